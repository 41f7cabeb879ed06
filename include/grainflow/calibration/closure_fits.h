#ifndef grainflow_calibration_closure_fits_h
#define grainflow_calibration_closure_fits_h

#include <grainflow/calibration/least_squares.h>
#include <grainflow/calibration/proportional_fits.h>

#include <string>
#include <vector>

namespace grainflow
{
  namespace calibration
  {
    /// A fitted closure constant with its standard error and the range of
    /// the independent variable it was fitted on (PHYSICS.md
    /// "Calibration")
    struct FittedConstant
    {
      std::string  name;
      double       value;
      double       uncertainty;
      std::string  variable; ///< "I", "phi", ...
      double       lower, upper;
      unsigned int n_data;
      double       rms_residual;
    };

    /// A fitted closure: its constants, for one `grainflow run` section
    struct ClosureFit
    {
      std::string                 what; ///< e.g. "mu(I) (R5)"
      std::vector<FittedConstant> constants;
      /// what else the fit measured (other estimators' values), for the
      /// comments of the closures file
      std::vector<std::string> notes;
    };

    /// The data of one fit: independent x, dependent y
    struct Samples
    {
      std::vector<double> x, y;
      void
      add(const double xi, const double yi)
      {
        x.push_back(xi);
        y.push_back(yi);
      }
    };

    /// mu(I) = mu_s + (mu_2 - mu_s)/(1 + I_0/I) (R5), x = I, y = mu, by
    /// nonlinear least squares
    ClosureFit
    fit_friction_law(const Samples &mu_of_I);

    /// f(I) = f_max - (f_max - f_min) I (R6), x = I, y = f
    ClosureFit
    fit_dilatancy(const Samples &f_of_I);

    /// psi = phi + b phi (1 - phi) (seed 003 [5.2], [5.3]), x = phi of the
    /// species, y = its psi; `name` "b_k" or "b_c"
    ClosureFit
    fit_partition(const Samples &psi_of_phi, const std::string &name);

    /// K1: <v'v'> rho_p / p = a_k I^n_k, x = I, y = <v'v'> rho_p / p, by
    /// nonlinear least squares (relative residuals: the fluctuations span
    /// decades)
    ClosureFit
    fit_local_kinetic_stress(const Samples &fluctuation_of_I);

    /// K2: <v'v'> = (xi_v^2 / 2) int d_mix gdot^2 dz, x = the integral, y =
    /// <v'v'>
    ClosureFit
    fit_geometric_kinetic_stress(const Samples &fluctuation_of_integral);

    /// The early-time data of the drag fit: per datum the drive X (the
    /// terms c_D multiplies), the gradient G = dphi/dz, the measured flux,
    /// and the time window and place (run and slab) it was measured at
    struct EarlyFluxes
    {
      std::vector<double>       X, G, flux;
      std::vector<unsigned int> window, place;
    };

    /**
     * The segregation-flux constants of S3 (seed 003 [2.11]): the measured
     * flux F = (X - d G)/c_D, X the driving term (psi_c - psi_k)/rho
     * dsigma_k/dz + (phi - psi_c) g_z, G = dphi/dz. d from the late-time
     * balance X = d G (seed 003 (6.3): least squares of X - d G), x = G,
     * y = X; then c_D from the early-time fluxes, X - d G = c_D F
     * (section 6.1), by `estimator` (fit_proportional: all three are in the
     * notes, with their bootstrap errors over the windows).
     */
    ClosureFit
    fit_segregation_flux(const Samples              &late_balance,
                         const EarlyFluxes          &early,
                         const ProportionalEstimator estimator);

    /// The driving terms of the species balance at one slab (PHYSICS.md S3,
    /// "Unequal densities"), for the flux F = (X_k - d G)/c_D + X_b/c_B.
    struct SpeciesBalanceDatum
    {
      /// rho_mix/(rho_0 rho_1) phi phi_1 [(b_c - b_k) dsigma_k/dz / f
      /// - b_c rho_mix g_z]
      double kinetic_drive;
      /// rho_mix/(rho_0 rho_1) (rho_0 - rho_1) phi phi_1 g_z
      double buoyancy_drive;
      /// rho_mix^2/(rho_0 rho_1) dphi/dz
      double gradient;
      double flux;
      /// the time window and the place (run and slab) of the datum
      unsigned int window = 0, place = 0;
    };

    /**
     * The segregation-flux constants of the species balance with unequal
     * densities, seed 003 sections 6.1-6.2 extended by the buoyancy term:
     * the late-time balance X_k + r X_b = d G (zero flux) gives d and the
     * ratio r = c_D/c_B, x = (G, -X_b), y = X_k; the early-time fluxes then
     * give c_D from X_k + r X_b - d G = c_D F by `estimator`; and c_B =
     * c_D / r.
     */
    ClosureFit
    fit_species_balance_flux(const std::vector<SpeciesBalanceDatum> &late,
                             const std::vector<SpeciesBalanceDatum> &early,
                             const ProportionalEstimator             estimator);

    /**
     * The segregation-flux constants where the late windows do not balance
     * (a drum's window in the middle of the flowing layer: the layer carries
     * the pattern along, so the flux there stays finite), seed 003
     * sections 6.1-6.2 as written: c_D from the early fluxes of the
     * equal-density data alone (X_k = c_D F, the gradients not yet grown,
     * by `estimator`); then c_D/c_B = r from the unequal-density early data
     * (c_D F - X_k = r X_b, least squares); then d from the late fluxes
     * with c_D and r known, X_k + r X_b - c_D F = d G (seed 003 (6.3), the
     * flux kept). c_B only when some datum has unequal densities.
     * `known_drag` > 0: c_D given (from an equal-density calibration), not
     * fitted.
     */
    ClosureFit
    fit_flowing_layer_flux(const std::vector<SpeciesBalanceDatum> &late,
                           const std::vector<SpeciesBalanceDatum> &early,
                           const ProportionalEstimator             estimator,
                           const double known_drag = 0.);

    /// <dz^2> = 2 D lag + c (seed 002 App. D), x = lag, y = <dz^2>
    ClosureFit
    fit_diffusivity(const Samples &msd_of_lag);

    /**
     * The shear-rate diffusion D = C gdot d_mix^2 (PHYSICS.md "Diffusion
     * models", Fan et al. 2014) through the origin: x = the mean gdot
     * d_mix^2 of the slabs a run's MSD grains start in, y = that run's D
     * (fit_diffusivity of its MSD alone). Runs at several shear rates
     * share one C.
     */
    ClosureFit
    fit_shear_rate_diffusion(const Samples &diffusivity_of_scale);
  } // namespace calibration
} // namespace grainflow

#endif
