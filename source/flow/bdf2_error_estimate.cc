#include <grainflow/flow/bdf2_error_estimate.h>

namespace grainflow
{
  namespace flow
  {
    Bdf2ErrorEstimate
    bdf2_error_estimate(const double h, const double h1, const double h2)
    {
      Bdf2ErrorEstimate e;
      // Lagrange weights of t_n, t_n-1, t_n-2 at t_n+1 = t_n + h
      e.predictor[0] = (h + h1) * (h + h1 + h2) / (h1 * (h1 + h2));
      e.predictor[1] = -h * (h + h1 + h2) / (h1 * h2);
      e.predictor[2] = h * (h + h1) / (h2 * (h1 + h2));
      const double a = h * (h + h1) / (2. * h + h1);
      const double b = h + h1 + h2;
      e.factor       = a / (a + b);
      return e;
    }
  } // namespace flow
} // namespace grainflow
