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
  const double        c_D = 6.3, d = 1.26e-5;
  Samples             late, msd;
  std::vector<double> X, G, F;
  for (unsigned int i = 0; i < 40; ++i)
  {
    const double g = 20. * std::sin(0.3 * i), x = 1e-4 * std::cos(0.7 * i);
    late.add(g, d * g);
    X.push_back(x);
    G.push_back(0.1 * g);
    F.push_back((x - d * 0.1 * g) / c_D);
    msd.add(1e-3 * i, 2. * 2e-6 * 1e-3 * i + 1e-9);
  }
  const ClosureFit flux = fit_segregation_flux(late, X, G, F);
  EXPECT_NEAR(value(flux, "c_D"), c_D, 1e-8 * c_D);
  EXPECT_NEAR(value(flux, "d"), d, 1e-8 * d);
  EXPECT_NEAR(value(fit_diffusivity(msd), "D"), 2e-6, 1e-14);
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
    early.push_back({xk, xb, g, (xk - d * g) / c_D + xb / c_B});
  }
  const ClosureFit flux = fit_species_balance_flux(late, early);
  EXPECT_NEAR(value(flux, "c_D"), c_D, 1e-8 * c_D);
  EXPECT_NEAR(value(flux, "d"), d, 1e-8 * d);
  EXPECT_NEAR(value(flux, "c_B"), c_B, 1e-8 * c_B);
}
