// Segregation on the computed F1 chute flow through the Simulator: T6 (S3
// with the geometric kinetic stress K2, VALIDATION.md) and the two-way
// coupled chute whose velocity profile follows the segregating mixture.
#include <deal.II/base/quadrature_lib.h>

#include "common/run_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using grainflow::testing::make_case;
using grainflow::testing::set_entry;

namespace
{
  const std::string chute = "prm/size_segregation_chute.prm";

  void
  report(const std::string &name, const grainflow::simulator::RunSummary &s)
  {
    const auto &fit = s.segregation_index_fit;
    std::cout << name << ": " << s.n_flow_solves << " flow solves, "
              << s.n_transport_steps << " transport steps, S(0) = "
              << s.segregation.front().segregation_index
              << ", S(end) = " << s.segregation.back().segregation_index
              << ", fit S_f = " << fit.final_value
              << ", tau_c = " << fit.time_scale << " s (rms " << fit.residual
              << "), centres of mass: large " << s.final_centres.first
              << " m, small " << s.final_centres.second << " m" << std::endl;
  }
} // namespace



// T6 is held to the DEM in the calibration issue; here it is a regression
// test of the model's own prediction: S(2 s) on the chute's mesh, within
// its discretisation error, estimated by the same case one level finer and
// at half the Courant number (0.443102 / 0.447657 / 0.443113; doc/
// transport.md, T6).
TEST(T6, RegressionLargeGrainsRiseForNegativeKineticPartition)
{
  // one-way: the flow is solved once (the skip logic), S3 with b_k < 0
  const auto s = make_case(chute,
                           set_entry("Time stepping/End time", "2")
                             + set_entry("Transport/Two-way coupling", "false"))
                   ->run();
  report("T6 b_k = -0.39", s);
  EXPECT_EQ(s.n_flow_solves, 1u);
  EXPECT_NEAR(s.segregation.back().segregation_index,
              0.443102,
              0.004555 + 0.000011);
  EXPECT_GT(s.final_centres.first, s.final_centres.second);
}



TEST(T6, SmokeLargeGrainsSinkForPositiveKineticPartition)
{
  // seed 003 section 7: large grains that carry more kinetic stress sink
  // (a direction only)
  const auto s
    = make_case(chute,
                set_entry("Time stepping/End time", "2")
                  + set_entry("Transport/Two-way coupling", "false")
                  + set_entry("Segregation/Kinetic stress partition/b_k",
                              "0.39"))
        ->run();
  report("T6 b_k = +0.39", s);
  EXPECT_LT(s.final_centres.first, s.final_centres.second);
}



namespace
{
  /**
   * The steady chute of a stratified mixture: tau/p = tan(theta) at every
   * depth (both integrate the same weight), so mu(I) = tan(theta) and
   * I = I_theta everywhere (R5), and with equal densities p = f rho_p g
   * cos(theta) (h - y):
   *   u(y) = integral_0^y I_theta sqrt(f g cos(theta) (h - eta)) / d_mix(eta)
   * for d_mix(eta) = phi d_large + (1 - phi) d_small (R3), phi(eta) =
   * phi_base + (phi_top - phi_base) eta / h. Gauss-Legendre with 20 points
   * on each of 200 intervals.
   */
  double
  stratified_chute_velocity(const double y)
  {
    const double theta = 25. * M_PI / 180., g = 9.81, f = 0.6, h = 0.04;
    const double mu_s = 0.3819, mu_2 = 0.6435, I_0 = 0.279;
    const double I_theta
      = I_0 * (std::tan(theta) - mu_s) / (mu_2 - std::tan(theta));
    const auto gdot = [&](const double eta)
    {
      const double phi = 0.1 + 0.8 * eta / h;
      const double d   = phi * 3e-3 + (1. - phi) * 2e-3;
      return I_theta * std::sqrt(f * g * std::cos(theta) * (h - eta)) / d;
    };
    const dealii::QGauss<1> gauss(20);
    double                  u = 0.;
    const unsigned int      n = 200;
    for (unsigned int k = 0; k < n; ++k)
      for (unsigned int q = 0; q < gauss.size(); ++q)
        u += gdot((k + gauss.point(q)[0]) * y / n) * gauss.weight(q) * y / n;
    return u;
  }
} // namespace



// Two-way coupling through the rheology: the flow solved on phi_0 of a
// stratified mixture (the run's first flow solve, d_mix from the
// transported phi, which represents the linear phi_0 exactly) against the
// exact profile, on the chute's mesh and one level finer. The profile ends
// as (h - y)^{3/2} at the surface, so Q2's error there falls as H^{3/2};
// below it, at the order >= 1.8 that VALIDATION.md expects of F1.
TEST(CoupledChute, StratifiedMixtureFlowsWithTheExactVelocity)
{
  std::vector<double> interior, surface;
  for (const std::string level : {"1", "2"})
  {
    const auto s = make_case(chute,
                             set_entry("Scene/Refinement level", level)
                               + set_entry("Transport/Initial concentration",
                                           "0.1 + 0.8*y/0.04")
                               + set_entry("Time stepping/End time", "1e-4"))
                     ->run();
    const auto  &u     = s.initial_velocity_profile;
    const double scale = stratified_chute_velocity(0.04);
    ASSERT_EQ(u.size(), 21u);
    double below = 0.;
    for (unsigned int k = 0; k < 20; ++k)
      below
        = std::max(below,
                   std::abs(u[k] - stratified_chute_velocity(0.04 * k / 20.))
                     / scale);
    interior.push_back(below);
    surface.push_back(std::abs(u[20] - scale) / scale);
    std::cout << "stratified chute, level " << level << ": surface speed "
              << u[20] << " m/s, exact " << scale
              << " m/s; relative error at the surface " << surface.back()
              << ", largest below it " << interior.back() << std::endl;
  }
  const double surface_order  = std::log2(surface[0] / surface[1]);
  const double interior_order = std::log2(interior[0] / interior[1]);
  std::cout << "stratified chute: observed orders " << surface_order
            << " (surface), " << interior_order << " (below)" << std::endl;
  EXPECT_GT(surface_order, 1.4);
  EXPECT_GT(interior_order, 1.8);
  // F1's tolerance for the surface speed (0.5 %)
  EXPECT_LT(surface[0], 5e-3);
}



TEST(CoupledChute, SmokeVelocityFollowsTheSegregatingMixture)
{
  // two-way: d_mix(phi) changes the inertial number, so the flow is
  // re-solved; the mass of phi stays put (a direction for the velocity,
  // the mass to round-off)
  const auto s = make_case(chute,
                           set_entry("Time stepping/End time", "1")
                             + set_entry("Transport/Reflow tolerance", "0.1"))
                   ->run();
  report("coupled chute", s);
  EXPECT_GT(s.n_flow_solves, 2u);
  double change = 0., scale = 0.;
  for (unsigned int k = 0; k < s.final_velocity_profile.size(); ++k)
  {
    change = std::max(change,
                      std::abs(s.final_velocity_profile[k]
                               - s.initial_velocity_profile[k]));
    scale  = std::max(scale, std::abs(s.initial_velocity_profile[k]));
  }
  std::cout << "coupled chute: max |u_x(end) - u_x(0)| / max u_x(0) = "
            << change / scale << ", surface speed "
            << s.initial_velocity_profile.back() << " -> "
            << s.final_velocity_profile.back() << " m/s" << std::endl;
  EXPECT_GT(change / scale, 0.02);
  const double mass_0 = s.segregation.front().mass;
  EXPECT_LT(std::abs(s.segregation.back().mass - mass_0) / mass_0, 1e-12);
}
