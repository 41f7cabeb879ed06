// The DEM -> closures pipeline end to end (issue 5): `grainflow dem` on a
// small periodic chute at three angles, `grainflow calibrate` on their
// output, and the closures file read back through the parameters of
// `grainflow run`. A minute of DEM: the flow is not yet steady (that is
// the slow C2 study, doc/calibration.md), so the checks are the pipeline's
// and the physics that holds from the start.
#include <grainflow/calibration/calibration.h>
#include <grainflow/dem/dem_run.h>
#include <grainflow/simulator/simulator.h>

#include "../common/dem_case.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace grainflow;

TEST(DemToClosures, ThreeChutesCalibrateTheContinuum)
{
  const std::string root
    = std::string(GRAINFLOW_TEST_OUTPUT) + "/dem_to_closures";
  std::vector<std::string> runs;
  std::vector<double>      angles{22., 24., 26.};
  for (const double angle : angles)
  {
    // the 20 x 12 mm chute, 20 mm deep (507 grains), 1.5 s, averaged over
    // the last 0.75 s
    const std::string name
      = "dem_to_closures/chute_" + std::to_string(int(angle));
    runs.push_back(std::string(GRAINFLOW_TEST_OUTPUT) + "/" + name);
    dem::run_dem(grainflow::testing::small_dem_chute("1.5",
                                                     "0.75",
                                                     name,
                                                     std::to_string(angle)),
                 false);
  }

  dealii::ParameterHandler prm;
  calibration::CalibrationParameters::declare_parameters(prm);
  prm.enter_subsection("Calibration");
  prm.set("DEM runs", runs[0] + ", " + runs[1] + ", " + runs[2]);
  prm.set("Early-time end", "0.3");
  prm.set("Late-time start", "0.75");
  prm.set("Output file", root + "/closures.prm");
  prm.leave_subsection();
  const auto result = calibration::calibrate(
    calibration::CalibrationParameters::parse_parameters(prm),
    true);

  // mu(I) through the bulk data of all three chutes: the fitted curve
  // within 2 % of every run's mean friction, and increasing with I
  const auto mu_s = result.constant("mu_s").value,
             mu_2 = result.constant("mu_2").value,
             I_0  = result.constant("I_0").value;
  EXPECT_LT(mu_s, mu_2);
  EXPECT_GT(mu_s, 0.);
  EXPECT_LT(result.constant("mu_s").rms_residual, 0.02 * mu_s);
  // a dense flow: f between the random loose and close packings
  EXPECT_GT(result.constant("f_max").value, 0.55);
  EXPECT_LT(result.constant("f_max").value, 0.65);
  // the large grains carry less kinetic stress than their share (seed
  // 003 [5.3], seed 004: their fluctuations are smaller), decisively
  const auto &b_k = result.constant("b_k");
  EXPECT_LT(b_k.value, -5. * b_k.uncertainty);
  // fluctuations grow with I (K1)
  EXPECT_GT(result.constant("n_k").value, 0.5);
  // a positive diffusivity from the MSD, determined to 30 %
  const auto &D = result.constant("D");
  EXPECT_GT(D.value, 0.);
  EXPECT_LT(D.uncertainty, 0.3 * D.value);

  // `grainflow run` reads the closures file: include it and get the values
  dealii::ParameterHandler run;
  simulator::declare_parameters(run);
  run.parse_input_from_string("include " + root + "/closures.prm\n");
  run.enter_subsection("Rheology");
  EXPECT_NEAR(run.get_double("mu_s"), mu_s, 1e-5 * mu_s);
  EXPECT_NEAR(run.get_double("I_0"), I_0, 1e-5 * I_0);
  run.leave_subsection();
  run.enter_subsection("Segregation");
  run.enter_subsection("Kinetic stress partition");
  EXPECT_NEAR(run.get_double("b_k"), b_k.value, 1e-5 * std::abs(b_k.value));
  run.leave_subsection();
  run.leave_subsection();
}
