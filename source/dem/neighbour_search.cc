#include <grainflow/dem/neighbour_search.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace dem
  {
    Vector3
    PeriodicBox::nearest_image(Vector3 gap) const
    {
      for (unsigned int d = 0; d < 3; ++d)
        if (periodic[d])
        {
          const double length = upper[d] - lower[d];
          gap[d] -= length * std::round(gap[d] / length);
        }
      return gap;
    }



    Vector3
    PeriodicBox::wrap(Vector3 x) const
    {
      for (unsigned int d = 0; d < 3; ++d)
        if (periodic[d])
        {
          const double length = upper[d] - lower[d];
          x[d] -= length * std::floor((x[d] - lower[d]) / length);
        }
      return x;
    }



    const std::vector<std::pair<unsigned int, unsigned int>> &
    CellList::find_pairs(const std::vector<Vector3> &positions,
                         const std::vector<double>  &radii,
                         const double                skin,
                         const PeriodicBox          &box)
    {
      pairs.clear();
      const unsigned int n = positions.size();
      if (n < 2)
        return pairs;
      double r_max = 0.;
      for (const double r : radii)
        r_max = std::max(r_max, r);
      const double reach = 2. * r_max + skin;

      // per axis: the origin, the number of cells and their size; a periodic
      // axis is tiled exactly by cells no smaller than the reach (a box must
      // be wider than two reaches, so that a pair meets through one image)
      Vector3      lower = positions[0], size;
      unsigned int count[3];
      for (unsigned int d = 0; d < 3; ++d)
        if (box.periodic[d])
        {
          const double length = box.upper[d] - box.lower[d];
          lower[d]            = box.lower[d];
          count[d] = std::max(1u, static_cast<unsigned int>(length / reach));
          size[d]  = length / count[d];
        }
        else
        {
          double upper = positions[0][d];
          for (const Vector3 &x : positions)
          {
            lower[d] = std::min(lower[d], x[d]);
            upper    = std::max(upper, x[d]);
          }
          count[d] = static_cast<unsigned int>((upper - lower[d]) / reach) + 1;
          size[d]  = reach;
        }
      const auto index_along = [&](const Vector3 &x, const unsigned int d)
      {
        const int k = static_cast<int>(std::floor((x[d] - lower[d]) / size[d]));
        return static_cast<unsigned int>(
          std::min(std::max(k, 0), static_cast<int>(count[d]) - 1));
      };
      const auto flat =
        [&](const unsigned int ix, const unsigned int iy, const unsigned int iz)
      {
        return (static_cast<std::size_t>(iz) * count[1] + iy) * count[0] + ix;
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
          = flat(index_along(x, 0), index_along(x, 1), index_along(x, 2));
        ++cell_start[cell_of[i] + 1];
      }
      for (std::size_t c = 0; c < n_cells; ++c)
        cell_start[c + 1] += cell_start[c];
      sorted.resize(n);
      std::vector<unsigned int> fill(cell_start.begin(), cell_start.end() - 1);
      for (unsigned int i = 0; i < n; ++i)
        sorted[fill[cell_of[i]]++] = i;

      std::vector<std::size_t> neighbours;
      for (unsigned int i = 0; i < n; ++i)
      {
        const Vector3 &x = positions[i];
        // the cells around i's, wrapped along periodic axes, each once
        int around[3][3], n_around[3];
        for (unsigned int d = 0; d < 3; ++d)
        {
          const int c = index_along(x, d), m = count[d];
          n_around[d] = 0;
          for (int o = -1; o <= 1; ++o)
          {
            int k = c + o;
            if (box.periodic[d])
              k = (k + m) % m;
            else if (k < 0 || k >= m)
              continue;
            if (std::find(around[d], around[d] + n_around[d], k)
                == around[d] + n_around[d])
              around[d][n_around[d]++] = k;
          }
        }
        neighbours.clear();
        for (int a = 0; a < n_around[0]; ++a)
          for (int b = 0; b < n_around[1]; ++b)
            for (int c = 0; c < n_around[2]; ++c)
              neighbours.push_back(
                flat(around[0][a], around[1][b], around[2][c]));
        for (const std::size_t cell : neighbours)
          for (unsigned int k = cell_start[cell]; k < cell_start[cell + 1]; ++k)
          {
            const unsigned int j = sorted[k];
            if (j <= i)
              continue;
            const double  contact = radii[i] + radii[j] + skin;
            const Vector3 gap     = box.nearest_image(x - positions[j]);
            if (dot(gap, gap) < contact * contact)
              pairs.emplace_back(i, j);
          }
      }
      return pairs;
    }
  } // namespace dem
} // namespace grainflow
