#ifndef grainflow_tests_drum_case_h
#define grainflow_tests_drum_case_h

#include <grainflow/simulator/simulator.h>

#include <string>

namespace grainflow
{
  namespace testing
  {
    /// the mean r^2 of the mixture in the half-full 36 mm drum: R^2/2
    constexpr double drum_mean_r2 = 0.5 * 0.036 * 0.036;

    /**
     * A segregation case of the rotating drum, `prm` with `end_time` and
     * `overrides` applied, run with its key numbers printed under `name`:
     * S at the end and its fit, the radial moments of both species, the
     * mass drift of phi, and for the full mode the flow steps and the
     * surface's angle and area drift.
     */
    simulator::RunSummary
    run_drum_case(const std::string &name,
                  const std::string &prm,
                  const std::string &end_time,
                  const std::string &overrides);
  } // namespace testing
} // namespace grainflow

#endif
