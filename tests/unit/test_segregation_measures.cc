// The segregation measures S(t), alpha(t) and the exponential fits
// (PHYSICS.md "Segregation measures").
#include <grainflow/core/slab_window.h>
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

TEST(SegregationMeasures, DelayedFitRecoversSeed003Table3)
{
  // seed 003 table 3, the 50/50 mixture: S_f = 0.40, S_o = 0.32, t_d =
  // 1.05 s, tau_c = 5.00 s, S* = S_f - S_o before t_d; sampled at the mid
  // times of 0.5 s windows to 30 s, as the DEM drum's windows are. The early
  // mean over 0.5-1 s (the window at 0.75 s) is S_f - S_o.
  const double S_f = 0.40, S_o = 0.32, t_d = 1.05, tau = 5.;
  std::vector<std::pair<double, double>> series;
  for (unsigned int k = 0; k < 60; ++k)
  {
    const double t = 0.25 + 0.5 * k;
    series.emplace_back(t,
                        t > t_d ? S_f - S_o * std::exp(-(t - t_d) / tau)
                                : S_f - S_o);
  }
  const auto fit = fit_delayed_exponential(series,
                                           early_mean_start,
                                           early_mean_end,
                                           0.5,
                                           3e3);
  EXPECT_NEAR(fit.early_value, S_f - S_o, 1e-12);
  EXPECT_NEAR(fit.final_value, S_f, 1e-6);
  EXPECT_NEAR(fit.amplitude, S_o, 1e-6);
  EXPECT_NEAR(fit.delay, t_d, 1e-4);
  EXPECT_NEAR(fit.time_scale, tau, 1e-4);
  EXPECT_LT(fit.residual, 1e-7);
}

TEST(SegregationMeasures, BinnedIndexSkipsEmptyBins)
{
  // three bins hold solids (phi 0.2, 0.5, 0.8 about the global 0.5), one
  // is empty (above the surface): S = sqrt((0.09 + 0 + 0.09) / 2)
  EXPECT_NEAR(binned_segregation_index({0.2, 1.0, 0., 1.6},
                                       {1., 2., 0., 2.},
                                       0.5),
              std::sqrt(0.09),
              1e-15);
}

TEST(SegregationMeasures, DrumLayerWindowIsTheCentralSeventhOfTheChord)
{
  // a drum of radius 36 mm whose surface line, inclined at 30 deg, lies 6
  // mm above the axis: the chord is 2 sqrt(36^2 - 6^2) mm long, the strip
  // 1/7 of it wide about the chord's middle (6 mm along the normal n =
  // (-sin 30, cos 30)), from the surface down to the wall, 42 mm deep
  const double R = 0.036, h = 0.006, a = 30. * 3.14159265358979323846 / 180.;
  const auto   window = grainflow::drum_layer_window(R, h, a);
  const dealii::Tensor<1, 2> n({-std::sin(a), std::cos(a)}),
    t({std::cos(a), std::sin(a)});
  const double half_width = std::sqrt(R * R - h * h) / 7.;
  const auto   at         = [&](const double depth, const double along)
  {
    return dealii::Point<2>((h - depth) * n + along * t);
  };
  const unsigned int bins = 21; // 2 mm each
  EXPECT_EQ(window.slab(at(0.001, 0.), bins), bins - 1);
  EXPECT_EQ(window.slab(at(0.041, 0.), bins), 0u);
  EXPECT_EQ(window.slab(at(0.011, 0.99 * half_width), bins), bins - 6);
  EXPECT_EQ(window.slab(at(0.011, -1.01 * half_width), bins), bins);
  EXPECT_EQ(window.slab(at(-0.001, 0.), bins), bins); // above the surface
  EXPECT_EQ(window.slab(at(0.043, 0.), bins), bins);  // beyond the wall
}
