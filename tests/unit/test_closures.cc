// The segregation velocity scales V of the closures S1-S5 (PHYSICS.md
// section 2) at one point, against the formulas evaluated by hand.
#include <deal.II/base/parameter_handler.h>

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
    ClosureCase(const std::string &text)
        : SegregationSetup(text, chute_gravity)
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



TEST(Closures, DensityClosuresSendTheHeavyGrainsDown)
{
  // S4, species 0 light: up the kinetic-stress gradient, B/(c_D rho_l f)
  ClosureCase light("subsection Mixture\n"
                    " set Particle diameters = 2e-3, 2e-3\n"
                    " set Particle densities = 2520, 7800\n"
                    " set Initial concentrations = 0.5, 0.5\n"
                    "end\n"
                    "subsection Segregation\n"
                    " set Closure = kinetic stress density\n"
                    " subsection Kinetic stress\n"
                    "  set Model = prescribed\n end\n"
                    "end\n");
  EXPECT_NEAR(light.model.closure->velocity_scale(light.point(0.5))[1],
              0.8 / (800. * 2520. * 0.6) * 30.,
              1e-15);

  // S5, species 0 heavy: V = (m_0 - m_1) g_n / (c pi eta d), D = T_E/(...)
  ClosureCase  heavy("subsection Mixture\n"
                     " set Particle diameters = 2e-3, 2e-3\n"
                     " set Particle densities = 7800, 2500\n"
                     " set Initial concentrations = 0.5, 0.5\n"
                     "end\n"
                     "subsection Segregation\n"
                     " set Closure = buoyancy drag\n"
                     "end\n");
  const auto   point = heavy.point(0.5);
  const double eta   = heavy.viscosity
                       ->evaluate(point.flow.shear_rate,
                                  point.flow.pressure,
                                  point.diameter,
                                  point.particle_density)
                       .viscosity;
  const double drag = 3. * M_PI * eta * 2e-3;
  const double dm   = M_PI / 6. * 8e-9 * (7800. - 2500.);
  const auto   V    = heavy.model.closure->velocity_scale(point);
  EXPECT_NEAR(V[1], -dm * 9.81 * std::cos(0.4) / drag, 1e-12);
  EXPECT_NEAR(heavy.model.diffusivity(point), 1e-9 / drag, 1e-20);
}
