#ifndef grainflow_dem_scenes_h
#define grainflow_dem_scenes_h

#include <grainflow/dem/dem_parameters.h>
#include <grainflow/dem/dem_system.h>

namespace grainflow
{
  namespace dem
  {
    /**
     * The system of DEM/Scene, the mobile grains of each species (10 %
     * polydisperse by default) placed at random without overlap, at rest:
     * - inclined chute: a base of frozen grains (diameter of the smallest
     *   species, on a jittered square lattice), the grains in a column of
     *   2.5 times the bed depth above it;
     * - vertical chute: two such rough walls facing each other at z = 0 and
     *   z = gap, gravity along +x, the grains between them at <f>;
     * - rotating drum: the drum's smooth wall rotating about the y axis,
     *   the grains in the whole disc.
     * Where random insertion cannot reach the bed's solids fraction (above
     * 0.3), the grains are inserted at a fraction of their size and grown
     * to full size without gravity or friction (grow_to_full_size).
     */
    DemSystem
    build_scene(const DemParameters &parameters);
  } // namespace dem
} // namespace grainflow

#endif
