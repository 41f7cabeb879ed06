#include <grainflow/core/input_error.h>
#include <grainflow/simulator/time_control.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace simulator
  {
    void
    TimeSteppingParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Time stepping");
      prm.declare_entry("Steady",
                        "true",
                        Patterns::Bool(),
                        "Solve the steady equations (R8) once instead of "
                        "stepping in time.");
      prm.declare_entry("End time",
                        "1",
                        Patterns::Double(0.),
                        "Final time of a transient run, in s.");
      prm.declare_entry("Time step",
                        "1e-3",
                        Patterns::Double(0.),
                        "Time step of BDF2, in s.");
      prm.declare_entry("Maximum step halvings",
                        "6",
                        Patterns::Integer(0),
                        "A step whose nonlinear solve fails is rejected "
                        "(the flow and a moving mesh go back to the start "
                        "of the step) and retried with half the step, at "
                        "most this many times in a row; after four accepted "
                        "steps the step doubles again, up to the time "
                        "step. 0: a failed step ends the run.");
      prm.declare_entry("Steady-state tolerance",
                        "0",
                        Patterns::Double(0.),
                        "Stop a transient run early when max|u_new - u_old| / "
                        "max|u| over a step falls below this (0: never).");
      prm.declare_entry(
        "Surface Courant number",
        "0.5",
        Patterns::Double(0., 1.),
        "A free surface's step is explicit, and its upwinding stable for "
        "Courant numbers dt |u . t| / L up to 1 (L a surface face's length): "
        "each step is cut to this Courant number at the surface velocity "
        "it starts from (FreeSurfaceMesh::surface_advection_rate), or "
        "sub-cycled to it (Surface sub-cycling). 0: no limit.");
      prm.declare_entry(
        "Surface sub-cycling",
        "false",
        Patterns::Bool(),
        "true: the flow's step is not cut for the free surface; the surface "
        "moves in as many equal sub-steps as keep each within the Surface "
        "Courant number, with the velocity the step starts from held (its "
        "explicit step is cheap, the flow solve is not).");
      prm.declare_entry(
        "Time step error tolerance",
        "0",
        Patterns::Double(0.),
        "Adaptive steps: the flow's local error estimate per step (Milne's "
        "device for BDF2 against a quadratic predictor, ||e_u|| / ||u|| in "
        "l2 over the velocity DoFs) "
        "is held to this; a step above it is rejected and retried smaller. "
        "Time step is then the first step. 0: fixed steps of Time step.");
      prm.declare_entry(
        "Time step controller",
        "PI",
        Patterns::Selection("PI|I"),
        "Adaptive steps: I sizes the next step from the last step's error "
        "estimate alone, dt (0.9 tol/err)^(1/3); PI from the last two, "
        "dt 0.9 (tol/err_n)^(0.7/3) (err_(n-1)/tol)^(0.4/3) (Gustafsson "
        "1991), which rejects fewer steps where the error oscillates about "
        "the tolerance. A rejected step is retried as with I.");
      prm.declare_entry("Maximum time step",
                        "0",
                        Patterns::Double(0.),
                        "The largest adaptive step, in s (0: no limit).");
      prm.declare_entry(
        "Steady-state refinements",
        "0",
        Patterns::Integer(0),
        "Mesh sequencing: each time the flow reaches the steady-state "
        "tolerance, refine the mesh globally once and go on from that state "
        "(the solution and its BDF2 history interpolated, a free surface "
        "kept where it is), this many times; the run ends at the steady "
        "state of the finest mesh or at the end time. Each level's steady "
        "state is in the run's summary (a mesh convergence study in one "
        "run, without a start-up on the finest mesh). Flow-only runs.");
      prm.leave_subsection();
    }



    TimeSteppingParameters
    TimeSteppingParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Time stepping");
      TimeSteppingParameters p;
      p.steady                   = prm.get_bool("Steady");
      p.end_time                 = prm.get_double("End time");
      p.time_step                = prm.get_double("Time step");
      p.max_step_halvings        = prm.get_integer("Maximum step halvings");
      p.steady_state_tolerance   = prm.get_double("Steady-state tolerance");
      p.steady_state_refinements = prm.get_integer("Steady-state refinements");
      p.surface_courant_number   = prm.get_double("Surface Courant number");
      p.surface_subcycling       = prm.get_bool("Surface sub-cycling");
      p.error_tolerance          = prm.get_double("Time step error tolerance");
      p.maximum_time_step        = prm.get_double("Maximum time step");
      p.proportional_integral_control = prm.get("Time step controller") == "PI";
      prm.leave_subsection();
      require_input(p.steady_state_refinements == 0
                      || (!p.steady && p.steady_state_tolerance > 0.),
                    "Time stepping/Steady-state refinements",
                    "refining at the steady state needs a transient run "
                    "(Steady = false) with a Steady-state tolerance > 0");
      require_input(p.steady || p.time_step > 0.,
                    "Time stepping/Time step",
                    "the time step must be positive");
      return p;
    }



    TimeControl::TimeControl(const TimeSteppingParameters &parameters)
        : parameters(parameters)
        , step_size(parameters.time_step)
    {
    }



    double
    TimeControl::time() const
    {
      return current_time;
    }



    bool
    TimeControl::running() const
    {
      return current_time < parameters.end_time * (1. - 1e-12);
    }



    double
    TimeControl::remaining() const
    {
      return parameters.end_time - current_time;
    }



    double
    TimeControl::next_step(const double limit) const
    {
      return std::min({step_size, limit, remaining()});
    }



    double
    TimeControl::nominal_step() const
    {
      return parameters.time_step;
    }



    bool
    TimeControl::reject(const double dt)
    {
      if (halvings >= parameters.max_step_halvings)
        return false;
      ++halvings;
      step_size              = 0.5 * dt;
      accepted_since_halving = 0;
      return true;
    }



    bool
    TimeControl::adaptive() const
    {
      return parameters.error_tolerance > 0.;
    }



    bool
    TimeControl::steady_state(const double change) const
    {
      return change < parameters.steady_state_tolerance;
    }



    namespace
    {
      /// the step after one of size dt with local error `error`: the error
      /// of BDF2 grows as dt^3
      double
      controlled_step(const double dt,
                      const double error,
                      const double tolerance)
      {
        const double factor
          = error > 0. ? 0.9 * std::cbrt(tolerance / error) : 2.;
        return dt * std::clamp(factor, 0.2, 2.);
      }

      /// ... and from the last two errors (Gustafsson 1991; Hairer and
      /// Wanner II, IV.2, (2.43c), with k = 3 for BDF2's dt^3)
      double
      proportional_integral_step(const double dt,
                                 const double error,
                                 const double last_error,
                                 const double tolerance)
      {
        if (!(error > 0.) || !(last_error > 0.))
          return controlled_step(dt, error, tolerance);
        const double factor = 0.9 * std::pow(tolerance / error, 0.7 / 3.)
                              * std::pow(last_error / tolerance, 0.4 / 3.);
        return dt * std::clamp(factor, 0.2, 2.);
      }
    } // namespace



    bool
    TimeControl::accurate(const double dt, const double error)
    {
      if (!adaptive() || !std::isfinite(error)
          || error <= parameters.error_tolerance)
        return true;
      step_size = controlled_step(dt, error, parameters.error_tolerance);
      // an error that does not fall with the step (a non-smooth event):
      // taken after as many rejections as a failing solve gets halvings
      return ++error_rejections > parameters.max_step_halvings;
    }



    void
    TimeControl::accept(const double dt, const double error)
    {
      current_time += dt;
      const bool after_rejection = error_rejections > 0 || halvings > 0;
      halvings                   = 0;
      error_rejections           = 0;
      if (adaptive())
      {
        // no estimate (the first steps): keep the size
        if (std::isfinite(error))
        {
          const double tol = parameters.error_tolerance;
          step_size        = parameters.proportional_integral_control
                               ? proportional_integral_step(dt, error, last_error, tol)
                               : controlled_step(dt, error, tol);
          if (parameters.proportional_integral_control && after_rejection)
            step_size = std::min(step_size, dt);
          last_error = error;
        }
        else
          step_size = std::max(step_size, dt);
        if (parameters.maximum_time_step > 0.)
          step_size = std::min(step_size, parameters.maximum_time_step);
        return;
      }
      if (step_size < parameters.time_step && ++accepted_since_halving == 4)
      {
        step_size              = std::min(2. * step_size, parameters.time_step);
        accepted_since_halving = 0;
      }
    }
  } // namespace simulator
} // namespace grainflow
