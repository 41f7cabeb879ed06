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



    namespace
    {
      /// best S_f for the fixed hinge and time scale, and its residual
      ExponentialFit
      delayed_fit_for(const std::vector<std::pair<double, double>> &series,
                      const double                                  early,
                      const double                                  delay,
                      const double                                  tau)
      {
        ExponentialFit fit;
        fit.delay       = delay;
        fit.time_scale  = tau;
        fit.early_value = early;
        // y - S_0 = A (1 - exp(-(t - t_d)/tau)) past the hinge, 0 before
        double num = 0., den = 0.;
        for (const auto &[t, y] : series)
          if (t > delay)
          {
            const double b = 1. - std::exp(-(t - delay) / tau);
            num += b * (y - early);
            den += b * b;
          }
        fit.amplitude   = den > 0. ? num / den : 0.;
        fit.final_value = early + fit.amplitude;
        double sum      = 0.;
        for (const auto &[t, y] : series)
        {
          const double model
            = t > delay
                ? fit.final_value - fit.amplitude * std::exp(-(t - delay) / tau)
                : early;
          sum += (model - y) * (model - y);
        }
        fit.residual = std::sqrt(sum / std::max<std::size_t>(series.size(), 1));
        return fit;
      }

      /// the best time scale for a fixed hinge: a scan on log tau, then
      /// golden section about its best point
      ExponentialFit
      best_time_scale(const std::vector<std::pair<double, double>> &series,
                      const double                                  early,
                      const double                                  delay,
                      const double                                  tau_min,
                      const double                                  tau_max)
      {
        const auto residual = [&](const double log_tau)
        {
          return delayed_fit_for(series, early, delay, std::exp(log_tau))
            .residual;
        };
        const unsigned int n_scan = 40;
        const double       lo = std::log(tau_min), hi = std::log(tau_max);
        const double       step = (hi - lo) / n_scan;
        double best_log = lo, best = std::numeric_limits<double>::max();
        for (unsigned int k = 0; k <= n_scan; ++k)
          if (const double r = residual(lo + k * step); r < best)
          {
            best     = r;
            best_log = lo + k * step;
          }
        double       a = best_log - step, b = best_log + step;
        const double golden = 0.5 * (std::sqrt(5.) - 1.);
        for (unsigned int iteration = 0; iteration < 60; ++iteration)
        {
          const double c = b - golden * (b - a), d = a + golden * (b - a);
          if (residual(c) < residual(d))
            b = d;
          else
            a = c;
        }
        return delayed_fit_for(series, early, delay, std::exp(0.5 * (a + b)));
      }
    } // namespace



    ExponentialFit
    fit_delayed_exponential(
      const std::vector<std::pair<double, double>> &series,
      const double                                  early_start,
      const double                                  early_end,
      const double                                  tau_min,
      const double                                  tau_max)
    {
      if (series.empty())
        return ExponentialFit();
      double       sum = 0.;
      unsigned int n   = 0;
      for (const auto &[t, y] : series)
        if (t >= early_start && t <= early_end)
        {
          sum += y;
          ++n;
        }
      const double early = n > 0 ? sum / n : series.front().second;
      const double last  = series.back().first;
      // the hinge: a scan, then golden section about its best point
      const unsigned int n_scan = 60;
      const double       step   = 0.5 * last / n_scan;
      const auto         fit_at = [&](const double delay)
      {
        return best_time_scale(series, early, delay, tau_min, tau_max);
      };
      double best_delay = 0., best = std::numeric_limits<double>::max();
      for (unsigned int k = 0; k <= n_scan; ++k)
        if (const double r = fit_at(k * step).residual; r < best)
        {
          best       = r;
          best_delay = k * step;
        }
      double       a = std::max(0., best_delay - step), b = best_delay + step;
      const double golden = 0.5 * (std::sqrt(5.) - 1.);
      for (unsigned int iteration = 0; iteration < 40; ++iteration)
      {
        const double c = b - golden * (b - a), d = a + golden * (b - a);
        if (fit_at(c).residual < fit_at(d).residual)
          b = d;
        else
          a = c;
      }
      const ExponentialFit refined = fit_at(0.5 * (a + b));
      return refined.residual <= best ? refined : fit_at(best_delay);
    }



    double
    binned_segregation_index(const std::vector<double> &tracked,
                             const std::vector<double> &volume,
                             const double               global_concentration)
    {
      std::vector<double> phi;
      for (unsigned int b = 0; b < volume.size(); ++b)
        if (volume[b] > 0.)
          phi.push_back(tracked[b] / volume[b]);
      return segregation_index(phi, global_concentration);
    }



    void
    write_segregation_csv(std::ostream      &out,
                          const std::string &selection,
                          const std::vector<std::pair<double, double>> &series,
                          const ExponentialFit                         &fit)
    {
      out << "# S(t) of species 0 over " << selection
          << " (seed 003 (4.1)); fit S_f - S_o exp(-(t - t_d)/tau_c) for t > "
             "t_d (seed 003 (4.2), S_f - S_o the early mean): S_f = "
          << fit.final_value << ", S_o = " << fit.amplitude
          << ", t_d = " << fit.delay << " s, tau_c = " << fit.time_scale
          << " s, early mean " << fit.early_value << ", rms residual "
          << fit.residual << "\nt,S\n"
          << std::setprecision(8);
      for (const auto &[t, S] : series)
        out << t << ',' << S << '\n';
    }
  } // namespace transport
} // namespace grainflow
