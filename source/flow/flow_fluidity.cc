#include <deal.II/fe/fe_values.h>

#include <grainflow/core/input_error.h>
#include <grainflow/flow/flow_solver.h>

#include <deal.II/base/quadrature_lib.h>

#include <cmath>

namespace grainflow
{
  namespace flow
  {
    template <int dim>
    rheology::ViscosityEvaluation
    FlowSolver<dim>::viscosity_at(const double shear_rate,
                                  const double pressure,
                                  const double diameter,
                                  const double density,
                                  const double g) const
    {
      if (fluidity != nullptr && fluidity->has_solution())
        return active_viscosity->evaluate_with_fluidity(shear_rate,
                                                        pressure,
                                                        diameter,
                                                        density,
                                                        g);
      return active_viscosity->evaluate(shear_rate,
                                        pressure,
                                        diameter,
                                        density);
    }



    template <int dim>
    double
    FlowSolver<dim>::update_fluidity()
    {
      using namespace dealii;
      TimerOutput::Scope               t(timer, "flow: nonlocal fluidity");
      const FEValuesExtractors::Vector velocities(0);
      const FEValuesExtractors::Scalar pressure_extractor(dim);
      std::vector<Tensor<2, dim>>      gradients;
      std::vector<double>              pressures, g;
      // the stress ratio mu = |tau| / p of the current iterate, with the
      // viscosity it was solved with (the local law before the first g),
      // as the cell's ratio of the means of |tau| = eta gdot and of p: the
      // pointwise eta gdot / p of a boundary layer that Q2 resolves only in
      // the mean is not the stress, and read at the wall it fed back into
      // g_w = beta g_loc(mu_w) from one iteration to the next
      const QGauss<dim>   cell_quadrature(fe.degree + 1);
      FEValues<dim>       cell_values(mapping_q,
                                fe,
                                cell_quadrature,
                                update_values | update_gradients
                                  | update_JxW_values);
      std::vector<double> diameter, density;
      const auto          state
        = [&](const typename Triangulation<dim>::active_cell_iterator &cell,
              const Quadrature<dim>   &quadrature,
              rheology::FluidityInput &input)
      {
        const typename DoFHandler<dim>::active_cell_iterator
          flow_cell(&triangulation, cell->level(), cell->index(), &dofs);
        cell_values.reinit(flow_cell);
        const unsigned int n_q = cell_quadrature.size();
        gradients.resize(n_q);
        pressures.resize(n_q);
        cell_values[velocities].get_function_gradients(ghosted_solution,
                                                       gradients);
        cell_values[pressure_extractor].get_function_values(ghosted_solution,
                                                            pressures);
        composition.mixture_properties(cell,
                                       cell_quadrature,
                                       diameter,
                                       density);
        if (fluidity->has_solution())
          fluidity->values(cell, cell_quadrature.get_points(), g);
        else
          g.assign(n_q, 0.);
        double stress = 0., pressure = 0.;
        for (unsigned int q = 0; q < n_q; ++q)
        {
          const auto   D          = symmetrize(gradients[q]);
          const double shear_rate = std::sqrt(2. * D * D);
          const auto   eval       = viscosity_at(shear_rate,
                                         pressures[q],
                                         diameter[q],
                                         density[q],
                                         g[q]);
          stress += eval.viscosity * eval.regularised_shear_rate
                    * cell_values.JxW(q);
          pressure
            += viscosity.regularisation.floored_pressure(pressures[q]).first
               * cell_values.JxW(q);
        }
        const double friction = stress / pressure;

        // the pressure and mixture at the points asked for: the cell's own
        // quadrature's values, or (a wall face) evaluated there
        input.friction.assign(quadrature.size(), friction);
        if (quadrature.get_points() == cell_quadrature.get_points())
        {
          input.pressure = pressures;
          input.diameter = diameter;
          input.density  = density;
          return;
        }
        FEValues<dim> values(mapping_q, fe, quadrature, update_values);
        values.reinit(flow_cell);
        input.pressure.resize(quadrature.size());
        values[pressure_extractor].get_function_values(ghosted_solution,
                                                       input.pressure);
        composition.mixture_properties(cell,
                                       quadrature,
                                       input.diameter,
                                       input.density);
      };
      return fluidity->solve(state);
    }



    template <int dim>
    void
    FlowSolver<dim>::iterate_fluidity(NonlinearSolveStatistics &stats)
    {
      if (fluidity == nullptr)
        return;
      const auto &k = viscosity.local_fluidity().parameters;
      for (unsigned int i = 0; i < k.maximum_iterations; ++i)
      {
        const double change = update_fluidity();
        ++stats.fluidity_iterations;
        pcout << "    nonlocal fluidity " << i + 1 << ": |dg|/|g| = " << change
              << " (" << fluidity->last_iterations() << " CG iterations)"
              << std::endl;
        // the flow with this g; Newton from the last flow, which is near
        solve_nonlinear(parameters.nonlinear_tolerance, false, stats);
        if (change < k.tolerance)
          return;
      }
      throw NumericalFailure(
        "the steady flow and the nonlocal fluidity (K4) did not reach a "
        "fixed point in Rheology/Nonlocal fluidity/Maximum iterations");
    }



    template <int dim>
    const rheology::NonlocalFluidity<dim> *
    FlowSolver<dim>::nonlocal_fluidity() const
    {
      return fluidity.get();
    }



    template rheology::ViscosityEvaluation
    FlowSolver<2>::viscosity_at(const double,
                                const double,
                                const double,
                                const double,
                                const double) const;
    template double
    FlowSolver<2>::update_fluidity();
    template void
    FlowSolver<2>::iterate_fluidity(NonlinearSolveStatistics &);
    template const rheology::NonlocalFluidity<2> *
    FlowSolver<2>::nonlocal_fluidity() const;
  } // namespace flow
} // namespace grainflow
