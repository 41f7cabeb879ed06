#ifndef grainflow_dem_dem_run_h
#define grainflow_dem_dem_run_h

#include <grainflow/dem/periodic_chute.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// Time-averaged profiles across the depth of the chute, per slab
    struct ChuteProfiles
    {
      std::vector<double>              height;          ///< slab centres [m]
      std::vector<std::vector<double>> solids_fraction; ///< [species][slab]
      std::vector<double>              velocity;        ///< u_x, mass-weighted
      std::vector<double> shear_stress;  ///< sigma_xz, contact + kinetic
      std::vector<double> normal_stress; ///< sigma_zz, contact + kinetic
    };

    struct DemRunSummary
    {
      unsigned int  n_grains;
      unsigned int  n_steps;
      double        time_step;
      double        rayleigh_time;
      double        hertz_time;
      double        loop_seconds; ///< wall time of the time loop
      ChuteProfiles profiles;
      /// t, then the mean height of each species' grains
      std::vector<std::vector<double>> series;
    };

    /**
     * `grainflow dem FILE.prm`: the periodic chute from the `DEM` section,
     * stepped to the end time; profiles averaged from the averaging start,
     * written with the time series as CSV into the output directory.
     */
    DemRunSummary
    run_periodic_chute(const DemParameters &parameters, const bool verbose);
  } // namespace dem
} // namespace grainflow

#endif
