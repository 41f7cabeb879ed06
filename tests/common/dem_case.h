#ifndef grainflow_tests_dem_case_h
#define grainflow_tests_dem_case_h

#include <grainflow/dem/dem_parameters.h>

#include <string>
#include <tuple>
#include <vector>

namespace grainflow
{
  namespace testing
  {
    /// (subsection of DEM, entry, value)
    using DemSetting = std::tuple<std::string, std::string, std::string>;

    /**
     * prm/`prm_file` with the given entries changed, writing into
     * `directory` under the test output.
     */
    dem::DemParameters
    dem_case(const std::string             &prm_file,
             const std::vector<DemSetting> &settings,
             const std::string             &directory);

    /**
     * prm/dem_periodic_chute.prm on a smaller chute (20 x 12 mm, 20 mm
     * deep: about 500 grains) at `angle` degrees.
     */
    dem::DemParameters
    small_dem_chute(const std::string &end_time,
                    const std::string &averaging_start,
                    const std::string &directory,
                    const std::string &angle = "24");
  } // namespace testing
} // namespace grainflow

#endif
