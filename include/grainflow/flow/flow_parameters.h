#ifndef grainflow_flow_flow_parameters_h
#define grainflow_flow_flow_parameters_h

#include <deal.II/base/parameter_handler.h>

namespace grainflow
{
  namespace flow
  {
    /// How the nonlinearity of eta(D, p) is iterated.
    enum class NonlinearSolver
    {
      picard,
      newton,
      picard_then_newton
    };

    /// How the linearised saddle-point system is solved.
    enum class LinearSolver
    {
      /// FGMRES with the block Schur preconditioner (AMG, M_p(1/eta))
      iterative,
      /// a sparse LU factorisation of the whole system (MUMPS)
      direct
    };

    /**
     * Subsection "Flow solver": discretisation and solver settings of
     * FlowSolver.
     */
    struct FlowSolverParameters
    {
      /// k of the Taylor-Hood pair Q(k+1)-Q(k).
      unsigned int pressure_degree;

      NonlinearSolver nonlinear_solver;
      double          nonlinear_tolerance;
      unsigned int    max_nonlinear_iterations;
      /// relative residual below which Picard hands over to Newton
      double newton_switch_tolerance;
      bool   line_search;
      /// direct solver: keep a factorisation while it contracts the
      /// residual (chord iterations)
      bool reuse_factorisation;

      LinearSolver linear_solver;
      double       linear_tolerance;
      unsigned int max_linear_iterations;
      /// 0: one AMG V-cycle for the velocity block; > 0: inner GMRES to
      /// this relative tolerance
      double velocity_block_tolerance;
      /// iterative solver, transient with inertia: add rho_b a0's pressure
      /// Laplacian to the Schur approximation (Cahouet-Chabard)
      bool inertial_schur;

      /// continuation in the shear-rate floor gdot_min for steady solves
      bool   continuation;
      double continuation_factor;

      /// viscosity of the Stokes solve that gives the first iterate
      double initial_viscosity;

      /// rho_b (du/dt + u.grad u) in (R8)
      bool inertia;

      /// theta of the free-surface stabilisation (Kaus et al. 2010): the
      /// surface traction taken at the surface moved by theta dt u
      double free_surface_stabilisation;
      /// the fraction of first-order upwinding of the free surface's
      /// advection along itself (FreeSurfaceMesh)
      double free_surface_upwinding;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      static FlowSolverParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };
  } // namespace flow
} // namespace grainflow

#endif
