#ifndef grainflow_calibration_least_squares_h
#define grainflow_calibration_least_squares_h

#include <functional>
#include <string>
#include <vector>

namespace grainflow
{
  namespace calibration
  {
    /**
     * The result of a least-squares fit of n parameters to m data: the
     * values, their standard errors from the covariance s^2 (J^T J)^-1 with
     * s^2 the residual sum of squares over m - n, and the root-mean-square
     * residual.
     */
    struct LeastSquaresFit
    {
      std::vector<double> values;
      std::vector<double> standard_errors;
      double              rms_residual;
      unsigned int        n_data;
    };

    /**
     * Linear least squares y ~ sum_j a_j X_j: `columns[j]` holds X_j at
     * every datum. Solved by the singular value decomposition (LAPACK
     * through deal.II); throws std::runtime_error naming `what` when the
     * data do not determine the parameters (fewer data than parameters, or
     * a design matrix of condition number above 1e10).
     */
    LeastSquaresFit
    fit_linear(const std::vector<std::vector<double>> &columns,
               const std::vector<double>              &y,
               const std::string                      &what);

    /**
     * Nonlinear least squares y ~ model(p, x) by Levenberg-Marquardt from
     * the guess p0, the Jacobian by central differences; the same
     * uncertainties and failure as fit_linear.
     */
    LeastSquaresFit
    fit_nonlinear(
      const std::function<double(const std::vector<double> &, double)> &model,
      const std::vector<double>                                        &x,
      const std::vector<double>                                        &y,
      const std::vector<double>                                        &p0,
      const std::string                                                &what);
  } // namespace calibration
} // namespace grainflow

#endif
