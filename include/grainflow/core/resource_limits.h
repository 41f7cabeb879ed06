#ifndef grainflow_core_resource_limits_h
#define grainflow_core_resource_limits_h

#include <string>

namespace grainflow
{
  /**
   * The memory a run needs per active cell of its mesh (Taylor-Hood Q2-Q1
   * flow, its direct or AMG solver, the transport): 35-38 kB per cell
   * measured on the drum at 6.8k and 27k cells (doc/exit_codes.md).
   */
  constexpr double bytes_per_cell = 40e3;

  /**
   * The memory the DEM needs per grain: 0.33 kB measured (1209 and 19247
   * grains of the periodic chute, peak memory 164.9 and 170.9 MB), taken
   * three times for the contacts of a dense bed and the samples' copies.
   */
  constexpr double bytes_per_grain = 1e3;

  /// What the machine has for a new run: MemAvailable of /proc/meminfo,
  /// else the physical memory.
  double
  available_memory();

  /**
   * Throw InputError(`entry`, ...) when a mesh of `cells` active cells
   * would need more memory than available_memory(), before the mesh is
   * made: a refinement level or a cell count that would end in bad_alloc
   * or the machine's out-of-memory killer is bad input.
   */
  void
  require_mesh_fits_memory(double cells, const std::string &entry);

  /// The same for a DEM of `grains` grains, before they are drawn.
  void
  require_grains_fit_memory(double grains, const std::string &entry);
} // namespace grainflow

#endif
