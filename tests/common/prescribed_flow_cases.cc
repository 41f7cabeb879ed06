#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include "common/prescribed_flow_cases.h"
#include "common/transport_case.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace grainflow
{
  namespace testing
  {
    namespace
    {
      const dealii::Tensor<1, 2> down({0., -1.});

      /// min and max of phi at the points DataOut evaluates with 2
      /// subdivisions per cell (the VTU and HDF5 output)
      std::pair<double, double>
      output_point_bounds(const TransportCase &c)
      {
        const auto         &dofs = c.solver->dof_handler();
        dealii::FEValues<2> values(c.mapping,
                                   dofs.get_fe(),
                                   dealii::QIterated<2>(dealii::QTrapezoid<1>(),
                                                        2),
                                   dealii::update_values);
        std::vector<double> phi(values.n_quadrature_points);
        double lower = std::numeric_limits<double>::max(), upper = -lower;
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned())
          {
            values.reinit(cell);
            values.get_function_values(c.solver->solution(), phi);
            for (const double v : phi)
            {
              lower = std::min(lower, v);
              upper = std::max(upper, v);
            }
          }
        return {dealii::Utilities::MPI::min(lower, MPI_COMM_WORLD),
                dealii::Utilities::MPI::max(upper, MPI_COMM_WORLD)};
      }
    } // namespace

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
        std::tie(s.min, s.max)               = c.solver->bounds();
        std::tie(s.output_min, s.output_max) = output_point_bounds(c);
        s.mass_drift = std::abs(c.solver->total_mass() - mass_0) / mass_0;
        snapshots.push_back(s);
      }
      return snapshots;
    }
  } // namespace testing
} // namespace grainflow
