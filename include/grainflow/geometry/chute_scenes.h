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
     * F2 (VALIDATION.md): flow down a vertical channel between walls at
     * y = -W/2 and y = W/2 under confining pressure p_w, periodic along the
     * flow (x, gravity along -x). p = p_w, |tau| = rho_b g |y|, a plug for
     * |y| < y_s = mu_s p_w/(rho_b g), and du/dy = I(y) sqrt(p_w/rho)/d with
     * mu(I(y)) = rho_b g |y| / p_w outside it.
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
                            const double                 gravity);

      double
      value(const dealii::Point<dim> &p,
            const unsigned int        component) const override;
      dealii::Tensor<1, dim>
      gradient(const dealii::Point<dim> &p,
               const unsigned int        component) const override;

      /// The plug half-width y_s.
      double
      plug_half_width() const;
      /// |du/dy| at distance |y| from the centre.
      double
      shear_rate(const double distance_from_centre) const;

    private:
      const rheology::FrictionLaw &law;
      const double                 width, confining_pressure, diameter, density;
      const double
        stress_gradient; // rho_b g / p_w: mu(y) = stress_gradient |y|
    };
  } // namespace geometry
} // namespace grainflow

#endif
