#include <grainflow/dem/neighbour_search.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace dem
  {
    const std::vector<std::pair<unsigned int, unsigned int>> &
    CellList::find_pairs(const std::vector<Vector3> &positions,
                         const std::vector<double>  &radii,
                         const double                skin)
    {
      pairs.clear();
      const unsigned int n = positions.size();
      if (n < 2)
        return pairs;
      Vector3 lower = positions[0], upper = positions[0];
      double  r_max = 0.;
      for (unsigned int i = 0; i < n; ++i)
      {
        for (unsigned int d = 0; d < 3; ++d)
        {
          lower[d] = std::min(lower[d], positions[i][d]);
          upper[d] = std::max(upper[d], positions[i][d]);
        }
        r_max = std::max(r_max, radii[i]);
      }
      const double cell = 2. * r_max + skin;
      unsigned int count[3];
      for (unsigned int d = 0; d < 3; ++d)
        count[d] = std::max(1u,
                            static_cast<unsigned int>(
                              std::floor((upper[d] - lower[d]) / cell) + 1));
      const auto index_along = [&](const Vector3 &x, const unsigned int d)
      {
        return std::min(count[d] - 1,
                        static_cast<unsigned int>((x[d] - lower[d]) / cell));
      };

      // counting sort of the grains by cell
      const std::size_t n_cells
        = static_cast<std::size_t>(count[0]) * count[1] * count[2];
      cell_start.assign(n_cells + 1, 0);
      cell_of.resize(n);
      for (unsigned int i = 0; i < n; ++i)
      {
        const Vector3 &x = positions[i];
        cell_of[i]
          = (index_along(x, 2) * count[1] + index_along(x, 1)) * count[0]
            + index_along(x, 0);
        ++cell_start[cell_of[i] + 1];
      }
      for (std::size_t c = 0; c < n_cells; ++c)
        cell_start[c + 1] += cell_start[c];
      sorted.resize(n);
      std::vector<unsigned int> fill(cell_start.begin(), cell_start.end() - 1);
      for (unsigned int i = 0; i < n; ++i)
        sorted[fill[cell_of[i]]++] = i;

      for (unsigned int i = 0; i < n; ++i)
      {
        const Vector3 &x  = positions[i];
        const int      cx = index_along(x, 0), cy = index_along(x, 1),
                  cz = index_along(x, 2);
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
            {
              const int ix = cx + dx, iy = cy + dy, iz = cz + dz;
              if (ix < 0 || iy < 0 || iz < 0 || ix >= int(count[0])
                  || iy >= int(count[1]) || iz >= int(count[2]))
                continue;
              const std::size_t c
                = (static_cast<std::size_t>(iz) * count[1] + iy) * count[0]
                  + ix;
              for (unsigned int k = cell_start[c]; k < cell_start[c + 1]; ++k)
              {
                const unsigned int j = sorted[k];
                if (j <= i)
                  continue;
                const double  reach = radii[i] + radii[j] + skin;
                const Vector3 gap   = x - positions[j];
                if (dot(gap, gap) < reach * reach)
                  pairs.emplace_back(i, j);
              }
            }
      }
      return pairs;
    }
  } // namespace dem
} // namespace grainflow
