#include <grainflow/dem/coarse_graining.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace dem
  {
    std::vector<std::array<double, 9>>
    slab_contact_stress(const DemSystem &system, const Slabs &slabs)
    {
      std::vector<std::array<double, 9>> stress(slabs.n);
      for (auto &s : stress)
        s.fill(0.);
      const double h = slabs.width();
      for (const Contact &c : system.contacts())
      {
        // the branch runs from `start` to `end` along the slab axis
        const double end   = system.particles().position[c.i][slabs.axis];
        const double start = end - c.branch[slabs.axis];
        const double low = std::min(start, end), high = std::max(start, end);
        const double length = high - low;
        const int    first
          = std::max(0, static_cast<int>(std::floor((low - slabs.lower) / h)));
        const int last
          = std::min(static_cast<int>(slabs.n) - 1,
                     static_cast<int>(std::floor((high - slabs.lower) / h)));
        for (int k = first; k <= last; ++k)
        {
          const double a = slabs.lower + k * h, b = a + h;
          // a branch lying in the slab plane belongs to the slab that holds
          // it
          const double share
            = length > 0.
                ? std::max(0., std::min(high, b) - std::max(low, a)) / length
                : 1.;
          if (share == 0.)
            continue;
          for (unsigned int p = 0; p < 3; ++p)
            for (unsigned int q = 0; q < 3; ++q)
              stress[k][3 * p + q]
                += share * c.force[p] * c.branch[q] / (h * slabs.area);
        }
      }
      return stress;
    }
  } // namespace dem
} // namespace grainflow
