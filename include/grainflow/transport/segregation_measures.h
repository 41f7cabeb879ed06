#ifndef grainflow_transport_segregation_measures_h
#define grainflow_transport_segregation_measures_h

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace transport
  {
    /**
     * S = sqrt(sum_j (phi_j - <phi>)^2 / (N_bin - 1)) over bin averages
     * (PHYSICS.md "Segregation measures"; seed 003 (4.1), seed 001 (3)).
     * <phi> is the global concentration of the species (seed 003 (4.1)),
     * which is the mean of the bins only when they tile the whole domain in
     * equal volumes (the chutes); the drum's window covers a part of it.
     */
    double
    segregation_index(const std::vector<double> &bin_concentrations,
                      const double               global_concentration);

    /**
     * alpha = (1 - (C_L - C_S)/(C_L,0 - C_S,0)) / 2 from the centres of mass
     * of the two species (seed 002 (11)); NaN when the initial centres
     * coincide to 1e-9 of `length` (the extent of the layer): a uniform
     * start, where alpha is not defined.
     */
    double
    degree_of_segregation(const double large_centre,
                          const double small_centre,
                          const double initial_large_centre,
                          const double initial_small_centre,
                          const double length);

    /// y = final_value - amplitude exp(-(t - delay) / time_scale) for t >
    /// delay, early_value = final_value - amplitude before it (a delay of 0
    /// for the fits without one)
    struct ExponentialFit
    {
      double final_value = 0.;
      double amplitude   = 0.;
      double time_scale  = 0.;
      double delay       = 0.;
      double early_value = 0.;
      /// root-mean-square residual of the fit
      double residual = 0.;
    };

    /**
     * Least-squares fit of y(t) = S_f - S_o exp(-t/tau): S* of seed 003 (4.2)
     * with the delay t_d absorbed in S_o; `through_origin` fixes S_o = S_f,
     * alpha_f (1 - exp(-t/tau_s)) of seed 002 (12). For each tau the model
     * is linear in the others, so tau is found by golden-section search on
     * log tau over [tau_min, tau_max].
     */
    ExponentialFit
    fit_saturating_exponential(const std::vector<double> &t,
                               const std::vector<double> &y,
                               const bool                 through_origin,
                               const double               tau_min,
                               const double               tau_max);
    /// seed 003 section 4.2: S_f - S_o is "the average initial segregation
    /// value (calculated by averaging the data from t = 0.5 to 1.0 s)"
    constexpr double early_mean_start = 0.5, early_mean_end = 1.0;

    /**
     * S*(t) = S_f - S_o exp(-(t - t_d)/tau_c) for t > t_d (seed 003 (4.2)),
     * fitted as seed 003 fits it: S_f - S_o is the mean of the data from
     * `early_start` to `early_end` (the seed's 0.5-1.0 s: the mixture's
     * level before segregation shows, which for a DEM is its finite-grain
     * noise floor), S* equals it up to the delay t_d (the hinge), and S_f,
     * t_d and tau_c minimise the squares over all the data. For each (t_d,
     * tau) S_f is linear; t_d is scanned over [0, t_last / 2] and refined by
     * golden section, tau by golden section on log tau over [tau_min,
     * tau_max] within each. The early window falls back to the first datum
     * when it holds none.
     */
    ExponentialFit
    fit_delayed_exponential(
      const std::vector<std::pair<double, double>> &series,
      const double                                  early_start,
      const double                                  early_end,
      const double                                  tau_min,
      const double                                  tau_max);

    /**
     * S (seed 003 (4.1)) of bins given by their summed volume of solids and
     * of the tracked species: over the bins that hold any solids, about the
     * global concentration. The one S of the DEM's grid and the continuum's
     * field: both sum into the bins of the same SlabWindow.
     */
    double
    binned_segregation_index(const std::vector<double> &tracked_volume,
                             const std::vector<double> &volume,
                             const double               global_concentration);

    /// S(t) as CSV ("t,S" rows) after a comment line: S of species 0 over
    /// `selection`, and the fit of seed 003 (4.2)
    void
    write_segregation_csv(std::ostream      &out,
                          const std::string &selection,
                          const std::vector<std::pair<double, double>> &series,
                          const ExponentialFit                         &fit);

    /// the same on (t, y) pairs
    ExponentialFit
    fit_saturating_exponential(
      const std::vector<std::pair<double, double>> &series,
      const bool                                    through_origin,
      const double                                  tau_min,
      const double                                  tau_max);
  } // namespace transport
} // namespace grainflow

#endif
