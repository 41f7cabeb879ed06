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



  void
  require_mesh_fits_memory(const double cells, const std::string &entry)
  {
    const double needed = cells * bytes_per_cell, have = available_memory();
    std::ostringstream message;
    message.precision(3);
    message << "the mesh would have about " << cells
            << " cells, which need about " << needed / 1e9
            << " GB; this machine has " << have / 1e9 << " GB available";
    require_input(std::isfinite(cells) && needed <= have, entry, message.str());
  }
} // namespace grainflow
