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

  /// T1: phi(z) = e^{Pe z/h} / (C + e^{Pe z/h}).
  class GrayChugunovProfile : public dealii::Function<2>
  {
  public:
    GrayChugunovProfile(const double Pe, const double phi_0, const double h)
        : Pe(Pe)
        , h(h)
        , C((std::exp(Pe) - std::exp(Pe * phi_0)) / (std::exp(Pe * phi_0) - 1.))
    {
    }
    double
    value(const dealii::Point<2> &p, const unsigned int = 0) const override
    {
      const double e = std::exp(Pe * p[1] / h);
      return e / (C + e);
    }

  private:
    const double Pe, h, C;
  };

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
    return {c.solver->l2_error(GrayChugunovProfile(Pe, phi_0, h)),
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
        // round-off: a few ulp per step
        EXPECT_LT(r.mass_drift, 1e-15 * r.steps);
      }
      const double order
        = observed_order(errors[errors.size() - 2], errors.back());
      std::cout << "T1 Pe " << Pe << " phi_0 " << phi_0 << " order " << order
                << std::endl;
    }
}
