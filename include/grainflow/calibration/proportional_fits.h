#ifndef grainflow_calibration_proportional_fits_h
#define grainflow_calibration_proportional_fits_h

#include <string>
#include <vector>

namespace grainflow
{
  namespace calibration
  {
    /// How the constant c of y = c x is estimated from data noisy on both
    /// sides (the drag c_D of seed 003 section 6.1: y the driving term, x
    /// the measured flux)
    enum class ProportionalEstimator
    {
      /// least squares of y on x, c = sum xy / sum x^2: seed 003 section
      /// 6.1 (it minimises the squares of c_D Phi_M - Phi_T c_D); biased
      /// low by the noise in x
      y_on_x,
      /// least squares of x on y, c = sum y^2 / sum xy; biased high by the
      /// noise in y
      x_on_y,
      /// errors in variables: Deming regression through the origin with
      /// the ratio of the noise variances of y and x
      deming
    };

    /// "seed 003", "inverse regression", "errors in variables"
    ProportionalEstimator
    proportional_estimator_from_name(const std::string &name);
    std::string
    proportional_estimator_name(const ProportionalEstimator estimator);
    /// the pattern of the names above, for declare_entry
    std::string
    proportional_estimator_names();

    /**
     * The data of y = c x, each datum labelled by its sample (the time
     * window it was measured in: the unit the bootstrap resamples) and its
     * place (run and slab: the noise is the scatter over the samples of one
     * place).
     */
    struct ProportionalData
    {
      std::vector<double>       x, y;
      std::vector<unsigned int> sample, place;

      void
      add(const double       xi,
          const double       yi,
          const unsigned int sample_i,
          const unsigned int place_i)
      {
        x.push_back(xi);
        y.push_back(yi);
        sample.push_back(sample_i);
        place.push_back(place_i);
      }
    };

    /**
     * c of y = c x by `estimator`. Deming through the origin minimises
     * sum (y_i - c X_i)^2 / s_y^2 + (x_i - X_i)^2 / s_x^2 over c and the
     * true X_i; with r = s_y^2 / s_x^2 and the raw sums S_xx, S_xy, S_yy,
     * c = (S_yy - r S_xx + sqrt((S_yy - r S_xx)^2 + 4 r S_xy^2)) / (2
     * S_xy), which tends to y_on_x as r -> infinity (x exact) and to
     * x_on_y as r -> 0 (York 1966; Deming 1943).
     */
    double
    estimate_proportional(const std::vector<double>  &x,
                          const std::vector<double>  &y,
                          const ProportionalEstimator estimator,
                          const double                noise_ratio);

    /// All three estimates with their bootstrap standard errors
    struct ProportionalFit
    {
      /// [y_on_x, x_on_y, deming]
      double values[3], standard_errors[3];
      /// s_y^2 / s_x^2: the pooled variance over the samples of each place
      double       noise_ratio;
      unsigned int n_data, n_samples;
    };

    /**
     * The three estimates of c, the noise ratio from the scatter of each
     * place's data over the samples (pooled variances about each place's
     * mean: the variance of a place's mean over resampled windows is the
     * same over their number for x and y, so the ratio is the bootstrap's),
     * and standard errors from `resamples` bootstrap draws of whole
     * samples with replacement (a fixed seed: the result is reproducible).
     * Throws std::runtime_error naming `what` with fewer than two samples
     * or no place seen twice.
     */
    ProportionalFit
    fit_proportional(const ProportionalData &data,
                     const std::string      &what,
                     const unsigned int      resamples = 400);
  } // namespace calibration
} // namespace grainflow

#endif
