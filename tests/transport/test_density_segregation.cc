// Density segregation T4 (S5, VALIDATION.md) and T5 (S4 with a prescribed
// kinetic stress, seed 001 eq. (16)), the latter against an independent
// finite-volume method-of-lines solution built here.
#include <deal.II/base/function.h>
#include <deal.II/base/function_parser.h>

#include "common/run_case.h"
#include "common/transport_case.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>

using grainflow::testing::make_periodic_strip;
using grainflow::testing::TransportCase;

namespace
{
  // Seed 001 vertical chute (VALIDATION.md T5): walls at y = +-W/2.
  const double W = 0.05, f = 0.6, rho_light = 2520., rho_dense = 7800.;
  const double q = 1e-3, D = 2e-7;
  const double A = 3.6e-2, B_prime = 250.;

  double
  kinetic_stress_gradient(const double y)
  {
    return (y > 0. ? 1. : -1.) * A * B_prime * std::exp(B_prime * std::abs(y));
  }

  /**
   * Reference: cell-centred finite volumes for (16) in 1D,
   *   d phi/dt + d/dy [ a(phi) q/(rho_l f) phi (1 - phi) sigma_k'
   *                     - b(phi) D phi' ] = 0,
   * central face values, zero flux at the walls, classical RK4. Seed 001
   * (16) has a = b = 1. The species balance grainflow solves (PHYSICS.md
   * S3, "Unequal densities") has the frame factor a = rho_mix/rho_d (the
   * flux relative to the volume-averaged velocity, which is the one that
   * vanishes between the walls) and seed 003's diffusion form,
   * b = rho_mix^2/(rho_l rho_d), rho_mix = phi rho_l + (1 - phi) rho_d.
   *
   * With a local solids fraction f_l(y) fixed in time (seed 001 (14)) and
   * omega = f_l/f: S4's 1/(f_l rho_l) and the mass balance of f_l phi,
   *   omega d phi/dt + d/dy [ a q/(rho_l f) phi (1 - phi) sigma_k'
   *                           - omega b D phi' ] = 0,
   * the segregation term's f_l cancelling against omega. `omega` empty:
   * omega = 1. Returns the cell averages at each time in `times`.
   */
  std::vector<std::vector<double>>
  method_of_lines(const unsigned int         n,
                  const std::vector<double> &times,
                  const bool                 frame_and_diffusion_form = true,
                  const std::function<double(double)> &omega          = {})
  {
    const double        dy = W / n;
    std::vector<double> face_gradient(n + 1);
    std::vector<double> face_omega(n + 1, 1.), cell_omega(n, 1.);
    for (unsigned int j = 0; j <= n; ++j)
    {
      face_gradient[j] = kinetic_stress_gradient(-W / 2 + j * dy);
      if (omega)
        face_omega[j] = omega(-W / 2 + j * dy);
    }
    if (omega)
      for (unsigned int j = 0; j < n; ++j)
        cell_omega[j] = omega(-W / 2 + (j + 0.5) * dy);
    const double coefficient = q / (rho_light * f);
    const auto   factors     = [&](const double c)
    {
      const double rho_mix = c * rho_light + (1. - c) * rho_dense;
      return frame_and_diffusion_form
               ? std::make_pair(rho_mix / rho_dense,
                                rho_mix * rho_mix / (rho_light * rho_dense))
               : std::make_pair(1., 1.);
    };
    const auto rate
      = [&](const std::vector<double> &phi, std::vector<double> &k)
    {
      std::vector<double> flux(n + 1, 0.);
      for (unsigned int j = 1; j < n; ++j)
      {
        const double c    = 0.5 * (phi[j - 1] + phi[j]);
        const auto [a, b] = factors(c);
        flux[j]           = a * coefficient * c * (1. - c) * face_gradient[j]
                  - face_omega[j] * b * D * (phi[j] - phi[j - 1]) / dy;
      }
      for (unsigned int j = 0; j < n; ++j)
        k[j] = -(flux[j + 1] - flux[j]) / (dy * cell_omega[j]);
    };
    // explicit stability: 4 D / dy^2 and the advective rate, with margin
    // (a <= 1, b <= rho_d / rho_l)
    const double max_speed = coefficient * std::abs(face_gradient[n]);
    const double lightest
      = *std::min_element(cell_omega.begin(), cell_omega.end());
    const double dt_limit
      = lightest
        / (2. * rho_dense / rho_light * D / (dy * dy) + max_speed / dy);
    std::vector<double> phi(n, 0.5), k1(n), k2(n), k3(n), k4(n), tmp(n);
    std::vector<std::vector<double>> result;
    double                           t = 0.;
    for (const double end : times)
    {
      const unsigned int steps = std::ceil((end - t) / dt_limit);
      const double       dt    = (end - t) / steps;
      for (unsigned int s = 0; s < steps; ++s)
      {
        rate(phi, k1);
        for (unsigned int j = 0; j < n; ++j)
          tmp[j] = phi[j] + 0.5 * dt * k1[j];
        rate(tmp, k2);
        for (unsigned int j = 0; j < n; ++j)
          tmp[j] = phi[j] + 0.5 * dt * k2[j];
        rate(tmp, k3);
        for (unsigned int j = 0; j < n; ++j)
          tmp[j] = phi[j] + dt * k3[j];
        rate(tmp, k4);
        for (unsigned int j = 0; j < n; ++j)
          phi[j] += dt / 6. * (k1[j] + 2. * k2[j] + 2. * k3[j] + k4[j]);
      }
      t = end;
      result.push_back(phi);
    }
    return result;
  }

  /// max |coarse_j - mean of the two fine cells in it|: how much a
  /// reference moves when dy is halved
  double
  refinement_change(const std::vector<double> &coarse,
                    const std::vector<double> &fine)
  {
    double change = 0.;
    for (unsigned int j = 0; j < coarse.size(); ++j)
      change
        = std::max(change,
                   std::abs(coarse[j] - 0.5 * (fine[2 * j] + fine[2 * j + 1])));
    return change;
  }

  /**
   * T4: 2 mm steel (7800) and glass (2500) beads under a load p_0 on a
   * layer h inclined at theta; gdot uniform. The zero-flux profile of S5 is
   * logistic, d ln(phi/(1 - phi))/dy = -(m_H - m_L) g cos(theta) / T_E.
   */
  struct DensityEquilibrium
  {
    const double h = 0.04, theta = 25. * M_PI / 180., g = 9.81, d = 2e-3;
    const double rho_H = 7800., rho_L = 2500., f_s = 0.6, p_0 = 200.;
    const double shear_rate = 20., T_E = 1.6e-6;

    double
    mass_difference() const
    {
      return M_PI / 6. * d * d * d * (rho_H - rho_L);
    }
    /// Pe of the logistic profile (negative: heavy grains at the base)
    double
    peclet() const
    {
      return -mass_difference() * g * std::cos(theta) * h / T_E;
    }
    std::string
    parameters() const
    {
      std::ostringstream s;
      s << std::setprecision(17) << "subsection Mixture\n"
        << " set Solids fraction = " << f_s << "\n"
        << " set Particle diameters = " << d << ", " << d << "\n"
        << " set Particle densities = " << rho_H << ", " << rho_L << "\n"
        << " set Initial concentrations = 0.5, 0.5\n"
        << "end\n"
        << "subsection Segregation\n"
        << " set Closure = buoyancy drag\n"
        << " subsection Buoyancy drag\n"
        << "  set Effective temperature = " << T_E << "\n end\n"
        << "end\n";
      return s.str();
    }
  };
} // namespace



TEST(T4, DensityEquilibriumLogisticProfile)
{
  const DensityEquilibrium   e;
  const dealii::Tensor<1, 2> gravity(
    {e.g * std::sin(e.theta), -e.g * std::cos(e.theta)});
  const double        rho_b = e.f_s * 0.5 * (e.rho_H + e.rho_L);
  std::vector<double> errors;
  for (const unsigned int n : {16u, 32u})
  {
    TransportCase c(
      e.parameters(),
      [&](auto &tria)
      {
        make_periodic_strip(tria, e.h, n);
      },
      gravity);
    std::ostringstream pressure;
    pressure << std::setprecision(17) << e.p_0 << " + "
             << rho_b * e.g * std::cos(e.theta) << " * (" << e.h << " - y)";
    auto p = std::make_shared<dealii::FunctionParser<2>>(1, 0., 1e-7);
    p->initialize("x,y", pressure.str(), {});
    c.solver->set_flow(grainflow::transport::PrescribedFlowField<2>(
      nullptr,
      std::make_shared<dealii::Functions::ConstantFunction<2>>(e.shear_rate),
      p));
    c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(0.5));
    const double       mass_0 = c.solver->total_mass();
    const unsigned int steps  = c.run_to_steady(1e-9, 5000.);
    errors.push_back(
      c.solver->l2_error(
        grainflow::testing::LogisticProfile(e.peclet(), 0.5, e.h))
      / std::sqrt(e.h * e.h / n));
    const auto bounds = c.solver->bounds();
    std::cout << "T4 cells " << n << " Pe " << e.peclet() << " steps " << steps
              << " t " << c.time << " s, RMS error " << errors.back()
              << ", phi_H at base/top " << bounds.second << ' ' << bounds.first
              << ", mass drift "
              << std::abs(c.solver->total_mass() - mass_0) / mass_0
              << std::endl;
    EXPECT_LT(c.time, 5000.) << "no steady state";
    EXPECT_LT(std::abs(c.solver->total_mass() - mass_0) / mass_0, 1e-11);
  }
  const double order = grainflow::testing::observed_order(errors[0], errors[1]);
  std::cout << "T4 order " << order << std::endl;
  EXPECT_GT(order, 1.9);
  EXPECT_LT(errors.back(), 2e-4);
}



namespace
{
  std::string
  t5_parameters(const unsigned int degree)
  {
    std::ostringstream s;
    s << "subsection Mixture\n"
      << " set Solids fraction = " << f << "\n"
      << " set Particle diameters = 2e-3, 2e-3\n"
      << " set Particle densities = " << rho_light << ", 7800\n"
      << " set Initial concentrations = 0.5, 0.5\n"
      << "end\n"
      << "subsection Transport\n set Degree = " << degree << "\nend\n"
      << "subsection Segregation\n"
      << " set Closure = kinetic stress density\n"
      << " subsection Kinetic stress density\n"
      << "  set B = 0.8\n  set c_D = 800\n  set d = 1.6e-4\n end\n"
      << " subsection Kinetic stress\n  set Model = prescribed\n"
      << "  subsection Prescribed\n"
      << "   set Function expression = 3.6e-2*exp(250*abs(y))\n  end\n"
      << " end\n"
      << "end\n";
    return s.str();
  }
} // namespace



TEST(T5, SeedOneVerticalChuteAgainstMethodOfLines)
{
  const std::vector<double> times = {100., 300.};
  // the reference, and its own convergence: halving dy changes it by less
  // than a tenth of the tolerance
  const auto reference = method_of_lines(2000, times);
  const auto coarse    = method_of_lines(1000, times);
  // what the frame factor and the diffusion form change against seed 001's
  // (16) as printed (for doc/transport.md)
  const auto literal = method_of_lines(1000, times, false);
  for (unsigned int k = 0; k < times.size(); ++k)
  {
    double change = 0.;
    for (unsigned int j = 0; j < 1000; ++j)
      change = std::max(change, std::abs(coarse[k][j] - literal[k][j]));
    std::cout << "T5 t = " << times[k]
              << " s: max |phi_l - phi_l of seed 001 (16) as printed| "
              << change << ", at the wall " << coarse[k][0] << " against "
              << literal[k][0] << std::endl;
  }
  for (unsigned int k = 0; k < times.size(); ++k)
  {
    const double change = refinement_change(coarse[k], reference[k]);
    std::cout << "T5 reference t = " << times[k]
              << " s: change under refinement " << change << std::endl;
    EXPECT_LT(change, 1e-4);
  }

  for (const unsigned int n : {100u})
  {
    TransportCase c(
      t5_parameters(2),
      [&](auto &tria)
      {
        make_periodic_strip(tria, W, n, -W / 2);
      },
      dealii::Tensor<1, 2>({-9.81, 0.}));
    c.solver->set_flow(
      grainflow::transport::PrescribedFlowField<2>(nullptr, nullptr, nullptr));
    c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(0.5));
    const double mass_0 = c.solver->total_mass();
    for (unsigned int k = 0; k < times.size(); ++k)
    {
      c.run_to(times[k]);
      std::vector<dealii::Point<2>> centres;
      const unsigned int            n_ref = reference[k].size();
      for (unsigned int j = 0; j < n_ref; ++j)
        centres.emplace_back(0.5 * W / n, -W / 2 + (j + 0.5) * W / n_ref);
      const auto values     = c.solver->point_values(centres);
      double     difference = 0., wall = 0., centre = 0.;
      for (unsigned int j = 0; j < n_ref; ++j)
        difference
          = std::max(difference, std::abs(values[j] - reference[k][j]));
      wall   = values[0];
      centre = values[n_ref / 2];
      std::cout << "T5 cells " << n << " t = " << times[k]
                << " s: max |phi_l - reference| " << difference
                << ", phi_l at the wall " << wall << ", at the centre "
                << centre << ", mass drift "
                << std::abs(c.solver->total_mass() - mass_0) / mass_0
                << std::endl;
      EXPECT_LT(difference, 1e-3);
      // lighter grains go to the walls
      EXPECT_GT(wall, 0.9);
      EXPECT_LT(centre, 0.5);
    }
  }
}



TEST(FlatPressure, GravityClosuresDoNotSegregateAcrossTheVerticalChute)
{
  // In the vertical chute the pressure is p_w everywhere (VALIDATION.md
  // F2): the solved grad p is discretisation noise, and S1 and S2, whose
  // flux points along -grad p, must take e = -g/|g| (along the flow, where
  // phi is uniform), so that no flux crosses the chute and phi stays 1/2.
  for (const std::string &closure :
       {grainflow::testing::set_entry("Segregation/Closure",
                                      "gravity partition")
          + grainflow::testing::set_entry(
            "Segregation/Gravity partition/Segregation velocity",
            "0.01"),
        grainflow::testing::set_entry("Segregation/Closure",
                                      "inertial number")})
  {
    const auto s
      = grainflow::testing::make_case(
          "prm/density_segregation_vertical_chute.prm",
          closure + grainflow::testing::set_entry("Time stepping/End time", "2")
            + grainflow::testing::set_entry("Mixture/Particle diameters",
                                            "3e-3, 2e-3"))
          ->run();
    double deviation = 0.;
    for (const double b : s.segregation.back().bins)
      deviation = std::max(deviation, std::abs(b - 0.5));
    std::cout << "vertical chute, " << s.n_transport_steps
              << " transport steps: max |phi - 1/2| over the slabs "
              << deviation << std::endl;
    EXPECT_LT(deviation, 1e-10);
  }
}



namespace
{
  /**
   * The dilatant vertical chute: T5 with f(I) = f_max - (f_max - f_min) I
   * (R6), I = gdot d / sqrt(p / rho_mix) (R2), from a prescribed shear rate
   * gdot = g_0 (1 + 6 (2y/W)^2) and a uniform wall pressure p_w, with
   * rho_mix of the uniform mixture (phi = 1/2 when f is taken).
   */
  struct DilatantChute
  {
    const double f_max = 0.6093, f_min = 0.446, p_w = 100., g_0 = 5.;
    const double d = 2e-3, rho_mix = 0.5 * (rho_light + rho_dense);

    double
    shear_rate(const double y) const
    {
      const double s = 2. * y / W;
      return g_0 * (1. + 6. * s * s);
    }
    double
    omega(const double y) const
    {
      const double I = shear_rate(y) * d / std::sqrt(p_w / rho_mix);
      return std::clamp(f_max - (f_max - f_min) * I, f_min, f_max) / f;
    }
    std::string
    parameters() const
    {
      std::ostringstream s;
      s << std::setprecision(17) << t5_parameters(2)
        << "subsection Mixture\n set Solids fraction model = dilatancy\n"
        << " set Maximum solids fraction = " << f_max << "\n"
        << " set Minimum solids fraction = " << f_min << "\nend\n";
      return s.str();
    }
  };
} // namespace



TEST(T5, DilatantVerticalChuteConservesFPhiAgainstMethodOfLines)
{
  const DilatantChute       chute;
  const std::vector<double> times = {100., 300.};
  const auto                omega = [&](const double y)
  {
    return chute.omega(y);
  };
  const auto reference = method_of_lines(2000, times, true, omega);
  const auto coarse    = method_of_lines(1000, times, true, omega);
  const auto constant  = method_of_lines(1000, times);
  for (unsigned int k = 0; k < times.size(); ++k)
  {
    const double change = refinement_change(coarse[k], reference[k]);
    double       effect = 0.;
    for (unsigned int j = 0; j < 1000; ++j)
      effect = std::max(effect, std::abs(coarse[k][j] - constant[k][j]));
    std::cout << "T5 dilatant reference t = " << times[k]
              << " s: change under refinement " << change
              << ", max |phi_l - phi_l at constant f| " << effect << " (omega "
              << chute.omega(0.) << " at the centre, " << chute.omega(W / 2)
              << " at the walls)" << std::endl;
    EXPECT_LT(change, 1e-4);
    // the case can tell f(I) from a constant f: they differ by far more
    // than the tolerance below
    EXPECT_GT(effect, 1e-2);
  }

  TransportCase c(
    chute.parameters(),
    [&](auto &tria)
    {
      make_periodic_strip(tria, W, 100, -W / 2);
    },
    dealii::Tensor<1, 2>({-9.81, 0.}));
  std::ostringstream gdot;
  gdot << std::setprecision(17) << chute.g_0 << "*(1 + 6*(2*y/" << W << ")^2)";
  auto shear_rate = std::make_shared<dealii::FunctionParser<2>>(1);
  shear_rate->initialize("x,y", gdot.str(), {});
  c.solver->set_flow(grainflow::transport::PrescribedFlowField<2>(
    nullptr,
    shear_rate,
    std::make_shared<dealii::Functions::ConstantFunction<2>>(chute.p_w)));
  c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(0.5));
  // the integral of omega phi, worked out here: phi = 1/2 times the
  // integral of omega across the strip (100 cells of height W/100, one
  // cell long; Simpson on each cell, omega is quadratic in I)
  double expected_mass = 0.;
  for (unsigned int j = 0; j < 100; ++j)
  {
    const double y0 = -W / 2 + j * W / 100, h = W / 100;
    expected_mass += 0.5 * h * (W / 100) / 6.
                     * (chute.omega(y0) + 4. * chute.omega(y0 + h / 2)
                        + chute.omega(y0 + h));
  }
  const double mass_0 = c.solver->total_mass();
  std::cout << "T5 dilatant: integral of omega phi " << mass_0
            << ", by Simpson here " << expected_mass << std::endl;
  EXPECT_NEAR(mass_0, expected_mass, 1e-6 * expected_mass);
  for (unsigned int k = 0; k < times.size(); ++k)
  {
    c.run_to(times[k]);
    std::vector<dealii::Point<2>> centres;
    const unsigned int            n_ref = reference[k].size();
    for (unsigned int j = 0; j < n_ref; ++j)
      centres.emplace_back(0.5 * W / 100, -W / 2 + (j + 0.5) * W / n_ref);
    const auto values     = c.solver->point_values(centres);
    double     difference = 0.;
    for (unsigned int j = 0; j < n_ref; ++j)
      difference = std::max(difference, std::abs(values[j] - reference[k][j]));
    const auto   bounds = c.solver->bounds();
    const double drift  = std::abs(c.solver->total_mass() - mass_0) / mass_0;
    std::cout << "T5 dilatant t = " << times[k]
              << " s: max |phi_l - reference| " << difference
              << ", phi_l at the wall " << values[0] << ", at the centre "
              << values[n_ref / 2] << ", drift of the integral of f phi "
              << drift << ", bounds " << bounds.first << ' ' << bounds.second
              << std::endl;
    // the tolerance of T5 (its DG error is 3.4e-4 at 100 s)
    EXPECT_LT(difference, 1e-3);
    EXPECT_LT(drift, 1e-12);
    // in [0, 1] to round-off, as T2
    EXPECT_GE(bounds.first, -1e-12);
    EXPECT_LE(bounds.second, 1. + 1e-12);
  }
}
