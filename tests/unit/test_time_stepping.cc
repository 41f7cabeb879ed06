// Adaptive time steps: the BDF2 error estimate (Milne's device) against the
// true local error of one variable-step BDF2 step, and the step-size
// controller (doc/scenes/drum.md, "Adaptive steps").
#include <deal.II/base/parameter_handler.h>

#include <grainflow/flow/bdf2_error_estimate.h>
#include <grainflow/simulator/time_control.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace grainflow;

namespace
{
  double
  u(const double t)
  {
    return std::exp(0.5 * t) * std::sin(3. * t);
  }
  double
  du(const double t)
  {
    return std::exp(0.5 * t) * (0.5 * std::sin(3. * t) + 3. * std::cos(3. * t));
  }

  /// |estimate / true local error - 1| for one BDF2 step of u' = du(t)
  /// from the exact u^n-1, u^n (and u^n-2 for the predictor) at t_n = 0.3
  double
  estimate_deviation(const double h, const double h1, const double h2)
  {
    const double t = 0.3;
    // variable-step BDF2, written here from its definition: the
    // quadratic through (t - h1, u^n-1), (t, u^n), (t + h, v) has slope
    // du(t + h) at t + h, i.e. with omega = h / h1
    //   (1 + 2 omega)/(1 + omega) v - (1 + omega) u^n
    //     + omega^2/(1 + omega) u^n-1 = h du(t + h)
    const double omega = h / h1;
    const double v     = (h * du(t + h) + (1. + omega) * u(t)
                      - omega * omega / (1. + omega) * u(t - h1))
                     * (1. + omega) / (1. + 2. * omega);
    const auto   e         = flow::bdf2_error_estimate(h, h1, h2);
    const double predicted = e.predictor[0] * u(t) + e.predictor[1] * u(t - h1)
                             + e.predictor[2] * u(t - h1 - h2);
    const double estimate = e.factor * (v - predicted);
    return std::abs(estimate / (v - u(t + h)) - 1.);
  }
} // namespace

TEST(Bdf2ErrorEstimate, PredictorIsTheQuadraticThroughThreeLevels)
{
  // equal steps: 3 u^n - 3 u^n-1 + u^n-2, and the factor 2/11
  const auto e = flow::bdf2_error_estimate(0.1, 0.1, 0.1);
  EXPECT_NEAR(e.predictor[0], 3., 1e-14);
  EXPECT_NEAR(e.predictor[1], -3., 1e-14);
  EXPECT_NEAR(e.predictor[2], 1., 1e-14);
  EXPECT_NEAR(e.factor, 2. / 11., 1e-15);
  // unequal steps: exact for t^2 (u = t^2 at t = -0.3, -0.2, 0 -> 0.25)
  const auto   f = flow::bdf2_error_estimate(0.5, 0.2, 0.1);
  const double p
    = f.predictor[0] * 0. + f.predictor[1] * 0.04 + f.predictor[2] * 0.09;
  EXPECT_NEAR(p, 0.25, 1e-14);
}

TEST(Bdf2ErrorEstimate, AsymptoticallyExactForEqualAndUnequalSteps)
{
  // the estimate is the leading (u''') term of the local error: its
  // relative deviation from the true error is O(h) and vanishes with h
  for (const double r1 : {1., 2., 0.5})
    for (const double r2 : {1., 0.5})
    {
      const double coarse = estimate_deviation(1e-2, r1 * 1e-2, r2 * 1e-2);
      const double fine   = estimate_deviation(1e-3, r1 * 1e-3, r2 * 1e-3);
      std::cout << "h1/h = " << r1 << ", h2/h = " << r2
                << ": |estimate/error - 1| = " << coarse << " (h = 1e-2), "
                << fine << " (h = 1e-3)" << std::endl;
      EXPECT_LT(fine, 0.05);
      EXPECT_LT(fine, 0.2 * coarse);
    }
}

namespace
{
  simulator::TimeSteppingParameters
  adaptive_parameters(const double       tolerance,
                      const double       maximum,
                      const std::string &controller = "PI")
  {
    dealii::ParameterHandler prm;
    simulator::TimeSteppingParameters::declare_parameters(prm);
    prm.parse_input_from_string("subsection Time stepping\n"
                                "  set Steady = false\n"
                                "  set End time = 10\n"
                                "  set Time step = 0.01\n"
                                "  set Time step error tolerance = "
                                + std::to_string(tolerance)
                                + "\n"
                                  "  set Maximum time step = "
                                + std::to_string(maximum)
                                + "\n  set Time step controller = " + controller
                                + "\nend\n");
    return simulator::TimeSteppingParameters::parse_parameters(prm);
  }
} // namespace

TEST(TimeControl, StepFollowsTheErrorEstimate)
{
  const auto             p = adaptive_parameters(1e-3, 0.05);
  simulator::TimeControl control(p);
  EXPECT_TRUE(control.adaptive());
  // no estimate yet (the first steps): the size is kept
  EXPECT_DOUBLE_EQ(control.next_step(1.), 0.01);
  control.accept(0.01);
  EXPECT_DOUBLE_EQ(control.next_step(1.), 0.01);
  // error at 1/8 of the tolerance: the step would double (0.9 * 2 = 1.8,
  // err ~ dt^3), within the growth limit of 2
  control.accept(0.01, 1e-3 / 8.);
  EXPECT_NEAR(control.next_step(1.), 0.018, 1e-15);
  // far below the tolerance: doubled, then held to the maximum step
  control.accept(0.018, 1e-9);
  EXPECT_NEAR(control.next_step(1.), 0.036, 1e-15);
  control.accept(0.036, 1e-9);
  EXPECT_NEAR(control.next_step(1.), 0.05, 1e-15);
  EXPECT_NEAR(control.time(), 0.074, 1e-15);
  // above the tolerance: rejected, the clock stays, the retry smaller
  // (8 times the tolerance: 0.9 / 2 of the step)
  EXPECT_FALSE(control.accurate(0.05, 8e-3));
  EXPECT_NEAR(control.next_step(1.), 0.0225, 1e-15);
  EXPECT_NEAR(control.time(), 0.074, 1e-15);
  // a huge error: at most a factor 5 smaller
  EXPECT_FALSE(control.accurate(0.0225, 1.));
  EXPECT_NEAR(control.next_step(1.), 0.0045, 1e-15);
  EXPECT_TRUE(control.accurate(0.0045, 1e-3));
}

TEST(TimeControl, RejectionsEndWhenTheErrorDoesNotFall)
{
  // an error that stays above the tolerance whatever the step (a jump):
  // taken after Maximum step halvings (6) rejections in a row
  const auto             p = adaptive_parameters(1e-3, 0.);
  simulator::TimeControl control(p);
  unsigned int           rejections = 0;
  while (!control.accurate(control.next_step(1.), 1e-2))
    ++rejections;
  EXPECT_EQ(rejections, 6u);
}

TEST(TimeControl, FixedStepsWithoutTolerance)
{
  const auto             p = adaptive_parameters(0., 0.);
  simulator::TimeControl control(p);
  EXPECT_FALSE(control.adaptive());
  EXPECT_TRUE(control.accurate(0.01, 1.));
  control.accept(0.01, 1e-9);
  EXPECT_DOUBLE_EQ(control.next_step(1.), 0.01);
}

TEST(TimeControl, ProportionalIntegralStepFromTheLastTwoErrors)
{
  // Gustafsson (1991), Hairer & Wanner II (IV.2): with k = 3 (BDF2's local
  // error ~ dt^3), dt_new = dt 0.9 (tol/err_n)^(0.7/k) (err_(n-1)/tol)^(0.4/k)
  const double           tol = 1e-3;
  const auto             p   = adaptive_parameters(tol, 0.);
  simulator::TimeControl control(p);
  control.accept(0.01);
  // one error only: dt 0.9 (tol/err)^(1/3)
  control.accept(0.01, 5e-4);
  const double dt2 = 0.01 * 0.9 * std::cbrt(2.);
  EXPECT_NEAR(control.next_step(1.), dt2, 1e-15);
  control.accept(dt2, 8e-4);
  EXPECT_NEAR(control.next_step(1.),
              dt2 * 0.9 * std::pow(1e-3 / 8e-4, 0.7 / 3.)
                * std::pow(5e-4 / 1e-3, 0.4 / 3.),
              1e-15);
}

TEST(TimeControl, NoGrowthRightAfterARejection)
{
  const auto             p = adaptive_parameters(1e-3, 0.);
  simulator::TimeControl control(p);
  control.accept(0.01);
  control.accept(0.01, 5e-4);
  const double dt = control.next_step(1.);
  // rejected at 8 tol: retried at dt 0.9 / 2
  EXPECT_FALSE(control.accurate(dt, 8e-3));
  const double retry = control.next_step(1.);
  EXPECT_NEAR(retry, 0.45 * dt, 1e-15);
  // the retry is far inside the tolerance, but its successor is no larger
  control.accept(retry, 1e-9);
  EXPECT_NEAR(control.next_step(1.), retry, 1e-15);
}

TEST(TimeControl, IntegralControlFromTheLastErrorOnly)
{
  const auto             p = adaptive_parameters(1e-3, 0., "I");
  simulator::TimeControl control(p);
  control.accept(0.01);
  control.accept(0.01, 5e-4);
  const double dt2 = 0.01 * 0.9 * std::cbrt(2.);
  control.accept(dt2, 8e-4);
  EXPECT_NEAR(control.next_step(1.), dt2 * 0.9 * std::cbrt(1e-3 / 8e-4), 1e-15);
}
