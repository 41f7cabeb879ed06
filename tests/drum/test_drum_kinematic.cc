// The rotating drum in the kinematic mode (VALIDATION.md D2, D3): the
// model's own prediction of size segregation and of its density reversal
// (regression tests with tolerances from mesh and time-step convergence),
// mass conservation, and a uniform mixture staying uniform in the
// divergence-free prescribed flow.
#include "common/run_case.h"
#include "drum/drum_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using grainflow::testing::set_entry;

namespace
{
  /// a drum case for `end_time` seconds on the coarse mesh (424 cells: the
  /// tests check directions and conservation, which do not need the
  /// resolution of the prm cases)
  grainflow::simulator::RunSummary
  run_drum(const std::string &name,
           const std::string &prm,
           const std::string &end_time,
           const std::string &overrides = "")
  {
    return grainflow::testing::run_drum_case(name,
                                             prm,
                                             end_time,
                                             set_entry("Scene/Refinement level",
                                                       "0")
                                               + overrides);
  }

  constexpr double mean_r2 = grainflow::testing::drum_mean_r2;
} // namespace



namespace
{
  /// |value - reference| within `mesh` + `step`: the discretisation error
  /// of the reference, estimated by the same case on 1696 cells and at
  /// half the step (doc/scenes/drum.md, "Regression references")
  void
  expect_within_discretisation_error(const std::string &what,
                                     const double       value,
                                     const double       reference,
                                     const double       mesh,
                                     const double       step)
  {
    std::cout << what << ": " << value << " (reference " << reference << " +- "
              << mesh + step << ")" << std::endl;
    EXPECT_NEAR(value, reference, mesh + step) << what;
  }
} // namespace



// Regression tests of the model's own prediction, not comparisons with the
// DEM (the calibration issue holds D2 and D3 to it): the kinematic drum at
// 8 s on 424 cells, the mean r^2 of each species (end over start) and S.
// They guard the closure, its kinetic stress and diffusion, and the
// transport against unintended change; a change that is meant moves the
// references, which the doc's study then remeasures.
TEST(D2, RegressionOfTheKinematicPattern)
{
  const auto s = run_drum("D2 kinematic", "prm/drum_size_segregation.prm", "8");
  const auto &first = s.segregation.front(), &last = s.segregation.back();
  EXPECT_EQ(s.n_flow_solves, 0u);
  // level 0 / level 1 / steps of 0.01 s: 1.197939 / 1.199371 / 1.197721;
  // 0.802061 / 0.800629 / 0.802279; S 0.274195 / 0.272209 / 0.273776
  expect_within_discretisation_error("mean r^2 of the large grains, end/start",
                                     last.radial_moments.first
                                       / first.radial_moments.first,
                                     1.197939,
                                     0.001433,
                                     0.000217);
  expect_within_discretisation_error("mean r^2 of the small grains, end/start",
                                     last.radial_moments.second
                                       / first.radial_moments.second,
                                     0.802061,
                                     0.001433,
                                     0.000217);
  expect_within_discretisation_error("S(8 s)",
                                     last.segregation_index,
                                     0.274195,
                                     0.001986,
                                     0.000419);
  EXPECT_LT(std::abs(last.mass - first.mass) / first.mass, 1e-10);
}



TEST(D3, RegressionOfTheKinematicReversal)
{
  const auto s = run_drum("D3 kinematic", "prm/drum_density_reversal.prm", "8");
  const auto &first = s.segregation.front(), &last = s.segregation.back();
  // level 0 / level 1 / steps of 0.01 s: 0.955921 / 0.957291 / 0.956077;
  // 1.004898 / 1.004745 / 1.004880; S 0.012876 / 0.012221 / 0.012876
  expect_within_discretisation_error("mean r^2 of the large grains, end/start",
                                     last.radial_moments.first
                                       / first.radial_moments.first,
                                     0.955921,
                                     0.001370,
                                     0.000156);
  expect_within_discretisation_error("mean r^2 of the small grains, end/start",
                                     last.radial_moments.second
                                       / first.radial_moments.second,
                                     1.004898,
                                     0.000152,
                                     0.000017);
  expect_within_discretisation_error("S(8 s)",
                                     last.segregation_index,
                                     0.012876,
                                     0.000655,
                                     1e-6);
  EXPECT_LT(std::abs(last.mass - first.mass) / first.mass, 1e-10);
}



TEST(D2, UniformMixtureStaysUniform)
{
  // no segregation (b_k = 0, b_c = 0) but diffusion: phi = 1/2 is a steady
  // state, and the prescribed flow u = curl psi_h (psi_h continuous) is
  // divergence-free in every cell with u . n continuous across faces, so the
  // DG scheme keeps phi = 1/2 to round-off (measured 1e-15)
  const auto s
    = run_drum("D2 uniform",
               "prm/drum_size_segregation.prm",
               "2",
               set_entry("Segregation/Kinetic stress partition/b_k", "0"));
  for (const double b : s.segregation.back().bins)
    EXPECT_NEAR(b, 0.5, 1e-12);
}
