// The kinetic stress closures K1 and K2 (PHYSICS.md section 3) against
// closed forms worked out here: on the F1 chute fed the exact Bagnold flow
// (VALIDATION.md "K1/K2 closed forms on F1"), and K2 on a manufactured case
// whose isobars curve, where n . grad w = s and div(n w) = s differ.
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>

#include "common/transport_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

using grainflow::testing::make_periodic_strip;
using grainflow::testing::TransportCase;
using Field = grainflow::testing::FunctionWithGradient;

namespace
{
  // F1 (VALIDATION.md): glass-bead mu(I) (R5), theta = 25 deg, d = 2 mm,
  // h = 40 mm, f = 0.6, rho_p = 2500 kg/m^3.
  const double theta = 25. * M_PI / 180., g = 9.81, d = 2e-3, h = 0.04;
  const double f = 0.6, rho_p = 2500.;
  const double mu_s = std::tan(20.9 * M_PI / 180.);
  const double mu_2 = std::tan(32.76 * M_PI / 180.), I_0 = 0.279;
  const double I_theta
    = I_0 * (std::tan(theta) - mu_s) / (mu_2 - std::tan(theta));
  const double xi_v = 0.9;

  /// a mixture of identical 2 mm grains (d_mix, rho_b constant), S3 with the
  /// kinetic stress `model` (its subsection text in `model_entries`)
  std::string
  parameters(const std::string &model,
             const std::string &model_entries,
             const unsigned int degree)
  {
    std::ostringstream s;
    s << std::setprecision(17) << "subsection Mixture\n"
      << " set Solids fraction = " << f << "\n"
      << " set Particle diameters = " << d << ", " << d << "\n"
      << " set Particle densities = " << rho_p << ", " << rho_p << "\n"
      << " set Initial concentrations = 0.5, 0.5\n"
      << "end\n"
      << "subsection Transport\n set Degree = " << degree << "\nend\n"
      << "subsection Segregation\n"
      << " set Closure = kinetic stress partition\n"
      << " subsection Kinetic stress\n"
      << "  set Model = " << model << "\n"
      << model_entries << " end\n"
      << "end\n";
    return s.str();
  }

  /// the Bagnold flow of F1: p = f rho_p g cos(theta) (h - y), gdot =
  /// (I_theta / d) sqrt(f g cos(theta) (h - y)), u along x
  grainflow::transport::PrescribedFlowField<2>
  bagnold_flow()
  {
    const double c = f * g * std::cos(theta);
    auto velocity  = std::make_shared<dealii::FunctionFromFunctionObjects<2>>(
      std::vector<std::function<double(const dealii::Point<2> &)>>{
         [c](const dealii::Point<2> &p)
         {
          return 2. / 3. * I_theta / d * std::sqrt(c)
                 * (std::pow(h, 1.5) - std::pow(h - p[1], 1.5));
        },
         [](const dealii::Point<2> &)
         {
          return 0.;
        }});
    auto shear_rate = std::make_shared<Field>(
      [c](const dealii::Point<2> &p)
      {
        return I_theta / d * std::sqrt(c * (h - p[1]));
      },
      nullptr);
    auto pressure = std::make_shared<Field>(
      [c](const dealii::Point<2> &p)
      {
        return rho_p * c * (h - p[1]);
      },
      [c](const dealii::Point<2> &)
      {
        return dealii::Tensor<1, 2>({0., -rho_p * c});
      });
    return grainflow::transport::PrescribedFlowField<2>(velocity,
                                                        shear_rate,
                                                        pressure);
  }

  /// ||<v'v'>_h - w|| / ||w||, <v'v'>_h = sigma_k / rho_b (rho_b uniform)
  double
  relative_error(const TransportCase                                   &c,
                 const std::function<double(const dealii::Point<2> &)> &w,
                 const double bulk_density)
  {
    const auto         &solver = *c.solver;
    const unsigned int  degree = solver.dof_handler().get_fe().degree;
    dealii::FEValues<2> values(c.mapping,
                               solver.dof_handler().get_fe(),
                               dealii::QGauss<2>(degree + 4),
                               dealii::update_values
                                 | dealii::update_quadrature_points
                                 | dealii::update_JxW_values);
    std::vector<double> sigma(values.n_quadrature_points);
    double              error = 0., norm = 0.;
    for (const auto &cell : solver.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
      {
        values.reinit(cell);
        values.get_function_values(solver.kinetic_stress(), sigma);
        for (unsigned int q = 0; q < sigma.size(); ++q)
        {
          const double exact = w(values.quadrature_point(q));
          error += std::pow(sigma[q] / bulk_density - exact, 2) * values.JxW(q);
          norm += exact * exact * values.JxW(q);
        }
      }
    return std::sqrt(dealii::Utilities::MPI::sum(error, MPI_COMM_WORLD)
                     / dealii::Utilities::MPI::sum(norm, MPI_COMM_WORLD));
  }

  /// the last error of a refinement sequence, and its order
  void
  report(const std::string &what, const std::vector<double> &errors)
  {
    std::cout << what << ": relative L2 error " << errors.back();
    if (errors.size() > 1)
      std::cout << ", order "
                << std::log2(errors[errors.size() - 2] / errors.back());
    std::cout << std::endl;
  }

  const dealii::Tensor<1, 2> chute_gravity({g * std::sin(theta),
                                            -g *std::cos(theta)});

  /// K2 on the F1 strip of `n` cells: w(y) = (xi_v^2/2)(I_theta^2/d) f g
  /// cos(theta) (h y - y^2/2), the integral of (xi_v^2/2) d gdot^2 from the
  /// base (VALIDATION.md)
  double
  geometric_error_on_f1(const unsigned int n, const unsigned int degree)
  {
    std::ostringstream entries;
    entries << std::setprecision(17)
            << "  subsection Geometric\n   set xi_v = " << xi_v << "\n  end\n";
    TransportCase c(
      parameters("geometric", entries.str(), degree),
      [&](auto &tria)
      {
        make_periodic_strip(tria, h, n);
      },
      chute_gravity);
    c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(0.5));
    c.solver->set_flow(bagnold_flow());
    return relative_error(
      c,
      [](const dealii::Point<2> &p)
      {
        const double y = p[1];
        return 0.5 * xi_v * xi_v * I_theta * I_theta / d * f * g
               * std::cos(theta) * (h * y - 0.5 * y * y);
      },
      f * rho_p);
  }
} // namespace



TEST(K1, ClosedFormOnTheBagnoldChute)
{
  // K1: <v'v'> = (p/rho_p) a_k I^n_k with I = I_theta at every depth, so
  // <v'v'> = a_k I_theta^n_k f g cos(theta) (h - y): linear in y, which Q1
  // holds exactly
  const double       a_k = 0.4, n_k = 1.5;
  std::ostringstream entries;
  entries << std::setprecision(17) << "  subsection Local\n   set a_k = " << a_k
          << "\n   set n_k = " << n_k << "\n  end\n";
  TransportCase c(
    parameters("local", entries.str(), 1),
    [&](auto &tria)
    {
      make_periodic_strip(tria, h, 16);
    },
    chute_gravity);
  c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(0.5));
  c.solver->set_flow(bagnold_flow());
  const double error = relative_error(
    c,
    [&](const dealii::Point<2> &p)
    {
      return a_k * std::pow(I_theta, n_k) * f * g * std::cos(theta)
             * (h - p[1]);
    },
    f * rho_p);
  std::cout << "K1 on F1 (16 Q1 cells): relative L2 error " << error
            << std::endl;
  EXPECT_LT(error, 1e-12);
}



TEST(K2, ClosedFormOnTheBagnoldChute)
{
  // Q2 holds the quadratic w exactly (upwind DG is consistent and its
  // solution unique, so a w in the space is the discrete solution)
  const double q2 = geometric_error_on_f1(8, 2);
  std::cout << "K2 on F1, 8 Q2 cells: relative L2 error " << q2 << std::endl;
  EXPECT_LT(q2, 1e-10);

  // Q1: order p + 1 = 2 for a smooth solution on a Cartesian mesh
  // (Lesaint & Raviart 1974)
  std::vector<double> errors;
  for (const unsigned int n : {8u, 16u, 32u, 64u})
  {
    errors.push_back(geometric_error_on_f1(n, 1));
    report("K2 on F1, " + std::to_string(n) + " Q1 cells", errors);
  }
  for (unsigned int k = 1; k < errors.size(); ++k)
  {
    const double order = std::log2(errors[k - 1] / errors[k]);
    EXPECT_GT(order, 1.8);
    EXPECT_LT(order, 2.2);
  }
}



TEST(K2, CurvedIsobarsManufactured)
{
  // On the unit square, p = p0 (2 - y - a x^2): the isobars are parabolas,
  // n = -grad p/|grad p| = (2 a x, 1)/sqrt(1 + 4 a^2 x^2), div n != 0. The
  // exact w = (1 - e^{-2y})(1 + x^2) vanishes on the only inflow side
  // (y = 0; on x = 0 n is tangent), and
  //   s = n . grad w = [4 a x^2 (1 - e^{-2y}) + 2 e^{-2y} (1 + x^2)]
  //                    / sqrt(1 + 4 a^2 x^2) >= 0
  // is the K2 source (xi_v^2/2) d gdot^2 for gdot = sqrt(2 s/(xi_v^2 d)).
  // A solver of div(n w) = s converges to another function.
  const double a = 0.5, p0 = 1000.;
  const auto   source = [a](const dealii::Point<2> &p)
  {
    const double x = p[0], e = std::exp(-2. * p[1]);
    return (4. * a * x * x * (1. - e) + 2. * e * (1. + x * x))
           / std::sqrt(1. + 4. * a * a * x * x);
  };
  const auto exact = [](const dealii::Point<2> &p)
  {
    return (1. - std::exp(-2. * p[1])) * (1. + p[0] * p[0]);
  };
  std::ostringstream entries;
  entries << std::setprecision(17)
          << "  subsection Geometric\n   set xi_v = " << xi_v << "\n  end\n";

  std::vector<double> errors;
  for (const unsigned int n : {8u, 16u, 32u, 64u})
  {
    TransportCase c(
      parameters("geometric", entries.str(), 1),
      [&](auto &tria)
      {
        dealii::GridGenerator::subdivided_hyper_cube(tria, n, 0., 1.);
      },
      dealii::Tensor<1, 2>({0., -g}));
    c.solver->set_concentration(dealii::Functions::ConstantFunction<2>(0.5));
    auto shear_rate = std::make_shared<Field>(
      [&](const dealii::Point<2> &p)
      {
        return std::sqrt(2. * source(p) / (xi_v * xi_v * d));
      },
      nullptr);
    auto pressure = std::make_shared<Field>(
      [&](const dealii::Point<2> &p)
      {
        return p0 * (2. - p[1] - a * p[0] * p[0]);
      },
      [&](const dealii::Point<2> &p)
      {
        return dealii::Tensor<1, 2>({-2. * a * p0 * p[0], -p0});
      });
    c.solver->set_flow(grainflow::transport::PrescribedFlowField<2>(nullptr,
                                                                    shear_rate,
                                                                    pressure));
    errors.push_back(relative_error(c, exact, f * rho_p));
    report("K2 curved isobars, " + std::to_string(n) + "^2 Q1 cells", errors);
  }
  // order p + 1 = 2 (smooth w; the mesh is Cartesian, n is not aligned
  // with it, so allow the p + 1/2 of the general estimate as the floor)
  for (unsigned int k = 1; k < errors.size(); ++k)
    EXPECT_GT(std::log2(errors[k - 1] / errors[k]), 1.5);
}
