#ifndef grainflow_core_slab_window_h
#define grainflow_core_slab_window_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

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
} // namespace grainflow

#endif
