#ifndef grainflow_simulator_time_control_h
#define grainflow_simulator_time_control_h

#include <deal.II/base/parameter_handler.h>

#include <limits>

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
      /// adaptive steps: the flow's local error estimate per step held to
      /// this (relative to max |u|); 0: fixed steps
      double error_tolerance;
      /// the largest adaptive step (0: no limit but the end time)
      double maximum_time_step;
      /// adaptive steps sized from the last error alone (I) or from the
      /// last two (PI, Gustafsson 1991)
      bool proportional_integral_control;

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
     * of the parameter file. With an error tolerance the size follows the
     * flow's local error estimate instead: a step above the tolerance is
     * rejected and retried at dt (0.9 tol / err)^(1/3) (the estimate is
     * O(dt^3) for BDF2; Hairer and Wanner, Solving ODEs II, IV.8); an
     * accepted step's successor is the same (I control) or, with PI
     * control, dt 0.9 (tol / err_n)^(0.7/3) (err_(n-1) / tol)^(0.4/3)
     * (Gustafsson 1991; Hairer and Wanner II, IV.2, (2.43c)), which damps
     * the step's oscillation about the tolerance that I control rejects
     * steps in; a step after a rejection does not grow. Each within
     * [0.2, 2] dt, from the time step of the parameter file as the first.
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
      /// a step of size `dt` was solved with the local error estimate
      /// `error` (NaN: none): false, and a smaller size, if it exceeds the
      /// error tolerance
      bool
      accurate(const double dt, const double error);
      /// a step of size `dt` was taken: advance the clock (and, with an
      /// error tolerance, size the next step from `error`)
      void
      accept(const double dt,
             const double error = std::numeric_limits<double>::quiet_NaN());
      /// true when steps follow the error estimate
      bool
      adaptive() const;
      /// a flow step changed the flow by `change` (relative, per step of
      /// the nominal size): below Steady-state tolerance
      bool
      steady_state(const double change) const;

    private:
      const TimeSteppingParameters &parameters;
      double                        current_time = 0.;
      double                        step_size;
      unsigned int                  halvings               = 0;
      unsigned int                  accepted_since_halving = 0;
      unsigned int                  error_rejections       = 0;
      /// the last accepted step's error estimate (NaN: none yet)
      double last_error = std::numeric_limits<double>::quiet_NaN();
    };
  } // namespace simulator
} // namespace grainflow

#endif
