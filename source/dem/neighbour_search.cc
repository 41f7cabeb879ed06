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
      std::sort(pairs.begin(), pairs.end());
      return pairs;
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
      if (sorted.size() < 2 || begin >= end)
        return;
      // the arrays through local pointers: `found` grows inside the loop,
      // and the compiler would otherwise reload every member after it
      const unsigned int *in_cells = sorted.data();
      const Vector3      *x_cells  = sorted_position.data();
      const double       *r_cells  = sorted_radius.data();
      const unsigned int *starts   = cell_start.data();
      const double        margin   = skin;
      const bool          images   = known_images;

      // a pair is found once, from the grain of the two that comes first in
      // the cells' order: from position a, a neighbouring cell's positions
      // after a (none in a cell before a's, all in one after it)
      NeighbourCell around[27];
      unsigned int  n_around = 0;
      std::size_t   cell
        = std::upper_bound(cell_start.begin(), cell_start.end(), begin)
          - cell_start.begin() - 1;
      std::size_t around_cell = cell_start.size();
      for (unsigned int a = begin; a < end; ++a)
      {
        while (a >= starts[cell + 1])
          ++cell;
        if (cell != around_cell)
        {
          n_around    = neighbour_cells(cell, around);
          around_cell = cell;
        }
        const unsigned int i = in_cells[a];
        const Vector3      x = x_cells[a];
        const double       r = r_cells[a];
        for (unsigned int m = 0; m < n_around; ++m)
        {
          const NeighbourCell &c     = around[m];
          const Vector3        image = c.image;
          for (unsigned int k = std::max(c.first, a + 1); k < c.last; ++k)
          {
            const double contact = r + r_cells[k] + margin;
            // x - (x_j + image): the gap to the image of j next to i
            const Vector3 gap = images ? (x - x_cells[k]) - image
                                       : box.nearest_image(x - x_cells[k]);
            if (dot(gap, gap) < contact * contact)
            {
              const unsigned int j = in_cells[k];
              found.emplace_back(std::min(i, j), std::max(i, j));
            }
          }
        }
      }
    }



    unsigned int
    CellList::neighbour_cells(const std::size_t cell,
                              NeighbourCell (&around)[27]) const
    {
      // the cells around `cell` along each axis, wrapped along a periodic
      // one, each once, with the shift of the image a wrapped one holds
      const int index[3] = {static_cast<int>(cell % count[0]),
                            static_cast<int>(cell / count[0] % count[1]),
                            static_cast<int>(cell / count[0] / count[1])};
      int       along[3][3], n_along[3];
      double    shift[3][3];
      for (unsigned int d = 0; d < 3; ++d)
      {
        const int m = count[d];
        n_along[d]  = 0;
        for (int o = -1; o <= 1; ++o)
        {
          int    k = index[d] + o;
          double s = 0.;
          if (box.periodic[d])
          {
            const double length = box.upper[d] - box.lower[d];
            s                   = k < 0 ? -length : k >= m ? length : 0.;
            k                   = (k + m) % m;
          }
          else if (k < 0 || k >= m)
            continue;
          if (std::find(along[d], along[d] + n_along[d], k)
              == along[d] + n_along[d])
          {
            shift[d][n_along[d]]   = s;
            along[d][n_along[d]++] = k;
          }
        }
      }
      unsigned int n = 0;
      for (int a = 0; a < n_along[0]; ++a)
        for (int b = 0; b < n_along[1]; ++b)
          for (int c = 0; c < n_along[2]; ++c)
          {
            const std::size_t f = flat(along[0][a], along[1][b], along[2][c]);
            if (cell_start[f] == cell_start[f + 1])
              continue;
            around[n++] = {cell_start[f],
                           cell_start[f + 1],
                           Vector3{shift[0][a], shift[1][b], shift[2][c]}};
          }
      return n;
    }
  } // namespace dem
} // namespace grainflow
