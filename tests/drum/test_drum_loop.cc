// The drum loop (VALIDATION.md C3, and the drums it predicts): the
// continuum drum in the full mode with the closures calibrated on the DEM's
// 50/50 drum and the chutes (data/drum_loop_closures/equal), on that drum
// and on drums the calibration never saw, held to grainflow's DEM of the
// same drums (data/drum_loop, every stored random seed): S_f, the balance
// of segregation and diffusion the closures set, within C3's 20 %. Both
// sides' S(t) and fit are the same code (the DEM's fit is in its
// dem_segregation.csv header). tau_c is printed, not held: it also follows
// the flow's rate, and with the angle and the surface speed the continuum
// misses it (doc/calibration.md, "The prediction").
#include "common/run_case.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

using grainflow::testing::set_entry;

namespace
{
  struct DemFit
  {
    double       final_value = 0., time_scale = 0.;
    unsigned int n_seeds = 0;
  };

  /// "KEY = value" from the fit comment of a dem_segregation.csv
  double
  header_value(const std::string &line, const std::string &key)
  {
    const auto at = line.find(key + " = ");
    EXPECT_NE(at, std::string::npos) << key << " in " << line;
    return std::stod(line.substr(at + key.size() + 3));
  }

  /// the mean over the stored seeds of a DEM drum case's fit
  DemFit
  dem_fit(const std::string &case_name)
  {
    DemFit     fit;
    const auto root
      = std::filesystem::path(GRAINFLOW_SOURCE_DIR) / "data" / "drum_loop";
    for (const auto &entry : std::filesystem::directory_iterator(root))
    {
      const std::string name = entry.path().filename().string();
      if (name.rfind(case_name + "_s", 0) != 0
          || name.find(".partial") != std::string::npos)
        continue;
      std::ifstream in(entry.path() / "dem_segregation.csv");
      std::string   line;
      std::getline(in, line);
      fit.final_value += header_value(line, "S_f");
      fit.time_scale += header_value(line, "tau_c");
      ++fit.n_seeds;
    }
    EXPECT_GT(fit.n_seeds, 0u) << case_name;
    fit.final_value /= std::max(fit.n_seeds, 1u);
    fit.time_scale /= std::max(fit.n_seeds, 1u);
    return fit;
  }

  void
  expect_prediction(const std::string &case_name, const std::string &entries)
  {
    const DemFit dem = dem_fit(case_name);
    const auto   s   = grainflow::testing::make_case(
                     "prm/drum_size_segregation_full.prm",
                     set_entry("Time stepping/End time", "20") + entries
                       + "include " + GRAINFLOW_SOURCE_DIR
                       + "/data/drum_loop_closures/equal/closures.prm\n")
                     ->run();
    const auto &fit = s.segregation_index_fit;
    std::cout << case_name << ": continuum S_f = " << fit.final_value
              << ", tau_c = " << fit.time_scale << " s; DEM (" << dem.n_seeds
              << " seeds) S_f = " << dem.final_value
              << ", tau_c = " << dem.time_scale << " s" << std::endl;
    EXPECT_NEAR(fit.final_value, dem.final_value, 0.2 * dem.final_value);
  }
} // namespace



TEST(C3Prediction, AnotherMixture)
{
  // seed 003 table 3's 75/25 of the same grains
  expect_prediction("pred_7525",
                    set_entry("Mixture/Initial concentrations", "0.75, 0.25"));
}



TEST(C3Prediction, AnotherFill)
{
  expect_prediction("pred_5050_fill035",
                    set_entry("Scene/Rotating drum/Fill fraction", "0.35"));
}



TEST(C3Calibration, FiftyFiftyBalance)
{
  // seed 003's own drum, which the closures were fitted on (c_D, b_k,
  // xi_v), not its S_f: the balance the fitted constants reach
  expect_prediction("cal_5050", "");
}
