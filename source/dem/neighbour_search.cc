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
      sort(positions, radii, skin, box);
      pairs.clear();
      pairs_of(0, positions.size(), pairs);
      return pairs;
    }



    unsigned int
    CellList::index_along(const Vector3 &x, const unsigned int d) const
    {
      const int k = static_cast<int>(std::floor((x[d] - lower[d]) / size[d]));
      return static_cast<unsigned int>(
        std::min(std::max(k, 0), static_cast<int>(count[d]) - 1));
    }



    std::size_t
    CellList::flat(const unsigned int ix,
                   const unsigned int iy,
                   const unsigned int iz) const
    {
      return (static_cast<std::size_t>(iz) * count[1] + iy) * count[0] + ix;
    }



    void
    CellList::sort(const std::vector<Vector3> &positions,
                   const std::vector<double>  &radii,
                   const double                skin,
                   const PeriodicBox          &box)
    {
      grains               = &positions;
      grain_radii          = &radii;
      this->skin           = skin;
      this->box            = box;
      const unsigned int n = positions.size();
      if (n < 2)
        return;
      double r_max = 0.;
      for (const double r : radii)
        r_max = std::max(r_max, r);
      const double reach = 2. * r_max + skin;

      // per axis: the origin, the number of cells and their size; a periodic
      // axis is tiled exactly by cells no smaller than the reach (a box must
      // be wider than two reaches, so that a pair meets through one image)
      lower = positions[0];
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

      // counting sort of the grains by cell, their positions and radii
      // copied in that order so that the search reads them contiguously
      const std::size_t n_cells
        = static_cast<std::size_t>(count[0]) * count[1] * count[2];
      cell_start.assign(n_cells + 1, 0);
      cell_of.resize(n);
      // along a periodic axis of three cells or more, with every grain
      // inside the box, the image of a grain in a neighbouring cell is the
      // one that cell's offset gives (the nearest, for any pair within the
      // reach); otherwise each gap is taken to its nearest image
      known_images = true;
      for (unsigned int d = 0; d < 3; ++d)
        if (box.periodic[d] && count[d] < 3)
          known_images = false;
      for (unsigned int i = 0; i < n; ++i)
      {
        const Vector3 &x = positions[i];
        for (unsigned int d = 0; d < 3; ++d)
          if (box.periodic[d] && (x[d] < box.lower[d] || x[d] >= box.upper[d]))
            known_images = false;
        cell_of[i]
          = flat(index_along(x, 0), index_along(x, 1), index_along(x, 2));
        ++cell_start[cell_of[i] + 1];
      }
      for (std::size_t c = 0; c < n_cells; ++c)
        cell_start[c + 1] += cell_start[c];
      sorted.resize(n);
      sorted_position.resize(n);
      sorted_radius.resize(n);
      std::vector<unsigned int> fill(cell_start.begin(), cell_start.end() - 1);
      for (unsigned int i = 0; i < n; ++i)
      {
        const unsigned int k = fill[cell_of[i]]++;
        sorted[k]            = i;
        sorted_position[k]   = positions[i];
        sorted_radius[k]     = radii[i];
      }
    }



    void
    CellList::pairs_of(
      const unsigned int                                  begin,
      const unsigned int                                  end,
      std::vector<std::pair<unsigned int, unsigned int>> &found) const
    {
      const std::vector<Vector3> &positions = *grains;
      const std::vector<double>  &radii     = *grain_radii;
      if (positions.size() < 2)
        return;
      std::vector<std::pair<std::size_t, Vector3>> neighbours;
      for (unsigned int i = begin; i < end; ++i)
      {
        const Vector3 &x = positions[i];
        // the cells around i's, wrapped along periodic axes, each once,
        // with the shift of the image a wrapped one holds
        int    around[3][3], n_around[3];
        double shift[3][3];
        for (unsigned int d = 0; d < 3; ++d)
        {
          const int c = index_along(x, d), m = count[d];
          n_around[d] = 0;
          for (int o = -1; o <= 1; ++o)
          {
            int    k = c + o;
            double s = 0.;
            if (box.periodic[d])
            {
              const double length = box.upper[d] - box.lower[d];
              s                   = k < 0 ? -length : k >= m ? length : 0.;
              k                   = (k + m) % m;
            }
            else if (k < 0 || k >= m)
              continue;
            if (std::find(around[d], around[d] + n_around[d], k)
                == around[d] + n_around[d])
            {
              shift[d][n_around[d]]    = s;
              around[d][n_around[d]++] = k;
            }
          }
        }
        neighbours.clear();
        for (int a = 0; a < n_around[0]; ++a)
          for (int b = 0; b < n_around[1]; ++b)
            for (int c = 0; c < n_around[2]; ++c)
              neighbours.emplace_back(
                flat(around[0][a], around[1][b], around[2][c]),
                Vector3{shift[0][a], shift[1][b], shift[2][c]});
        // the arrays through local pointers: `found` grows inside the loop,
        // and the compiler would otherwise reload every member after it
        const double        r        = radii[i];
        const unsigned int *in_cells = sorted.data();
        const Vector3      *x_cells  = sorted_position.data();
        const double       *r_cells  = sorted_radius.data();
        const double        margin   = skin;
        const bool          images   = known_images;
        for (const auto &[cell, image] : neighbours)
        {
          const unsigned int first = cell_start[cell],
                             last  = cell_start[cell + 1];
          for (unsigned int k = first; k < last; ++k)
          {
            const unsigned int j = in_cells[k];
            if (j <= i)
              continue;
            const double contact = r + r_cells[k] + margin;
            // x - (x_j + image): the gap to the image of j next to i
            const Vector3 gap = images ? (x - x_cells[k]) - image
                                       : box.nearest_image(x - x_cells[k]);
            if (dot(gap, gap) < contact * contact)
              found.emplace_back(i, j);
          }
        }
      }
    }
  } // namespace dem
} // namespace grainflow
