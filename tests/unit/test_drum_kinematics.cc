// The rotating drum's geometry and kinematic flow (geometry/rotating_drum.h):
// fill fraction, stream function boundary values and continuity, surface
// speed.
#include <deal.II/base/numbers.h>

#include <grainflow/geometry/rotating_drum.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace grainflow::geometry;
using dealii::numbers::PI;

namespace
{
  /// area fraction below the line y = c of the unit-radius disk, by
  /// midpoint quadrature in y
  double
  filled_fraction(const double c)
  {
    const unsigned int n   = 200000;
    double             sum = 0.;
    for (unsigned int k = 0; k < n; ++k)
    {
      const double y = -1. + (c + 1.) * (k + 0.5) / n;
      sum += 2. * std::sqrt(1. - y * y) * (c + 1.) / n;
    }
    return sum / PI;
  }

  DrumGeometry
  drum(const double fill)
  {
    DrumGeometry g;
    g.radius         = 0.036;
    g.surface_offset = drum_surface_offset(fill, g.radius);
    g.angle          = 30. * PI / 180.;
    g.rotation_rate  = 2. * PI * 16. / 60.;
    return g;
  }
} // namespace



TEST(DrumGeometry, SurfaceOffsetGivesTheFillFraction)
{
  EXPECT_NEAR(drum_surface_offset(0.5, 0.036), 0., 1e-15);
  for (const double fill : {0.2, 0.35, 0.65, 0.9})
  {
    const double c = drum_surface_offset(fill, 1.);
    EXPECT_NEAR(filled_fraction(c), fill, 1e-8) << "fill " << fill;
  }
}



TEST(DrumKinematics, StreamFunctionVanishesOnWallAndSurface)
{
  for (const double fill : {0.5, 0.3, 0.7})
  {
    const DrumGeometry            g = drum(fill);
    const DrumLayerStreamFunction psi(g,
                                      0.02 * (g.radius + g.surface_offset)
                                        / g.radius);
    const double                  L = g.half_length();
    // the scale of psi: Omega R^2 / 2
    const double scale = 0.5 * g.rotation_rate * g.radius * g.radius;
    for (unsigned int k = 0; k <= 100; ++k)
    {
      const double           xi = -L + 2. * L * k / 100.;
      const dealii::Point<2> on_surface(g.surface_offset * g.normal()
                                        + xi * g.tangent());
      EXPECT_LT(std::abs(psi.value(on_surface)), 1e-12 * scale);
    }
    // the wall below the surface: from one end of the chord to the other
    // through the bottom
    const dealii::Point<2> end_a(g.surface_offset * g.normal()
                                 + L * g.tangent());
    const dealii::Point<2> end_b(g.surface_offset * g.normal()
                                 - L * g.tangent());
    const double           from = std::atan2(end_b[1], end_b[0]);
    double                 to   = std::atan2(end_a[1], end_a[0]);
    if (to > from)
      to -= 2. * PI;
    for (unsigned int k = 0; k <= 100; ++k)
    {
      const double           t = from + (to - from) * k / 100.;
      const dealii::Point<2> on_wall(g.radius * std::cos(t),
                                     g.radius * std::sin(t));
      EXPECT_LT(std::abs(psi.value(on_wall)), 1e-12 * scale)
        << "fill " << fill << " angle " << t;
    }
  }
}



TEST(DrumKinematics, LayerMatchesSolidBodyAndCarriesTheFlux)
{
  const DrumGeometry            g     = drum(0.5);
  const double                  delta = 0.02;
  const DrumLayerStreamFunction psi(g, delta);
  const double                  Omega = g.rotation_rate, R = g.radius;
  const auto                    at = [&](const double xi, const double eta)
  {
    return dealii::Point<2>((g.surface_offset + eta) * g.normal()
                            + xi * g.tangent());
  };
  // u . t = d psi / d eta, by central differences
  const double h         = 1e-7;
  const auto   u_tangent = [&](const double xi, const double eta)
  {
    return (psi.value(at(xi, eta + h)) - psi.value(at(xi, eta - h))) / (2. * h);
  };

  // surface speed at the middle, downhill (along -t): the profile is linear
  // in depth (K-layer), so extrapolating from two depths inside is exact
  EXPECT_NEAR(-(2. * u_tangent(0., -1e-6) - u_tangent(0., -2e-6)),
              psi.surface_speed(),
              1e-5 * psi.surface_speed());
  // at the base of the layer: psi and u . t equal the solid body's
  for (const double xi : {-0.02, 0., 0.015})
  {
    const double local = delta * std::sqrt(R * R - xi * xi) / R;
    const auto   base  = at(xi, -local);
    EXPECT_NEAR(psi.value(base),
                0.5 * Omega * (R * R - base.square()),
                1e-12 * Omega * R * R);
    EXPECT_NEAR(u_tangent(xi, -local + 1e-5),
                u_tangent(xi, -local - 1e-5),
                2e-3 * psi.surface_speed());
  }
  // surface speed for R = 36 mm, 16 rpm, delta_0 = 20 mm
  EXPECT_NEAR(psi.surface_speed(), Omega * R * R / delta, 1e-12);
  std::cout << "drum kinematics: surface speed " << psi.surface_speed()
            << " m/s" << std::endl;
}
