#ifndef grainflow_dem_dem_run_h
#define grainflow_dem_dem_run_h

#include <grainflow/dem/coarse_graining.h>
#include <grainflow/dem/dem_parameters.h>
#include <grainflow/dem/dem_system.h>
#include <grainflow/dem/drum_observer.h>
#include <grainflow/dem/grid_average.h>
#include <grainflow/transport/segregation_measures.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <string>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    struct DemRunSummary
    {
      /// the largest grain-grain overlap at the samples, relative to the
      /// smaller radius (a run stops past 0.5)
      double       largest_overlap = 0.;
      unsigned int n_grains;
      unsigned int n_steps;
      double       time_step;
      double       rayleigh_time;
      double       hertz_time;
      double       loop_seconds; ///< wall time of the time loop
      /// the steps from the averaging start to the end, and their wall time
      unsigned int averaging_steps   = 0;
      double       averaging_seconds = 0.;
      /// where the steps' time went (the rest of the loop: sampling and
      /// coarse graining)
      PhaseTimes phases;
      /// averaged from the averaging start to the end
      SlabProfiles profiles;
      /// the profiles of each time window, with the window's mid time
      std::vector<std::pair<double, SlabProfiles>> windows;
      /// lag, <dz^2>, origins (MeanSquareDisplacement)
      std::vector<std::array<double, 3>> msd;
      /// t, then the mean height of each species' grains
      std::vector<std::vector<double>> series;
      /// S(t) of species 0 over the dense slabs of each window (seed 003
      /// (4.1)), and its fit S_f - S_o exp(-t/tau_c) (4.2)
      std::vector<std::pair<double, double>> segregation;
      transport::ExponentialFit              segregation_fit;
      /// alpha(t) of species 0 against 1 from the centres of mass (seed 002
      /// (11)), from the reference time on, for a layered start of two
      /// species; its fit alpha_f (1 - exp(-(t - t_ref)/tau_s)) (12)
      std::vector<std::pair<double, double>> alpha;
      transport::ExponentialFit              alpha_fit;
      /// rotating drum (instead of the slab fields above, which stay
      /// empty): the angle and radial distances of every sample, the 2D grid
      /// averaged from the averaging start and per window; `segregation` is
      /// then S(t) over the central 1/7 of the drum
      std::vector<DrumState>                       drum_series;
      GridProfiles                                 grid;
      std::vector<std::pair<double, GridProfiles>> grid_windows;
    };

    /**
     * `grainflow dem FILE.prm`: the scene of the `DEM` section (build_scene)
     * stepped to the end time. Written into the output directory: always
     * dem_parameters.prm (the run's parameters), dem_initial.csv (the
     * grains at t = 0) and dem_segregation.csv (S(t) of the windows and its
     * fit); for the chutes, with slabs across z, dem_profiles.csv (averaged
     * from the averaging start), dem_windows.csv (per time window),
     * dem_msd.csv (mean-square displacement across the bed), dem_series.csv
     * (mean z of each species, alpha(t) of a layered start) and
     * dem_profiles.h5; for the drum the DrumObserver's files.
     */
    /// a contact whose overlap passes this fraction of the smaller radius
    /// is a blow-up, far beyond where Hertz's law holds
    constexpr double overlap_bound = 0.5;

    /**
     * The state at a sample: every mobile grain's position and velocity
     * finite, and every grain-grain contact the last step recorded within
     * overlap_bound; `largest` keeps the largest relative overlap seen. A
     * failure writes the grains to `directory`/dem_failed.csv and throws
     * NumericalFailure naming the time, the step, the grain (its id) and
     * the quantity.
     */
    void
    check_dem_state(const DemSystem   &system,
                    double             time,
                    unsigned int       step,
                    const std::string &directory,
                    const std::string &scene,
                    double            &largest);

    DemRunSummary
    run_dem(const DemParameters &parameters, const bool verbose);
  } // namespace dem
} // namespace grainflow

#endif
