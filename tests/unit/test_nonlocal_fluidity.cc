// The nonlocal fluidity K4 (PHYSICS.md; Henann & Kamrin, PNAS 2013): its
// pointwise relations from the equations, and its two solvers (the finite
// elements of the flow and the 1D profile of the calibration) against the
// closed-form solution of a uniform layer.
#include <deal.II/base/quadrature.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>

#include <grainflow/calibration/nonlocal_fit.h>
#include <grainflow/rheology/friction_law.h>
#include <grainflow/rheology/local_fluidity.h>
#include <grainflow/rheology/nonlocal_fluidity.h>
#include <grainflow/rheology/viscosity.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

using namespace grainflow;
using namespace grainflow::rheology;

namespace
{
  // glass beads, PHYSICS.md R5
  const double mu_s = 0.3819, mu_2 = 0.6435, I_0 = 0.279;
  const double d = 2e-3, rho = 2500.;

  NonlocalFluidityParameters
  k4(const double A, const double beta)
  {
    NonlocalFluidityParameters k;
    k.enabled             = true;
    k.amplitude           = A;
    k.wall_fluidity_ratio = beta;
    return k;
  }

  /**
   * -xi^2 g'' + g = g_loc on (0, H), uniform xi and g_loc, g' = 0 at H and
   * at z = 0 the Robin condition -xi^2 g' + kappa (g - g_w) = 0 (kappa =
   * infinity: g = g_w): g = g_loc + C cosh((H - z)/xi) with
   * C = kappa (g_w - g_loc) / (kappa cosh(H/xi) + xi sinh(H/xi)).
   */
  double
  uniform_layer(const double z,
                const double H,
                const double xi,
                const double g_loc,
                const double g_w,
                const double kappa)
  {
    const double C
      = std::isinf(kappa)
          ? (g_w - g_loc) / std::cosh(H / xi)
          : kappa * (g_w - g_loc)
              / (kappa * std::cosh(H / xi) + xi * std::sinh(H / xi));
    return g_loc + C * std::cosh((H - z) / xi);
  }
} // namespace

TEST(NonlocalFluidity, LocalRelationsFollowTheEquations)
{
  const JopFrictionLaw law(mu_s, mu_2, I_0);
  const LocalFluidity  fluidity(law, k4(0.48, 3.), 1e-3);
  const double         mu = 0.5, p = 200.;
  // mu(I) inverted by hand: I = I_0 (mu - mu_s)/(mu_2 - mu)
  const double I = I_0 * (mu - mu_s) / (mu_2 - mu);
  EXPECT_NEAR(fluidity.local_inertial_number(mu), I, 1e-12);
  // gdot = mu g where the flow is local, gdot = I sqrt(p/rho)/d (R2)
  const double g_loc = I * std::sqrt(p / rho) / (d * mu);
  EXPECT_NEAR(fluidity.local_fluidity(mu, p, d, rho), g_loc, 1e-10 * g_loc);
  EXPECT_EQ(fluidity.local_fluidity(0.9 * mu_s, p, d, rho), 0.);
  EXPECT_NEAR(fluidity.cooperativity_length(mu, d),
              0.48 * d / std::sqrt(mu - mu_s),
              1e-15);
  // below mu_s too: xi = A d / sqrt(|mu - mu_s|)
  EXPECT_NEAR(fluidity.cooperativity_length(mu_s - 0.04, d),
              0.48 * d / 0.2,
              1e-15);
  EXPECT_NEAR(fluidity.wall_fluidity(mu, p, d, rho), 3. * g_loc, 1e-9);

  // eta = p / g, and the stress ratio it gives
  const MixtureViscosity viscosity(std::make_shared<JopFrictionLaw>(law),
                                   Regularisation{1e-6, 1e-3, 1e8},
                                   k4(0.48, 3.));
  const auto eval = viscosity.evaluate_with_fluidity(30., p, d, rho, g_loc);
  EXPECT_NEAR(eval.viscosity, p / g_loc, 1e-9 * p / g_loc);
  EXPECT_NEAR(eval.friction, 30. / g_loc, 1e-6);
  EXPECT_EQ(eval.viscosity_shear_rate_derivative_over_shear_rate, 0.);
  EXPECT_NEAR(eval.viscosity_pressure_derivative, 1. / g_loc, 1e-12);
  // no fluidity: the cap
  EXPECT_EQ(viscosity.evaluate_with_fluidity(30., p, d, rho, 0.).viscosity,
            1e8);
}

TEST(NonlocalFluidity, ProfileSolverMatchesTheUniformLayer)
{
  const JopFrictionLaw         law(mu_s, mu_2, I_0);
  const double                 mu = 0.5, p = 100., H = 0.02;
  const LocalFluidity          fluidity(law, k4(0.6, 4.), 1e-3);
  calibration::FluidityProfile profile;
  profile.top = H;
  for (unsigned int k = 0; k < 20; ++k)
  {
    profile.z.push_back((k + 0.5) * H / 20.);
    profile.friction.push_back(mu);
    profile.pressure.push_back(p);
    profile.diameter.push_back(d);
    profile.density.push_back(rho);
    profile.shear_rate.push_back(0.);
  }
  const double xi = 0.6 * d / std::sqrt(mu - mu_s);
  const double g_loc
    = I_0 * (mu - mu_s) / (mu_2 - mu) * std::sqrt(p / rho) / (d * mu);
  const std::vector<double> gdot
    = calibration::nonlocal_shear_rate(profile, fluidity, 2001);
  for (unsigned int k = 0; k < profile.z.size(); ++k)
  {
    const double exact
      = mu * uniform_layer(profile.z[k], H, xi, g_loc, 4. * g_loc, INFINITY);
    EXPECT_NEAR(gdot[k], exact, 1e-5 * exact) << "z = " << profile.z[k];
  }
}

TEST(NonlocalFluidity, FiniteElementsConvergeToTheUniformLayer)
{
  using namespace dealii;
  const JopFrictionLaw law(mu_s, mu_2, I_0);
  const double         mu = 0.5, p = 100., H = 0.02;
  const LocalFluidity  fluidity(law, k4(0.6, 4.), 1e-3);
  const double         xi = 0.6 * d / std::sqrt(mu - mu_s);
  const double         g_loc
    = I_0 * (mu - mu_s) / (mu_2 - mu) * std::sqrt(p / rho) / (d * mu);
  const auto state = [&](const NonlocalFluidity<2>::CellIterator &,
                         const Quadrature<2> &quadrature,
                         FluidityInput       &input)
  {
    for (unsigned int q = 0; q < quadrature.size(); ++q)
    {
      input.friction[q] = mu;
      input.pressure[q] = p;
      input.diameter[q] = d;
      input.density[q]  = rho;
    }
  };
  // the largest relative error at points inside the cells, against the
  // Robin problem the penalty solves (kappa = 10 (k+1)^2 xi^2 / h) and
  // against g = g_w at the wall
  const auto errors = [&](const unsigned int n_cells)
  {
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    // a strip 4 H long; boundary 2 the base
    GridGenerator::subdivided_hyper_rectangle(tria,
                                              {8, n_cells},
                                              Point<2>(0., 0.),
                                              Point<2>(4. * H, H),
                                              true);
    const MappingQ<2>   mapping(2);
    NonlocalFluidity<2> field(fluidity, tria, mapping, 2, {}, {2});
    field.setup();
    EXPECT_EQ(field.solve(state), 1.);
    // the same state again: the same g
    EXPECT_LT(field.solve(state), 1e-12);
    const double kappa = 90. * xi * xi / (H / n_cells);
    double       robin = 0., dirichlet = 0.;
    for (const auto &cell : tria.active_cell_iterators())
    {
      const std::vector<Point<2>> unit
        = {Point<2>(0.5, 0.), Point<2>(0.3, 0.7)};
      std::vector<double> g;
      field.values(cell, unit, g);
      for (unsigned int k = 0; k < unit.size(); ++k)
      {
        const double z = mapping.transform_unit_to_real_cell(cell, unit[k])[1];
        const double exact = uniform_layer(z, H, xi, g_loc, 4. * g_loc, kappa);
        robin              = std::max(robin, std::abs(g[k] - exact) / exact);
        const double wall
          = uniform_layer(z, H, xi, g_loc, 4. * g_loc, INFINITY);
        dirichlet = std::max(dirichlet, std::abs(g[k] - wall) / wall);
      }
    }
    return std::make_pair(robin, dirichlet);
  };
  const auto coarse = errors(16), fine = errors(32);
  std::cout << "Q2 on h = " << H / 16 / xi << " and " << H / 32 / xi
            << " xi: " << coarse.first << ", " << fine.first << " (Robin); "
            << coarse.second << ", " << fine.second << " (g = g_w)"
            << std::endl;
  // Q2: third order in the values
  EXPECT_GT(std::log2(coarse.first / fine.first), 2.5);
  EXPECT_LT(fine.first, 1e-4);
  // the penalty's departure from g = g_w is O(h / (90 xi)) of the wall jump
  EXPECT_LT(fine.second, 5e-3);
}
