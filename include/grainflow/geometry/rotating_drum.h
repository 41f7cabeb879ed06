#ifndef grainflow_geometry_rotating_drum_h
#define grainflow_geometry_rotating_drum_h

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <grainflow/core/slab_window.h>

namespace grainflow
{
  namespace geometry
  {
    /**
     * The signed distance c from the drum centre to a straight free surface
     * such that the circular segment below it fills `fill_fraction` of the
     * disk of radius R: f = (pi - acos(c/R) + (c/R) sqrt(1 - c^2/R^2)) / pi.
     */
    double
    drum_surface_offset(const double fill_fraction, const double radius);

    /// The geometry and kinematics of a rotating drum with a flat surface.
    struct DrumGeometry
    {
      double radius;
      double surface_offset; ///< c: the surface is x . n = c
      double angle;          ///< of the surface to the horizontal, rad
      double rotation_rate;  ///< Omega, rad/s, > 0 anticlockwise

      /// unit vector along the surface, uphill (the flow runs against it)
      dealii::Tensor<1, 2>
      tangent() const;
      /// unit normal of the surface, out of the material
      dealii::Tensor<1, 2>
      normal() const;
      /// half length of the surface chord, sqrt(R^2 - c^2)
      double
      half_length() const;
    };

    /**
     * Where seed 003 (4.1) samples S(t) under a flat surface: the central
     * 1/7 of the surface, binned normal to it from the surface through the
     * bed to the wall (their 185 bins of 0.2 mm span the 37 mm from the
     * surface of the half-full drum to its wall). The drum's centre is the
     * origin.
     */
    SlabWindow<2>
    central_layer_window(const DrumGeometry &geometry);

    /**
     * The kinematic flow of continuum drum models (Khakhar, McCarthy &
     * Ottino 1997; Christov, Ottino & Lueptow 2011) as a stream function
     * psi, u = (d psi/dy, -d psi/dx):
     *  - solid-body rotation psi_b = Omega (R^2 - |x|^2) / 2 below a surface
     *    layer (psi = 0 on the wall);
     *  - in the layer -delta(xi) < eta < 0 (xi along the surface from its
     *    middle, eta the distance above the surface), a velocity along the
     *    surface linear in depth
     *    that equals the solid-body velocity at the base of the layer and
     *    carries back the flux the rotation brings up: psi = 0 on the
     *    surface.
     * The layer is a fixed fraction of the bed depth below the surface,
     * delta = delta_0 (c + sqrt(R^2 - xi^2)) / (c + R), which is the
     * classical delta_0 sqrt(1 - xi^2/L^2) for a half-full drum and stays
     * inside the drum for any fill. psi and u . t are continuous at the base
     * of the layer; all boundaries are the streamline psi = 0.
     */
    class DrumLayerStreamFunction : public dealii::Function<2>
    {
    public:
      DrumLayerStreamFunction(const DrumGeometry &geometry,
                              const double        layer_thickness);

      double
      value(const dealii::Point<2> &p, const unsigned int = 0) const override;

      /// the surface speed (along -tangent) at the middle of the surface
      double
      surface_speed() const;

    private:
      const DrumGeometry geometry;
      const double       layer_thickness;
    };

    /// The lithostatic pressure rho_b g cos(theta) times the depth below the
    /// surface (zero above it), with its gradient.
    class DrumLithostaticPressure : public dealii::Function<2>
    {
    public:
      DrumLithostaticPressure(const DrumGeometry &geometry,
                              const double        bulk_density,
                              const double        gravity);

      double
      value(const dealii::Point<2> &p, const unsigned int = 0) const override;
      dealii::Tensor<1, 2>
      gradient(const dealii::Point<2> &p,
               const unsigned int = 0) const override;

    private:
      const DrumGeometry geometry;
      const double       weight; ///< rho_b g cos(theta)
    };
  } // namespace geometry
} // namespace grainflow

#endif
