#ifndef grainflow_core_slab_window_h
#define grainflow_core_slab_window_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace grainflow
{
  /**
   * Where a layer profile is sampled, for S(t) (seed 003 (4.1)): equal slabs
   * of the coordinate s = (x - origin) . across over [lower, upper], counting
   * only points with |(x - origin) . along| <= half_width (the central
   * strip of a drum's flowing layer; everything for a chute).
   */
  template <int dim>
  struct SlabWindow
  {
    dealii::Point<dim>     origin;
    dealii::Tensor<1, dim> across;
    double                 lower = 0., upper = 1.;
    dealii::Tensor<1, dim> along;
    double                 half_width = std::numeric_limits<double>::infinity();

    /// The slab of `x` in 0..n_slabs-1, or n_slabs if outside the window.
    unsigned int
    slab(const dealii::Point<dim> &x, const unsigned int n_slabs) const
    {
      const dealii::Tensor<1, dim> r = x - origin;
      const double                 s = r * across;
      if (s < lower || s > upper
          || (std::isfinite(half_width) && std::abs(r * along) > half_width))
        return n_slabs;
      return std::min<unsigned int>(static_cast<unsigned int>(
                                      (s - lower) / (upper - lower) * n_slabs),
                                    n_slabs - 1);
    }
  };

  /**
   * The window of S(t) in a rotating drum, the one the DEM's grid and the
   * continuum's field are both binned in (seed 003 section 4, "the central
   * 1/7 of the drum"): the strip across the flowing layer normal to the
   * surface line x . n = offset, n = (-sin a, cos a) out of the bed (a the
   * line's inclination), centred on the chord's middle (the axis's
   * projection, offset n), 1/7 of the chord wide, from the surface line down
   * to the wall (depth radius + offset). The axis is at the origin.
   */
  inline SlabWindow<2>
  drum_layer_window(const double radius,
                    const double surface_offset,
                    const double surface_angle)
  {
    SlabWindow<2> window;
    window.across = dealii::Tensor<1, 2>(
      {-std::sin(surface_angle), std::cos(surface_angle)});
    window.along = dealii::Tensor<1, 2>(
      {std::cos(surface_angle), std::sin(surface_angle)});
    window.origin = dealii::Point<2>(surface_offset * window.across);
    window.lower  = -(radius + surface_offset);
    window.upper  = 0.;
    window.half_width
      = std::sqrt(
          std::max(0., radius * radius - surface_offset * surface_offset))
        / 7.;
    return window;
  }
} // namespace grainflow

#endif
