// The segregation measures S(t), alpha(t) and the exponential fits
// (PHYSICS.md "Segregation measures").
#include <grainflow/transport/segregation_measures.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace grainflow::transport;

TEST(SegregationMeasures, IndexOfKnownBins)
{
  EXPECT_DOUBLE_EQ(segregation_index({0.5, 0.5, 0.5, 0.5}, 0.5), 0.);
  // fully segregated 50/50 in 4 bins: deviations +-1/2, S = sqrt(1/3)
  EXPECT_NEAR(segregation_index({0., 0., 1., 1.}, 0.5),
              std::sqrt(1. / 3.),
              1e-15);
  // a window that holds only large grains of a 50/50 mixture: the
  // deviations are from the global 1/2, not from the window's mean 1
  EXPECT_NEAR(segregation_index({1., 1., 1.}, 0.5), std::sqrt(3. / 8.), 1e-15);
}

TEST(SegregationMeasures, DegreeOfSegregation)
{
  // large grains start 10 mm below the small ones and end 10 mm above
  EXPECT_NEAR(degree_of_segregation(0.03, 0.02, 0.02, 0.03, 0.04), 1., 1e-14);
  EXPECT_NEAR(degree_of_segregation(0.02, 0.03, 0.02, 0.03, 0.04), 0., 1e-14);
  EXPECT_TRUE(
    std::isnan(degree_of_segregation(0.02, 0.02, 0.025, 0.025, 0.04)));
  // a channel symmetric about y = 0: both centres at 0 up to round-off
  EXPECT_TRUE(std::isnan(degree_of_segregation(0., 0., 1e-18, -1e-18, 0.05)));
}

TEST(SegregationMeasures, FitRecoversKnownParameters)
{
  std::vector<double>              t, s, a;
  std::mt19937                     random(1);
  std::normal_distribution<double> noise(0., 1e-3);
  for (unsigned int k = 0; k <= 200; ++k)
  {
    t.push_back(0.1 * k);
    s.push_back(0.4 - 0.35 * std::exp(-t.back() / 5.) + noise(random));
    a.push_back(0.8 * (1. - std::exp(-t.back() / 2.5)));
  }
  const auto fit_s = fit_saturating_exponential(t, s, false, 0.01, 1e3);
  EXPECT_NEAR(fit_s.final_value, 0.4, 2e-3);
  EXPECT_NEAR(fit_s.amplitude, 0.35, 2e-3);
  EXPECT_NEAR(fit_s.time_scale, 5., 0.05);
  const auto fit_a = fit_saturating_exponential(t, a, true, 0.01, 1e3);
  EXPECT_NEAR(fit_a.final_value, 0.8, 1e-8);
  EXPECT_NEAR(fit_a.time_scale, 2.5, 1e-6);
  EXPECT_LT(fit_a.residual, 1e-9);
}
