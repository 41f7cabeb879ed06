// The rotating drum in the kinematic mode (VALIDATION.md D2, D3): the
// pattern direction of size segregation and of its density reversal, mass
// conservation, and a uniform mixture staying uniform in the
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



TEST(D2, LargeGrainsGoToThePeriphery)
{
  const auto s = run_drum("D2 kinematic", "prm/drum_size_segregation.prm", "8");
  const auto &first = s.segregation.front(), &last = s.segregation.back();
  EXPECT_EQ(s.n_flow_solves, 0u);
  // large (species 0) outwards, small inwards, by more than 5 % of the
  // mean r^2 of the mixture
  EXPECT_GT(last.radial_moments.first - first.radial_moments.first,
            0.05 * mean_r2);
  EXPECT_LT(last.radial_moments.second - first.radial_moments.second,
            -0.05 * mean_r2);
  EXPECT_GT(last.segregation_index, 0.1);
  EXPECT_LT(std::abs(last.mass - first.mass) / first.mass, 1e-10);
}



TEST(D3, LargeDenserGrainsGoToTheCore)
{
  const auto s = run_drum("D3 kinematic", "prm/drum_density_reversal.prm", "8");
  const auto &first = s.segregation.front(), &last = s.segregation.back();
  EXPECT_LT(last.radial_moments.first - first.radial_moments.first,
            -0.05 * mean_r2);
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
