#include <grainflow/calibration/proportional_fits.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>

namespace grainflow
{
  namespace calibration
  {
    namespace
    {
      const std::map<std::string, ProportionalEstimator> &
      estimators()
      {
        static const std::map<std::string, ProportionalEstimator> names{
          {"seed 003", ProportionalEstimator::y_on_x},
          {"inverse regression", ProportionalEstimator::x_on_y},
          {"errors in variables", ProportionalEstimator::deming}};
        return names;
      }

      /// the pooled variance of v about the mean of each place
      double
      pooled_variance(const std::vector<double>       &v,
                      const std::vector<unsigned int> &place)
      {
        std::map<unsigned int, std::pair<double, unsigned int>> sums;
        for (unsigned int i = 0; i < v.size(); ++i)
        {
          sums[place[i]].first += v[i];
          ++sums[place[i]].second;
        }
        double       squares = 0.;
        unsigned int dof     = 0;
        for (unsigned int i = 0; i < v.size(); ++i)
        {
          const auto  &s    = sums[place[i]];
          const double mean = s.first / s.second;
          squares += (v[i] - mean) * (v[i] - mean);
        }
        for (const auto &[p, s] : sums)
          dof += s.second - 1;
        return dof > 0 ? squares / dof
                       : std::numeric_limits<double>::quiet_NaN();
      }
    } // namespace



    ProportionalEstimator
    proportional_estimator_from_name(const std::string &name)
    {
      const auto it = estimators().find(name);
      if (it == estimators().end())
        throw std::invalid_argument("unknown estimator " + name);
      return it->second;
    }



    std::string
    proportional_estimator_name(const ProportionalEstimator estimator)
    {
      for (const auto &[name, e] : estimators())
        if (e == estimator)
          return name;
      return "";
    }



    std::string
    proportional_estimator_names()
    {
      return "seed 003|inverse regression|errors in variables";
    }



    double
    estimate_proportional(const std::vector<double>  &x,
                          const std::vector<double>  &y,
                          const ProportionalEstimator estimator,
                          const double                noise_ratio)
    {
      double Sxx = 0., Sxy = 0., Syy = 0.;
      for (unsigned int i = 0; i < x.size(); ++i)
      {
        Sxx += x[i] * x[i];
        Sxy += x[i] * y[i];
        Syy += y[i] * y[i];
      }
      switch (estimator)
      {
        case ProportionalEstimator::y_on_x:
          return Sxy / Sxx;
        case ProportionalEstimator::x_on_y:
          return Syy / Sxy;
        case ProportionalEstimator::deming:
        default:
        {
          // x exact: the noise is all in y
          if (std::isinf(noise_ratio))
            return Sxy / Sxx;
          const double r = noise_ratio, a = Syy - r * Sxx;
          return (a + std::sqrt(a * a + 4. * r * Sxy * Sxy)) / (2. * Sxy);
        }
      }
    }



    ProportionalFit
    fit_proportional(const ProportionalData &data,
                     const std::string      &what,
                     const unsigned int      resamples)
    {
      // the samples and their data
      std::map<unsigned int, std::vector<unsigned int>> by_sample;
      for (unsigned int i = 0; i < data.x.size(); ++i)
        by_sample[data.sample[i]].push_back(i);
      ProportionalFit fit;
      fit.n_data    = data.x.size();
      fit.n_samples = by_sample.size();
      if (fit.n_samples < 2)
        throw std::runtime_error(what
                                 + ": needs data from two or more time "
                                   "windows");
      const double noise_x = pooled_variance(data.x, data.place),
                   noise_y = pooled_variance(data.y, data.place);
      if (!(std::isfinite(noise_x) && std::isfinite(noise_y)))
        throw std::runtime_error(what
                                 + ": no place (run and slab) is seen "
                                   "in two time windows, so the noise "
                                   "of the data is not measured");
      // exact data on both sides: the three estimates coincide
      fit.noise_ratio                    = noise_x > 0. ? noise_y / noise_x
                                           : noise_y > 0. ? std::numeric_limits<double>::infinity()
                                                          : 1.;
      const ProportionalEstimator all[3] = {ProportionalEstimator::y_on_x,
                                            ProportionalEstimator::x_on_y,
                                            ProportionalEstimator::deming};
      for (unsigned int e = 0; e < 3; ++e)
        fit.values[e]
          = estimate_proportional(data.x, data.y, all[e], fit.noise_ratio);

      std::vector<const std::vector<unsigned int> *> samples;
      for (const auto &[s, members] : by_sample)
        samples.push_back(&members);
      std::mt19937                                rng(20261223);
      std::uniform_int_distribution<unsigned int> pick(0, samples.size() - 1);
      double              sum[3] = {0., 0., 0.}, squares[3] = {0., 0., 0.};
      std::vector<double> x, y;
      for (unsigned int b = 0; b < resamples; ++b)
      {
        x.clear();
        y.clear();
        for (unsigned int k = 0; k < samples.size(); ++k)
          for (const unsigned int i : *samples[pick(rng)])
          {
            x.push_back(data.x[i]);
            y.push_back(data.y[i]);
          }
        for (unsigned int e = 0; e < 3; ++e)
        {
          const double c = estimate_proportional(x, y, all[e], fit.noise_ratio);
          sum[e] += c;
          squares[e] += c * c;
        }
      }
      for (unsigned int e = 0; e < 3; ++e)
      {
        const double mean = sum[e] / resamples;
        fit.standard_errors[e]
          = std::sqrt(std::max(0., squares[e] / resamples - mean * mean)
                      * resamples / (resamples - 1.));
      }
      return fit;
    }
  } // namespace calibration
} // namespace grainflow
