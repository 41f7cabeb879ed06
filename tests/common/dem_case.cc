#include "dem_case.h"

#include <deal.II/base/parameter_handler.h>

namespace grainflow
{
  namespace testing
  {
    dem::DemParameters
    dem_case(const std::string             &prm_file,
             const std::vector<DemSetting> &settings,
             const std::string             &directory)
    {
      dealii::ParameterHandler prm;
      dem::DemParameters::declare_parameters(prm);
      prm.parse_input(std::string(GRAINFLOW_SOURCE_DIR) + "/prm/" + prm_file);
      prm.enter_subsection("DEM");
      for (const auto &[section, entry, value] : settings)
      {
        prm.enter_subsection(section);
        prm.set(entry, value);
        prm.leave_subsection();
      }
      prm.enter_subsection("Output");
      prm.set("Directory",
              std::string(GRAINFLOW_TEST_OUTPUT) + "/" + directory);
      prm.leave_subsection();
      prm.leave_subsection();
      return dem::DemParameters::parse_parameters(prm);
    }



    dem::DemParameters
    small_dem_chute(const std::string &end_time,
                    const std::string &averaging_start,
                    const std::string &directory,
                    const std::string &angle)
    {
      return dem_case("dem_periodic_chute.prm",
                      {{"Chute", "Length", "0.02"},
                       {"Chute", "Width", "0.012"},
                       {"Chute", "Depth", "0.02"},
                       {"Chute", "Inclination angle", angle},
                       {"Time stepping", "End time", end_time},
                       {"Time stepping", "Averaging start", averaging_start}},
                      directory);
    }
  } // namespace testing
} // namespace grainflow
