#ifndef grainflow_geometry_chute_scenes_h
#define grainflow_geometry_chute_scenes_h

#include <deal.II/base/function.h>

#include <grainflow/geometry/scene.h>

namespace grainflow
{
  namespace geometry
  {
    /**
     * F1 (VALIDATION.md): the steady Bagnold profile on an inclined plane.
     * x along the slope, y normal to it; rough base (no slip) at y = 0, free
     * surface at y = h, periodic in x. With mu(I_theta) = tan(theta) the
     * exact solution is p = f rho g cos(theta) (h - y) and
     * u = (2/3)(I_theta/d) sqrt(f g cos(theta)) (h^{3/2} - (h - y)^{3/2}).
     */
    template <int dim>
    class InclinedChuteSolution : public dealii::Function<dim>
    {
    public:
      InclinedChuteSolution(const double angle,
                            const double depth,
                            const double inertial_number,
                            const double diameter,
                            const double solids_fraction,
                            const double density,
                            const double gravity);

      double
      value(const dealii::Point<dim> &p,
            const unsigned int        component) const override;
      dealii::Tensor<1, dim>
      gradient(const dealii::Point<dim> &p,
               const unsigned int        component) const override;

      const double angle, depth, inertial_number, diameter, solids_fraction,
        density, gravity;
    };

    /**
     * F2 (VALIDATION.md), generalised to a moving wall: flow along x between
     * a fixed wall at y = -W/2 and a wall at y = W/2 that moves with speed U
     * along x, under confining pressure p_w, gravity g along -x (g may be 0:
     * plane Couette flow). Then p = p_w and the shear stress is
     * tau(y) = rho_b g y + tau_0; where |tau| > mu_s p_w the material flows
     * with du/dy = sign(tau) I sqrt(p_w/rho)/d, mu(I) = |tau|/p_w, and it is
     * rigid elsewhere. u(-W/2) = 0, and tau_0 is found by bisection so that
     * u(W/2) = U (tau_0 = 0 by symmetry when U = 0, the F2 case).
     */
    template <int dim>
    class VerticalChuteSolution : public dealii::Function<dim>
    {
    public:
      VerticalChuteSolution(const rheology::FrictionLaw &law,
                            const double                 width,
                            const double                 confining_pressure,
                            const double                 diameter,
                            const double                 solids_fraction,
                            const double                 density,
                            const double                 gravity,
                            const double                 wall_velocity = 0.);

      double
      value(const dealii::Point<dim> &p,
            const unsigned int        component) const override;
      dealii::Tensor<1, dim>
      gradient(const dealii::Point<dim> &p,
               const unsigned int        component) const override;

      /// The plug half-width y_s of the symmetric case U = 0.
      double
      plug_half_width() const;
      /// du/dy at y.
      double
      shear_rate(const double y) const;

    private:
      /// int_{a}^{b} du/dy dy, split where the integrand is not smooth
      double
      integrate_shear_rate(const double a, const double b) const;

      const rheology::FrictionLaw &law;
      const double                 width, confining_pressure, diameter, density;
      const double                 weight;      // rho_b g
      double                       wall_stress; // tau_0
    };
  } // namespace geometry
} // namespace grainflow

#endif
