// C2 with the nonlocal fluidity (PHYSICS.md K4): the continuum chute at
// 24 deg, an angle the calibration did not use (the closures of
// data/chute_nonlocal/closures_nonlocal.prm come from the 30 mm chutes at
// 21, 22, 23 and 25 deg, scripts/study_chute_nonlocal.py), held to
// grainflow's DEM of that chute (data/chute_loop/chute_24deg_s1): the
// velocity over the DEM's dense slabs within C2's 10 % (relative l2). The
// 15 and 45 mm beds miss it (doc/validation/chute_nonlocal.md).
#include <grainflow/io/csv_table.h>

#include "common/run_case.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

using grainflow::testing::set_entry;

TEST(C2Nonlocal, VelocityAtAnAngleTheCalibrationDidNotUse)
{
  const std::string             source = GRAINFLOW_SOURCE_DIR;
  const grainflow::io::CsvTable dem(
    source + "/data/chute_loop/chute_24deg_s1/dem_profiles.csv",
    "test");
  const auto &z = dem.column("z"), &f = dem.column("f"), &u = dem.column("u_x");
  // the bed's top: where f falls to half the dense slabs' median
  std::vector<double> dense_f;
  for (const double v : f)
    if (v >= 0.45)
      dense_f.push_back(v);
  std::nth_element(dense_f.begin(),
                   dense_f.begin() + dense_f.size() / 2,
                   dense_f.end());
  const double half = 0.5 * dense_f[dense_f.size() / 2];
  unsigned int k    = 0;
  for (unsigned int i = 0; i < f.size(); ++i)
    if (f[i] >= half)
      k = i;
  const double H = z[k] + (z[k + 1] - z[k]) * (f[k] - half) / (f[k] - f[k + 1]);

  const auto s = grainflow::testing::make_case(
    "prm/size_segregation_chute.prm",
    "include " + source + "/data/chute_nonlocal/closures_nonlocal.prm\n"
      + set_entry("Scene/Inclined chute/Inclination angle", "24")
      + set_entry("Scene/Inclined chute/Depth", std::to_string(H))
      + set_entry("Segregation/Closure", "kinetic stress partition")
      + set_entry("Segregation/Kinetic stress/Model", "local")
      + set_entry("Time stepping/End time", "12"));
  s->run();

  std::vector<dealii::Point<2>> points;
  std::vector<double>           u_dem;
  for (unsigned int i = 0; i < z.size(); ++i)
    if (f[i] >= 0.45 && z[i] < H)
    {
      points.emplace_back(0., z[i]);
      u_dem.push_back(u[i]);
    }
  const auto values     = s->flow_solver().point_values(points);
  double     difference = 0., norm = 0.;
  for (unsigned int i = 0; i < points.size(); ++i)
  {
    difference += std::pow(values[i].velocity[0] - u_dem[i], 2);
    norm += u_dem[i] * u_dem[i];
    std::cout << "z = " << points[i][1] * 1e3 << " mm: DEM " << u_dem[i]
              << " m/s, continuum " << values[i].velocity[0] << " m/s"
              << std::endl;
  }
  const double relative = std::sqrt(difference / norm);
  std::cout << "relative l2 difference " << relative << std::endl;
  EXPECT_LT(relative, 0.10);
}
