#ifndef grainflow_dem_neighbour_search_h
#define grainflow_dem_neighbour_search_h

#include <grainflow/dem/vector3.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /**
     * The box of the periodic axes: a grain leaving through upper[d] comes
     * back at lower[d] along every periodic axis d; gaps between grains are
     * taken to the nearest image.
     */
    struct PeriodicBox
    {
      Vector3 lower, upper;
      bool    periodic[3] = {false, false, false};

      /// the shortest of the images of the gap x_i - x_j
      Vector3
      nearest_image(Vector3 gap) const;
      /// x moved into the box along the periodic axes
      Vector3
      wrap(Vector3 x) const;
    };

    /**
     * Cell-list neighbour search: the grains are sorted into cubic cells
     * no smaller than the largest contact distance, and only the 27 cells
     * around each one are searched, so a search costs O(N).
     */
    class CellList
    {
    public:
      /// the pairs i < j with |x_i - x_j| < r_i + r_j + skin
      const std::vector<std::pair<unsigned int, unsigned int>> &
      find_pairs(const std::vector<Vector3> &positions,
                 const std::vector<double>  &radii,
                 const double                skin = 0.,
                 const PeriodicBox          &box  = PeriodicBox());

      /// the same in two parts, so that threads can share the second: the
      /// grains sorted into their cells (the arrays are kept by reference
      /// until the search), then the pairs (min(i, j), max(i, j)) found from
      /// the grains at the positions [begin, end) of cell_order(), appended
      /// to `found`: each pair is found from the one of its grains that
      /// comes first in that order, so the ranges [0, n) cut in pieces find
      /// every pair once, in the same order as one search over all (not
      /// grouped by i: find_pairs sorts them)
      void
      sort(const std::vector<Vector3> &positions,
           const std::vector<double>  &radii,
           const double                skin,
           const PeriodicBox          &box);
      void
      pairs_of(const unsigned int                                  begin,
               const unsigned int                                  end,
               std::vector<std::pair<unsigned int, unsigned int>> &found) const;

      /// the grains in the order of their cells (the last sort's), each
      /// cell's in increasing index
      const std::vector<unsigned int> &
      cell_order() const
      {
        return sorted;
      }

      /// the grains were renumbered in cell_order() (grain k is the one
      /// that was cell_order()[k]): the cells hold the same grains, now
      /// numbered in order, and the copies of their positions and radii
      /// the search reads are already in that order
      void
      follow_cell_order()
      {
        for (unsigned int k = 0; k < sorted.size(); ++k)
          sorted[k] = k;
      }

    private:
      /// a cell around a grain's: its range in cell_order() and the shift
      /// to the image of its grains next to the grain's cell
      struct NeighbourCell
      {
        unsigned int first, last;
        Vector3      image;
      };

      unsigned int
      index_along(const Vector3 &x, const unsigned int d) const
      {
        const int k = static_cast<int>(std::floor((x[d] - lower[d]) / size[d]));
        return static_cast<unsigned int>(
          std::min(std::max(k, 0), static_cast<int>(count[d]) - 1));
      }
      std::size_t
      flat(const unsigned int ix,
           const unsigned int iy,
           const unsigned int iz) const
      {
        return (static_cast<std::size_t>(iz) * count[1] + iy) * count[0] + ix;
      }
      /// the non-empty cells around `cell` (its own included), each once;
      /// returns their number
      unsigned int
      neighbour_cells(const std::size_t cell,
                      NeighbourCell (&around)[27]) const;

      const std::vector<Vector3>                        *grains      = nullptr;
      const std::vector<double>                         *grain_radii = nullptr;
      double                                             skin        = 0.;
      PeriodicBox                                        box;
      Vector3                                            lower, size;
      unsigned int                                       count[3] = {1, 1, 1};
      bool                                               known_images = true;
      std::vector<unsigned int>                          cell_start;
      std::vector<unsigned int>                          sorted;
      std::vector<unsigned int>                          cell_of;
      std::vector<Vector3>                               sorted_position;
      std::vector<double>                                sorted_radius;
      std::vector<std::pair<unsigned int, unsigned int>> pairs;
    };
  } // namespace dem
} // namespace grainflow

#endif
