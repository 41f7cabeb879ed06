#include "dem_case.h"

#include <deal.II/base/parameter_handler.h>

namespace grainflow
{
  namespace testing
  {
    dem::DemParameters
    small_dem_chute(const std::string &end_time,
                    const std::string &averaging_start,
                    const std::string &directory,
                    const std::string &angle)
    {
      dealii::ParameterHandler prm;
      dem::DemParameters::declare_parameters(prm);
      prm.parse_input(std::string(GRAINFLOW_SOURCE_DIR)
                      + "/prm/dem_periodic_chute.prm");
      prm.enter_subsection("DEM");
      prm.enter_subsection("Chute");
      prm.set("Length", "0.02");
      prm.set("Width", "0.012");
      prm.set("Depth", "0.02");
      prm.set("Inclination angle", angle);
      prm.leave_subsection();
      prm.enter_subsection("Time stepping");
      prm.set("End time", end_time);
      prm.set("Averaging start", averaging_start);
      prm.leave_subsection();
      prm.enter_subsection("Output");
      prm.set("Directory",
              std::string(GRAINFLOW_TEST_OUTPUT) + "/" + directory);
      prm.leave_subsection();
      prm.leave_subsection();
      return dem::DemParameters::parse_parameters(prm);
    }
  } // namespace testing
} // namespace grainflow
