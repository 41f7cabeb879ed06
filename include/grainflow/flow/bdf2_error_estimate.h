#ifndef grainflow_flow_bdf2_error_estimate_h
#define grainflow_flow_bdf2_error_estimate_h

#include <array>

namespace grainflow
{
  namespace flow
  {
    /**
     * Milne's device for a variable-step BDF2 step of size h after steps h1
     * (t_n - t_n-1) and h2 (t_n-1 - t_n-2): the local error is estimated as
     * factor (u_BDF2 - u_pred), u_pred = sum_k predictor[k] u^(n-k) the
     * quadratic through u^n, u^n-1, u^n-2 extrapolated to t_n+1. BDF2 (the
     * derivative at t_n+1 of the quadratic through u^n-1, u^n, u^n+1) and
     * the predictor are exact for quadratics in t; for a cubic,
     *   u_BDF2 - u = u''' h^2 (h + h1)^2 / (6 (2h + h1)),
     *   u - u_pred = u''' h (h + h1) (h + h1 + h2) / 6,
     * so factor = a / (a + b), a = h (h + h1) / (2h + h1), b = h + h1 + h2
     * (2/11 at equal steps).
     */
    struct Bdf2ErrorEstimate
    {
      std::array<double, 3> predictor;
      double                factor;
    };

    Bdf2ErrorEstimate
    bdf2_error_estimate(const double h, const double h1, const double h2);
  } // namespace flow
} // namespace grainflow

#endif
