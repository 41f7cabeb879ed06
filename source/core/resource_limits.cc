#include <grainflow/core/input_error.h>
#include <grainflow/core/resource_limits.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace grainflow
{
  double
  available_memory()
  {
    std::ifstream in("/proc/meminfo");
    std::string   line;
    while (std::getline(in, line))
      if (line.rfind("MemAvailable:", 0) == 0)
      {
        std::istringstream row(line.substr(13));
        double             kilobytes = 0.;
        if (row >> kilobytes && kilobytes > 0.)
          return kilobytes * 1024.;
      }
    return static_cast<double>(::sysconf(_SC_PHYS_PAGES))
           * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  }



  namespace
  {
    /// `count` things of `bytes_each` against the available memory
    void
    require_fits(const double       count,
                 const double       bytes_each,
                 const std::string &what,
                 const std::string &entry)
    {
      const double       needed = count * bytes_each, have = available_memory();
      std::ostringstream message;
      message.precision(3);
      message << "the " << what << " would have about " << count
              << ", which need about " << needed / 1e9
              << " GB; this machine has " << have / 1e9 << " GB available";
      require_input(std::isfinite(count) && needed <= have,
                    entry,
                    message.str());
    }
  } // namespace



  void
  require_mesh_fits_memory(const double cells, const std::string &entry)
  {
    require_fits(cells, bytes_per_cell, "mesh cells", entry);
  }



  void
  require_grains_fit_memory(const double grains, const std::string &entry)
  {
    require_fits(grains, bytes_per_grain, "DEM grains", entry);
  }
} // namespace grainflow
