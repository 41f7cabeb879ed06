// Calibration fits on synthetic data (VALIDATION.md C1): each closure fit
// of `grainflow calibrate` recovers the parameters the data were made with
// (within 1 %), and with noise its reported uncertainty covers the error.
#include <grainflow/calibration/closure_fits.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

using namespace grainflow::calibration;

namespace
{
  double
  value(const ClosureFit &fit, const std::string &name)
  {
    for (const auto &c : fit.constants)
      if (c.name == name)
      {
        std::cout << "C1: " << fit.what << ": " << name << " = " << c.value
                  << " +- " << c.uncertainty << " on " << c.variable << " in ["
                  << c.lower << ", " << c.upper << "], " << c.n_data
                  << " data, rms residual " << c.rms_residual << std::endl;
        return c.value;
      }
    ADD_FAILURE() << "no constant " << name << " in " << fit.what;
    return 0.;
  }

  const FittedConstant &
  find(const ClosureFit &fit, const std::string &name)
  {
    for (const auto &c : fit.constants)
      if (c.name == name)
        return c;
    throw std::runtime_error("no " + name);
  }

  // the glass-bead defaults of PHYSICS.md (R5)
  const double mu_s = 0.3819, mu_2 = 0.6435, I_0 = 0.279;

  double
  jop(const double I)
  {
    return mu_s + (mu_2 - mu_s) / (1. + I_0 / I);
  }

  std::vector<double>
  logspace(const double a, const double b, const unsigned int n)
  {
    std::vector<double> x;
    for (unsigned int i = 0; i < n; ++i)
      x.push_back(a * std::pow(b / a, i / (n - 1.)));
    return x;
  }
} // namespace



TEST(C1, FrictionLawFromExactData)
{
  Samples data;
  for (const double I : logspace(0.01, 1., 30))
    data.add(I, jop(I));
  const ClosureFit fit = fit_friction_law(data);
  EXPECT_NEAR(value(fit, "mu_s"), mu_s, 1e-6 * mu_s);
  EXPECT_NEAR(value(fit, "mu_2"), mu_2, 1e-6 * mu_2);
  EXPECT_NEAR(value(fit, "I_0"), I_0, 1e-6 * I_0);
}



TEST(C1, FrictionLawFromNoisyDataWithinItsUncertainty)
{
  // 0.5 % noise on mu over the I range of a set of chute angles
  std::mt19937                     random(5);
  std::normal_distribution<double> noise(0., 0.005);
  Samples                          data;
  for (const double I : logspace(0.02, 0.8, 60))
    data.add(I, jop(I) * (1. + noise(random)));
  const ClosureFit fit = fit_friction_law(data);
  for (const auto &[name, exact] :
       std::vector<std::pair<std::string, double>>{{"mu_s", mu_s},
                                                   {"mu_2", mu_2},
                                                   {"I_0", I_0}})
  {
    const double          fitted = value(fit, name);
    const FittedConstant &c      = find(fit, name);
    EXPECT_GT(c.uncertainty, 0.);
    EXPECT_LT(std::abs(fitted - exact), 4. * c.uncertainty) << name;
  }
  // mu_s and mu_2 within 1 %; I_0, the least constrained, within 5 %
  EXPECT_NEAR(value(fit, "mu_s"), mu_s, 0.01 * mu_s);
  EXPECT_NEAR(value(fit, "mu_2"), mu_2, 0.01 * mu_2);
  EXPECT_NEAR(value(fit, "I_0"), I_0, 0.05 * I_0);
}



TEST(C1, FrictionLawNeedsARangeOfInertialNumbers)
{
  // one chute angle: mu = tan theta at every depth, whatever I is; the fit
  // must say it cannot determine mu(I), not return numbers
  Samples data;
  for (const double I : logspace(0.1, 0.3, 20))
    data.add(I, std::tan(24. * M_PI / 180.));
  EXPECT_THROW(fit_friction_law(data), std::runtime_error);
}



TEST(C1, DilatancyPartitionsAndKineticStress)
{
  Samples f, psi, fluctuation, geometric;
  for (const double I : logspace(0.01, 0.5, 20))
  {
    f.add(I, 0.6 - (0.6 - 0.45) * I);
    fluctuation.add(I, 1.3 * std::pow(I, 1.8));
    geometric.add(I * 1e-2, 0.5 * 0.9 * 0.9 * I * 1e-2);
  }
  for (unsigned int i = 1; i < 20; ++i)
  {
    const double phi = i / 20.;
    psi.add(phi, phi - 0.39 * phi * (1. - phi));
  }
  const ClosureFit dilatancy = fit_dilatancy(f);
  EXPECT_NEAR(value(dilatancy, "f_max"), 0.6, 1e-10);
  EXPECT_NEAR(value(dilatancy, "f_min"), 0.45, 1e-10);
  EXPECT_NEAR(value(fit_partition(psi, "b_k"), "b_k"), -0.39, 1e-10);
  const ClosureFit local = fit_local_kinetic_stress(fluctuation);
  EXPECT_NEAR(value(local, "a_k"), 1.3, 1e-9);
  EXPECT_NEAR(value(local, "n_k"), 1.8, 1e-9);
  EXPECT_NEAR(value(fit_geometric_kinetic_stress(geometric), "xi_v"),
              0.9,
              1e-9);
}



TEST(C1, SegregationFluxAndDiffusivity)
{
  // S3 with seed 003 Table 4: c_D = 6.3 1/s, d = 1.26e-5 m^2/s^2; the
  // late windows balance (X = d G), the early ones carry F = (X - d G)/c_D
  const double c_D = 6.3, d = 1.26e-5;
  Samples      late, msd;
  EarlyFluxes  early;
  for (unsigned int i = 0; i < 40; ++i)
  {
    const double g = 20. * std::sin(0.3 * i), x = 1e-4 * std::cos(0.7 * i);
    late.add(g, d * g);
    early.X.push_back(x);
    early.G.push_back(0.1 * g);
    early.flux.push_back((x - d * 0.1 * g) / c_D);
    // four windows of ten slabs
    early.window.push_back(i / 10);
    early.place.push_back(i % 10);
    msd.add(1e-3 * i, 2. * 2e-6 * 1e-3 * i + 1e-9);
  }
  // exact data: every estimator gives c_D
  for (const auto estimator : {ProportionalEstimator::y_on_x,
                               ProportionalEstimator::x_on_y,
                               ProportionalEstimator::deming})
    EXPECT_NEAR(value(fit_segregation_flux(late, early, estimator), "c_D"),
                c_D,
                1e-8 * c_D);
  const ClosureFit flux
    = fit_segregation_flux(late, early, ProportionalEstimator::y_on_x);
  EXPECT_NEAR(value(flux, "d"), d, 1e-8 * d);
  EXPECT_NEAR(value(fit_diffusivity(msd), "D"), 2e-6, 1e-14);
  // D = C gdot d^2 with C = 0.05 at three shear rates of 2.5 mm grains
  Samples diffusivities;
  for (const double shear_rate : {10., 20., 30.})
    diffusivities.add(shear_rate * 6.25e-6, 0.05 * shear_rate * 6.25e-6);
  EXPECT_NEAR(value(fit_shear_rate_diffusion(diffusivities), "C_gdot"),
              0.05,
              1e-12);
}



TEST(C1, SpeciesBalanceFluxWithADensityDrag)
{
  // the species balance with unequal densities: c_D = 96 1/s, d = 9e-4
  // m^2/s^2, c_B = 1400 1/s; the late windows balance (X_k + (c_D/c_B) X_b
  // = d G), the early ones carry F = (X_k - d G)/c_D + X_b/c_B
  const double                     c_D = 96., d = 9e-4, c_B = 1400.;
  std::vector<SpeciesBalanceDatum> late, early;
  for (unsigned int i = 0; i < 40; ++i)
  {
    const double xb = -1e-2 * (1.5 + std::sin(0.3 * i));
    const double xk = 2e-2 * std::cos(0.7 * i);
    // late: G that balances the drives
    late.push_back({xk, xb, (xk + c_D / c_B * xb) / d, 0.});
    const double g = 3. * std::sin(1.1 * i);
    early.push_back({xk, xb, g, (xk - d * g) / c_D + xb / c_B, i / 10, i % 10});
  }
  const ClosureFit flux
    = fit_species_balance_flux(late, early, ProportionalEstimator::deming);
  EXPECT_NEAR(value(flux, "c_D"), c_D, 1e-8 * c_D);
  EXPECT_NEAR(value(flux, "d"), d, 1e-8 * d);
  EXPECT_NEAR(value(flux, "c_B"), c_B, 1e-8 * c_B);
}



TEST(C1, FlowingLayerFluxKeepsTheLateFluxes)
{
  // seed 003 (2.11) with a buoyancy drag: c_D F = X_k + (c_D/c_B) X_b - d G
  // in every window. c_D = 7.5 1/s from the equal-density early data (X_b
  // = 0, G = 0: the mixed start), c_B = 2900 1/s from the unequal-density
  // early data, d = 2.9e-5 m^2/s^2 from late windows whose flux is not
  // zero (a drum's window, fed along the layer)
  const double                     c_D = 7.5, d = 2.9e-5, c_B = 2900.;
  std::vector<SpeciesBalanceDatum> late, early;
  for (unsigned int i = 0; i < 30; ++i)
  {
    const double xk = 1e-2 * (1. + 0.5 * std::sin(0.7 * i));
    const double xb = i < 15 ? 0. : -0.5 * (1.5 + std::sin(0.3 * i));
    early.push_back({xk, xb, 0., (xk + c_D / c_B * xb) / c_D, i / 5, i % 5});
    const double g = 40. * std::cos(1.1 * i);
    late.push_back(
      {xk, xb, g, (xk + c_D / c_B * xb - d * g) / c_D, 6 + i / 5, i % 5});
  }
  for (const auto estimator : {ProportionalEstimator::y_on_x,
                               ProportionalEstimator::x_on_y,
                               ProportionalEstimator::deming})
  {
    const ClosureFit flux = fit_flowing_layer_flux(late, early, estimator);
    EXPECT_NEAR(value(flux, "c_D"), c_D, 1e-8 * c_D);
    EXPECT_NEAR(value(flux, "c_B"), c_B, 1e-8 * c_B);
    EXPECT_NEAR(value(flux, "d"), d, 1e-8 * d);
  }
  // c_D given: only c_B and d are fitted, from the unequal-density data
  std::vector<SpeciesBalanceDatum> dense(early.begin() + 15, early.end());
  const ClosureFit                 given
    = fit_flowing_layer_flux(late, dense, ProportionalEstimator::deming, c_D);
  EXPECT_NEAR(value(given, "c_B"), c_B, 1e-8 * c_B);
  EXPECT_NEAR(value(given, "d"), d, 1e-8 * d);
  EXPECT_THROW(fit_flowing_layer_flux(late,
                                      dense,
                                      ProportionalEstimator::deming),
               std::runtime_error);
}



TEST(C1, DragEstimatorsWithNoiseOnBothSides)
{
  // drive = c flux with noise on both sides, as the early windows have it:
  // 20 places (slabs) of true flux xi_p, each measured in 80 windows with
  // noise s_x on the flux and s_y on the drive. In expectation S_xy = c
  // sum xi^2, S_xx = sum xi^2 + N s_x^2, S_yy = c^2 sum xi^2 + N s_y^2, so
  // least squares of the drive on the flux (seed 003 6.1) gives c sum xi^2
  // / (sum xi^2 + N s_x^2), of the flux on the drive (c^2 sum xi^2 + N
  // s_y^2) / (c sum xi^2), and Deming with s_y^2/s_x^2 gives c.
  const double                     c = 300., s_x = 2e-4, s_y = 0.03;
  const unsigned                   places = 20, windows = 80;
  std::mt19937                     rng(7);
  std::normal_distribution<double> unit(0., 1.);
  ProportionalData                 data;
  double                           xi2 = 0.;
  for (unsigned int w = 0; w < windows; ++w)
    for (unsigned int p = 0; p < places; ++p)
    {
      const double xi = 3e-4 * std::sin(0.9 * p + 0.4);
      xi2 += xi * xi;
      // drawn in a fixed order (argument evaluation order is not)
      const double e_x = unit(rng), e_y = unit(rng);
      data.add(xi + s_x * e_x, c * xi + s_y * e_y, w, p);
    }
  const double          N           = places * windows;
  const double          expected[3] = {c * xi2 / (xi2 + N * s_x * s_x),
                                       (c * c * xi2 + N * s_y * s_y) / (c * xi2),
                                       c};
  const ProportionalFit fit         = fit_proportional(data, "test");
  std::cout << "C1 drag estimators: y on x " << fit.values[0] << " +- "
            << fit.standard_errors[0] << " (expected " << expected[0]
            << "), x on y " << fit.values[1] << " +- " << fit.standard_errors[1]
            << " (expected " << expected[1] << "), Deming " << fit.values[2]
            << " +- " << fit.standard_errors[2] << " (c = " << c
            << "); noise ratio " << fit.noise_ratio << " against "
            << s_y * s_y / (s_x * s_x) << std::endl;
  for (unsigned int e = 0; e < 3; ++e)
    EXPECT_NEAR(fit.values[e], expected[e], 4. * fit.standard_errors[e]);
  // the noise ratio is measured from the scatter over the windows:
  // within 4 standard errors of a variance ratio from N - places degrees of
  // freedom each (relative error sqrt(2 / dof) per variance)
  const double ratio = s_y * s_y / (s_x * s_x);
  EXPECT_NEAR(fit.noise_ratio,
              ratio,
              4. * ratio * std::sqrt(4. / (N - places)));
  // the biases are large here, so the test tells the estimators apart
  EXPECT_GT(std::abs(expected[0] - c), 5. * fit.standard_errors[0]);
  EXPECT_GT(std::abs(expected[1] - c), 5. * fit.standard_errors[1]);
}
