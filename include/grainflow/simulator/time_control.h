#ifndef grainflow_simulator_time_control_h
#define grainflow_simulator_time_control_h

#include <deal.II/base/parameter_handler.h>

namespace grainflow
{
  namespace simulator
  {
    /// Subsection "Time stepping".
    struct TimeSteppingParameters
    {
      bool   steady;
      double end_time;
      double time_step;
      /// a step whose nonlinear solve fails is retried with half the step,
      /// at most this many times in a row
      unsigned int max_step_halvings;
      /// stop early when max|u_new - u_old| / max|u| per step drops below
      double steady_state_tolerance;
      /// mesh sequencing: global refinements, one at each steady state
      unsigned int steady_state_refinements;
      /// a free surface's steps are cut to dt |u . t| / L at most this
      /// (0: no limit)
      double surface_courant_number;
      /// the surface in sub-steps within that Courant number instead
      bool surface_subcycling;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      static TimeSteppingParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };



    /**
     * The flow's clock and step size (in the manner of Lethe's
     * SimulationControl): the time reached, the step the flow takes next,
     * and what a rejected or an accepted step does to it. A rejected step
     * halves the size, at most Maximum step halvings times in a row; after
     * four accepted steps a halved size doubles again, up to the time step
     * of the parameter file.
     */
    class TimeControl
    {
    public:
      TimeControl(const TimeSteppingParameters &parameters);

      /// the time the flow has reached
      double
      time() const;
      /// false once the end time is reached (to a relative 1e-12)
      bool
      running() const;
      /// end time - time
      double
      remaining() const;
      /// the next step: the current size, cut to `limit` and to what is
      /// left of the run
      double
      next_step(const double limit) const;
      /// the step of the parameter file
      double
      nominal_step() const;
      /// a step of size `dt` failed: halve, and true if it may be retried
      bool
      reject(const double dt);
      /// a step of size `dt` was taken: advance the clock
      void
      accept(const double dt);

    private:
      const TimeSteppingParameters &parameters;
      double                        current_time = 0.;
      double                        step_size;
      unsigned int                  halvings               = 0;
      unsigned int                  accepted_since_halving = 0;
    };
  } // namespace simulator
} // namespace grainflow

#endif
