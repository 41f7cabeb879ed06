#include <grainflow/transport/segregation_measures.h>

#include <iomanip>

#include <cmath>
#include <limits>
#include <numeric>

namespace grainflow
{
  namespace transport
  {
    double
    segregation_index(const std::vector<double> &phi, const double mean)
    {
      if (phi.size() < 2)
        return 0.;
      double sum = 0.;
      for (const double p : phi)
        sum += (p - mean) * (p - mean);
      return std::sqrt(sum / (phi.size() - 1));
    }



    double
    degree_of_segregation(const double large_centre,
                          const double small_centre,
                          const double initial_large_centre,
                          const double initial_small_centre,
                          const double length)
    {
      const double initial = initial_large_centre - initial_small_centre;
      if (std::abs(initial) < 1e-9 * length)
        return std::numeric_limits<double>::quiet_NaN();
      return 0.5 * (1. - (large_centre - small_centre) / initial);
    }



    namespace
    {
      /// best (S_f, S_o) for a fixed tau by linear least squares
      ExponentialFit
      fit_for(const std::vector<double> &t,
              const std::vector<double> &y,
              const bool                 through_origin,
              const double               tau)
      {
        ExponentialFit fit;
        fit.time_scale = tau;
        if (through_origin)
        {
          // y = a (1 - e), least squares in a
          double num = 0., den = 0.;
          for (unsigned int k = 0; k < t.size(); ++k)
          {
            const double b = 1. - std::exp(-t[k] / tau);
            num += b * y[k];
            den += b * b;
          }
          fit.final_value = den > 0. ? num / den : 0.;
          fit.amplitude   = fit.final_value;
        }
        else
        {
          // y = a - b e: normal equations of [1, -e]
          double n = t.size(), se = 0., see = 0., sy = 0., sey = 0.;
          for (unsigned int k = 0; k < t.size(); ++k)
          {
            const double e = std::exp(-t[k] / tau);
            se += e;
            see += e * e;
            sy += y[k];
            sey += e * y[k];
          }
          const double det = n * see - se * se;
          if (std::abs(det) > 0.)
          {
            fit.final_value = (see * sy - se * sey) / det;
            fit.amplitude   = (se * sy - n * sey) / det;
          }
        }
        double sum = 0.;
        for (unsigned int k = 0; k < t.size(); ++k)
        {
          const double r
            = fit.final_value - fit.amplitude * std::exp(-t[k] / tau) - y[k];
          sum += r * r;
        }
        fit.residual = std::sqrt(sum / std::max<std::size_t>(t.size(), 1));
        return fit;
      }
    } // namespace



    ExponentialFit
    fit_saturating_exponential(const std::vector<double> &t,
                               const std::vector<double> &y,
                               const bool                 through_origin,
                               const double               tau_min,
                               const double               tau_max)
    {
      // the residual is unimodal in log tau for data of this shape; a coarse
      // scan first guards against a local minimum at the ends
      const unsigned int n_scan   = 60;
      double             best_log = std::log(tau_min);
      double             best     = std::numeric_limits<double>::max();
      for (unsigned int k = 0; k <= n_scan; ++k)
      {
        const double log_tau
          = std::log(tau_min)
            + (std::log(tau_max) - std::log(tau_min)) * k / n_scan;
        const double r
          = fit_for(t, y, through_origin, std::exp(log_tau)).residual;
        if (r < best)
        {
          best     = r;
          best_log = log_tau;
        }
      }
      const double step = (std::log(tau_max) - std::log(tau_min)) / n_scan;
      double       a = best_log - step, b = best_log + step;
      const double golden = 0.5 * (std::sqrt(5.) - 1.);
      for (unsigned int iteration = 0; iteration < 100; ++iteration)
      {
        const double c = b - golden * (b - a), d = a + golden * (b - a);
        if (fit_for(t, y, through_origin, std::exp(c)).residual
            < fit_for(t, y, through_origin, std::exp(d)).residual)
          b = d;
        else
          a = c;
      }
      return fit_for(t, y, through_origin, std::exp(0.5 * (a + b)));
    }



    ExponentialFit
    fit_saturating_exponential(
      const std::vector<std::pair<double, double>> &series,
      const bool                                    through_origin,
      const double                                  tau_min,
      const double                                  tau_max)
    {
      std::vector<double> t, y;
      for (const auto &[time, value] : series)
      {
        t.push_back(time);
        y.push_back(value);
      }
      return fit_saturating_exponential(t, y, through_origin, tau_min, tau_max);
    }



    void
    write_segregation_csv(std::ostream      &out,
                          const std::string &selection,
                          const std::vector<std::pair<double, double>> &series,
                          const ExponentialFit                         &fit)
    {
      out << "# S(t) of species 0 over " << selection
          << " (seed 003 (4.1)); fit S_f - S_o exp(-t/tau_c): S_f = "
          << fit.final_value << ", S_o = " << fit.amplitude
          << ", tau_c = " << fit.time_scale << " s, rms residual "
          << fit.residual << "\nt,S\n"
          << std::setprecision(8);
      for (const auto &[t, S] : series)
        out << t << ',' << S << '\n';
    }
  } // namespace transport
} // namespace grainflow
