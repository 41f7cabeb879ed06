// Regression tests F1-F4 (VALIDATION.md): errors against exact solutions at
// each refinement level, observed orders, iteration counts.
#include <deal.II/base/function.h>
#include <deal.II/base/utilities.h>

#include <grainflow/geometry/chute_scenes.h>

#include "common/run_case.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>

using grainflow::testing::make_case;
using grainflow::testing::observed_order;
using grainflow::testing::set_entry;

namespace
{
  /// Stored rounded errors: one line "level u_l2 u_h1 p_l2" per level.
  std::map<unsigned int, std::array<double, 3>>
  read_expected(const std::string &name)
  {
    std::ifstream in(std::string(GRAINFLOW_SOURCE_DIR) + "/tests/regression/"
                     + name + ".expected");
    std::map<unsigned int, std::array<double, 3>> expected;
    std::string                                   line;
    while (std::getline(in, line))
    {
      if (line.empty() || line[0] == '#')
        continue;
      std::istringstream    ss(line);
      unsigned int          level;
      std::array<double, 3> e;
      ss >> level >> e[0] >> e[1] >> e[2];
      expected[level] = e;
    }
    return expected;
  }

  struct LevelResult
  {
    unsigned int                level;
    grainflow::flow::FlowErrors errors;
    double                      h;
  };

  /// Run `prm` at each level and compare with `name`.expected (2%).
  std::vector<LevelResult>
  convergence_study(const std::string               &prm,
                    const std::string               &name,
                    const std::vector<unsigned int> &levels,
                    const std::string               &overrides = "")
  {
    const auto               expected = read_expected(name);
    std::vector<LevelResult> results;
    std::cout << name
              << ": level  cells  dofs  ||u-u_h||_L2  |u-u_h|_H1  "
                 "||p-p_h||_L2\n";
    for (const unsigned int level : levels)
    {
      auto       sim     = make_case(prm,
                           overrides
                             + set_entry("Scene/Refinement level",
                                         std::to_string(level)));
      const auto summary = sim->run();
      EXPECT_TRUE(summary.errors.has_value());
      const auto &e = *summary.errors;
      std::cout << std::setprecision(3) << std::scientific << name << ": "
                << level << ' ' << summary.n_cells << ' ' << summary.n_dofs
                << ' ' << e.velocity_l2 << ' ' << e.velocity_h1_seminorm << ' '
                << e.pressure_l2 << std::defaultfloat << std::endl;
      results.push_back({level, e, 0.});
      const auto it = expected.find(level);
      EXPECT_NE(it, expected.end()) << "no stored errors for level " << level;
      if (it == expected.end())
        continue;
      const double measured[3]
        = {e.velocity_l2, e.velocity_h1_seminorm, e.pressure_l2};
      // ||u_h||, |u_h|_H1, ||p_h||: the scale of "exact to solver tolerance"
      const auto norms = sim->flow_solver().compute_errors(
        dealii::Functions::ZeroFunction<2>(3));
      const double scale[3]
        = {norms.velocity_l2, norms.velocity_h1_seminorm, norms.pressure_l2};
      // 2% of the stored value; a stored 0 means "exact up to the nonlinear
      // tolerance 1e-8", relative to the norm of the solution
      for (unsigned int k = 0; k < 3; ++k)
        if (it->second[k] > 0.)
          EXPECT_NEAR(measured[k], it->second[k], 0.02 * it->second[k])
            << name << " level " << level << " norm " << k;
        else
          EXPECT_LT(measured[k], 1e-8 * scale[k])
            << name << " level " << level << " norm " << k;
    }
    return results;
  }
} // namespace



namespace
{
  /// Observed order of ||u - u_h||_L2 between successive levels >= min_order.
  void
  expect_velocity_orders(const std::vector<LevelResult> &results,
                         const std::string              &name,
                         const double                    min_order)
  {
    for (unsigned int k = 1; k < results.size(); ++k)
    {
      const double rate = observed_order(results[k - 1].errors.velocity_l2,
                                         results[k].errors.velocity_l2);
      std::cout << name << ": order of ||u - u_h||_L2 at level "
                << results[k].level << ": " << rate << std::endl;
      EXPECT_GE(rate, min_order);
    }
  }
} // namespace



// F1: Bagnold profile on the 25 degree chute, Q2-Q1. The velocity has
// limited smoothness at the free surface; VALIDATION.md expects order >= 1.8.
TEST(F1, InclinedChuteBagnoldConvergence)
{
  const auto results = convergence_study("prm/inclined_chute.prm",
                                         "f1_inclined_chute",
                                         {0, 1, 2, 3, 4});
  expect_velocity_orders(results, "F1", 1.8);
  // the lithostatic pressure is linear: exact up to solver tolerance
  for (unsigned int k = 1; k < results.size(); ++k)
    EXPECT_LT(results[k].errors.pressure_l2, 1e-8);
}



// F2: vertical chute; profile outside the plug and the plug half-width.
TEST(F2, VerticalChuteProfileAndPlug)
{
  const auto results = convergence_study("prm/vertical_chute.prm",
                                         "f2_vertical_chute",
                                         {1, 2, 3, 4});
  expect_velocity_orders(results, "F2", 1.5);

  for (const unsigned int level : {2u, 3u, 4u})
  {
    auto sim
      = make_case("prm/vertical_chute.prm",
                  set_entry("Scene/Refinement level", std::to_string(level)));
    sim->run();
    const auto exact = std::dynamic_pointer_cast<
      const grainflow::geometry::VerticalChuteSolution<2>>(
      sim->scene().exact_flow_solution());
    ASSERT_TRUE(exact);
    const double W = 0.05, cell = W / (8 << level);
    const double y_s = exact->plug_half_width();

    // outside the plug (one cell away from its edge): pointwise error
    std::vector<dealii::Point<2>> points;
    for (unsigned int i = 0; i <= 2000; ++i)
      points.emplace_back(0., -W / 2. + W * i / 2000.);
    const auto   values     = sim->flow_solver().point_values(points);
    const double plug_speed = std::abs(exact->value(dealii::Point<2>(), 0));
    double       max_error  = 0.;
    double       wall_shear = 0.;
    for (unsigned int i = 0; i < points.size(); ++i)
    {
      wall_shear = std::max(wall_shear, values[i].shear_rate);
      if (std::abs(points[i][1]) > y_s + cell)
        max_error = std::max(max_error,
                             std::abs(values[i].velocity[0]
                                      - exact->value(points[i], 0)));
    }
    // numerical plug edge: where the shear rate rises above 1% of the wall
    // value on the y > 0 side
    double edge = 0.;
    for (unsigned int i = 1000; i < points.size(); ++i)
      if (values[i].shear_rate > 0.01 * wall_shear)
      {
        edge = points[i][1];
        break;
      }
    std::cout << "F2: level " << level << ": max |u - u_h| outside the plug "
              << max_error / plug_speed << " of the plug speed; plug edge "
              << edge << " m, exact " << y_s << " m, cell " << cell
              << " m; plug speed " << std::abs(values[1000].velocity[0])
              << " m/s, exact " << plug_speed << " m/s" << std::endl;
    EXPECT_LT(max_error / plug_speed, 2e-2);
    EXPECT_LT(std::abs(edge - y_s), cell);
    EXPECT_NEAR(std::abs(values[1000].velocity[0]),
                plug_speed,
                2e-2 * plug_speed);
    // a point outside the channel has no value, and one inside the same
    // as point_values gives
    const auto found = sim->flow_solver().point_values_where_found(
      {points[1000], dealii::Point<2>(0., W)});
    ASSERT_TRUE(found[0].has_value());
    EXPECT_EQ(found[0]->velocity[0], values[1000].velocity[0]);
    EXPECT_FALSE(found[1].has_value());
  }
}



// F3: manufactured solution; Q2-Q1 orders 3 (u, L2), 2 (u, H1), 2 (p, L2).
TEST(F3, ManufacturedSolutionOrders)
{
  const auto results = convergence_study("prm/manufactured_flow.prm",
                                         "f3_manufactured_flow",
                                         {0, 1, 2, 3});
  for (unsigned int k = 1; k < results.size(); ++k)
  {
    const auto  &c = results[k - 1].errors, &f = results[k].errors;
    const double r_u = observed_order(c.velocity_l2, f.velocity_l2);
    const double r_h1
      = observed_order(c.velocity_h1_seminorm, f.velocity_h1_seminorm);
    const double r_p = observed_order(c.pressure_l2, f.pressure_l2);
    std::cout << "F3: orders at level " << results[k].level << ": u L2 " << r_u
              << ", u H1 " << r_h1 << ", p L2 " << r_p << std::endl;
    if (k + 1 == results.size()) // asymptotic range
    {
      EXPECT_GE(r_u, 2.8);
      EXPECT_GE(r_h1, 1.8);
      EXPECT_GE(r_p, 1.8);
    }
  }
}



// F4: Newton converges to 1e-8 in <= 15 iterations per continuation stage
// at 4 refinement levels.
TEST(F4, NewtonIterations)
{
  for (const std::string prm : {"prm/manufactured_flow.prm",
                                "prm/inclined_chute.prm",
                                "prm/vertical_chute.prm"})
  {
    for (const unsigned int level : {1u, 2u, 3u, 4u})
    {
      auto sim
        = make_case(prm,
                    set_entry("Scene/Refinement level", std::to_string(level))
                      + set_entry("Flow solver/Nonlinear solver", "Newton"));
      const auto   summary = sim->run();
      const auto  &stats   = summary.solves.at(0);
      const double per_stage
        = double(stats.newton_iterations) / stats.continuation_stages;
      const double mean = double(stats.total_linear_iterations())
                          / stats.linear_iterations.size();
      std::cout << "F4: " << prm << " level " << level << ": " << summary.n_dofs
                << " DoFs, " << stats.newton_iterations
                << " Newton iterations in " << stats.continuation_stages
                << " stages, " << mean << " FGMRES iterations per solve"
                << std::endl;
      EXPECT_LE(per_stage, 15.);
      EXPECT_LE(stats.relative_residual, 1e-8);
    }
  }
}



// F4: outer FGMRES iterations per linear solve stay bounded under refinement
// (growth < 30% over levels 2-5 of F3, 2467 to 148739 DoFs), with the default
// solver settings. The statistic is the median over the linear solves of the
// nonlinear solve; the largest count is printed beside it (the first solve
// from the Stokes iterate is an outlier, see doc/flow_solver.md).
TEST(F4, LinearIterationsBounded)
{
  std::vector<double> medians;
  for (const unsigned int level : {2u, 3u, 4u, 5u})
  {
    auto sim
      = make_case("prm/manufactured_flow.prm",
                  set_entry("Scene/Refinement level", std::to_string(level)));
    const auto summary = sim->run();
    auto       counts  = summary.solves.at(0).linear_iterations;
    std::sort(counts.begin(), counts.end());
    const double median
      = counts.size() % 2
          ? counts[counts.size() / 2]
          : 0.5 * (counts[counts.size() / 2 - 1] + counts[counts.size() / 2]);
    medians.push_back(median);
    std::cout << "F4: F3 level " << level << ": " << summary.n_dofs << " DoFs, "
              << counts.size() << " linear solves, median " << median
              << ", max " << counts.back() << " FGMRES iterations" << std::endl;
  }
  const double growth = *std::max_element(medians.begin(), medians.end())
                        / *std::min_element(medians.begin(), medians.end());
  std::cout << "F4: growth of the median over the levels " << growth
            << std::endl;
  EXPECT_LT(growth, 1.3);
}



// F4: a viscosity contrast of at least 1e6 (vertical chute with a stiff plug
// capped at eta_max). Round-off in a system with this contrast stalls the
// residual near 5e-8, so this case is converged to 1e-7.
TEST(F4, ViscosityContrast)
{
  auto sim = make_case(
    "prm/vertical_chute.prm",
    set_entry("Scene/Refinement level", "3")
      + set_entry("Rheology/Regularisation/Minimum shear rate", "1e-6")
      + set_entry("Rheology/Regularisation/Maximum viscosity", "1e7")
      + set_entry("Flow solver/Nonlinear tolerance", "1e-7"));
  const auto                    summary = sim->run();
  std::vector<dealii::Point<2>> points;
  for (unsigned int i = 0; i <= 400; ++i)
    points.emplace_back(0., -0.025 + 0.05 * i / 400.);
  const auto values  = sim->flow_solver().point_values(points);
  double     eta_min = 1e300, eta_max = 0.;
  for (const auto &v : values)
  {
    eta_min = std::min(eta_min, v.viscosity);
    eta_max = std::max(eta_max, v.viscosity);
  }
  std::cout << "F4: viscosity contrast " << eta_max / eta_min << " solved in "
            << summary.solves[0].nonlinear_iterations()
            << " nonlinear iterations, errors u L2 "
            << summary.errors->velocity_l2 << std::endl;
  EXPECT_GE(eta_max / eta_min, 1e6);
  EXPECT_LE(summary.solves[0].relative_residual, 1e-7);
  // the flowing part is still right: the plug speed is within 2%
  const double plug_speed = std::abs(
    sim->scene().exact_flow_solution()->value(dealii::Point<2>(), 0));
  EXPECT_NEAR(std::abs(values[200].velocity[0]), plug_speed, 2e-2 * plug_speed);
}



// F1 on the gmsh strip meshes/chute_strip.msh (16 cells across, read with
// GridIn, physical names -> boundary roles) matches the built-in strip at the
// same resolution.
TEST(F1, GmshStripMatchesBuiltInStrip)
{
  auto       gmsh     = make_case("prm/inclined_chute.prm",
                        set_entry("Scene/Refinement level", "0")
                          + set_entry("Scene/Inclined chute/Mesh file",
                                      std::string(GRAINFLOW_SOURCE_DIR)
                                        + "/meshes/chute_strip.msh"));
  auto       built_in = make_case("prm/inclined_chute.prm",
                            set_entry("Scene/Refinement level", "1"));
  const auto g        = gmsh->run();
  const auto b        = built_in->run();
  EXPECT_EQ(g.n_cells, b.n_cells);
  EXPECT_NEAR(g.errors->velocity_l2,
              b.errors->velocity_l2,
              1e-6 * b.errors->velocity_l2);
}



namespace
{
  /// Surface speed of the F1 chute started from rest, after `end_time`.
  double
  transient_surface_speed(const double end_time,
                          const double time_step,
                          const double steady_tolerance = 0.)
  {
    auto sim = make_case(
      "prm/inclined_chute.prm",
      set_entry("Scene/Refinement level", "1")
        + set_entry("Flow solver/Inertia", "true")
        + set_entry("Time stepping/Steady", "false")
        + set_entry("Time stepping/End time", std::to_string(end_time))
        + set_entry("Time stepping/Time step", std::to_string(time_step))
        + set_entry("Time stepping/Steady-state tolerance",
                    std::to_string(steady_tolerance)));
    sim->run();
    return sim->flow_solver()
      .point_values({dealii::Point<2>(0., 0.04)})[0]
      .velocity[0];
  }
} // namespace



// Started from rest, the transient chute settles to the steady Bagnold
// profile (here to 0.5% of the surface speed).
TEST(F1, TransientReachesBagnoldProfile)
{
  const double u = transient_surface_speed(200., 0.5, 1e-7);
  const double exact
    = grainflow::geometry::InclinedChuteSolution<2>(25. * M_PI / 180.,
                                                    0.04,
                                                    0.132905,
                                                    2e-3,
                                                    0.6,
                                                    2500.,
                                                    9.81)
        .value(dealii::Point<2>(0., 0.04), 0);
  std::cout << "F1 transient: steady surface speed " << u << " m/s, exact "
            << exact << " m/s" << std::endl;
  EXPECT_NEAR(u, exact, 5e-3 * exact);
}



// The partially regularised law (Barker & Gray 2017) equals (R5) above
// I_1 = 0.0194; F1 runs at I_theta = 0.133, so the flow and its error are
// those of the Jop law.
TEST(F1, PartiallyRegularisedLawGivesTheBagnoldFlow)
{
  auto       jop         = make_case("prm/inclined_chute.prm",
                       set_entry("Scene/Refinement level", "2"));
  auto       regularised = make_case("prm/inclined_chute.prm",
                               set_entry("Scene/Refinement level", "2")
                                 + set_entry("Rheology/Friction law",
                                             "partially regularised"));
  const auto j           = jop->run();
  const auto r           = regularised->run();
  std::cout << "F1 partially regularised: ||u - u_h||_L2 = "
            << r.errors->velocity_l2 << " (Jop " << j.errors->velocity_l2 << ")"
            << std::endl;
  EXPECT_NEAR(r.errors->velocity_l2,
              j.errors->velocity_l2,
              1e-3 * j.errors->velocity_l2);
}



namespace
{
  /// Jop's (R5) mu and dmu/dI for the glass beads of F1
  const double jop_mu_s = 0.3819, jop_mu_2 = 0.6435, jop_I_0 = 0.279;
  double
  jop_friction(const double I)
  {
    return jop_mu_s + (jop_mu_2 - jop_mu_s) / (1. + jop_I_0 / I);
  }
  double
  jop_slope(const double I)
  {
    return (jop_mu_2 - jop_mu_s) * jop_I_0 / ((jop_I_0 + I) * (jop_I_0 + I));
  }
  /// (R7): C(I) = 4 nu^2 - 4 nu + mu^2 (1 - nu/2)^2, nu = I mu'/mu
  double
  ill_posedness(const double I)
  {
    const double mu = jop_friction(I), nu = I * jop_slope(I) / mu;
    return 4. * nu * nu - 4. * nu + mu * mu * (1. - nu / 2.) * (1. - nu / 2.);
  }
} // namespace



// The low-I branch of the partially regularised law (Barker & Gray 2017):
// below the lower well-posed bound I_1 of (R7), mu = sqrt(alpha/ln(A/I)),
// alpha and A from mu and mu' continuous at I_1. At 20 deg, tan(theta) <
// mu_s, Jop's chute does not flow; this one flows with mu(I_theta) =
// tan(theta), I_theta = A exp(-alpha/tan^2(theta)) (about 1.6e-3), and the
// Bagnold profile of F1 with that I_theta (the basal viscosity some 550
// Pa s, far under the cap of 1e8). I_1, alpha and A are worked out here.
TEST(F1, PartiallyRegularisedLawInItsLowInertialBranch)
{
  // I_1: C changes sign from positive (ill-posed) to negative in
  // [1e-4, 0.1] for these constants; bisection to 1e-14
  double a = 1e-4, b = 0.1;
  ASSERT_GT(ill_posedness(a), 0.);
  ASSERT_LT(ill_posedness(b), 0.);
  while (b - a > 1e-14)
  {
    const double m                  = 0.5 * (a + b);
    (ill_posedness(m) > 0. ? a : b) = m;
  }
  const double I_1  = 0.5 * (a + b);
  const double mu_1 = jop_friction(I_1);
  // mu^2 = alpha / L, L = ln(A/I): mu' = mu^3 / (2 alpha I), so at I_1
  // alpha = mu_1^3 / (2 I_1 mu'_1) and L_1 = alpha / mu_1^2
  const double alpha   = mu_1 * mu_1 * mu_1 / (2. * I_1 * jop_slope(I_1));
  const double A       = I_1 * std::exp(alpha / (mu_1 * mu_1));
  const double theta   = 20. * M_PI / 180.;
  const double I_theta = A * std::exp(-alpha / std::pow(std::tan(theta), 2));
  const double h = 0.04, d = 2e-3, f = 0.6, g = 9.81;
  const auto   exact = [&](const double y)
  {
    return 2. / 3. * I_theta / d * std::sqrt(f * g * std::cos(theta))
           * (std::pow(h, 1.5) - std::pow(h - y, 1.5));
  };

  auto sim
    = make_case("prm/inclined_chute.prm",
                set_entry("Rheology/Friction law", "partially regularised")
                  + set_entry("Scene/Inclined chute/Inclination angle", "20"));
  sim->run();
  std::vector<dealii::Point<2>> points;
  for (unsigned int k = 0; k <= 20; ++k)
    points.emplace_back(0., h * k / 20.);
  const auto values = sim->flow_solver().point_values(points);
  double     error  = 0.;
  for (unsigned int k = 0; k <= 20; ++k)
    error
      = std::max(error, std::abs(values[k].velocity[0] - exact(points[k][1])));
  std::cout << "F1 low-I branch: I_1 = " << I_1 << ", alpha = " << alpha
            << ", A = " << A << ", I_theta = " << I_theta << "; surface speed "
            << values.back().velocity[0] << " m/s, exact " << exact(h)
            << " m/s, max |u - exact| / surface speed " << error / exact(h)
            << std::endl;
  // the window of PHYSICS.md (R7) for the glass beads
  EXPECT_NEAR(I_1, 0.0194, 5e-5);
  // F1's tolerance for the surface speed (0.5 %)
  EXPECT_LT(error, 5e-3 * exact(h));
}



// A moving confining wall. Without gravity: plane Couette flow, uniform shear,
// which Q2 represents exactly (error at solver tolerance). With gravity: the
// asymmetric channel flow whose wall stress tau_0 the exact solution finds by
// bisection; errors converge at the F2 rate.
TEST(F2, PlaneCouetteFlowIsExact)
{
  auto sim
    = make_case("prm/vertical_chute.prm",
                set_entry("Gravity", "0")
                  + set_entry("Scene/Vertical chute/Wall velocity", "0.2")
                  + set_entry("Scene/Vertical chute/Confining pressure", "500")
                  + set_entry("Scene/Refinement level", "1"));
  const auto summary = sim->run();
  const auto norms
    = sim->flow_solver().compute_errors(dealii::Functions::ZeroFunction<2>(3));
  std::cout << "F2 Couette: ||u - u_h||_L2 = " << summary.errors->velocity_l2
            << " of ||u_h|| = " << norms.velocity_l2 << std::endl;
  EXPECT_LT(summary.errors->velocity_l2, 1e-8 * norms.velocity_l2);
  EXPECT_LT(summary.errors->pressure_l2, 1e-8 * norms.pressure_l2);
}

TEST(F2, MovingWallWithGravityConverges)
{
  std::vector<LevelResult> results;
  for (const unsigned int level : {1u, 2u, 3u, 4u})
  {
    auto       sim     = make_case("prm/vertical_chute.prm",
                         set_entry("Scene/Vertical chute/Wall velocity", "0.3")
                           + set_entry("Scene/Refinement level",
                                       std::to_string(level)));
    const auto summary = sim->run();
    std::cout << "F2 moving wall: level " << level
              << ": ||u - u_h||_L2 = " << summary.errors->velocity_l2
              << std::endl;
    results.push_back({level, *summary.errors, 0.});
  }
  expect_velocity_orders(results, "F2 moving wall", 1.5);
  EXPECT_LT(results.back().errors.velocity_l2, 1e-7);
}
