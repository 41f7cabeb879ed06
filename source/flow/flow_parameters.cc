#include <grainflow/core/input_error.h>
#include <grainflow/flow/flow_parameters.h>

namespace grainflow
{
  namespace flow
  {
    void
    FlowSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Flow solver");
      prm.declare_entry("Pressure degree",
                        "1",
                        Patterns::Integer(1, 4),
                        "k of the Taylor-Hood element Q(k+1)-Q(k).");
      prm.declare_entry("Nonlinear solver",
                        "Picard then Newton",
                        Patterns::Selection("Picard|Newton|Picard then Newton"),
                        "Iteration for eta(D, p): Picard (defect correction "
                        "with the frozen viscosity), Newton (consistent "
                        "Jacobian including d eta/dD and d eta/dp), or Picard "
                        "until the switch tolerance, then Newton (as ASPECT).");
      prm.declare_entry("Nonlinear tolerance",
                        "1e-8",
                        Patterns::Double(0.),
                        "Stop when the residual norm, relative to the norm of "
                        "the load (body force and tractions), is below this.");
      prm.declare_entry("Maximum nonlinear iterations",
                        "100",
                        Patterns::Integer(1),
                        "Give up (exit status 1) after this many iterations.");
      prm.declare_entry("Newton switch tolerance",
                        "1e-2",
                        Patterns::Double(0.),
                        "Relative residual at which 'Picard then Newton' "
                        "switches to Newton.");
      prm.declare_entry(
        "Reuse factorisation",
        "true",
        Patterns::Bool(),
        "With the direct linear solver: keep the last factorisation for the "
        "next iterations, and the next time steps, while each of them "
        "reduces the residual by a factor of 4 or more (a chord iteration: "
        "a residual and a back substitution, no matrix assembly or "
        "factorisation); a weaker contraction makes a fresh one. The "
        "solution is the same to the nonlinear tolerance.");
      prm.declare_entry("Line search",
                        "true",
                        Patterns::Bool(),
                        "Backtracking line search on the residual norm.");
      prm.declare_entry(
        "Linear solver",
        "iterative",
        Patterns::Selection("iterative|direct"),
        "iterative: FGMRES preconditioned by AMG on the velocity block and "
        "the 1/eta-weighted pressure mass matrix for the Schur complement, "
        "which scales to large meshes but needs the viscosity to vary "
        "smoothly; direct: a sparse LU factorisation of the whole system "
        "(MUMPS, distributed over the ranks), independent of the viscosity "
        "contrast, for 2D problems whose capped plugs, free surface and "
        "rho/dt defeat the Schur approximation (the full rotating drum).");
      prm.declare_entry("Linear solver tolerance",
                        "1e-6",
                        Patterns::Double(0., 1.),
                        "FGMRES stops when the linear residual is this "
                        "fraction of the current nonlinear residual.");
      prm.declare_entry("Maximum linear iterations",
                        "1000",
                        Patterns::Integer(1),
                        "FGMRES iteration limit per linear solve.");
      prm.declare_entry("Regularisation continuation",
                        "true",
                        Patterns::Bool(),
                        "Steady solves start with a shear-rate floor of a "
                        "tenth of the largest shear rate of the first iterate "
                        "and reduce it by the continuation factor per stage "
                        "down to the requested gdot_min: Newton's method "
                        "converges from each stage to the next where it "
                        "would not from a Stokes flow when plugs are stiff.");
      prm.declare_entry("Continuation factor",
                        "10",
                        Patterns::Double(1.),
                        "Ratio of the shear-rate floors of successive "
                        "continuation stages.");
      prm.declare_entry("Velocity block tolerance",
                        "1e-2",
                        Patterns::Double(0., 1.),
                        "How the preconditioner inverts the velocity block: 0 "
                        "applies one AMG V-cycle; a positive value runs GMRES "
                        "with that V-cycle to this relative tolerance, which "
                        "costs more per outer iteration but keeps the outer "
                        "FGMRES count independent of the mesh.");
      prm.declare_entry(
        "Inertial Schur complement",
        "true",
        Patterns::Bool(),
        "Iterative solver, transient flows with inertia: approximate the "
        "inverse Schur complement by M_p(1/eta)^-1 + L_p(1/(rho a0))^-1 "
        "(Cahouet and Chabard 1988), L_p a pressure Laplacian, Dirichlet on "
        "the free surface and traction boundaries, a0 the BDF2 coefficient "
        "of u^(n+1); where rho/dt outweighs eta/h^2 (near a free surface, "
        "where p -> 0 makes eta small) the viscous mass matrix alone "
        "underestimates the inverse. Needs a boundary the flow may cross "
        "(free surface, traction, confining wall): in a closed domain L_p "
        "is singular and the term is left out.");
      prm.declare_entry("Initial viscosity",
                        "1",
                        Patterns::Double(0.),
                        "Viscosity in Pa s of the linear Stokes solve that "
                        "provides the first iterate.");
      prm.declare_entry("Inertia",
                        "false",
                        Patterns::Bool(),
                        "Include rho_b (du/dt + u.grad u) in the momentum "
                        "equation (R8).");
      prm.declare_entry("Free surface stabilisation",
                        "1",
                        Patterns::Double(0., 1.),
                        "theta of the free-surface stabilisation of a "
                        "moving surface (Kaus, Muhlhaus & May 2010): the "
                        "weight on the surface is taken where it will be "
                        "after theta dt, which removes the surface's "
                        "sloshing instability from the time-step limit; "
                        "0 turns it off.");
      prm.declare_entry("Free surface upwinding",
                        "1",
                        Patterns::Double(0., 1.),
                        "Fraction of first-order upwinding of a moving "
                        "surface's advection along itself: a diffusion of "
                        "its shape with kappa = |u . t| L / 2 per surface "
                        "face of length L. Without it (0) the surface's "
                        "central discretisation lets the flowing layer grow "
                        "grid-scale waves on it; 1 damps them at the price "
                        "of a first-order error in the surface's shape.");
      prm.leave_subsection();
    }



    FlowSolverParameters
    FlowSolverParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Flow solver");
      FlowSolverParameters p;
      p.pressure_degree           = prm.get_integer("Pressure degree");
      const std::string nonlinear = prm.get("Nonlinear solver");
      p.nonlinear_solver
        = nonlinear == "Picard"
            ? NonlinearSolver::picard
            : (nonlinear == "Newton" ? NonlinearSolver::newton
                                     : NonlinearSolver::picard_then_newton);
      p.nonlinear_tolerance = prm.get_double("Nonlinear tolerance");
      p.max_nonlinear_iterations
        = prm.get_integer("Maximum nonlinear iterations");
      p.newton_switch_tolerance  = prm.get_double("Newton switch tolerance");
      p.line_search              = prm.get_bool("Line search");
      p.reuse_factorisation      = prm.get_bool("Reuse factorisation");
      p.linear_solver            = prm.get("Linear solver") == "direct"
                                     ? LinearSolver::direct
                                     : LinearSolver::iterative;
      p.linear_tolerance         = prm.get_double("Linear solver tolerance");
      p.max_linear_iterations    = prm.get_integer("Maximum linear iterations");
      p.velocity_block_tolerance = prm.get_double("Velocity block tolerance");
      p.inertial_schur           = prm.get_bool("Inertial Schur complement");
      p.initial_viscosity        = prm.get_double("Initial viscosity");
      p.continuation             = prm.get_bool("Regularisation continuation");
      p.continuation_factor      = prm.get_double("Continuation factor");
      p.inertia                  = prm.get_bool("Inertia");
      p.free_surface_stabilisation
        = prm.get_double("Free surface stabilisation");
      p.free_surface_upwinding = prm.get_double("Free surface upwinding");
      prm.leave_subsection();
#ifdef GRAINFLOW_USE_PETSC
      // PETSc wants each rank's rows contiguous, which the block numbering
      // of (u, p) is not
      require_input(p.linear_solver != LinearSolver::direct,
                    "Flow solver/Linear solver",
                    "the direct solver needs the Trilinos build");
#endif
      require_input(p.nonlinear_tolerance > 0.,
                    "Flow solver/Nonlinear tolerance",
                    "the tolerance must be positive");
      require_input(p.linear_tolerance > 0.,
                    "Flow solver/Linear solver tolerance",
                    "the tolerance must be positive");
      require_input(p.initial_viscosity > 0.,
                    "Flow solver/Initial viscosity",
                    "the initial viscosity must be positive");
      require_input(p.continuation_factor > 1.,
                    "Flow solver/Continuation factor",
                    "the continuation factor must exceed 1");
      return p;
    }
  } // namespace flow
} // namespace grainflow
