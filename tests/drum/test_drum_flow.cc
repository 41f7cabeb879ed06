// The rotating drum in the full mode (VALIDATION.md D1): the transient mu(I)
// flow with inertia under a free surface that moves with the grains (ALE),
// run from solid-body rotation to its steady state. The numbers are held to
// the physics (an angle between the static and the fully mobilised friction
// angles) and to our DEM of seed 003's drum (doc/dem.md: 26.5 deg, surface
// speed 0.144 m/s, layer 12-14 mm deep at the middle).
#include "common/run_case.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using grainflow::testing::make_case;
using grainflow::testing::set_entry;

namespace
{
  /// D1 on the generated mesh of `cells` cells along the radius refined
  /// `level` times, to the steady state (or `end_time`)
  grainflow::simulator::RunSummary
  run_d1(const std::string &name,
         const unsigned int cells,
         const unsigned int level,
         const std::string &end_time  = "4",
         const std::string &overrides = "")
  {
    const auto s
      = make_case("prm/drum_flow.prm",
                  set_entry("Scene/Rotating drum/Cells along radius",
                            std::to_string(cells))
                    + set_entry("Scene/Refinement level", std::to_string(level))
                    + set_entry("Time stepping/End time", end_time) + overrides)
          ->run();
    const auto &last = s.free_surface.back();
    std::cout << name << ": " << s.n_cells << " cells, " << s.n_time_steps
              << " steps (" << s.rejected_steps
              << " rejected) to t = " << last.time << " s in " << s.wall_time
              << " s wall; angle " << last.angle << " deg, layer "
              << last.layer_thickness * 1e3 << " mm, peak surface speed "
              << last.peak_surface_speed << " m/s, straight to "
              << last.straightness * 1e3 << " mm, area drift "
              << last.area / s.free_surface.front().area - 1. << std::endl;
    return s;
  }

  constexpr double degrees = 180. / M_PI;
} // namespace



TEST(D1, FullFlowSettlesToASteadyLayer)
{
  const std::string directory = std::string(GRAINFLOW_TEST_OUTPUT) + "/d1";
  const auto        s
    = run_d1("D1 full", 3, 0, "4", set_entry("Output/Directory", directory));
  const auto &last = s.free_surface.back();
  // settled (the run stops at the steady-state tolerance) well before 4 s
  EXPECT_LT(last.time, 3.);
  // a flowing layer between the static and the fully mobilised friction
  // angles, atan(mu_s) = 20.9 and atan(mu_2) = 32.8 deg, and between our
  // DEM's 26.5 deg and seed 003's "about 30" (fig. 1), 1 deg either side
  EXPECT_GT(last.angle, std::atan(0.3819) * degrees);
  EXPECT_LT(last.angle, std::atan(0.6435) * degrees);
  EXPECT_GT(last.angle, 25.5);
  EXPECT_LT(last.angle, 31.);
  // the DEM's surface speed (0.144 m/s) within 25 %, its layer depth
  // (12-14 mm) within 25 %
  EXPECT_NEAR(last.peak_surface_speed, 0.144, 0.25 * 0.144);
  EXPECT_NEAR(last.layer_thickness, 0.013, 0.25 * 0.013);
  // the granular area is kept by the surface's motion (VALIDATION.md D1:
  // 0.1 %; what drifts, drifts in the start-up avalanche, doc/scenes/drum.md)
  EXPECT_LT(std::abs(last.area / s.free_surface.front().area - 1.), 1e-3);
  // the surface profile: downhill everywhere on its central 80 %, fastest
  // near the middle
  const auto &profile = s.final_surface_profile;
  ASSERT_EQ(profile.along.size(), 17u);
  for (const double u : profile.surface_speed)
    EXPECT_GT(u, 0.);
  EXPECT_GT(profile.middle_layer_thickness(), profile.layer_thickness.front());
  EXPECT_GT(profile.middle_layer_thickness(), profile.layer_thickness.back());

  // surface_shape.csv is the surface about its least-squares line (of y
  // on x, the contact points at half weight): the weighted heights and
  // their moment along x vanish, the largest height is the straightness,
  // and the rows go from the lower (downhill) contact point to the upper
  std::ifstream                      file(directory + "/surface_shape.csv");
  std::vector<std::array<double, 4>> rows;
  for (std::string line; std::getline(file, line);)
    if (!line.empty() && line[0] != '#' && line[0] != 'x')
    {
      std::array<double, 4> row;
      char                  comma;
      std::istringstream(line) >> row[0] >> comma >> row[1] >> comma >> row[2]
        >> comma >> row[3];
      rows.push_back(row);
    }
  ASSERT_GE(rows.size(), 10u);
  const double angle = last.angle / degrees;
  double       sum = 0., moment = 0., largest = 0.;
  for (unsigned int k = 0; k < rows.size(); ++k)
  {
    const double w   = (k == 0 || k + 1 == rows.size()) ? 0.5 : 1.;
    const double eta = rows[k][3];
    sum += w * eta;
    moment += w * (rows[k][2] * std::cos(angle) - eta * std::sin(angle)) * eta;
    largest = std::max(largest, std::abs(eta));
  }
  // to the file's 10 digits, against heights of some 1e-3 m
  EXPECT_LT(std::abs(sum), 1e-11);
  EXPECT_LT(std::abs(moment), 1e-12);
  EXPECT_NEAR(largest, last.straightness, 1e-9);
  EXPECT_LT(rows.front()[1], rows.back()[1]);
  for (unsigned int k = 1; k < rows.size(); ++k)
    EXPECT_GT(rows[k][2], rows[k - 1][2]);
}



// The iterative solver on the drum (FGMRES, AMG on the velocity block, the
// Schur approximation with the viscosity-weighted pressure mass matrix and
// the inertial pressure Laplacian): it converges on the drum's contrast (the
// plug's 1e5 Pa s cap, the surface's p_min), and
// - reproduces the direct solver's flow: both solve each step to the
//   relative residual 1e-6 (the prm's Nonlinear tolerance), so the surface's
//   angle, layer and speed after three steps agree to 100 times that;
// - its outer iterations stay bounded under refinement: the median per
//   linear solve on 1696 cells within 30 % of that on 424 (the bound of
//   VALIDATION.md F4).
TEST(DrumIterativeSolver, MatchesTheDirectOneAndScales)
{
  const std::string steps
    = set_entry("Time stepping/Time step", "0.0025")
      + set_entry("Flow solver/Maximum linear iterations", "3000");
  const auto iterative
    = set_entry("Flow solver/Linear solver", "iterative") + steps;
  const auto direct = run_d1("D1 direct", 6, 0, "0.0075", steps);
  const auto coarse = run_d1("D1 iterative", 6, 0, "0.0075", iterative);
  const auto fine   = run_d1("D1 iterative", 6, 1, "0.0075", iterative);

  const auto &a = coarse.free_surface.back();
  const auto &b = direct.free_surface.back();
  EXPECT_NEAR(a.angle, b.angle, 1e-4 * b.angle);
  EXPECT_NEAR(a.layer_thickness, b.layer_thickness, 1e-4 * b.layer_thickness);
  EXPECT_NEAR(a.peak_surface_speed,
              b.peak_surface_speed,
              1e-4 * b.peak_surface_speed);

  const auto median = [](const grainflow::simulator::RunSummary &s)
  {
    std::vector<unsigned int> counts;
    for (const auto &solve : s.solves)
      counts.insert(counts.end(),
                    solve.linear_iterations.begin(),
                    solve.linear_iterations.end());
    std::sort(counts.begin(), counts.end());
    return counts.size() % 2
             ? double(counts[counts.size() / 2])
             : 0.5
                 * (counts[counts.size() / 2 - 1] + counts[counts.size() / 2]);
  };
  const double m0 = median(coarse), m1 = median(fine);
  std::cout << "D1 iterative: median FGMRES iterations per linear solve " << m0
            << " (424 cells), " << m1 << " (1696 cells)" << std::endl;
  EXPECT_LT(std::max(m0, m1) / std::min(m0, m1), 1.3);
}



// The steady state does not remember the start (FreeSurfaceMesh: the end
// regions' mass balance). Without it the contact points only followed their
// neighbours, the steady shape was one condition short at each end, and
// the two starts settled 0.26 deg apart on this mesh (0.45 deg on 424
// cells); with it 0.11 deg, what remains being the two meshes gmsh makes
// at the two start angles.
TEST(D1, SteadyStateForgetsTheStart)
{
  const auto from_22 = run_d1("D1 from 22 deg", 3, 0).free_surface.back();
  const auto from_30
    = run_d1("D1 from 30 deg",
             3,
             0,
             "4",
             set_entry("Scene/Rotating drum/Surface angle", "30"))
        .free_surface.back();
  EXPECT_LT(std::abs(from_22.angle - from_30.angle), 0.2);
  EXPECT_NEAR(from_22.layer_thickness,
              from_30.layer_thickness,
              0.01 * from_30.layer_thickness);
  EXPECT_NEAR(from_22.peak_surface_speed,
              from_30.peak_surface_speed,
              0.01 * from_30.peak_surface_speed);
}



// The Coulomb wall (PHYSICS.md R8): the drum turns the bed only through the
// wall's friction. A half-full bed at angle theta needs the wall torque
// M g (4R/3pi) sin(theta) = mu_w R int p ds >= mu_w R M g, so sin(theta)
// <= (3pi/4) mu_w (int p ds over the bed's weight, >= 1): mu_w = 1 holds
// the rolling layer of the no-slip wall, mu_w = 0.12 cannot (16.5 deg with
// int p ds = M g), and the bed slides back along the wall.
TEST(CoulombWall, FrictionTurnsTheBedOrLetsItSlip)
{
  const double wall_speed = 16. * 2. * M_PI / 60. * 0.036; // Omega R
  const auto   late_means = [](const grainflow::simulator::RunSummary &s)
  {
    double slip = 0., angle = 0.;
    int    n = 0;
    for (const auto &sample : s.free_surface)
      if (sample.time >= 0.5)
      {
        slip += sample.wall_slip;
        angle += sample.angle;
        ++n;
      }
    return std::make_pair(slip / n, angle / n);
  };
  const auto coulomb = [](const std::string &friction)
  {
    return set_entry("Scene/Rotating drum/Wall condition", "Coulomb")
           + set_entry("Scene/Rotating drum/Wall friction", friction)
           + set_entry("Time stepping/Steady-state tolerance", "0");
  };

  const auto rough = run_d1("D1 mu_w = 1", 3, 0, "1.5", coulomb("1"));
  const auto [rough_slip, rough_angle] = late_means(rough);
  const auto smooth = run_d1("D1 mu_w = 0.12", 3, 0, "1.5", coulomb("0.12"));
  const auto [smooth_slip, smooth_angle] = late_means(smooth);
  std::cout << "Coulomb wall, means over t >= 0.5 s: mu_w = 1: slip "
            << rough_slip / wall_speed << " Omega R, angle " << rough_angle
            << " deg; mu_w = 0.12: slip " << smooth_slip / wall_speed
            << " Omega R, angle " << smooth_angle << " deg" << std::endl;

  // a rough wall: the grains creep along it (within the slip speed scale's
  // reach), the layer is the no-slip wall's (D1.FullFlowSettlesToASteadyLayer)
  EXPECT_LT(rough_slip, 0.1 * wall_speed);
  EXPECT_GT(rough.free_surface.back().angle, 25.5);
  EXPECT_LT(rough.free_surface.back().angle, 31.);
  // a smooth wall: the bed slides about as fast as the wall turns, at the
  // angle the wall's torque can hold, below the static angle atan(mu_s)
  EXPECT_GT(smooth_slip, 0.5 * wall_speed);
  EXPECT_GT(smooth_angle, std::asin(0.75 * M_PI * 0.12) * degrees - 1.);
  EXPECT_LT(smooth_angle, std::atan(0.3819) * degrees);
  // no flow through the wall: the granular area is kept
  for (const auto *s : {&rough, &smooth})
    EXPECT_LT(
      std::abs(s->free_surface.back().area / s->free_surface.front().area - 1.),
      1e-3);
}



// The steady state moves the mesh no more: over 10 revolutions (37.5 s)
// the granular area stays within 0.1 % (VALIDATION.md D1).
TEST(D1Slow, AreaOverTenRevolutions)
{
  const auto s     = run_d1("D1 ten revolutions",
                        3,
                        0,
                        "37.5",
                        set_entry("Time stepping/Steady-state tolerance", "0"));
  double     worst = 0.;
  for (const auto &sample : s.free_surface)
    worst = std::max(worst,
                     std::abs(sample.area / s.free_surface.front().area - 1.));
  std::cout << "D1 ten revolutions: worst area drift " << worst << std::endl;
  EXPECT_NEAR(s.free_surface.back().time, 37.5, 1e-9);
  EXPECT_LT(worst, 1e-3);
}



// Mesh convergence: angle, peak surface speed and layer depth change less
// at each refinement of the 3-cells-per-radius mesh (VALIDATION.md D1).
// Mesh sequencing (Time stepping/Steady-state refinements): level 0 from
// the flat start to its steady state, each finer level from the steady
// state of the one below (D1.SteadyStateForgetsTheStart is why that may
// stand for a start from rest; it spares the finest mesh the start-up).
// One time step for all levels, 3 ms (the finest mesh's surface Courant
// number 0.5): the steady state still depends on dt a little (216 cells,
// each run to 6 s: 27.2951 deg at 0.01 s, 27.2600 deg at 3 ms), likely
// through the mesh, whose vertices' places along the surface depend on
// the path the surface took (up to 0.26 mm, 6 % of a face, apart between
// the two), so the Courant cut's smaller steps on the finer meshes would
// add a change of dt to the change of h. (The free-surface stabilisation's
// spring is zero in a steady state: it acts on the surface's own rate of
// motion.) The steady-state tolerance is 3e-6 per 3 ms step (1e-5 per
// 0.01 s): the prm's 1e-4 per 0.01 s stops while the angle still swings by
// some 0.03 deg about its steady value (a damped oscillation of about
// 0.8 s), as much as it changes between the levels.
TEST(D1Slow, MeshConvergence)
{
  const auto s
    = run_d1("D1 mesh sequence",
             3,
             0,
             "10",
             set_entry("Time stepping/Steady-state refinements", "2")
               + set_entry("Time stepping/Time step", "0.003")
               + set_entry("Time stepping/Steady-state tolerance", "3e-6"));
  ASSERT_EQ(s.mesh_stages.size(), 3u);
  for (const auto &stage : s.mesh_stages)
  {
    const auto &f = *stage.free_surface;
    std::cout << "D1 mesh sequence: " << stage.n_cells << " cells, "
              << stage.n_dofs << " DoFs, steady at t = " << stage.time << " s ("
              << stage.wall_time << " s wall): angle " << f.angle
              << " deg, peak surface speed " << f.peak_surface_speed
              << " m/s, layer " << f.layer_thickness * 1e3 << " mm"
              << std::endl;
    // each level reached its steady state before the end time
    EXPECT_LT(stage.time, 10. - 1e-9);
  }
  const auto change = [&](const auto member, const unsigned int k)
  {
    return std::abs((*s.mesh_stages[k + 1].free_surface).*member
                    - (*s.mesh_stages[k].free_surface).*member);
  };
  using Sample = grainflow::simulator::RunSummary::FreeSurfaceSample;
  for (const auto member :
       {&Sample::angle, &Sample::peak_surface_speed, &Sample::layer_thickness})
  {
    std::cout << "D1 mesh convergence: changes " << change(member, 0) << ", "
              << change(member, 1) << std::endl;
    EXPECT_LT(change(member, 1), change(member, 0));
  }
}
