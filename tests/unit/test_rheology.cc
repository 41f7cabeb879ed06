// Unit tests of the rheology: plain functions, no mesh.
#include <grainflow/rheology/friction_law.h>
#include <grainflow/rheology/viscosity.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace grainflow::rheology;

namespace
{
  // glass beads, PHYSICS.md R5
  const double mu_s = 0.3819, mu_2 = 0.6435, I_0 = 0.279;

  double
  central_difference(const std::function<double(double)> &f,
                     const double                         x,
                     const double                         h)
  {
    return (f(x + h) - f(x - h)) / (2. * h);
  }
} // namespace

TEST(JopLaw, ValuesAndLimits)
{
  const JopFrictionLaw law(mu_s, mu_2, I_0);
  EXPECT_DOUBLE_EQ(law.friction(0.), mu_s);
  EXPECT_NEAR(law.friction(I_0), 0.5 * (mu_s + mu_2), 1e-15);
  EXPECT_NEAR(law.friction(1e12), mu_2, 1e-12);
  // F1: tan 25 deg gives I_theta = I_0 (tan - mu_s)/(mu_2 - tan) = 0.1330
  const double t = std::tan(25. * M_PI / 180.);
  EXPECT_NEAR(inertial_number_for_friction(law, t),
              I_0 * (t - mu_s) / (mu_2 - t),
              1e-12);
  // VALIDATION.md quotes I_theta = 0.1330 to four digits (0.13290...)
  EXPECT_NEAR(inertial_number_for_friction(law, t), 0.1330, 1e-4);
  EXPECT_THROW(inertial_number_for_friction(law, 0.7), std::domain_error);
}

TEST(JopLaw, DerivativeMatchesFiniteDifference)
{
  const JopFrictionLaw law(mu_s, mu_2, I_0);
  for (const double I : {1e-4, 1e-2, 0.1, 0.5, 2., 10.})
  {
    const double fd = central_difference(
      [&](double x)
      {
        return law.friction(x);
      },
      I,
      1e-4 * I);
    EXPECT_NEAR(law.friction_derivative(I), fd, 1e-6 * std::abs(fd) + 1e-12)
      << "I = " << I;
  }
}

TEST(WellPosedness, GlassBeadWindow)
{
  // Barker et al. (2015): well posed for 0.0194 < I < 0.852 (PHYSICS.md R7)
  const JopFrictionLaw law(mu_s, mu_2, I_0);
  const auto           window = well_posed_window(law);
  EXPECT_NEAR(window.first, 0.0194, 5e-5);
  EXPECT_NEAR(window.second, 0.852, 5e-4);
  EXPECT_LT(well_posedness_criterion(law, 0.1), 0.);
  EXPECT_GT(well_posedness_criterion(law, 1e-3), 0.);
  EXPECT_GT(well_posedness_criterion(law, 2.), 0.);
}

TEST(PartiallyRegularisedLaw, ContinuousAtTransitionAndWellPosedBelow)
{
  const PartiallyRegularisedFrictionLaw law(mu_s, mu_2, I_0, 0.);
  const double                          I_1 = law.transition_inertial_number();
  EXPECT_NEAR(I_1, 0.0194, 5e-5);
  const double eps = 1e-9 * I_1;
  EXPECT_NEAR(law.friction(I_1 - eps), law.friction(I_1 + eps), 1e-8);
  EXPECT_NEAR(law.friction_derivative(I_1 - eps),
              law.friction_derivative(I_1 + eps),
              1e-6 * law.friction_derivative(I_1));
  // above I_1 it is (R5)
  const JopFrictionLaw jop(mu_s, mu_2, I_0);
  EXPECT_NEAR(law.friction(0.3), jop.friction(0.3), 1e-14);
  // below I_1 the branch sqrt(alpha/ln(A/I)) is not ill posed (C <= 0 up to
  // round-off: nu = 1/(2 ln(A/I)) makes it marginal) and tends to 0 with I
  for (const double I : {1e-8, 1e-5, 1e-3, 0.5 * I_1})
    EXPECT_LE(well_posedness_criterion(law, I), 1e-10) << "I = " << I;
  EXPECT_LT(law.friction(1e-12), law.friction(1e-6));
  EXPECT_LT(law.friction(1e-6), law.friction(0.5 * I_1));
  EXPECT_LT(law.friction(1e-100), 0.1);
  for (const double I : {1e-6, 1e-3, 0.01})
  {
    const double fd = central_difference(
      [&](double x)
      {
        return law.friction(x);
      },
      I,
      1e-4 * I);
    EXPECT_NEAR(law.friction_derivative(I), fd, 1e-6 * std::abs(fd));
  }
}

TEST(Viscosity, DefinitionAndRegularisation)
{
  auto law = std::make_shared<JopFrictionLaw>(mu_s, mu_2, I_0);
  const MixtureViscosity eta(law, {1e-3, 1e-2, 1e8});
  const double           d = 2e-3, rho = 2500.;
  // (R1)-(R2) at a generic point
  const double gdot = 30., p = 500.;
  const auto   e   = eta.evaluate(gdot, p, d, rho);
  const double g_r = std::sqrt(gdot * gdot + 1e-6);
  const double I   = g_r * d / std::sqrt(p / rho);
  EXPECT_NEAR(e.inertial_number, I, 1e-14);
  EXPECT_NEAR(e.viscosity, law->friction(I) * p / g_r, 1e-12);
  // shear-rate floor: finite at rest, eta = mu_s... p / gdot_min
  const auto at_rest = eta.evaluate(0., p, d, rho);
  EXPECT_NEAR(at_rest.regularised_shear_rate, 1e-3, 1e-15);
  EXPECT_TRUE(std::isfinite(at_rest.viscosity));
  // pressure floor: p below p_min behaves like p_min, and d eta/dp = 0
  const auto floored = eta.evaluate(gdot, -5., d, rho);
  EXPECT_NEAR(floored.viscosity,
              eta.evaluate(gdot, 1e-2, d, rho).viscosity,
              1e-15);
  EXPECT_EQ(floored.viscosity_pressure_derivative, 0.);
  // viscosity cap
  const MixtureViscosity capped(law, {1e-3, 1e-2, 10.});
  const auto             c = capped.evaluate(1e-2, p, d, rho);
  EXPECT_EQ(c.viscosity, 10.);
  EXPECT_EQ(c.viscosity_shear_rate_derivative_over_shear_rate, 0.);
}

TEST(Viscosity, DerivativesMatchFiniteDifferences)
{
  // the Newton Jacobian uses d eta/d gdot and d eta/dp
  for (const bool regularised : {false, true})
  {
    std::shared_ptr<const FrictionLaw> law;
    if (regularised)
      law = std::make_shared<PartiallyRegularisedFrictionLaw>(mu_s,
                                                              mu_2,
                                                              I_0,
                                                              0.05);
    else
      law = std::make_shared<JopFrictionLaw>(mu_s, mu_2, I_0);
    const MixtureViscosity eta(law, {0.5, 1e-3, 1e12});
    const double           d = 2e-3, rho = 2500.;
    for (const double gdot : {0.1, 3., 40.})
      for (const double p : {5., 500.})
      {
        const auto e = eta.evaluate(gdot, p, d, rho);
        // d eta/d gdot = (d eta/d gdot_reg / gdot_reg) * gdot
        const double fd_gdot = central_difference(
          [&](double x)
          {
            return eta.evaluate(x, p, d, rho).viscosity;
          },
          gdot,
          1e-6 * gdot);
        EXPECT_NEAR(e.viscosity_shear_rate_derivative_over_shear_rate * gdot,
                    fd_gdot,
                    1e-6 * std::abs(fd_gdot) + 1e-12)
          << law->name() << " gdot = " << gdot << " p = " << p;
        const double fd_p = central_difference(
          [&](double x)
          {
            return eta.evaluate(gdot, x, d, rho).viscosity;
          },
          p,
          1e-6 * p);
        EXPECT_NEAR(e.viscosity_pressure_derivative,
                    fd_p,
                    1e-6 * std::abs(fd_p) + 1e-12)
          << law->name() << " gdot = " << gdot << " p = " << p;
      }
  }
}
