// Diffusion where grains rearrange (PHYSICS.md section 2, "Diffusion
// models"): in a disc turning as a solid body, the shear-rate and the
// kinetic-stress diffusion vanish, so a concentration pattern is carried
// round as the scheme carries it at D = 0; seed 003's constant d/c_D mixes
// it.
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>

#include "common/transport_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using grainflow::testing::TransportCase;

namespace
{
  // seed 003's drum: R = 36 mm at 16 rpm
  const double R = 0.036, Omega = 16. * 2. * M_PI / 60., g = 9.81;
  const double rho_b = 0.6 * 2500.;

  /// the initial pattern: a blob of species 0 off the axis, 8 mm wide
  double
  pattern(const dealii::Point<2> &x)
  {
    const dealii::Point<2> centre(0.015, 0.);
    return 0.5 + 0.4 * std::exp(-x.distance_square(centre) / (2. * 64e-6));
  }

  /// ||phi(t) - phi_0(rotated back by Omega t)||_L2 over r < 0.8 R: the
  /// polygonal boundary cuts the circular streamlines, and what that does
  /// next to it is the same for every D
  double
  rotation_error(const TransportCase &c, const double t)
  {
    const auto         &dofs = c.solver->dof_handler();
    dealii::FEValues<2> values(c.mapping,
                               dofs.get_fe(),
                               dealii::QGauss<2>(4),
                               dealii::update_values
                                 | dealii::update_quadrature_points
                                 | dealii::update_JxW_values);
    std::vector<double> phi(values.n_quadrature_points);
    double              error = 0.;
    const double        a = -Omega * t, ca = std::cos(a), sa = std::sin(a);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        values.reinit(cell);
        values.get_function_values(c.solver->solution(), phi);
        for (unsigned int q = 0; q < phi.size(); ++q)
        {
          const auto &x = values.quadrature_point(q);
          if (x.norm() > 0.8 * R)
            continue;
          const dealii::Point<2> back(ca * x[0] - sa * x[1],
                                      sa * x[0] + ca * x[1]);
          error += std::pow(phi[q] - pattern(back), 2) * values.JxW(q);
        }
      }
    return std::sqrt(dealii::Utilities::MPI::sum(error, MPI_COMM_WORLD));
  }

  /// phi after `end_time` in the turning disc with the diffusion entries
  double
  run_rotation(const std::string &diffusion, const double end_time)
  {
    const std::string parameters
      = "subsection Mixture\n"
        " set Particle diameters = 2e-3, 2e-3\n"
        " set Particle densities = 2500, 2500\n"
        " set Initial concentrations = 0.5, 0.5\n"
        "end\n"
        "subsection Transport\n set Degree = 1\nend\n"
        "subsection Segregation\n"
        " set Closure = kinetic stress partition\n"
        " subsection Kinetic stress partition\n"
        "  set b_k = 0\n"
        " end\n"
        " subsection Kinetic stress\n  set Model = geometric\n end\n"
        + diffusion + "end\n";
    TransportCase c(
      parameters,
      [](auto &tria)
      {
        dealii::GridGenerator::hyper_ball(tria, dealii::Point<2>(), R);
        tria.refine_global(3);
      },
      dealii::Tensor<1, 2>({0., -g}));
    auto velocity = std::make_shared<dealii::FunctionFromFunctionObjects<2>>(
      std::vector<std::function<double(const dealii::Point<2> &)>>{
        [](const dealii::Point<2> &x)
        {
          return -Omega * x[1];
        },
        [](const dealii::Point<2> &x)
        {
          return Omega * x[0];
        }});
    // lithostatic pressure under a level surface at y = R: the direction of
    // K2's accumulation; the shear rate of a solid-body rotation is zero
    auto pressure = std::make_shared<grainflow::testing::FunctionWithGradient>(
      [](const dealii::Point<2> &x)
      {
        return rho_b * g * (R - x[1]);
      },
      [](const dealii::Point<2> &)
      {
        return dealii::Tensor<1, 2>({0., -rho_b * g});
      });
    c.solver->set_concentration(dealii::ScalarFunctionFromFunctionObject<2>(
      [](const dealii::Point<2> &x)
      {
        return pattern(x);
      }));
    c.solver->set_flow(grainflow::transport::PrescribedFlowField<2>(velocity,
                                                                    nullptr,
                                                                    pressure));
    c.run_to(end_time);
    return rotation_error(c, end_time);
  }
} // namespace



TEST(SolidBody, AgitationDiffusionLeavesARigidBedUnmixed)
{
  const double t = 10.;
  const double none
    = run_rotation(" subsection Kinetic stress partition\n  set d = 0\n end\n",
                   t);
  const double shear_rate
    = run_rotation(" subsection Diffusion\n  set Model = shear rate\n end\n",
                   t);
  const double kinetic = run_rotation(
    " subsection Diffusion\n  set Model = kinetic stress\n end\n",
    t);
  const double constant = run_rotation("", t);
  std::cout << "solid-body rotation, 10 s: L2 distance to the rotated pattern "
            << none << " at D = 0 (the scheme's own), " << shear_rate
            << " with D = C gdot d^2, " << kinetic << " with D ~ sigma_k, "
            << constant << " with seed 003's constant d/c_D" << std::endl;
  // the agitation models add nothing to what the scheme does at D = 0
  EXPECT_LT(shear_rate, 1.01 * none);
  EXPECT_LT(kinetic, 1.01 * none);
}
