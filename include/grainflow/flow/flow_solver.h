#ifndef grainflow_flow_flow_solver_h
#define grainflow_flow_flow_solver_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>

#include <grainflow/core/linear_algebra.h>
#include <grainflow/flow/flow_parameters.h>
#include <grainflow/geometry/scene.h>
#include <grainflow/rheology/mixture.h>
#include <grainflow/rheology/nonlocal_fluidity.h>
#include <grainflow/rheology/viscosity.h>

#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace grainflow
{
  namespace flow
  {
    /// What one nonlinear solve did.
    struct NonlinearSolveStatistics
    {
      unsigned int picard_iterations = 0;
      /// stages of the shear-rate-floor continuation (1: none)
      unsigned int continuation_stages = 1;
      unsigned int newton_iterations   = 0;
      /// steady flow-fluidity iterations (K4)
      unsigned int fluidity_iterations = 0;
      /// iterations with an earlier iteration's factorisation
      unsigned int chord_iterations = 0;
      /// factorisations made (direct solver)
      unsigned int              factorisations = 0;
      std::vector<unsigned int> linear_iterations;
      double                    relative_residual = 0.;
      /// a transient step's local error estimate, ||e_u|| / ||u|| (l2
      /// over the velocity DoFs; FlowSolver::time_error_estimate()); NaN
      /// where there is none (the first two steps)
      double time_error = std::numeric_limits<double>::quiet_NaN();

      unsigned int
      nonlinear_iterations() const
      {
        return picard_iterations + newton_iterations + chord_iterations;
      }
      unsigned int
      total_linear_iterations() const;
    };

    /// Error norms against an exact solution.
    struct FlowErrors
    {
      double velocity_l2;
      double velocity_h1_seminorm;
      double pressure_l2;
    };

    /// The flow state at one point: what profiles and diagnostics report.
    template <int dim>
    struct FlowPointValues
    {
      dealii::Tensor<1, dim> velocity;
      double                 pressure;
      double                 shear_rate;
      double                 inertial_number;
      double                 viscosity;
      double                 friction;
    };

    /**
     * Incompressible mu(I) flow (PHYSICS.md R1-R5, R8) with Taylor-Hood
     * Q(k+1)-Q(k) elements on a distributed mesh. The nonlinear iteration
     * solves J(x) dx = -R(x) with J the Picard operator (frozen eta) or the
     * consistent Newton Jacobian (d eta/dD and d eta/dp), with a backtracking
     * line search. Linear systems: FGMRES with a block upper-triangular
     * preconditioner, AMG on the velocity block and the 1/eta-weighted
     * pressure mass matrix for the Schur complement.
     *
     * The implementation is split by topic: flow_solver.cc (setup),
     * flow_assembly.cc, flow_solve.cc (nonlinear and linear solvers),
     * flow_postprocess.cc (errors, point values, output fields).
     */
    template <int dim>
    class FlowSolver
    {
    public:
      FlowSolver(const FlowSolverParameters &parameters,
                 const dealii::parallel::distributed::Triangulation<dim> &tria,
                 const geometry::Scene<dim>                              &scene,
                 const geometry::FlowBoundaryConditions<dim> &conditions,
                 const rheology::MixtureViscosity            &viscosity,
                 const rheology::Mixture                     &mixture,
                 const rheology::CompositionField<dim>       &composition,
                 dealii::ConditionalOStream                  &pcout,
                 dealii::TimerOutput                         &timer);

      /// Distribute DoFs, build constraints and matrices, set u = 0, p = 0.
      void
      setup();

      /// The vertices have moved (ALE): the Dirichlet values are taken at
      /// the new support points (a wall velocity that depends on position
      /// stays tangent to the moved wall) and the iterate takes them.
      void
      mesh_moved();

      /**
       * Mesh sequencing: register the iterate and its two time levels for
       * transfer to a refined mesh. Call before the triangulation's
       * execute_coarsening_and_refinement(), and mesh_refined() after it.
       */
      void
      prepare_for_refinement();
      /// DoFs, constraints and matrices on the refined mesh, and there the
      /// iterate and the BDF2 history transferred from the coarser one
      void
      mesh_refined();

      /// Start from the velocity u0 (dim components; the Dirichlet values
      /// win on their boundaries), p = 0.
      void
      set_initial_velocity(const dealii::Function<dim> &u0);

      /// Solve the steady problem (with inertia if enabled).
      NonlinearSolveStatistics
      solve_steady();

      /**
       * Advance the transient problem by one step of size `time_step` with
       * BDF2 (BDF1 on the first step); needs inertia. If the nonlinear
       * solve fails (NumericalFailure), the solver is left as it was before
       * the call, so the step can be retried.
       */
      NonlinearSolveStatistics
      solve_time_step(const double time_step);

      /// Undo the last solve_time_step() (a step whose error estimate is
      /// too large): the solution and its history as before it.
      void
      reject_last_step();

      /**
       * ALE: the mesh moves with velocity w, components 0..dim-1 of the
       * ghosted field `mesh_velocity` on `mesh_dofs` (same triangulation);
       * the inertia then convects with u - w (the BDF terms on the nodal
       * values are the time derivative following the mesh). Both must
       * outlive the solver's use of them.
       */
      void
      set_mesh_velocity(const dealii::DoFHandler<dim> &mesh_dofs,
                        const LA::MPI::Vector         &mesh_velocity);

      FlowErrors
      compute_errors(const dealii::Function<dim> &exact) const;

      /// The mean slip speed |(I - n n)(u - U_w)| over the Coulomb walls
      /// (weighted by length; collective); 0 without one.
      double
      mean_wall_slip() const;

      /// Values at arbitrary points (collective; every rank gets all).
      /// Every point must lie in the mesh.
      std::vector<FlowPointValues<dim>>
      point_values(const std::vector<dealii::Point<dim>> &points) const;
      /// The same where a point may lie outside the mesh (a sample near a
      /// moving boundary): no value there.
      std::vector<std::optional<FlowPointValues<dim>>>
      point_values_where_found(
        const std::vector<dealii::Point<dim>> &points) const;

      /// The ghosted solution (u, p).
      const LA::MPI::BlockVector &
      solution() const;
      const dealii::DoFHandler<dim> &
      dof_handler() const;
      const dealii::FESystem<dim> &
      finite_element() const;
      const dealii::Mapping<dim> &
      mapping() const;
      dealii::types::global_dof_index
      n_dofs() const;

      /// the fluidity field of the nonlocal rheology (K4); null with the
      /// local one
      const rheology::NonlocalFluidity<dim> *
      nonlocal_fluidity() const;
      /// eta, I, mu and gdot at the support points of a DataOut patch.
      rheology::ViscosityEvaluation
      evaluate_viscosity(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Point<dim>     &unit_point,
        const dealii::Tensor<2, dim> &velocity_gradient,
        const double                  pressure) const;

    private:
      /// What to assemble.
      enum class Linearisation
      {
        stokes_initial, ///< constant viscosity: the first iterate
        picard,
        newton
      };

      /// DoFs, their partitioning, constraints, matrices and vectors
      void
      distribute_dofs();
      void
      setup_constraints();
      void
      setup_matrices();
      /// the DoFs update_constraints eliminates (of the locally relevant)
      dealii::IndexSet
      constrained_dofs() const;

      /// Residual -R(x) into system_rhs (always) and the operator of
      /// `linearisation` into system_matrix (if `assemble_matrix`).
      void
      assemble(const Linearisation linearisation, const bool assemble_matrix);

      /// system_matrix update = system_rhs to `tolerance`; returns the
      /// iterations (1 for the direct solver)
      unsigned int
      solve_linear_system(const double tolerance);
      /// the direct solve, with the matrix just assembled factorised first
      /// if `factorise`, otherwise with the last factorisation (a chord
      /// step)
      void
      solve_direct(const bool factorise);

      /// Replace the iterate by a constant-viscosity Stokes solution.
      void
      solve_stokes_iterate();

      /// Iterate to the relative residual `tolerance`, adding to `stats`;
      /// Picard iterations only if `allow_picard` (and the parameters ask).
      void
      solve_nonlinear(const double              tolerance,
                      const bool                allow_picard,
                      NonlinearSolveStatistics &stats);

      double
      residual_norm() const;

      /// whether the Schur approximation takes the inertial term: the
      /// parameter asks, the iterative solver runs a transient step with
      /// inertia, and the mesh has a boundary where L_p is Dirichlet
      bool
      uses_inertial_schur() const;
      /// a boundary through which the velocity may flow (none of: all
      /// velocity components prescribed, a friction wall, periodic): the
      /// free surface, a traction, a confining wall; L_p is Dirichlet there
      bool
      is_open_boundary(const dealii::types::boundary_id boundary) const;
      /// L_p(1/(rho_b a0)) into inertial_schur_matrix and its AMG
      void
      assemble_inertial_schur();

      /// K4's g from the current iterate; returns its relative change
      double
      update_fluidity();
      /// a steady flow with K4: flow and fluidity in turn to a fixed point
      void
      iterate_fluidity(NonlinearSolveStatistics &stats);
      /// the viscosity at one point, with the fluidity where K4 has one
      rheology::ViscosityEvaluation
      viscosity_at(const double shear_rate,
                   const double pressure,
                   const double diameter,
                   const double density,
                   const double fluidity) const;
      /// a steady solve has converged: the next starts from its solution
      bool has_steady_solution = false;


      const FlowSolverParameters                               parameters;
      const dealii::parallel::distributed::Triangulation<dim> &triangulation;
      const geometry::Scene<dim>                              &scene;
      const geometry::FlowBoundaryConditions<dim>              conditions;
      const rheology::MixtureViscosity                        &viscosity;
      const rheology::Mixture                                 &mixture;
      const rheology::CompositionField<dim>                   &composition;
      MPI_Comm                                                 mpi_communicator;
      dealii::ConditionalOStream                              &pcout;
      dealii::TimerOutput                                     &timer;

      const dealii::FESystem<dim> fe;
      const dealii::MappingQ<dim> mapping_q;
      dealii::DoFHandler<dim>     dofs;

      std::vector<dealii::IndexSet> owned_partitioning;
      std::vector<dealii::IndexSet> relevant_partitioning;

      /// constraints of the solution (inhomogeneous Dirichlet values)
      dealii::AffineConstraints<double> solution_constraints;
      /// homogeneous constraints of the updates
      dealii::AffineConstraints<double> update_constraints;

      /// the iterative solver's operator and Schur approximation
      LA::MPI::BlockSparseMatrix system_matrix;
      LA::MPI::BlockSparseMatrix preconditioner_matrix;
      /// the Schur approximation's pressure Laplacian (Cahouet-Chabard),
      /// assembled once per nonlinear solve (the mesh, rho_b and a0 do not
      /// change within one), and its AMG
      LA::MPI::BlockSparseMatrix                inertial_schur_matrix;
      std::unique_ptr<LA::MPI::PreconditionAMG> inertial_schur_amg;
      bool                                      inertial_schur_stale = true;
      bool                                      has_open_boundary    = false;
      /// the direct solver's operator: the whole system in one matrix
      LA::MPI::SparseMatrix direct_matrix;
      /// the direct solver's last factorisation (Reuse factorisation);
      /// null until the first and after the DoFs change; destroyed before
      /// the matrix it was made from
      dealii::SolverControl direct_control{1, 0.};
      std::unique_ptr<dealii::TrilinosWrappers::SolverDirect> factorisation;
      LA::MPI::BlockVector                                    system_rhs;
      /// body force and tractions alone, to scale residuals
      LA::MPI::BlockVector load_vector;
      LA::MPI::BlockVector update;

      /// current iterate, owned (for updates) and ghosted (for assembly)
      LA::MPI::BlockVector current_solution;
      LA::MPI::BlockVector ghosted_solution;
      /// u at the two previous time levels (ghosted) for BDF2
      LA::MPI::BlockVector old_solution;
      LA::MPI::BlockVector older_solution;
      /// u one level further back, for the error estimate's predictor
      LA::MPI::BlockVector oldest_solution;
      /// the state solve_time_step() started from (reject_last_step())
      struct StepStart
      {
        LA::MPI::BlockVector current, old, older, oldest;
        double               previous_time_step = 0.;
        double               older_time_step    = 0.;
        unsigned int         n_time_steps       = 0;
        unsigned int         history            = 0;
      };
      StepStart step_start;
      /// the local error estimate of a step just solved (see
      /// solve_time_step())
      double
      time_error_estimate(const double time_step) const;
      /// the three between prepare_for_refinement() and mesh_refined()
      std::unique_ptr<dealii::parallel::distributed::
                        SolutionTransfer<dim, LA::MPI::BlockVector>>
        solution_transfer;

      /// BDF coefficients: du/dt ~ a0 u + a1 u_old + a2 u_older; 0 if steady
      double bdf_coefficients[3] = {0., 0., 0.};

      /// The viscosity the assembly uses: `viscosity`, or during the
      /// continuation of a steady solve one with a larger shear-rate floor.
      const rheology::MixtureViscosity                *active_viscosity;
      std::unique_ptr<rheology::MixtureViscosity>      continuation_viscosity;
      std::unique_ptr<rheology::NonlocalFluidity<dim>> fluidity;
      /// max gdot over the quadrature points at the last assembly
      /// the ALE mesh velocity, if the mesh moves
      const dealii::DoFHandler<dim> *mesh_dofs          = nullptr;
      const LA::MPI::Vector         *mesh_velocity      = nullptr;
      double                         max_shear_rate     = 0.;
      double                         previous_time_step = 0.;
      /// the step before that (the predictor's spacing)
      double older_time_step = 0.;
      /// the step being solved (for the free-surface stabilisation)
      double       current_time_step = 0.;
      unsigned int n_time_steps      = 0;
      /// the past levels on the current mesh (a refinement restarts them)
      unsigned int history = 0;
    };
  } // namespace flow
} // namespace grainflow

#endif
