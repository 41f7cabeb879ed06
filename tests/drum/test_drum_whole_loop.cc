// The drum loop end to end from the stored DEM runs (VALIDATION.md C3;
// doc/calibration.md, "The drum loop"): `grainflow calibrate` on the five
// stored chutes and the two stored seeds of seed 003's 50/50 drum, with the
// loop's settings (data/drum_loop_closures/equal/calibrate.prm), then the
// continuum in the full mode with those fresh closures on drums the
// calibration never saw, held to grainflow's DEM of the same drums: S_f
// within C3's 20 % of the mean over the DEM's stored seeds. The DEM runs
// themselves are not repeated (15-55 min each): they are the stored ones,
// made by scripts/study_drum_loop.py dem.
#include <grainflow/calibration/calibration.h>

#include <deal.II/base/parameter_handler.h>

#include "common/run_case.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

using grainflow::testing::set_entry;
namespace fs = std::filesystem;

namespace
{
  const fs::path source = GRAINFLOW_SOURCE_DIR;
  const fs::path output = fs::path(GRAINFLOW_TEST_OUTPUT) / "whole_loop";

  /// a stored run with its gzipped files unpacked, as calibrate reads runs
  std::string
  unpacked(const fs::path &stored)
  {
    const fs::path target = output / "runs" / stored.filename();
    fs::create_directories(target);
    for (const auto &entry : fs::directory_iterator(stored))
    {
      const std::string name = entry.path().filename().string();
      if (name.size() > 3 && name.substr(name.size() - 3) == ".gz")
      {
        const std::string command
          = "gzip -dc '" + entry.path().string() + "' > '"
            + (target / name.substr(0, name.size() - 3)).string() + "'";
        EXPECT_EQ(std::system(command.c_str()), 0) << command;
      }
      else
        fs::copy_file(entry.path(),
                      target / name,
                      fs::copy_options::overwrite_existing);
    }
    return target.string();
  }

  /// S_f of a DEM drum case: the mean of its stored seeds' fits
  double
  dem_final_value(const std::string &case_name)
  {
    double       sum = 0.;
    unsigned int n   = 0;
    for (const auto &entry :
         fs::directory_iterator(source / "data" / "drum_loop"))
    {
      const std::string name = entry.path().filename().string();
      if (name.rfind(case_name + "_s", 0) != 0)
        continue;
      std::ifstream in(entry.path() / "dem_segregation.csv");
      std::string   line;
      std::getline(in, line);
      const auto at = line.find("S_f = ");
      EXPECT_NE(at, std::string::npos) << name;
      sum += std::stod(line.substr(at + 6));
      ++n;
    }
    EXPECT_GT(n, 0u) << case_name;
    return sum / std::max(n, 1u);
  }
} // namespace



TEST(C3WholeLoop, CalibrateThenPredictFromStoredDemRuns)
{
  fs::remove_all(output);
  std::string runs;
  for (const std::string angle : {"21", "22", "23", "24", "25"})
    runs += unpacked(source / "data" / "chute_loop"
                     / ("chute_" + angle + "deg_s1"))
            + ", ";
  runs += unpacked(source / "data" / "drum_loop" / "cal_5050_s1") + ", "
          + unpacked(source / "data" / "drum_loop" / "cal_5050_s2");

  dealii::ParameterHandler prm;
  grainflow::calibration::CalibrationParameters::declare_parameters(prm);
  prm.enter_subsection("Calibration");
  prm.set("DEM runs", runs);
  prm.set("Output file", (output / "closures.prm").string());
  prm.set("Early-time end", "2");
  prm.set("Late-time start", "8");
  // the drum's segregation closures from the drum, with seed 003's own
  // drum model psi_c = phi (doc/calibration.md, "One set of S3 closures")
  prm.set("Segregation runs", "drums");
  prm.set("Contact partition", "concentration");
  prm.enter_subsection("Drums");
  prm.set("Early-time end", "2");
  prm.leave_subsection();
  prm.leave_subsection();
  const auto result = grainflow::calibration::calibrate(
    grainflow::calibration::CalibrationParameters::parse_parameters(prm),
    true);
  // seed 003 section 5: the large grains carry less kinetic stress
  const auto &b_k = result.constant("b_k");
  EXPECT_LT(b_k.value, -5. * b_k.uncertainty);

  for (const auto &[case_name, entries] :
       {std::pair<std::string, std::string>{
          "pred_7525",
          set_entry("Mixture/Initial concentrations", "0.75, 0.25")},
        {"pred_5050_fill035",
         set_entry("Scene/Rotating drum/Fill fraction", "0.35")}})
  {
    const double dem = dem_final_value(case_name);
    const auto   s
      = grainflow::testing::make_case("prm/drum_size_segregation_full.prm",
                                      set_entry("Time stepping/End time", "20")
                                        + entries + "include "
                                        + (output / "closures.prm").string()
                                        + "\n")
          ->run();
    const auto &fit = s.segregation_index_fit;
    std::cout << case_name << ": continuum S_f = " << fit.final_value
              << ", tau_c = " << fit.time_scale << " s; DEM S_f = " << dem
              << std::endl;
    EXPECT_NEAR(fit.final_value, dem, 0.2 * dem) << case_name;
  }
}
