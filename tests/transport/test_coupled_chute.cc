// Segregation on the computed F1 chute flow through the Simulator: T6 (S3
// with the geometric kinetic stress K2, VALIDATION.md) and the two-way
// coupled chute whose velocity profile follows the segregating mixture.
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



TEST(CoupledChute, VelocityFollowsTheSegregatingMixture)
{
  // two-way: d_mix(phi) changes the inertial number, so the flow is
  // re-solved; the mass of phi stays put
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
