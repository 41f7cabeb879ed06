#include <grainflow/flow/surface_flow_profile.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace flow
  {
    double
    SurfaceFlowProfile::peak_surface_speed() const
    {
      return surface_speed.empty()
               ? 0.
               : *std::max_element(surface_speed.begin(), surface_speed.end());
    }



    double
    SurfaceFlowProfile::middle_layer_thickness() const
    {
      if (along.empty())
        return 0.;
      std::size_t middle = 0;
      for (std::size_t k = 1; k < along.size(); ++k)
        if (std::abs(along[k]) < std::abs(along[middle]))
          middle = k;
      return layer_thickness[middle];
    }



    SurfaceFlowProfile
    surface_flow_profile(const FlowSolver<2>    &flow,
                         const SurfaceLine      &line,
                         const dealii::Point<2> &centre,
                         const double            radius,
                         const unsigned int      n_stations,
                         const double            span,
                         const unsigned int      n_depths)
    {
      const dealii::Tensor<1, 2> t(
        {std::cos(line.angle), std::sin(line.angle)});
      const dealii::Tensor<1, 2> n({-t[1], t[0]}); // up, out of the bed
      // the first depth a fixed small distance under the surface itself
      // (not under the line: the surface's bow, the straightness, grows
      // under refinement and would move the sample into the layer's shear),
      // the last as far above the wall: the points stay inside the moved
      // mesh
      const double margin = 1e-3 * radius;

      std::vector<double>           along;
      std::vector<dealii::Point<2>> points;
      std::vector<double>           sampled_depth;
      for (unsigned int s = 0; s < n_stations; ++s)
      {
        const double xi
          = line.half_length * span
            * (n_stations == 1 ? 0. : -1. + 2. * s / (n_stations - 1.));
        const dealii::Point<2> top = line.centre + xi * t + line.height(xi) * n;
        // the wall below: |top - depth n - centre| = radius
        const dealii::Tensor<1, 2> r = top - centre;
        const double               b = r * n;
        const double bottom = b + std::sqrt(b * b - r * r + radius * radius);
        along.push_back(xi);
        sampled_depth.push_back(bottom - 2. * margin);
        for (unsigned int k = 0; k < n_depths; ++k)
          points.push_back(
            top - (margin + sampled_depth.back() * k / (n_depths - 1.)) * n);
      }
      const auto values = flow.point_values_where_found(points);

      SurfaceFlowProfile profile;
      for (unsigned int s = 0; s < n_stations; ++s)
      {
        // a station whose column leaves the moved mesh (a surface that is
        // no longer a graph over its line, or a point outside a chord of the
        // wall) is left out rather than guessed at
        if (std::any_of(values.begin() + s * n_depths,
                        values.begin() + (s + 1) * n_depths,
                        [](const auto &v)
                        {
                          return !v.has_value();
                        }))
          continue;
        const auto downhill = [&](const unsigned int k)
        {
          return -(values[s * n_depths + k]->velocity * t);
        };
        profile.along.push_back(along[s]);
        profile.surface_speed.push_back(downhill(0));
        // the first sign change of the downhill speed, linearly
        // interpolated between the sample depths
        double thickness = 0.;
        if (downhill(0) > 0.)
          for (unsigned int k = 1; k < n_depths; ++k)
            if (downhill(k) <= 0.)
            {
              const double step  = sampled_depth[s] / (n_depths - 1.),
                           upper = margin + (k - 1) * step;
              thickness
                = upper
                  + step * downhill(k - 1) / (downhill(k - 1) - downhill(k));
              break;
            }
        profile.layer_thickness.push_back(thickness);
      }
      return profile;
    }
  } // namespace flow
} // namespace grainflow
