#include "drum/drum_case.h"

#include "common/run_case.h"

#include <iostream>

namespace grainflow
{
  namespace testing
  {
    simulator::RunSummary
    run_drum_case(const std::string &name,
                  const std::string &prm,
                  const std::string &end_time,
                  const std::string &overrides)
    {
      const auto s
        = make_case(prm,
                    set_entry("Time stepping/End time", end_time) + overrides)
            ->run();
      const auto &first = s.segregation.front(), &last = s.segregation.back();
      const auto &fit = s.segregation_index_fit;
      std::cout << name << ": " << s.n_cells << " cells, "
                << s.n_transport_steps << " transport steps";
      if (!s.free_surface.empty())
        std::cout << ", " << s.n_flow_solves << " flow steps ("
                  << s.rejected_steps << " rejected), surface at "
                  << s.free_surface.back().angle << " deg, area drift "
                  << s.free_surface.back().area / s.free_surface.front().area
                       - 1.;
      std::cout << ", " << s.wall_time
                << " s wall; S(end) = " << last.segregation_index
                << ", fit S_f = " << fit.final_value
                << ", tau_c = " << fit.time_scale
                << " s; mean r^2 of species 0: " << first.radial_moments.first
                << " -> " << last.radial_moments.first
                << " m^2, of species 1: " << first.radial_moments.second
                << " -> " << last.radial_moments.second << " m^2; mass drift "
                << (last.mass - first.mass) / first.mass << std::endl;
      return s;
    }
  } // namespace testing
} // namespace grainflow
