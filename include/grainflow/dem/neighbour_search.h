#ifndef grainflow_dem_neighbour_search_h
#define grainflow_dem_neighbour_search_h

#include <grainflow/dem/vector3.h>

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
     * around each one are searched, so a search costs O(N) (issue 5).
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

    private:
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
