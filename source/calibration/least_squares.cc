#include <grainflow/calibration/least_squares.h>

#include <deal.II/lac/lapack_full_matrix.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace grainflow
{
  namespace calibration
  {
    namespace
    {
      /// the least-squares solution of J dp = r by the SVD, the residual
      /// of the data, and (J^T J)^-1 on the diagonal; throws when J is
      /// rank deficient
      struct SvdSolution
      {
        std::vector<double> step;
        std::vector<double> covariance_diagonal;
      };

      SvdSolution
      solve_by_svd(const std::vector<std::vector<double>> &jacobian_columns,
                   const std::vector<double>              &r,
                   const std::string                      &what)
      {
        const unsigned int n = jacobian_columns.size(), m = r.size();
        if (m <= n)
          throw std::runtime_error(what + ": " + std::to_string(m)
                                   + " data cannot determine "
                                   + std::to_string(n) + " parameters");
        dealii::LAPACKFullMatrix<double> J(m, n);
        for (unsigned int j = 0; j < n; ++j)
          for (unsigned int i = 0; i < m; ++i)
            J(i, j) = jacobian_columns[j][i];
        J.compute_svd();
        const double largest = J.singular_value(0);
        for (unsigned int j = 0; j < n; ++j)
          if (!(J.singular_value(j) > 1e-10 * largest))
            throw std::runtime_error(
              what
              + ": the data do not determine the parameters (singular "
                "design matrix; for mu(I), runs at several angles are "
                "needed)");
        const auto         &U  = J.get_svd_u();
        const auto         &VT = J.get_svd_vt();
        SvdSolution         s;
        std::vector<double> utr(n, 0.);
        for (unsigned int j = 0; j < n; ++j)
        {
          for (unsigned int i = 0; i < m; ++i)
            utr[j] += U(i, j) * r[i];
          utr[j] /= J.singular_value(j);
        }
        s.step.assign(n, 0.);
        s.covariance_diagonal.assign(n, 0.);
        for (unsigned int a = 0; a < n; ++a)
          for (unsigned int j = 0; j < n; ++j)
          {
            s.step[a] += VT(j, a) * utr[j];
            s.covariance_diagonal[a]
              += VT(j, a) * VT(j, a)
                 / (J.singular_value(j) * J.singular_value(j));
          }
        return s;
      }

      double
      sum_of_squares(const std::vector<double> &r)
      {
        double s = 0.;
        for (const double v : r)
          s += v * v;
        return s;
      }

      LeastSquaresFit
      finish(const std::vector<double> &values,
             const std::vector<double> &residual,
             const std::vector<double> &covariance_diagonal)
      {
        const unsigned int m = residual.size(), n = values.size();
        const double       rss = sum_of_squares(residual);
        LeastSquaresFit    fit{values, {}, std::sqrt(rss / m), m};
        for (unsigned int a = 0; a < n; ++a)
          fit.standard_errors.push_back(
            std::sqrt(rss / (m - n) * covariance_diagonal[a]));
        return fit;
      }
    } // namespace



    LeastSquaresFit
    fit_linear(const std::vector<std::vector<double>> &columns,
               const std::vector<double>              &y,
               const std::string                      &what)
    {
      const SvdSolution   s = solve_by_svd(columns, y, what);
      std::vector<double> residual(y);
      for (unsigned int i = 0; i < y.size(); ++i)
        for (unsigned int j = 0; j < columns.size(); ++j)
          residual[i] -= s.step[j] * columns[j][i];
      return finish(s.step, residual, s.covariance_diagonal);
    }



    LeastSquaresFit
    fit_nonlinear(
      const std::function<double(const std::vector<double> &, double)> &model,
      const std::vector<double>                                        &x,
      const std::vector<double>                                        &y,
      const std::vector<double>                                        &p0,
      const std::string                                                &what)
    {
      const unsigned int m = x.size(), n = p0.size();
      const auto         residual_of = [&](const std::vector<double> &p)
      {
        std::vector<double> r(m);
        for (unsigned int i = 0; i < m; ++i)
          r[i] = y[i] - model(p, x[i]);
        return r;
      };
      const auto jacobian_of = [&](const std::vector<double> &p)
      {
        std::vector<std::vector<double>> columns(n, std::vector<double>(m));
        for (unsigned int j = 0; j < n; ++j)
        {
          const double h    = 1e-6 * std::max(std::abs(p[j]), 1e-6);
          auto         plus = p, minus = p;
          plus[j] += h;
          minus[j] -= h;
          for (unsigned int i = 0; i < m; ++i)
            columns[j][i] = (model(plus, x[i]) - model(minus, x[i])) / (2. * h);
        }
        return columns;
      };

      // Levenberg-Marquardt: the damped normal equations (J^T J + lambda
      // D) dp = J^T r solved as the least-squares problem of J stacked
      // over sqrt(lambda D)
      std::vector<double> p   = p0;
      std::vector<double> r   = residual_of(p);
      double              rss = sum_of_squares(r), lambda = 1e-3;
      for (unsigned int iteration = 0; iteration < 200; ++iteration)
      {
        const auto J        = jacobian_of(p);
        bool       improved = false;
        while (lambda < 1e12)
        {
          auto                stacked = J;
          std::vector<double> rhs     = r;
          for (unsigned int j = 0; j < n; ++j)
          {
            double scale = 0.;
            for (const double v : J[j])
              scale += v * v;
            for (unsigned int k = 0; k < n; ++k)
              stacked[k].push_back(k == j ? std::sqrt(lambda * scale) : 0.);
            rhs.push_back(0.);
          }
          const SvdSolution   s = solve_by_svd(stacked, rhs, what);
          std::vector<double> trial(p);
          for (unsigned int j = 0; j < n; ++j)
            trial[j] += s.step[j];
          const auto   trial_r   = residual_of(trial);
          const double trial_rss = sum_of_squares(trial_r);
          if (std::isfinite(trial_rss) && trial_rss < rss)
          {
            const double decrease = rss - trial_rss;
            p                     = trial;
            r                     = trial_r;
            rss                   = trial_rss;
            lambda                = std::max(lambda / 10., 1e-12);
            improved              = decrease > 1e-15 * rss;
            break;
          }
          lambda *= 10.;
        }
        if (!improved)
          break;
      }
      const SvdSolution s = solve_by_svd(jacobian_of(p), r, what);
      return finish(p, r, s.covariance_diagonal);
    }
  } // namespace calibration
} // namespace grainflow
