#ifndef grainflow_dem_coarse_graining_h
#define grainflow_dem_coarse_graining_h

#include <grainflow/dem/dem_system.h>

#include <array>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// Slabs normal to `axis`: n equal slabs from lower to upper, of
    /// cross-section `area` (the periodic box's, across the axis)
    struct Slabs
    {
      unsigned int axis;
      double       lower, upper;
      unsigned int n;
      double       area;

      double
      width() const
      {
        return (upper - lower) / n;
      }
    };

    /**
     * The contact stress sigma_c = sum_c F_c (x) l_c / V_slab per slab
     * (seed 003 (3.4); PHYSICS.md "Coarse graining"), positive in
     * compression: F_c the force on grain i, l_c the branch vector to i's
     * centre. Each contact is shared among the slabs by the length of its
     * branch segment in each, which makes the slab average exact for a
     * static packing: the weight above, counted by grain centres.
     * Component (a, b) is entry 3 a + b.
     */
    std::vector<std::array<double, 9>>
    slab_contact_stress(const DemSystem &system, const Slabs &slabs);
  } // namespace dem
} // namespace grainflow

#endif
