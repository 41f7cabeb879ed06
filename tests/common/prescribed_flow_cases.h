#ifndef grainflow_tests_prescribed_flow_cases_h
#define grainflow_tests_prescribed_flow_cases_h

#include <string>
#include <vector>

namespace grainflow
{
  namespace testing
  {
    /**
     * The S1 (constant q) and constant-D sections of a binary mixture of
     * identical grains, so d_mix and rho_mix do not change; Q`degree`.
     */
    std::string
    gravity_partition_parameters(const double       q,
                                 const double       D,
                                 const unsigned int degree);

    /// T1 (VALIDATION.md) at steady state.
    struct T1Result
    {
      double       l2_error;
      double       mass_drift; ///< |M - M_0| / M_0
      unsigned int steps;
    };

    /**
     * T1: F = q phi (1 - phi) up, D = q h / Pe, uniform phi_0 at t = 0,
     * h = q = 1, `n_cells` across the depth of a periodic strip, stepped
     * until max|dphi/dt| < 1e-7 q / h; the L2 error against the
     * Gray-Chugunov logistic profile.
     */
    T1Result
    run_t1(const double       Pe,
           const double       phi_0,
           const unsigned int n_cells,
           const unsigned int degree);

    /// T2 (VALIDATION.md) at one time.
    struct T2Snapshot
    {
      double time;
      double top_front, exact_top_front;       ///< phi = (1 + phi_0)/2
      double bottom_front, exact_bottom_front; ///< phi = phi_0/2
      double l1_error; ///< of phi(z) against the exact piecewise constant
      double min, max; ///< over the limiter's points (bounds())
      /// over the points the VTU output writes (each cell's corners, edge
      /// midpoints and centre: 2 subdivisions), evaluated here
      double       output_min, output_max;
      double       mass_drift; ///< |M - M_0| / M_0
      unsigned int steps;      ///< since t = 0
    };

    /**
     * T2: D = 0, F = q phi (1 - phi) up, uniform phi_0 and a uniform flow
     * along the periodic strip, h = q = 1, `n_cells` across the depth; the
     * state at each of `times` (increasing). phi is uniform along the strip,
     * so its depth profile is sampled on 4000 points across the depth.
     */
    std::vector<T2Snapshot>
    run_t2(const double               phi_0,
           const unsigned int         n_cells,
           const unsigned int         degree,
           const std::vector<double> &times);
  } // namespace testing
} // namespace grainflow

#endif
