#include <grainflow/core/input_error.h>
#include <grainflow/simulator/flow_stepper.h>

#include <cmath>

#include <limits>

namespace grainflow
{
  namespace simulator
  {
    template <int dim>
    FlowStepper<dim>::FlowStepper(flow::FlowSolver<dim>        &flow,
                                  flow::FreeSurfaceMesh        *free_surface,
                                  TimeControl                  &time_control,
                                  const TimeSteppingParameters &parameters,
                                  dealii::ConditionalOStream   &pcout,
                                  dealii::TimerOutput          &timer)
        : flow(flow)
        , free_surface(free_surface)
        , time_control(time_control)
        , parameters(parameters)
        , pcout(pcout)
        , timer(timer)
    {
    }



    template <int dim>
    double
    FlowStepper<dim>::advance(
      std::vector<flow::NonlinearSolveStatistics> &solves,
      unsigned int                                &rejected,
      const Hooks                                 &hooks)
    {
      if (free_surface && hooks.before_motion)
        hooks.before_motion();
      // the surface's stable step, at the velocity the step starts from:
      // the flow's step is cut to it, or the surface sub-cycles within it
      double surface_step = std::numeric_limits<double>::infinity();
      if (free_surface && parameters.surface_courant_number > 0.)
        surface_step
          = parameters.surface_courant_number
            / std::max(free_surface->surface_advection_rate(flow.dof_handler(),
                                                            flow.solution()),
                       std::numeric_limits<double>::min());
      const double flow_limit = parameters.surface_subcycling
                                  ? std::numeric_limits<double>::infinity()
                                  : surface_step;
      while (true)
      {
        const double       dt = time_control.next_step(flow_limit);
        const unsigned int substeps
          = std::isfinite(surface_step)
              ? std::max(1u,
                         static_cast<unsigned int>(
                           std::ceil(dt / surface_step * (1. - 1e-12))))
              : 1u;
        try
        {
          if (free_surface)
          {
            dealii::TimerOutput::Scope t(timer, "free surface: mesh motion");
            free_surface->advance(flow.dof_handler(),
                                  flow.solution(),
                                  dt,
                                  substeps);
            flow.mesh_moved();
            flow.set_mesh_velocity(free_surface->dof_handler(),
                                   free_surface->mesh_velocity());
          }
          solves.push_back(flow.solve_time_step(dt));
          const double error = solves.back().time_error;
          if (!time_control.accurate(dt, error))
          {
            // too large an error: back to the start of the step, smaller
            flow.reject_last_step();
            if (free_surface)
            {
              free_surface->undo_last_step();
              flow.mesh_moved();
            }
            ++rejected;
            pcout << "  step rejected (error estimate " << error
                  << "); retrying with dt = "
                  << time_control.next_step(flow_limit) << " s" << std::endl;
            continue;
          }
        }
        catch (const NumericalFailure &failure)
        {
          // the flow solver has gone back to the start of the step; the
          // mesh follows
          if (free_surface)
          {
            free_surface->undo_last_step();
            flow.mesh_moved();
          }
          if (!time_control.reject(dt))
            throw;
          ++rejected;
          pcout << "  step rejected (" << failure.what()
                << "); retrying with dt = "
                << time_control.next_step(flow_limit) << " s" << std::endl;
          continue;
        }
        time_control.accept(dt, solves.back().time_error);
        if (hooks.after_step)
          hooks.after_step();
        return dt;
      }
    }



    template class FlowStepper<2>;
  } // namespace simulator
} // namespace grainflow
