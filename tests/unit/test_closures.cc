// The segregation velocity scales V of the closures S1-S5 (PHYSICS.md
// section 2) at one point, against the formulas evaluated by hand.
#include <deal.II/base/parameter_handler.h>

#include <grainflow/core/input_error.h>
#include <grainflow/transport/segregation_closure.h>

#include "common/transport_case.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace grainflow;

namespace
{
  const dealii::Tensor<1, 2> chute_gravity({9.81 * std::sin(0.4),
                                            -9.81 * std::cos(0.4)});

  /// the closures of a parameter text, and a point in a chute
  struct ClosureCase : grainflow::testing::SegregationSetup
  {
    ClosureCase(const std::string          &text,
                const dealii::Tensor<1, 2> &gravity = chute_gravity)
        : SegregationSetup(text, gravity)
    {
    }

    /// a point in a chute: p = 500 Pa, grad p = -rho_b g_n (y up), gdot = 10
    transport::SegregationPoint<2>
    point(const double phi) const
    {
      transport::SegregationPoint<2> p;
      p.concentration    = phi;
      const auto &s      = mixture->species;
      p.diameter         = phi * s[0].diameter + (1. - phi) * s[1].diameter;
      p.particle_density = phi * s[0].density + (1. - phi) * s[1].density;
      p.bulk_density     = mixture->solids_fraction * p.particle_density;
      p.flow.shear_rate  = 10.;
      p.flow.pressure    = 500.;
      p.flow.pressure_gradient
        = dealii::Tensor<1, 2>({0., -p.bulk_density * 9.81 * std::cos(0.4)});
      p.kinetic_stress_gradient = dealii::Tensor<1, 2>({0., 30.});
      return p;
    }
  };

  const std::string size_mixture = "subsection Mixture\n"
                                   " set Particle diameters = 3e-3, 2e-3\n"
                                   " set Particle densities = 2500, 2500\n"
                                   " set Initial concentrations = 0.5, 0.5\n"
                                   "end\n";
} // namespace



TEST(Closures, GravityPartitionPointsUpTheLayer)
{
  ClosureCase c(size_mixture
                + "subsection Segregation\n"
                  " set Closure = gravity partition\n"
                  " subsection Gravity partition\n"
                  "  set Shear-rate scaling = 0.2\n end\n"
                  "end\n");
  const auto  point = c.point(0.5);
  const auto  V     = c.model.closure->velocity_scale(point);
  // q = S_r gdot d_mix along -grad p (normal to the slope, not along g)
  EXPECT_NEAR(V[0], 0., 1e-15);
  EXPECT_NEAR(V[1], 0.2 * 10. * 2.5e-3, 1e-15);
}



TEST(Closures, KineticStressPartitionBothTerms)
{
  // b_c = b_k: the sigma_k term vanishes and the gravity term is left,
  // V = -(b_c/c_D) g_n with g_n the component of g into the layer
  ClosureCase c(size_mixture
                + "subsection Segregation\n"
                  " set Closure = kinetic stress partition\n"
                  " subsection Kinetic stress partition\n"
                  "  set b_c = 0.2\n  set b_k = 0.2\n end\n"
                  " subsection Kinetic stress\n"
                  "  set Model = geometric\n end\n"
                  "end\n");
  const auto  V = c.model.closure->velocity_scale(c.point(0.5));
  EXPECT_NEAR(V[0], 0., 1e-14);
  EXPECT_NEAR(V[1], 0.2 / 6.3 * 9.81 * std::cos(0.4), 1e-12);
  EXPECT_NEAR(c.model.diffusivity(c.point(0.5)), 1.26e-5 / 6.3, 1e-18);

  // b_c = 0, b_k = -0.39: V = 0.39/(rho_b c_D) grad sigma_k
  ClosureCase k(size_mixture
                + "subsection Segregation\n"
                  " set Closure = kinetic stress partition\n"
                  " subsection Kinetic stress\n"
                  "  set Model = geometric\n end\n"
                  "end\n");
  const auto  point = k.point(0.5);
  EXPECT_NEAR(k.model.closure->velocity_scale(point)[1],
              0.39 / (point.bulk_density * 6.3) * 30.,
              1e-14);
}



TEST(Closures, BuoyancyDragByHand)
{
  // S5, species 0 heavy: V = (m_0 - m_1) g_n / (c pi eta d), D = T_E/(...),
  // eta = mu(I) p / gdot (R1) worked out here from (R2), (R5) with the
  // glass-bead defaults and the shear-rate floor sqrt(gdot^2 + gdot_min^2)
  ClosureCase  heavy("subsection Mixture\n"
                     " set Particle diameters = 2e-3, 2e-3\n"
                     " set Particle densities = 7800, 2500\n"
                     " set Initial concentrations = 0.5, 0.5\n"
                     "end\n"
                     "subsection Segregation\n"
                     " set Closure = buoyancy drag\n"
                     "end\n");
  const auto   point = heavy.point(0.5);
  const double gdot  = std::sqrt(10. * 10. + 1e-3 * 1e-3);
  const double I     = gdot * 2e-3 / std::sqrt(500. / 5150.);
  const double mu_s  = std::tan(20.9 * M_PI / 180.);
  const double mu_2  = std::tan(32.76 * M_PI / 180.);
  const double mu    = mu_s + (mu_2 - mu_s) / (1. + 0.279 / I);
  const double eta   = mu * 500. / gdot;
  const double drag  = 3. * M_PI * eta * 2e-3;
  const double dm    = M_PI / 6. * 8e-9 * (7800. - 2500.);
  const auto   V     = heavy.model.closure->velocity_scale(point);
  EXPECT_NEAR(V[0], 0., 1e-15);
  EXPECT_NEAR(V[1] / (-dm * 9.81 * std::cos(0.4) / drag), 1., 1e-4);
  EXPECT_NEAR(heavy.model.diffusivity(point) / (1e-9 / drag), 1., 1e-4);
}



namespace
{
  /// seed 001's steel/glass, species 0 the light glass
  const std::string steel_glass = "subsection Mixture\n"
                                  " set Particle diameters = 2e-3, 2e-3\n"
                                  " set Particle densities = 2520, 7800\n"
                                  " set Initial concentrations = 0.5, 0.5\n"
                                  "end\n";

  /// gravity along the flow (x) of seed 001's vertical chute
  const dealii::Tensor<1, 2> vertical_gravity({-9.81, 0.});

  /// a point with the pressure flat up to `pressure_noise` Pa/m and grad
  /// sigma_k across (y), as in seed 001's vertical chute
  transport::SegregationPoint<2>
  vertical_chute_point(const ClosureCase &c,
                       const double       phi,
                       const double       pressure_noise)
  {
    auto p = c.point(phi);
    p.flow.pressure_gradient
      = dealii::Tensor<1, 2>({pressure_noise, -pressure_noise});
    return p;
  }
} // namespace



TEST(Closures, SpeciesBalanceEqualSizesIsSeedOne)
{
  // Equal sizes, no gravity across the flow: seed 001 (12) for the light
  // species, rho_l (v_l - v) = B phi_l phi_d / c_D dsigma_k/dy - (d/c_D)
  // d(rho_l)/dy, with rho_l = f rho_p,l phi_l. In grainflow's volume-averaged
  // frame the flux is F = (rho_mix/rho_d) phi_l (v_l - v) (PHYSICS.md S3,
  // "Frame"); the diffusion is seed 003's -rho d dphi/dy, rho_mix/rho_l times
  // seed 001's. At phi_l = 0.3:
  const double phi = 0.3, B = 0.8, c_D = 800., d = 1.6e-4, f = 0.6;
  const double rho_l = 2520., rho_d = 7800.;
  const double rho_mix              = phi * rho_l + (1. - phi) * rho_d;
  const double seed_one_velocity    = B / (c_D * f * rho_l) * 30.;
  const double seed_one_diffusivity = d / c_D;
  const double frame                = rho_mix / rho_d;

  for (const std::string &closure :
       {std::string("subsection Segregation\n"
                    " set Closure = kinetic stress density\n"),
        std::string("subsection Segregation\n"
                    " set Closure = kinetic stress partition\n"
                    " subsection Kinetic stress partition\n"
                    "  set b_c = 0\n  set b_k = -0.8\n  set c_D = 800\n"
                    "  set d = 1.6e-4\n  set Density drag = 1000\n"
                    " end\n")})
  {
    ClosureCase c(steel_glass + closure
                    + " subsection Kinetic stress\n"
                      "  set Model = prescribed\n end\n"
                      "end\n",
                  vertical_gravity);
    const auto  point = vertical_chute_point(c, phi, 1e-9);
    const auto  V     = c.model.closure->velocity_scale(point);
    EXPECT_NEAR(V[1] / (frame * seed_one_velocity), 1., 1e-12);
    EXPECT_NEAR(c.model.diffusivity(point)
                  / (frame * rho_mix / rho_l * seed_one_diffusivity),
                1.,
                1e-12);
  }

  // the flux of the heavy species tracked instead is the opposite one
  ClosureCase heavy("subsection Mixture\n"
                    " set Particle diameters = 2e-3, 2e-3\n"
                    " set Particle densities = 7800, 2520\n"
                    " set Initial concentrations = 0.5, 0.5\n"
                    "end\n"
                    "subsection Segregation\n"
                    " set Closure = kinetic stress density\n"
                    " subsection Kinetic stress\n"
                    "  set Model = prescribed\n end\n"
                    "end\n",
                    vertical_gravity);
  const auto  point = vertical_chute_point(heavy, 1. - phi, 1e-9);
  EXPECT_NEAR(heavy.model.closure->velocity_scale(point)[1]
                / (-frame * seed_one_velocity),
              1.,
              1e-12);
}



TEST(Closures, SpeciesBalanceBuoyancyTerm)
{
  // Equal 2 mm sizes, species 0 steel (7800) in glass (2500), no partition
  // effect (b_c = b_k = 0): only the buoyancy term is left,
  //   phi (v_0 - v) f rho_0 = f (rho_0 - rho_1) phi phi_1 g_n / c_B,
  // times the frame factor rho_mix/rho_1. Its dilute limit is Archimedes
  // against a linear drag: v = (1 - rho_1/rho_0) g_n / c_B.
  const double rho_0 = 7800., rho_1 = 2500., c_B = 500.;
  const double g_n = -9.81 * std::cos(0.4);
  ClosureCase  c("subsection Mixture\n"
                 " set Particle diameters = 2e-3, 2e-3\n"
                 " set Particle densities = 7800, 2500\n"
                 " set Initial concentrations = 0.5, 0.5\n"
                 "end\n"
                 "subsection Segregation\n"
                 " set Closure = kinetic stress partition\n"
                 " subsection Kinetic stress partition\n"
                 "  set b_c = 0\n  set b_k = 0\n  set Density drag = 500\n"
                 " end\n"
                 " subsection Kinetic stress\n"
                 "  set Model = geometric\n end\n"
                 "end\n");
  for (const double phi : {0.3, 1e-9})
  {
    const double rho_mix = phi * rho_0 + (1. - phi) * rho_1;
    const auto   V       = c.model.closure->velocity_scale(c.point(phi));
    EXPECT_NEAR(V[0], 0., 1e-15);
    EXPECT_NEAR(V[1] / (rho_mix / rho_1 * (rho_0 - rho_1) / rho_0 * g_n / c_B),
                1.,
                1e-12);
  }
  EXPECT_NEAR(c.model.closure->velocity_scale(c.point(1e-9))[1]
                / ((1. - rho_1 / rho_0) * g_n / c_B),
              1.,
              1e-8);
}



TEST(Closures, SpeciesBalanceNeedsADensityDrag)
{
  EXPECT_THROW(ClosureCase("subsection Mixture\n"
                           " set Particle diameters = 3e-3, 2e-3\n"
                           " set Particle densities = 7750, 2500\n"
                           " set Initial concentrations = 0.1, 0.9\n"
                           "end\n"
                           "subsection Segregation\n"
                           " set Closure = kinetic stress partition\n"
                           " subsection Kinetic stress\n"
                           "  set Model = geometric\n end\n"
                           "end\n"),
               grainflow::InputError);
}



TEST(Closures, InertialNumberScalingByHand)
{
  // S2 in water: I' = gdot d sqrt(rho_p / p), g' = g (rho_p - rho_f)/rho_p,
  // V = A I' sqrt(g' d) along -grad p (seed 002 (10), (13))
  ClosureCase  c(size_mixture
                + "subsection Segregation\n"
                   " set Closure = inertial number\n"
                   " subsection Inertial number\n"
                   "  set A = 0.2\n  set Fluid density = 1000\n end\n"
                   "end\n");
  const double I         = 10. * 2.5e-3 * std::sqrt(2500. / 500.);
  const double g_reduced = 9.81 * 1500. / 2500.;
  const auto   V         = c.model.closure->velocity_scale(c.point(0.5));
  EXPECT_NEAR(V[0], 0., 1e-15);
  EXPECT_NEAR(V[1] / (0.2 * I * std::sqrt(g_reduced * 2.5e-3)), 1., 1e-12);
}



TEST(Closures, UpIsAgainstGravityWherePressureIsFlat)
{
  // a pressure gradient of round-off size (1e-9 Pa/m against rho_b g of
  // 1.5e4 Pa/m) has no direction: e = -g/|g|; a real one is followed
  ClosureCase                c(size_mixture
                + "subsection Segregation\n"
                                 " set Closure = gravity partition\n"
                                 " subsection Gravity partition\n"
                                 "  set Segregation velocity = 0.01\n end\n"
                                 "end\n");
  auto                       point = vertical_chute_point(c, 0.5, 1e-9);
  auto                       V     = c.model.closure->velocity_scale(point);
  const dealii::Tensor<1, 2> up    = -chute_gravity / chute_gravity.norm();
  EXPECT_NEAR(V[0], 0.01 * up[0], 1e-15);
  EXPECT_NEAR(V[1], 0.01 * up[1], 1e-15);
  point.flow.pressure_gradient = dealii::Tensor<1, 2>({-3e3, -4e3});
  V                            = c.model.closure->velocity_scale(point);
  EXPECT_NEAR(V[0], 0.006, 1e-15);
  EXPECT_NEAR(V[1], 0.008, 1e-15);
}



TEST(Closures, DiffusionModelsByHand)
{
  const auto model = [](const std::string &closure_and_diffusion)
  {
    return ClosureCase(size_mixture + "subsection Segregation\n"
                       + closure_and_diffusion
                       + " subsection Kinetic stress\n"
                         "  set Model = geometric\n end\n"
                         "end\n");
  };
  // Fan et al. (2014): D = C gdot d_mix^2, in place of S3's own d/c_D
  {
    auto c = model(" set Closure = kinetic stress partition\n"
                   " subsection Diffusion\n  set Model = shear rate\n end\n");
    EXPECT_NEAR(c.model.diffusivity(c.point(0.5)),
                0.042 * 10. * 2.5e-3 * 2.5e-3,
                1e-20);
  }
  // D = d/c_D beside S1
  {
    auto c = model(" set Closure = gravity partition\n"
                   " subsection Diffusion\n  set Model = ratio\n"
                   "  subsection Ratio\n   set d = 2e-5\n   set c_D = 4\n"
                   "  end\n end\n");
    EXPECT_NEAR(c.model.diffusivity(c.point(0.5)), 5e-6, 1e-20);
  }
  // D = D_ref sigma_k / sigma_k,ref; zero without kinetic stress
  {
    auto c               = model(" set Closure = kinetic stress partition\n"
                                 " subsection Diffusion\n  set Model = kinetic stress\n"
                                 "  subsection Kinetic stress\n"
                                 "   set Reference diffusivity = 3e-6\n"
                                 "   set Reference kinetic stress = 2\n"
                                 "  end\n end\n");
    auto point           = c.point(0.5);
    point.kinetic_stress = 5.;
    EXPECT_NEAR(c.model.diffusivity(point), 3e-6 * 5. / 2., 1e-20);
    point.kinetic_stress = 0.;
    EXPECT_EQ(c.model.diffusivity(point), 0.);
  }
}
