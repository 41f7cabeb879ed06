#ifndef grainflow_transport_weight_direction_h
#define grainflow_transport_weight_direction_h

#include <deal.II/base/tensor.h>

#include <grainflow/rheology/mixture.h>

#include <algorithm>

namespace grainflow
{
  namespace transport
  {
    /**
     * The direction in which the contact network carries the weight:
     * e = -grad p / |grad p|, "up" through a flowing layer (S1, S2 and the
     * accumulation direction of K2, PHYSICS.md sections 2-3), and g_n, the
     * part of g along it (S3's (2.12b), S5's g_y).
     *
     * Where the weight sets the pressure, |grad p| is of the order of
     * rho_b |g|. A gradient below `flat_fraction` f min(rho_p,i) |g| is not
     * one the weight sets: the pressure is flat up to round-off and
     * discretisation noise (the vertical chute, p = p_w, PHYSICS.md F2), and
     * its direction is noise. There e is opposite to gravity and all of g
     * counts as normal.
     */
    template <int dim>
    class WeightDirection
    {
    public:
      /// the relative size of a gradient that counts as flat
      static constexpr double flat_fraction = 1e-6;

      WeightDirection(const rheology::Mixture      &mixture,
                      const dealii::Tensor<1, dim> &gravity)
          : gravity(gravity)
          , threshold(flat_fraction * mixture.solids_fraction
                      * std::min_element(mixture.species.begin(),
                                         mixture.species.end(),
                                         [](const auto &a, const auto &b)
                                         {
                                           return a.density < b.density;
                                         })
                          ->density
                      * gravity.norm())
      {
      }

      bool
      flat(const dealii::Tensor<1, dim> &pressure_gradient) const
      {
        return !(pressure_gradient.norm() >= threshold);
      }

      /// e, a unit vector
      dealii::Tensor<1, dim>
      upward(const dealii::Tensor<1, dim> &pressure_gradient) const
      {
        if (flat(pressure_gradient))
          return -gravity / gravity.norm();
        return -pressure_gradient / pressure_gradient.norm();
      }

      /// g_n = (g . e) e
      dealii::Tensor<1, dim>
      normal_gravity(const dealii::Tensor<1, dim> &pressure_gradient) const
      {
        if (flat(pressure_gradient))
          return gravity;
        const dealii::Tensor<1, dim> e = upward(pressure_gradient);
        return (gravity * e) * e;
      }

      const dealii::Tensor<1, dim> &
      gravity_vector() const
      {
        return gravity;
      }

    private:
      dealii::Tensor<1, dim> gravity;
      double                 threshold;
    };
  } // namespace transport
} // namespace grainflow

#endif
