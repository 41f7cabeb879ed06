#include <deal.II/base/function.h>

#include "common/prescribed_flow_cases.h"
#include "common/transport_case.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace grainflow
{
  namespace testing
  {
    namespace
    {
      const dealii::Tensor<1, 2> down({0., -1.});
    }

    std::string
    gravity_partition_parameters(const double       q,
                                 const double       D,
                                 const unsigned int degree)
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



    T1Result
    run_t1(const double       Pe,
           const double       phi_0,
           const unsigned int n_cells,
           const unsigned int degree)
    {
      const double  h = 1., q = 1.;
      TransportCase c(
        gravity_partition_parameters(q, q * h / Pe, degree),
        [&](auto &tria)
        {
          make_periodic_strip(tria, h, n_cells);
        },
        down);
      c.solver->set_flow(
        transport::PrescribedFlowField<2>(nullptr, nullptr, nullptr));
      c.solver->set_concentration(
        dealii::Functions::ConstantFunction<2>(phi_0));
      const double       mass_0 = c.solver->total_mass();
      const unsigned int steps  = c.run_to_steady(1e-7 * q / h, 50. * h / q);
      return {c.solver->l2_error(LogisticProfile(Pe, phi_0, h)),
              std::abs(c.solver->total_mass() - mass_0) / mass_0,
              steps};
    }



    std::vector<T2Snapshot>
    run_t2(const double               phi_0,
           const unsigned int         n_cells,
           const unsigned int         degree,
           const std::vector<double> &times)
    {
      // a pure-large layer grows from the top at q phi_0, a pure-small one
      // from the base at q (1 - phi_0); from t = h/q on one stationary
      // shock at z = h (1 - phi_0)
      const double  h = 1., q = 1.;
      TransportCase c(
        gravity_partition_parameters(q, 0., degree),
        [&](auto &tria)
        {
          make_periodic_strip(tria, h, n_cells);
        },
        down);
      c.solver->set_flow(transport::PrescribedFlowField<2>(
        std::make_shared<dealii::Functions::ConstantFunction<2>>(
          std::vector<double>{1., 0.}),
        nullptr,
        nullptr));
      c.solver->set_concentration(
        dealii::Functions::ConstantFunction<2>(phi_0));
      const double mass_0 = c.solver->total_mass();

      const unsigned int            n_samples = 4000;
      std::vector<dealii::Point<2>> line;
      for (unsigned int k = 0; k < n_samples; ++k)
        line.emplace_back(0.5 * h / n_cells, h * (k + 0.5) / n_samples);

      std::vector<T2Snapshot> snapshots;
      unsigned int            steps = 0;
      for (const double t : times)
      {
        steps += c.run_to(t);
        T2Snapshot s;
        s.steps           = steps;
        s.time            = t;
        s.exact_top_front = t < h / q ? h - q * phi_0 * t : h * (1. - phi_0);
        s.exact_bottom_front
          = t < h / q ? q * (1. - phi_0) * t : h * (1. - phi_0);
        const auto values = c.solver->point_values(line);
        // top front: the highest sample below (1 + phi_0)/2, scanning down;
        // bottom front: the lowest sample above phi_0/2, scanning up
        s.top_front = 0.;
        for (int k = n_samples - 1; k >= 0; --k)
          if (values[k] < 0.5 * (1. + phi_0))
          {
            s.top_front = line[k][1];
            break;
          }
        s.bottom_front = h;
        for (unsigned int k = 0; k < n_samples; ++k)
          if (values[k] > 0.5 * phi_0)
          {
            s.bottom_front = line[k][1];
            break;
          }
        s.l1_error = 0.;
        for (unsigned int k = 0; k < n_samples; ++k)
        {
          const double z     = line[k][1];
          const double exact = z > s.exact_top_front      ? 1.
                               : z < s.exact_bottom_front ? 0.
                                                          : phi_0;
          s.l1_error += std::abs(values[k] - exact) * h / n_samples;
        }
        std::tie(s.min, s.max) = c.solver->bounds();
        s.mass_drift = std::abs(c.solver->total_mass() - mass_0) / mass_0;
        snapshots.push_back(s);
      }
      return snapshots;
    }
  } // namespace testing
} // namespace grainflow
