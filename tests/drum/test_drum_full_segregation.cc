// Segregation in the rotating drum in the full mode (VALIDATION.md D2, D3):
// phi carried on the mesh that moves with the free surface (ALE)
// by the solved transient mu(I) flow. Mass is kept cell by cell, a uniform
// mixture stays uniform through the start-up avalanche (the largest mesh
// motion of the run), and the patterns go the way of the kinematic mode's.
#include "common/run_case.h"
#include "drum/drum_case.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <utility>

using grainflow::testing::set_entry;

namespace
{
  /// a full-mode drum case on the mesh of 3 cells along the radius (216
  /// cells) for `end_time` seconds
  grainflow::simulator::RunSummary
  run_full(const std::string &name,
           const std::string &prm,
           const std::string &end_time,
           const std::string &overrides = "")
  {
    return grainflow::testing::run_drum_case(
      name,
      prm,
      end_time,
      set_entry("Scene/Rotating drum/Cells along radius", "3") + overrides);
  }

  constexpr double mean_r2 = grainflow::testing::drum_mean_r2;
} // namespace



// No segregation velocity (b_k = b_c = 0: S3's diffusion only) between
// identical species: phi = 1/2 is a steady state of T1, so what moves it is
// the scheme. Over the first second the surface avalanches from 30 degrees
// and the mesh moves the most. The budget is the accuracy target
// for S(t), 2 % of it, taken at seed 003 Table 3's S_f = 0.40 for D2: a
// uniform mixture must not show more segregation than that, at the shipped
// 0.01 s flow step and at 0.04 s with the surface sub-cycled, split and with
// the implicit advection (whose flux through the surface is implicit). The
// mass of phi is kept to round-off (every step conserves it exactly).
TEST(DrumALE, UniformMixtureStaysUniformAndMassIsKept)
{
  constexpr double                          budget = 0.02 * 0.40;
  const std::pair<std::string, std::string> cases[]
    = {{"0.01", "split"}, {"0.04", "split"}, {"0.04", "implicit advection"}};
  for (const auto &[step, scheme] : cases)
  {
    const std::string name
      = "uniform on the moving mesh, flow step " + step + " s, " + scheme;
    const auto s
      = run_full(name,
                 "prm/drum_size_segregation_full.prm",
                 "1",
                 set_entry("Mixture/Particle diameters", "2e-3, 2e-3")
                   + set_entry("Segregation/Kinetic stress partition/b_k", "0")
                   + set_entry("Segregation/Diffusion/Model", "closure")
                   + set_entry("Output/Sampling interval", "0.1")
                   + set_entry("Time stepping/Time step", step)
                   + set_entry("Time stepping/Time step error tolerance", "0")
                   + set_entry("Time stepping/Surface sub-cycling",
                               step == "0.01" ? "false" : "true")
                   + set_entry("Transport/Time integration", scheme));
    double deviation = 0., largest_S = 0.;
    for (const auto &sample : s.segregation)
    {
      largest_S = std::max(largest_S, sample.segregation_index);
      for (const double b : sample.bins)
        deviation = std::max(deviation, std::abs(b - 0.5));
    }
    std::cout << name << ": max |bin - 1/2| = " << deviation
              << ", largest S = " << largest_S << std::endl;
    // the surface has moved: the start-up avalanche lowers the angle
    EXPECT_LT(s.free_surface.back().angle, 29.5);
    const double mass_0 = s.segregation.front().mass;
    for (const auto &sample : s.segregation)
      EXPECT_NEAR(sample.mass, mass_0, 1e-12 * mass_0);
    EXPECT_LT(largest_S, budget);
  }
}



// D2 and D3 on the solved flow: smoke tests of the pattern's direction
// (the 5 % margins are not an error estimate), mass and area; the
// calibration issue holds them to the DEM.
TEST(D2Full, SmokeLargeGrainsGoToThePeriphery)
{
  const auto  s     = run_full("D2 full",
                          "prm/drum_size_segregation_full.prm",
                          "6",
                          set_entry("Output/Sampling interval", "0.1"));
  const auto &first = s.segregation.front(), &last = s.segregation.back();
  // large (species 0) outwards, small inwards, by more than 5 % of the
  // mean r^2 of the mixture, as in the kinematic mode (D2.*)
  EXPECT_GT(last.radial_moments.first - first.radial_moments.first,
            0.05 * mean_r2);
  EXPECT_LT(last.radial_moments.second - first.radial_moments.second,
            -0.05 * mean_r2);
  EXPECT_GT(last.segregation_index, 0.1);
  EXPECT_LT(std::abs(last.mass - first.mass) / first.mass, 1e-10);
  EXPECT_LT(std::abs(s.free_surface.back().area / s.free_surface.front().area
                     - 1.),
            1e-3);
}



TEST(D3Full, SmokeLargeDenserGrainsGoToTheCore)
{
  const auto  s     = run_full("D3 full",
                          "prm/drum_density_reversal_full.prm",
                          "6",
                          set_entry("Output/Sampling interval", "0.1"));
  const auto &first = s.segregation.front(), &last = s.segregation.back();
  EXPECT_LT(last.radial_moments.first - first.radial_moments.first,
            -0.05 * mean_r2);
  EXPECT_LT(std::abs(last.mass - first.mass) / first.mass, 1e-10);
}



// The shipped files' adaptive steps against fixed steps four times smaller
// than the 0.01 s they replace (the surface cut to its Courant number), on
// 216 cells through the start-up avalanche and the rise of S: the issue's
// accuracy targets for the fast runs, S within 2 %, the angle within 0.1
// degrees, layer and surface speed within 2 % of the small-step run.
TEST(DrumAdaptiveSteps, MatchSmallFixedSteps)
{
  const auto adaptive = run_full("D2 full, adaptive steps",
                                 "prm/drum_size_segregation_full.prm",
                                 "2",
                                 set_entry("Output/Sampling interval", "0.1"));
  const auto fixed
    = run_full("D2 full, fixed 0.0025 s steps",
               "prm/drum_size_segregation_full.prm",
               "2",
               set_entry("Output/Sampling interval", "0.1")
                 + set_entry("Time stepping/Time step", "0.0025")
                 + set_entry("Time stepping/Time step error tolerance", "0")
                 + set_entry("Time stepping/Surface sub-cycling", "false"));
  const auto  &a = adaptive.free_surface.back(), &f = fixed.free_surface.back();
  const double S_a = adaptive.segregation.back().segregation_index;
  const double S_f = fixed.segregation.back().segregation_index;
  std::cout << "adaptive against 0.0025 s steps at 2 s: "
            << adaptive.n_flow_solves << " / " << fixed.n_flow_solves
            << " flow steps, S " << S_a << " / " << S_f << ", angle " << a.angle
            << " / " << f.angle << " deg, layer " << a.layer_thickness << " / "
            << f.layer_thickness << " m, surface speed " << a.peak_surface_speed
            << " / " << f.peak_surface_speed << " m/s" << std::endl;
  EXPECT_LT(adaptive.n_flow_solves, fixed.n_flow_solves / 2);
  EXPECT_NEAR(S_a, S_f, 0.02 * S_f);
  EXPECT_NEAR(a.angle, f.angle, 0.1);
  EXPECT_NEAR(a.layer_thickness, f.layer_thickness, 0.02 * f.layer_thickness);
  EXPECT_NEAR(a.peak_surface_speed,
              f.peak_surface_speed,
              0.02 * f.peak_surface_speed);
}
