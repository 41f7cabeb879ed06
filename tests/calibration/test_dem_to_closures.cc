// The DEM -> closures pipeline end to end: `grainflow dem` on a small
// periodic chute at three angles, `grainflow calibrate` on their output,
// and the closures file read back through the parameters of `grainflow
// run`. Half a minute of DEM: the flow is not yet steady (that is the slow
// C2 study, doc/calibration.md), so the checks are the pipeline's and the
// physics that holds from the start. mu(I) (R5) is not among them: its
// three constants are not determined by 1.5 s of developing flow in about
// half of the realisations (doc/dem_spatial_sort.md), so which way the fit
// goes is a matter of the chaotic realisation (the summation order of the
// forces), not of the code.
#include <grainflow/calibration/calibration.h>
#include <grainflow/dem/dem_run.h>
#include <grainflow/io/csv_table.h>
#include <grainflow/simulator/simulator.h>

#include "../common/dem_case.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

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

  // the bulk's friction |sigma_xz| / sigma_zz, averaged over the dense
  // slabs of each chute (smoke: directions only): below tan(theta), as
  // the momentum balance along the slope gives for a flow that still
  // accelerates, and rising with the angle
  double previous = 0.;
  for (unsigned int r = 0; r < runs.size(); ++r)
  {
    const io::CsvTable profile(runs[r] + "/dem_profiles.csv", "DEM run");
    double             sum = 0.;
    unsigned int       n   = 0;
    for (unsigned int k = 0; k < profile.n_rows(); ++k)
      if (profile.column("f")[k] > 0.5)
      {
        sum += std::abs(profile.column("sigma_xz")[k])
               / profile.column("sigma_zz")[k];
        ++n;
      }
    ASSERT_GT(n, 3u) << runs[r];
    const double friction = sum / n;
    std::cout << "bulk friction at " << angles[r] << " deg: " << friction
              << " (tan theta " << std::tan(angles[r] * M_PI / 180.) << ")"
              << std::endl;
    EXPECT_LT(friction, std::tan(angles[r] * M_PI / 180.));
    EXPECT_GT(friction, previous);
    previous = friction;
  }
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
  // (mu(I) when the data determined it)
  for (const auto &fit : result.fits)
    if (fit.what == "mu(I) (R5)")
    {
      run.enter_subsection("Rheology");
      for (const auto &c : fit.constants)
        EXPECT_NEAR(run.get_double(c.name), c.value, 1e-5 * std::abs(c.value));
      run.leave_subsection();
    }
  run.enter_subsection("Segregation");
  run.enter_subsection("Kinetic stress partition");
  EXPECT_NEAR(run.get_double("b_k"), b_k.value, 1e-5 * std::abs(b_k.value));
  run.leave_subsection();
  run.leave_subsection();
}



TEST(DemToClosures, StoredDrumRunSmoke)
{
  // a smoke test of calibrating on a drum run: the stored first 1.5 s of
  // seed 003's drum (tests/data/dem_drum_short, scripts/make_test_dem_drum.py)
  // read across its flowing layer; the early windows 0.25-0.75 s give c_D,
  // the late ones d. What holds from the start, as in the chutes: the large
  // grains carry less kinetic stress than their share (seed 003 section 5,
  // figure 5: b_k < 0), by more than 5 standard errors; and the flowing
  // layer holds enough dense bins to fit.
  dealii::ParameterHandler prm;
  calibration::CalibrationParameters::declare_parameters(prm);
  prm.enter_subsection("Calibration");
  prm.set("DEM runs",
          std::string(GRAINFLOW_SOURCE_DIR) + "/tests/data/dem_drum_short");
  prm.enter_subsection("Drums");
  prm.set("Early-time start", "0.25");
  prm.set("Early-time end", "0.75");
  prm.set("Late-time start", "1");
  prm.leave_subsection();
  // the drums' late windows do not balance: a drum alone is fitted as
  // seed 003 sections 6.1-6.2 have it, the late fluxes kept
  prm.set("Segregation runs", "drums");
  prm.set("Output file",
          std::string(GRAINFLOW_TEST_OUTPUT) + "/drum_closures/closures.prm");
  prm.leave_subsection();
  const auto result = calibration::calibrate(
    calibration::CalibrationParameters::parse_parameters(prm),
    true);
  const auto &b_k = result.constant("b_k");
  EXPECT_LT(b_k.value, -5. * b_k.uncertainty);
  EXPECT_GE(b_k.n_data, 10u);
  const auto &c_D = result.constant("c_D");
  EXPECT_GE(c_D.n_data, 4u);

  // seed 003's drum model, psi_c = phi: b_c written as 0, a model value
  // (no data, not flagged), the fluxes of the drums' windows kept
  prm.enter_subsection("Calibration");
  prm.set("Contact partition", "concentration");
  prm.leave_subsection();
  const auto seed_003 = calibration::calibrate(
    calibration::CalibrationParameters::parse_parameters(prm),
    true);
  EXPECT_EQ(seed_003.constant("b_c").value, 0.);
  EXPECT_EQ(seed_003.constant("b_c").n_data, 0u);
  EXPECT_EQ(seed_003.constant("b_k").value, b_k.value);
  // and c_D as seed 003 fitted it on this drum: table 4 gives 5.3-7.4 1/s
  // over its five mixtures (6.3 the mean); the interval of two standard
  // errors overlaps that range
  const auto &drag = seed_003.constant("c_D");
  EXPECT_LT(drag.value - 2. * drag.uncertainty, 7.4);
  EXPECT_GT(drag.value + 2. * drag.uncertainty, 5.3);
  std::ifstream     closures(std::string(GRAINFLOW_TEST_OUTPUT)
                         + "/drum_closures/closures.prm");
  const std::string text((std::istreambuf_iterator<char>(closures)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("set b_c = 0\n"), std::string::npos);
  EXPECT_EQ(text.find("0 data, rms residual 0; POORLY"), std::string::npos);
}
