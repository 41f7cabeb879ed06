// Transport validation T1-T3 (VALIDATION.md) on prescribed flows: the
// Gray-Chugunov steady profile, the Gray-Thornton inviscid shocks and a
// manufactured solution.
#include <deal.II/base/function.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include "common/run_case.h"
#include "common/transport_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

using grainflow::testing::make_periodic_strip;
using grainflow::testing::observed_order;
using grainflow::testing::TransportCase;

namespace
{
  const dealii::Tensor<1, 2> down({0., -1.});

  /// Binary mixture of identical grains: d_mix and rho_mix do not change.
  std::string
  s1_parameters(const double q, const double D, const unsigned int degree)
  {
    std::ostringstream s;
    s << std::setprecision(17) << "subsection Mixture\n"
      << " set Particle diameters = 2e-3, 2e-3\n"
      << " set Particle densities = 2500, 2500\n"
      << " set Initial concentrations = 0.5, 0.5\n"
      << "end\n"
      << "subsection Transport\n set Degree = " << degree << "\nend\n"
      << "subsection Segregation\n"
      << " set Closure = gravity partition\n"
      << " subsection Gravity partition\n"
      << "  set Segregation velocity = " << q << "\n end\n"
      << " subsection Diffusion\n  set Model = constant\n"
      << "  subsection Constant\n   set Diffusivity = " << D << "\n  end\n"
      << " end\n"
      << "end\n";
    return s.str();
  }

  struct T1Result
  {
    double       error;
    double       mass_drift;
    unsigned int steps;
  };

  T1Result
  run_t1(const double       Pe,
         const double       phi_0,
         const unsigned int n_cells,
         const unsigned int degree)
  {
    const double  h = 1., q = 1.;
    TransportCase c(
      s1_parameters(q, q * h / Pe, degree),
      [&](auto &tria)
      {
        make_periodic_strip(tria, h, n_cells);
      },
      down);
    c.solver->set_flow(
      grainflow::transport::PrescribedFlowField<2>(nullptr, nullptr, nullptr));
    c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(phi_0));
    const double       mass_0 = c.solver->total_mass();
    const unsigned int steps  = c.run_to_steady(1e-7 * q / h, 50. * h / q);
    return {c.solver->l2_error(
              grainflow::testing::LogisticProfile(Pe, phi_0, h)),
            std::abs(c.solver->total_mass() - mass_0) / mass_0,
            steps};
  }
} // namespace



TEST(T1, GrayChugunovSteadyProfile)
{
  for (const double Pe : {2., 20., 100.})
    for (const double phi_0 : {0.5, 0.2})
    {
      std::vector<double> errors;
      const unsigned int  n_0 = Pe > 50. ? 32 : 16;
      for (const unsigned int n : {n_0, 2 * n_0, 4 * n_0})
      {
        const auto r = run_t1(Pe, phi_0, n, 1);
        std::cout << "T1 Pe " << Pe << " phi_0 " << phi_0 << " cells " << n
                  << " L2 error " << r.error << " mass drift " << r.mass_drift
                  << " steps " << r.steps << std::endl;
        errors.push_back(r.error);
        // round-off: some ulp per step
        EXPECT_LT(r.mass_drift, 5e-15 * r.steps);
      }
      const double order
        = observed_order(errors[errors.size() - 2], errors.back());
      std::cout << "T1 Pe " << Pe << " phi_0 " << phi_0 << " order " << order
                << std::endl;
      // Q1: second order in L2 (the thin Pe = 100 layer is resolved from
      // 64 cells on)
      EXPECT_GT(order, 1.9);
    }
}



TEST(T2, InviscidShocks)
{
  // D = 0, uniform phi_0, a uniform flow along the periodic x: a pure-large
  // layer grows from the top at q phi_0, a pure-small one from the base at
  // q (1 - phi_0); at t = h/q one shock at z = h (1 - phi_0).
  const double       h = 1., q = 1.;
  const unsigned int n = 100;
  for (const double phi_0 : {0.5, 0.3})
  {
    TransportCase c(
      s1_parameters(q, 0., 1),
      [&](auto &tria)
      {
        make_periodic_strip(tria, h, n);
      },
      down);
    c.solver->set_flow(grainflow::transport::PrescribedFlowField<2>(
      std::make_shared<dealii::Functions::ConstantFunction<2>>(
        std::vector<double>{1., 0.}),
      nullptr,
      nullptr));
    c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(phi_0));
    const double mass_0 = c.solver->total_mass();

    std::vector<dealii::Point<2>> line;
    for (unsigned int k = 0; k <= 4000; ++k)
      line.emplace_back(0.5 * h / n, h * k / 4000.);
    for (const double t : {0.4, 1.2})
    {
      c.run_to(t);
      const auto values = c.solver->point_values(line);
      // top front: the highest point below (1 + phi_0)/2, scanning down;
      // bottom front: the lowest point above phi_0/2, scanning up
      double top = 0., bottom = h;
      for (int k = values.size() - 1; k >= 0; --k)
        if (values[k] < 0.5 * (1. + phi_0))
        {
          top = line[k][1];
          break;
        }
      for (unsigned int k = 0; k < values.size(); ++k)
        if (values[k] > 0.5 * phi_0)
        {
          bottom = line[k][1];
          break;
        }
      const double exact_top = t < h / q ? h - q * phi_0 * t : h * (1. - phi_0);
      const double exact_bottom
        = t < h / q ? q * (1. - phi_0) * t : h * (1. - phi_0);
      const auto   bounds = c.solver->bounds();
      const double drift  = std::abs(c.solver->total_mass() - mass_0) / mass_0;
      std::cout << "T2 phi_0 " << phi_0 << " t " << t << " top front " << top
                << " (exact " << exact_top << ") bottom front " << bottom
                << " (exact " << exact_bottom << ") min " << bounds.first
                << " max " << bounds.second << " mass drift " << drift
                << std::endl;
      EXPECT_LT(std::abs(top - exact_top), 2. * h / n);
      EXPECT_LT(std::abs(bottom - exact_bottom), 2. * h / n);
      EXPECT_GT(bounds.first, -1e-12);
      EXPECT_LT(bounds.second, 1. + 1e-12);
      EXPECT_LT(drift, 1e-12);
    }
  }
}



namespace
{
  /// T3: phi = 1/2 + sin(2 pi x) sin(2 pi y) cos(2 pi omega t) / 5 on the
  /// periodic unit square, u = (u_x, u_y), F_seg = q phi (1 - phi) e_y,
  /// constant D.
  struct Manufactured
  {
    double u_x = 1., u_y = 0.5, q = 0.5, D = 0., omega = 1.;

    double
    phi(const dealii::Point<2> &p, const double t) const
    {
      return 0.5
             + 0.2 * std::sin(2. * M_PI * p[0]) * std::sin(2. * M_PI * p[1])
                 * std::cos(2. * M_PI * omega * t);
    }
    /// s = phi_t + u . grad phi + q (1 - 2 phi) phi_y - D lap phi
    double
    source(const dealii::Point<2> &p, const double t) const
    {
      const double k = 2. * M_PI, sx = std::sin(k * p[0]),
                   cx = std::cos(k * p[0]), sy = std::sin(k * p[1]),
                   cy = std::cos(k * p[1]), ct = std::cos(k * omega * t),
                   st    = std::sin(k * omega * t);
      const double c     = phi(p, t);
      const double phi_t = -0.2 * k * omega * sx * sy * st;
      const double phi_x = 0.2 * k * cx * sy * ct;
      const double phi_y = 0.2 * k * sx * cy * ct;
      const double lap   = -2. * k * k * (c - 0.5);
      return phi_t + u_x * phi_x + u_y * phi_y + q * (1. - 2. * c) * phi_y
             - D * lap;
    }
  };

  class ManufacturedFunction : public dealii::Function<2>
  {
  public:
    ManufacturedFunction(const Manufactured &m, const bool source)
        : m(m)
        , is_source(source)
    {
    }
    double
    value(const dealii::Point<2> &p, const unsigned int = 0) const override
    {
      return is_source ? m.source(p, get_time()) : m.phi(p, get_time());
    }

  private:
    const Manufactured m;
    const bool         is_source;
  };

  /// L2 error at t = 1/4 on the periodic unit square with 2^level cells a
  /// side and the constant time step `dt`; the solution in `phi`.
  double
  run_t3(const Manufactured         &m,
         const unsigned int          degree,
         const unsigned int          level,
         const double                dt,
         grainflow::LA::MPI::Vector *phi = nullptr)
  {
    TransportCase c(
      s1_parameters(m.q, m.D, degree),
      [&](auto &tria)
      {
        dealii::GridGenerator::hyper_cube(tria, 0., 1., true);
        std::vector<dealii::GridTools::PeriodicFacePair<
          typename dealii::parallel::distributed::Triangulation<
            2>::cell_iterator>>
          faces;
        dealii::GridTools::collect_periodic_faces(tria, 0, 1, 0, faces);
        dealii::GridTools::collect_periodic_faces(tria, 2, 3, 1, faces);
        tria.add_periodicity(faces);
        tria.refine_global(level);
      },
      down);
    c.solver->set_flow(grainflow::transport::PrescribedFlowField<2>(
      std::make_shared<dealii::Functions::ConstantFunction<2>>(
        std::vector<double>{m.u_x, m.u_y}),
      nullptr,
      nullptr));
    ManufacturedFunction exact(m, false), source(m, true);
    c.solver->set_concentration(exact);
    c.solver->set_source(&source);
    const double       end_time = 0.25;
    const unsigned int n_steps  = std::lround(end_time / dt);
    EXPECT_LE(dt, c.solver->stable_time_step());
    for (unsigned int k = 0; k < n_steps; ++k, c.time += dt)
      c.solver->advance(c.time, dt);
    exact.set_time(end_time);
    if (phi != nullptr)
      *phi = c.solver->solution();
    return c.solver->l2_error(exact);
  }
} // namespace



TEST(T3, ManufacturedOrderInSpace)
{
  // small steps, so that the spatial error dominates: order p + 1
  for (const double D : {0., 0.01})
    for (const unsigned int degree : {1u, 2u})
    {
      Manufactured m;
      m.D = D;
      std::vector<double> errors;
      for (const unsigned int level : {3u, 4u, 5u})
      {
        const double dt = 0.25 / (16. * (1u << level));
        errors.push_back(run_t3(m, degree, level, dt));
        std::cout << "T3 space D " << D << " Q" << degree << " level " << level
                  << " L2 error " << errors.back() << std::endl;
      }
      const double order = observed_order(errors[1], errors[2]);
      std::cout << "T3 space D " << D << " Q" << degree << " order " << order
                << std::endl;
      EXPECT_GT(order, degree + 1 - 0.2);
    }
}



TEST(T3, ManufacturedOrderInTime)
{
  // fixed mesh (Q1, 16 x 16), a fast oscillation in time; the differences
  // from a run with a 16 times smaller step cancel the spatial error:
  // order 3 for SSP-RK3 (D = 0), 2 for IMEX ARS(2,3,2) (D > 0).
  for (const double D : {0., 0.01})
  {
    Manufactured m;
    m.D     = D;
    m.omega = 4.;
    grainflow::LA::MPI::Vector reference, phi;
    const double               dt_0 = 0.25 / 64;
    run_t3(m, 1, 4, dt_0 / 64, &reference);
    std::vector<double> differences;
    for (const double dt : {dt_0, dt_0 / 2, dt_0 / 4})
    {
      run_t3(m, 1, 4, dt, &phi);
      phi -= reference;
      differences.push_back(phi.l2_norm());
    }
    const double order = observed_order(differences[1], differences[2]);
    std::cout << "T3 time D " << D << " differences " << differences[0] << ' '
              << differences[1] << ' ' << differences[2] << " orders "
              << observed_order(differences[0], differences[1]) << ' ' << order
              << std::endl;
    EXPECT_GT(order, (D > 0. ? 2. : 3.) - 0.2);
  }
}
