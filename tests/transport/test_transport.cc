// Transport validation T1-T3 (VALIDATION.md) on prescribed flows: the
// Gray-Chugunov steady profile, the Gray-Thornton inviscid shocks and a
// manufactured solution.
#include <deal.II/base/function.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include "common/prescribed_flow_cases.h"
#include "common/run_case.h"
#include "common/transport_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

using grainflow::testing::gravity_partition_parameters;
using grainflow::testing::observed_order;
using grainflow::testing::run_t1;
using grainflow::testing::run_t2;
using grainflow::testing::TransportCase;

namespace
{
  const dealii::Tensor<1, 2> down({0., -1.});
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
                  << " L2 error " << r.l2_error << " mass drift "
                  << r.mass_drift << " steps " << r.steps << std::endl;
        errors.push_back(r.l2_error);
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



TEST(T1, FluxOutputVanishesAtEquilibrium)
{
  // The flux field: F = q phi_0 (1 - phi_0) e_y exactly in the uniform
  // start; at the steady Gray-Chugunov profile the segregation and diffusive
  // fluxes cancel up to the error of grad phi, first order for Q1.
  const double        Pe = 20., phi_0 = 0.5, q = 1., h = 1.;
  const double        F_0 = q * phi_0 * (1. - phi_0);
  std::vector<double> residual_flux;
  for (const unsigned int n : {32u, 64u, 128u})
  {
    TransportCase c(
      gravity_partition_parameters(q, q * h / Pe, 1),
      [&](auto &tria)
      {
        grainflow::testing::make_periodic_strip(tria, h, n);
      },
      down);
    c.solver->set_flow(
      grainflow::transport::PrescribedFlowField<2>(nullptr, nullptr, nullptr));
    c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(phi_0));
    const auto             initial = c.solver->segregation_flux();
    dealii::Vector<double> at_point(2);
    dealii::VectorTools::point_value(c.mapping,
                                     c.solver->flux_dof_handler(),
                                     initial,
                                     dealii::Point<2>(0.5 * h / n, 0.3 * h),
                                     at_point);
    EXPECT_NEAR(at_point[0], 0., 1e-12);
    EXPECT_NEAR(at_point[1], F_0, 1e-12);
    EXPECT_NEAR(initial.linfty_norm(), F_0, 1e-12);

    c.run_to_steady(1e-7 * q / h, 50. * h / q);
    residual_flux.push_back(c.solver->segregation_flux().linfty_norm());
    std::cout << "T1 flux, " << n << " cells: at t = 0 (" << at_point[0] << ", "
              << at_point[1] << "), max at steady state "
              << residual_flux.back() << std::endl;
  }
  const double order = observed_order(residual_flux[1], residual_flux[2]);
  std::cout << "T1 flux at steady state: order " << order << std::endl;
  EXPECT_GT(order, 0.9);
  EXPECT_LT(residual_flux.back(), 0.05 * F_0);
}



TEST(T2, InviscidShocks)
{
  // D = 0, uniform phi_0: the fronts within two cells, bounds and mass to
  // round-off, before (t = 0.4) and after (t = 1.2) the fronts meet
  const unsigned int n = 100;
  for (const double phi_0 : {0.5, 0.3})
    for (const auto &s : run_t2(phi_0, n, 1, {0.4, 1.2}))
    {
      std::cout << "T2 phi_0 " << phi_0 << " t " << s.time << " top front "
                << s.top_front << " (exact " << s.exact_top_front
                << ") bottom front " << s.bottom_front << " (exact "
                << s.exact_bottom_front << ") L1 error " << s.l1_error
                << " min " << s.min << " max " << s.max
                << ", at the output points " << s.output_min << ", "
                << s.output_max << ", mass drift " << s.mass_drift << std::endl;
      EXPECT_LT(std::abs(s.top_front - s.exact_top_front), 2. / n);
      EXPECT_LT(std::abs(s.bottom_front - s.exact_bottom_front), 2. / n);
      EXPECT_GT(s.min, -1e-12);
      EXPECT_LT(s.max, 1. + 1e-12);
      // every value written lies in [0, 1] too
      EXPECT_GT(s.output_min, -1e-12);
      EXPECT_LT(s.output_max, 1. + 1e-12);
      EXPECT_LT(s.mass_drift, 1e-12);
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
  /// `transport` is added to the parameters (a Transport subsection).
  double
  run_t3(const Manufactured         &m,
         const unsigned int          degree,
         const unsigned int          level,
         const double                dt,
         grainflow::LA::MPI::Vector *phi       = nullptr,
         const std::string          &transport = "")
  {
    TransportCase c(
      gravity_partition_parameters(m.q, m.D, degree) + transport,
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
    EXPECT_LE(dt, c.solver->step_limit());
    for (unsigned int k = 0; k < n_steps; ++k, c.time += dt)
      c.solver->advance(c.time, dt);
    exact.set_time(end_time);
    if (phi != nullptr)
      *phi = c.solver->solution();
    return c.solver->l2_error(exact);
  }



  /// || phi(dt) - phi_ref ||_L2 at t = 1/4 on 16 x 16 Q1 cells for dt =
  /// dt_0, dt_0 / 2, dt_0 / 4, each run with the Transport subsection
  /// `transport(dt)`, the reference phi_ref in the default scheme at dt_0 /
  /// `refinement`; printed after `label` with the two observed orders
  std::vector<double>
  step_differences(const Manufactured                       &m,
                   const double                              dt_0,
                   const double                              refinement,
                   const std::function<std::string(double)> &transport,
                   const std::string                        &label)
  {
    grainflow::LA::MPI::Vector reference, phi;
    run_t3(m, 1, 4, dt_0 / refinement, &reference);
    std::vector<double> differences;
    for (const double dt : {dt_0, dt_0 / 2, dt_0 / 4})
    {
      run_t3(m, 1, 4, dt, &phi, transport(dt));
      phi -= reference;
      differences.push_back(phi.l2_norm());
    }
    std::cout << label << ": differences " << differences[0] << ' '
              << differences[1] << ' ' << differences[2] << " orders "
              << observed_order(differences[0], differences[1]) << ' '
              << observed_order(differences[1], differences[2]) << std::endl;
    return differences;
  }

  /// the Transport subsection of one time integration at step `dt`
  std::function<std::string(double)>
  time_integration(const std::string &scheme)
  {
    return [scheme](const double dt)
    {
      std::ostringstream text;
      text << std::setprecision(17) << "subsection Transport\n"
           << " set Time integration = " << scheme << "\n"
           << " set Splitting interval = " << dt << "\nend\n";
      return text.str();
    };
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
  // from a run with a 64 times smaller step cancel the spatial error:
  // order 3 for SSP-RK3 (D = 0), 2 for IMEX ARS(2,3,2) (D > 0).
  for (const double D : {0., 0.01})
  {
    Manufactured m;
    m.D                    = D;
    m.omega                = 4.;
    const auto differences = step_differences(
      m,
      0.25 / 64,
      64,
      [](double)
      {
        return std::string();
      },
      "T3 time D " + std::to_string(D));
    EXPECT_GT(observed_order(differences[1], differences[2]),
              (D > 0. ? 2. : 3.) - 0.2);
  }
}



TEST(T3, SplitSchemeFirstOrderInItsInterval)
{
  // The same case with D > 0 in Lie splitting: SSP-RK3 sub-steps within
  // each interval, one backward-Euler diffusion solve at its end. Lie
  // splitting and backward Euler are both first order, so the difference
  // from the small-step IMEX reference falls at least as the interval.
  Manufactured m;
  m.D                    = 0.01;
  m.omega                = 4.;
  const auto differences = step_differences(m,
                                            0.25 / 16,
                                            256,
                                            time_integration("split"),
                                            "T3 split");
  EXPECT_GT(observed_order(differences[1], differences[2]), 1. - 0.2);
}



TEST(T3, ImplicitAdvectionOrderInTime)
{
  // The implicit advection (IMEX ARS(2,2,2), the flux linearly implicit
  // about phi* extrapolated to each stage's time) at Courant numbers u dt /
  // h of 0.5 to 2. Its semi-discrete system is the explicit schemes'
  // (A(phi) phi is their residual's flux terms), so the differences from a
  // small-step IMEX ARS(2,3,2) run are time error alone: second order,
  // ARS(2,2,2)'s, both where F is linear in phi (q = 0) and where its
  // coefficient (1 - phi*) V follows phi* (q > 0), phi* being second-order
  // accurate at each stage's time.
  for (const double q : {0., 0.5})
  {
    Manufactured m;
    m.q = q;
    m.D = 0.01;
    const auto differences
      = step_differences(m,
                         0.25 / 8,
                         256,
                         time_integration("implicit advection"),
                         "T3 implicit advection q " + std::to_string(q));
    EXPECT_GT(observed_order(differences[1], differences[2]), 2. - 0.2);
  }
}
