#ifndef grainflow_calibration_calibration_h
#define grainflow_calibration_calibration_h

#include <grainflow/calibration/closure_fits.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace grainflow
{
  namespace calibration
  {
    /**
     * The `Calibration` section of a `grainflow calibrate` parameter file:
     * the DEM runs to fit (their output directories, each holding the
     * dem_parameters.prm it ran with) and how their slabs are selected.
     */
    struct CalibrationParameters
    {
      std::vector<std::string> runs;
      unsigned int             tracked_species;
      double                   minimum_solids_fraction;
      /// how a kind of run's profiles are read: the bulk and the windows
      struct Selection
      {
        double excluded_depth; ///< in largest diameters
        double early_time_start, early_time_end;
        double late_time_start;
      };
      /// the chutes' (the section's top level) and the drums' (its
      /// subsection Drums)
      Selection chutes, drums;
      /// the runs the segregation closures (partitions, K1, K2, the flux)
      /// are fitted on: all, chutes or drums
      std::string segregation_runs;
      /// false: psi_c = phi (seed 003 section 5), b_c = 0 not fitted
      bool fit_contact_partition;
      /// mu(I) alone, or with the nonlocal fluidity K4 fitted to the
      /// chutes' shear-rate profiles
      bool nonlocal_rheology;
      /// c_D given to a drums-only fit (0: fitted)
      double                known_drag;
      double                msd_fit_start; ///< fraction of the longest lag
      ProportionalEstimator drag_estimator;
      std::string           output_file;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      /// parse and check; throws InputError naming the entry
      static CalibrationParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /// What a calibration found: every closure fit, in the order written
    struct CalibrationResult
    {
      std::vector<ClosureFit> fits;
      double                  mean_solids_fraction;

      /// the fitted constant called `name`
      const FittedConstant &
      constant(const std::string &name) const;
    };

    /**
     * `grainflow calibrate FILE.prm` (PHYSICS.md "Calibration"): from the
     * steady profiles of the runs, mu(I) (R5) over all their slabs, f(I)
     * (R6), K1 and K2; from their time windows and steady profiles the
     * partitions b_k and b_c of the tracked species; from the windows the
     * S3 constants d (late-time balance) and c_D (early-time fluxes); from
     * the mean-square displacement D. Writes the closures as a parameter
     * file `grainflow run` includes, each value with its uncertainty and
     * fitted range in a comment. Throws InputError when the data are
     * missing or do not determine a closure (nothing is written then).
     */
    CalibrationResult
    calibrate(const CalibrationParameters &parameters, const bool verbose);
  } // namespace calibration
} // namespace grainflow

#endif
