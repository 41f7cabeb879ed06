#ifndef grainflow_tests_dem_case_h
#define grainflow_tests_dem_case_h

#include <grainflow/dem/dem_parameters.h>

#include <string>

namespace grainflow
{
  namespace testing
  {
    /**
     * prm/dem_periodic_chute.prm on a smaller chute (20 x 12 mm, 20 mm
     * deep: about 500 grains) at `angle` degrees, writing into
     * `directory` under the test output.
     */
    dem::DemParameters
    small_dem_chute(const std::string &end_time,
                    const std::string &averaging_start,
                    const std::string &directory,
                    const std::string &angle = "24");
  } // namespace testing
} // namespace grainflow

#endif
