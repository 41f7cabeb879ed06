#ifndef grainflow_simulator_flow_stepper_h
#define grainflow_simulator_flow_stepper_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <grainflow/flow/flow_solver.h>
#include <grainflow/flow/free_surface_mesh.h>
#include <grainflow/simulator/time_control.h>

#include <functional>
#include <vector>

namespace grainflow
{
  namespace simulator
  {
    /**
     * One transient flow step with the mesh motion, tried and rolled back.
     * With a free surface (ALE) the surface and the mesh first move with the
     * last velocity, then the flow is solved on the moved mesh. A step whose
     * nonlinear solve fails goes back, flow and mesh, and is retried with
     * the step the TimeControl gives after the rejection; when it gives
     * none, the NumericalFailure goes on to the caller.
     *
     * What else follows the mesh (the transport's cells) comes in as
     * hooks, so that the flow stepper knows no other module.
     */
    template <int dim>
    class FlowStepper
    {
    public:
      struct Hooks
      {
        /// before the mesh moves (keep what must be carried)
        std::function<void()> before_motion;
        /// after a step was accepted on the moved mesh
        std::function<void()> after_step;
      };

      FlowStepper(flow::FlowSolver<dim>        &flow,
                  flow::FreeSurfaceMesh        *free_surface,
                  TimeControl                  &time_control,
                  const TimeSteppingParameters &parameters,
                  dealii::ConditionalOStream   &pcout,
                  dealii::TimerOutput          &timer);

      /// one step: the solve's statistics into `solves`, each rejection
      /// counted in `rejected`; returns the step taken (the TimeControl's
      /// clock has moved by it)
      double
      advance(std::vector<flow::NonlinearSolveStatistics> &solves,
              unsigned int                                &rejected,
              const Hooks                                 &hooks);

    private:
      flow::FlowSolver<dim>        &flow;
      flow::FreeSurfaceMesh        *free_surface;
      TimeControl                  &time_control;
      const TimeSteppingParameters &parameters;
      dealii::ConditionalOStream   &pcout;
      dealii::TimerOutput          &timer;
    };
  } // namespace simulator
} // namespace grainflow

#endif
