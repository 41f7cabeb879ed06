#include <deal.II/dofs/dof_tools.h>
#ifdef GRAINFLOW_USE_PETSC
#  include <deal.II/lac/petsc_precondition.h>
#endif
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#ifndef GRAINFLOW_USE_PETSC
#  include <deal.II/lac/trilinos_solver.h>
#endif
#include <deal.II/numerics/vector_tools.h>

#include <grainflow/core/input_error.h>
#include <grainflow/flow/bdf2_error_estimate.h>
#include <grainflow/flow/flow_solver.h>

#include <cmath>
#include <iomanip>

namespace grainflow
{
  namespace flow
  {
    namespace
    {
      using MassMatrixPreconditioner = LA::PreconditionIncompleteLU;

      /**
       * Block upper-triangular preconditioner for [A B^T; B 0]:
       * z_p = -M_p(1/eta)^{-1} r_p, z_u = A~^{-1} (r_u - B^T z_p). A~^{-1} is
       * one AMG V-cycle, or, when `inner_tolerance` > 0, GMRES with that
       * V-cycle to that relative tolerance; M_p^{-1} is one ILU sweep of the
       * viscosity-weighted pressure mass matrix (FGMRES tolerates the
       * inexact, even variable, inner solves). With `inertial` (one AMG
       * V-cycle of L_p(1/(rho_b a0)), see assemble_inertial_schur()) the
       * Schur inverse is Cahouet-Chabard's sum M_p(1/eta)^{-1} + L_p^{-1}.
       */
      class BlockSchurPreconditioner
      {
      public:
        BlockSchurPreconditioner(const LA::MPI::BlockSparseMatrix &system,
                                 const LA::MPI::PreconditionAMG   &velocity,
                                 const MassMatrixPreconditioner   &schur,
                                 const LA::MPI::PreconditionAMG   *inertial,
                                 const double inner_tolerance)
            : system(system)
            , velocity(velocity)
            , schur(schur)
            , inertial(inertial)
            , inner_tolerance(inner_tolerance)
        {
        }

        void
        vmult(LA::MPI::BlockVector &dst, const LA::MPI::BlockVector &src) const
        {
          schur.vmult(dst.block(1), src.block(1));
          if (inertial != nullptr)
          {
            LA::MPI::Vector inertial_part(src.block(1));
            inertial->vmult(inertial_part, src.block(1));
            dst.block(1) += inertial_part;
          }
          dst.block(1) *= -1.;
          LA::MPI::Vector tmp(src.block(0));
          system.block(0, 1).vmult(tmp, dst.block(1));
          tmp.sadd(-1., src.block(0));
          if (inner_tolerance > 0.)
          {
            dealii::SolverControl control(1000,
                                          inner_tolerance * tmp.l2_norm());
            // right preconditioning: the tolerance applies to the true
            // residual, not to the AMG-preconditioned one
            dealii::SolverGMRES<LA::MPI::Vector> solver(
              control,
              dealii::SolverGMRES<LA::MPI::Vector>::AdditionalData(
                50,
                /*right_preconditioning=*/true));
            dst.block(0) = 0.;
            solver.solve(system.block(0, 0), dst.block(0), tmp, velocity);
            inner_iterations += control.last_step();
          }
          else
          {
            velocity.vmult(dst.block(0), tmp);
            inner_iterations += 1;
          }
        }

        /// V-cycles applied so far
        mutable unsigned int inner_iterations = 0;

      private:
        const LA::MPI::BlockSparseMatrix &system;
        const LA::MPI::PreconditionAMG   &velocity;
        const MassMatrixPreconditioner   &schur;
        const LA::MPI::PreconditionAMG   *inertial;
        const double                      inner_tolerance;
      };
    } // namespace



    template <int dim>
    unsigned int
    FlowSolver<dim>::solve_linear_system(const double tolerance)
    {
      dealii::TimerOutput::Scope t(timer, "flow: linear solve");
      using namespace dealii;
      if (parameters.linear_solver == LinearSolver::direct)
      {
        solve_direct(true);
        return 1;
      }

      LA::MPI::PreconditionAMG velocity_preconditioner;
      {
        LA::MPI::PreconditionAMG::AdditionalData data;
#ifdef GRAINFLOW_USE_PETSC
        data.symmetric_operator = false;
#else
        std::vector<std::vector<bool>> constant_modes;
        DoFTools::extract_constant_modes(dofs,
                                         fe.component_mask(
                                           FEValuesExtractors::Vector(0)),
                                         constant_modes);
        data.constant_modes        = constant_modes;
        data.elliptic              = true;
        data.higher_order_elements = fe.degree > 1;
        data.smoother_sweeps       = 2;
        data.aggregation_threshold = 0.02;
#endif
        velocity_preconditioner.initialize(system_matrix.block(0, 0), data);
      }
      MassMatrixPreconditioner schur_preconditioner;
      schur_preconditioner.initialize(preconditioner_matrix.block(1, 1));
      const bool inertial = uses_inertial_schur();
      if (inertial && inertial_schur_stale)
        assemble_inertial_schur();

      const BlockSchurPreconditioner preconditioner(
        system_matrix,
        velocity_preconditioner,
        schur_preconditioner,
        inertial ? inertial_schur_amg.get() : nullptr,
        parameters.velocity_block_tolerance);
      SolverControl control(parameters.max_linear_iterations, tolerance);
      SolverFGMRES<LA::MPI::BlockVector> solver(
        control,
        SolverFGMRES<LA::MPI::BlockVector>::AdditionalData(100));
      update = 0.;
      try
      {
        solver.solve(system_matrix, update, system_rhs, preconditioner);
      }
      catch (const SolverControl::NoConvergence &e)
      {
        throw NumericalFailure("flow: the linear solver did not converge in "
                               + std::to_string(e.last_step)
                               + " iterations (residual "
                               + std::to_string(e.last_residual) + ", wanted "
                               + std::to_string(tolerance) + ")");
      }
      update_constraints.distribute(update);
      return control.last_step();
    }



    template <int dim>
    void
    FlowSolver<dim>::solve_direct(const bool factorise)
    {
#ifndef GRAINFLOW_USE_PETSC
      using namespace dealii;
      // the block vectors in one vector of the same global numbering
      const IndexSet &owned = dofs.locally_owned_dofs();
      LA::MPI::Vector rhs(owned, mpi_communicator), x(owned, mpi_communicator);
      for (const auto i : owned)
        rhs(i) = system_rhs(i);
      rhs.compress(VectorOperation::insert);

      if (factorise || !factorisation)
      {
        factorisation = std::make_unique<TrilinosWrappers::SolverDirect>(
          direct_control,
          TrilinosWrappers::SolverDirect::AdditionalData(false,
                                                         "Amesos_Mumps"));
        factorisation->initialize(direct_matrix);
      }
      factorisation->solve(x, rhs);
      for (const auto i : owned)
        update(i) = x(i);
      update.compress(VectorOperation::insert);
      update_constraints.distribute(update);
#endif
    }



    template <int dim>
    double
    FlowSolver<dim>::residual_norm() const
    {
      return system_rhs.l2_norm();
    }



    template <int dim>
    void
    FlowSolver<dim>::solve_nonlinear(const double              tolerance,
                                     const bool                allow_picard,
                                     NonlinearSolveStatistics &stats)
    {
      using namespace dealii;
      const bool use_picard_first
        = parameters.nonlinear_solver == NonlinearSolver::picard
          || (allow_picard
              && parameters.nonlinear_solver
                   == NonlinearSolver::picard_then_newton);
      const bool may_use_newton
        = parameters.nonlinear_solver != NonlinearSolver::picard;
      bool       newton = !use_picard_first;
      const bool direct = parameters.linear_solver == LinearSolver::direct;
      const bool reuse  = direct && parameters.reuse_factorisation;
      // the first iteration tries the factorisation of the last solve
      bool chord_allowed = reuse;

      // the mesh, rho_b and the BDF coefficients may have changed
      inertial_schur_stale = true;
      assemble(Linearisation::picard, false);
      double load_scale = load_vector.l2_norm();
      double residual   = residual_norm();
      if (!(load_scale > 0.))
        load_scale = residual > 0. ? residual : 1.;

      for (unsigned int iteration = 0;; ++iteration)
      {
        const double relative   = residual / load_scale;
        stats.relative_residual = relative;
        if (!std::isfinite(relative))
          throw NumericalFailure("flow: the nonlinear residual is not finite");
        if (relative < tolerance)
          break;
        if (iteration >= parameters.max_nonlinear_iterations)
          throw NumericalFailure(
            "flow: no convergence in "
            + std::to_string(parameters.max_nonlinear_iterations)
            + " nonlinear iterations (relative residual "
            + std::to_string(relative) + ")");
        if (!newton && may_use_newton
            && relative < parameters.newton_switch_tolerance)
          newton = true;

        // a chord iteration with the last factorisation while it contracts
        // (it may be from an earlier step: the Jacobian changes little
        // between steps), a fresh Jacobian where it did not
        const bool   chord    = chord_allowed && factorisation != nullptr;
        unsigned int n_linear = 1;
        if (chord)
        {
          dealii::TimerOutput::Scope t(timer, "flow: linear solve");
          solve_direct(false);
          ++stats.chord_iterations;
        }
        else
        {
          assemble(newton ? Linearisation::newton : Linearisation::picard,
                   true);
          n_linear
            = solve_linear_system(parameters.linear_tolerance * residual);
          (newton ? stats.newton_iterations : stats.picard_iterations) += 1;
          if (direct)
            ++stats.factorisations;
        }
        stats.linear_iterations.push_back(n_linear);

        // backtracking line search on the residual norm
        const LA::MPI::BlockVector start(current_solution);
        double                     step         = 1.;
        double                     new_residual = 0.;
        for (unsigned int trial = 0;; ++trial)
        {
          current_solution = start;
          current_solution.add(step, update);
          ghosted_solution = current_solution;
          assemble(Linearisation::picard, false);
          new_residual = residual_norm();
          if (!parameters.line_search || trial >= 10
              || new_residual < (1. - 1e-4 * step) * residual)
            break;
          step *= 0.5;
        }
        // contraction by 4 or more, or the next iteration refactorises
        chord_allowed = reuse && new_residual < 0.25 * residual;
        pcout << "      "
              << (chord    ? "chord"
                  : newton ? "Newton"
                           : "Picard")
              << " iteration " << std::setw(2) << stats.nonlinear_iterations()
              << ": relative residual " << std::scientific
              << std::setprecision(3) << new_residual / load_scale
              << std::defaultfloat << ", " << n_linear << " linear iterations"
              << (step < 1. ? ", step " + std::to_string(step) : "")
              << std::endl;
        residual = new_residual;
      }
    }



    template <int dim>
    void
    FlowSolver<dim>::solve_stokes_iterate()
    {
      // a linear Stokes flow with constant viscosity: its pressure is the
      // one mu(I) is first evaluated with (lithostatic in a chute)
      assemble(Linearisation::stokes_initial, true);
      const double rhs_norm = residual_norm();
      if (rhs_norm > 0.)
      {
        solve_linear_system(1e-8 * rhs_norm);
        current_solution.add(1., update);
        ghosted_solution = current_solution;
      }
    }



    template <int dim>
    NonlinearSolveStatistics
    FlowSolver<dim>::solve_steady()
    {
      dealii::TimerOutput::Scope t(timer, "flow: nonlinear solve");
      bdf_coefficients[0] = bdf_coefficients[1] = bdf_coefficients[2] = 0.;
      NonlinearSolveStatistics stats;

      // a re-solve (the mixture has moved since the last steady solve)
      // starts from that solution, near the new one: Newton without the
      // continuation; if it fails, from the Stokes iterate as the first
      if (has_steady_solution)
      {
        const LA::MPI::BlockVector previous(current_solution);
        try
        {
          solve_nonlinear(parameters.nonlinear_tolerance, false, stats);
          iterate_fluidity(stats);
          return stats;
        }
        catch (const NumericalFailure &failure)
        {
          pcout << "    re-solve from the last steady flow failed ("
                << failure.what() << "); from the Stokes iterate" << std::endl;
          current_solution = previous;
          ghosted_solution = current_solution;
          stats            = NonlinearSolveStatistics();
        }
      }

      solve_stokes_iterate();

      // continuation in the shear-rate floor: stages from a tenth of the
      // largest shear rate of the first iterate down to the requested floor
      const rheology::Regularisation target = viscosity.regularisation;
      if (parameters.continuation)
      {
        assemble(Linearisation::stokes_initial, false);
        for (double floor = 0.1 * max_shear_rate;
             floor > target.minimum_shear_rate;
             floor /= parameters.continuation_factor)
        {
          rheology::Regularisation stage = target;
          stage.minimum_shear_rate       = floor;
          continuation_viscosity = std::make_unique<rheology::MixtureViscosity>(
            viscosity.shared_friction_law(),
            stage);
          active_viscosity = continuation_viscosity.get();
          pcout << "    continuation stage " << stats.continuation_stages
                << ": gdot_min = " << floor << " 1/s" << std::endl;
          // Picard only from the Stokes iterate; later stages start close
          // to their solution, where Newton converges and Picard stalls
          solve_nonlinear(std::max(parameters.nonlinear_tolerance, 1e-4),
                          stats.continuation_stages == 1,
                          stats);
          ++stats.continuation_stages;
        }
        active_viscosity = &viscosity;
      }
      solve_nonlinear(parameters.nonlinear_tolerance,
                      stats.continuation_stages == 1,
                      stats);
      iterate_fluidity(stats);
      has_steady_solution = true;
      return stats;
    }



    template <int dim>
    NonlinearSolveStatistics
    FlowSolver<dim>::solve_time_step(const double time_step)
    {
      dealii::TimerOutput::Scope t(timer, "flow: nonlinear solve");
      require_input(parameters.inertia,
                    "Flow solver/Inertia",
                    "transient flow needs inertia");
      require_input(fluidity == nullptr,
                    "Rheology/Nonlocal fluidity/Enabled",
                    "the nonlocal fluidity is built for steady flows: its "
                    "transient form is not");
      current_time_step = time_step;
      // what a failed or rejected step goes back to
      step_start.current            = current_solution;
      step_start.old                = old_solution;
      step_start.older              = older_solution;
      step_start.oldest             = oldest_solution;
      step_start.previous_time_step = previous_time_step;
      step_start.older_time_step    = older_time_step;
      step_start.n_time_steps       = n_time_steps;
      step_start.history            = history;
      // variable-step BDF2 (BDF1 on the first step)
      if (n_time_steps == 0)
      {
        // start from the given velocity with the pressure of the Stokes
        // iterate rather than p = 0, where mu(I) p / gdot has no meaning
        const LA::MPI::Vector initial_velocity(current_solution.block(0));
        solve_stokes_iterate();
        current_solution.block(0) = initial_velocity;
        ghosted_solution          = current_solution;

        bdf_coefficients[0] = 1. / time_step;
        bdf_coefficients[1] = -1. / time_step;
        bdf_coefficients[2] = 0.;
        older_solution      = ghosted_solution;
      }
      else
      {
        const double omega  = time_step / previous_time_step;
        bdf_coefficients[0] = (1. + 2. * omega) / (time_step * (1. + omega));
        bdf_coefficients[1] = -(1. + omega) / time_step;
        bdf_coefficients[2] = omega * omega / (time_step * (1. + omega));
        oldest_solution     = older_solution;
        older_solution      = old_solution;
      }
      old_solution = ghosted_solution;
      // The first iterate extrapolates the last two steps, x^n + omega
      // (x^n - x^(n-1)), whose distance from the solution is O(dt^2) where
      // x^n's is O(dt): fewer iterations to the same tolerance. On a moving
      // mesh the values belong to the moving nodes, as the BDF2 history's.
      if (n_time_steps > 0)
      {
        const double         omega = time_step / previous_time_step;
        LA::MPI::BlockVector previous(current_solution);
        previous = older_solution;
        current_solution.sadd(1. + omega, -omega, previous);
        // the boundary values of the moved mesh (x^(n-1) has those of the
        // mesh before, and the updates keep whatever the start has there)
        solution_constraints.distribute(current_solution);
        ghosted_solution = current_solution;
      }

      NonlinearSolveStatistics stats;
      // each step starts near its solution, mostly within the Newton
      // switch tolerance of it; where it is not (a surface that has to
      // yield, as in the drum's first steps), Newton's steps from the
      // capped plug viscosity stall and Picard's converge
      try
      {
        solve_nonlinear(parameters.nonlinear_tolerance, true, stats);
      }
      catch (const NumericalFailure &)
      {
        reject_last_step();
        throw;
      }
      if (history >= 3)
        stats.time_error = time_error_estimate(time_step);
      older_time_step    = previous_time_step;
      previous_time_step = time_step;
      ++n_time_steps;
      history = std::min(history + 1, 3u);
      return stats;
    }



    template <int dim>
    void
    FlowSolver<dim>::reject_last_step()
    {
      current_solution   = step_start.current;
      ghosted_solution   = current_solution;
      old_solution       = step_start.old;
      older_solution     = step_start.older;
      oldest_solution    = step_start.oldest;
      previous_time_step = step_start.previous_time_step;
      older_time_step    = step_start.older_time_step;
      n_time_steps       = step_start.n_time_steps;
      history            = step_start.history;
    }



    template <int dim>
    double
    FlowSolver<dim>::time_error_estimate(const double h) const
    {
      const Bdf2ErrorEstimate estimate
        = bdf2_error_estimate(h, previous_time_step, older_time_step);
      const LA::MPI::Vector &u = current_solution.block(0);
      LA::MPI::Vector        difference(u), level(u);
      level = old_solution.block(0);
      difference.add(-estimate.predictor[0], level);
      level = older_solution.block(0);
      difference.add(-estimate.predictor[1], level);
      level = oldest_solution.block(0);
      difference.add(-estimate.predictor[2], level);
      // relative l2 over the velocity DoFs (an RMS norm, as ODE codes
      // take): the max norm is held by a few nodes next to the contact
      // points, whose paths are not smooth in time (doc/scenes/drum.md,
      // "Adaptive steps")
      const double scale = u.l2_norm();
      return scale > 0. ? estimate.factor * difference.l2_norm() / scale
                        : std::numeric_limits<double>::quiet_NaN();
    }



    template unsigned int
    FlowSolver<2>::solve_linear_system(const double);
    template void
    FlowSolver<2>::solve_stokes_iterate();
    template double
    FlowSolver<2>::residual_norm() const;
    template void
    FlowSolver<2>::solve_nonlinear(const double,
                                   const bool,
                                   NonlinearSolveStatistics &);
    template void
    FlowSolver<2>::reject_last_step();
    template double
    FlowSolver<2>::time_error_estimate(const double) const;
    template NonlinearSolveStatistics
    FlowSolver<2>::solve_steady();
    template NonlinearSolveStatistics
    FlowSolver<2>::solve_time_step(const double);
  } // namespace flow
} // namespace grainflow
