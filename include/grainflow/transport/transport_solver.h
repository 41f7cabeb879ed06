#ifndef grainflow_transport_transport_solver_h
#define grainflow_transport_transport_solver_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <grainflow/core/linear_algebra.h>
#include <grainflow/core/slab_window.h>
#include <grainflow/core/sparse_lu.h>
#include <grainflow/rheology/mixture.h>
#include <grainflow/transport/block_adder.h>
#include <grainflow/transport/flow_field.h>
#include <grainflow/transport/segregation_closure.h>
#include <grainflow/transport/transport_parameters.h>

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace grainflow
{
  namespace transport
  {
    /// Counters for the run log and the benchmarks.
    struct TransportStatistics
    {
      unsigned int time_steps              = 0;
      unsigned int diffusion_solves        = 0;
      unsigned int diffusion_iterations    = 0;
      unsigned int preconditioner_builds   = 0;
      unsigned int kinetic_stress_updates  = 0;
      unsigned int diffusion_assemblies    = 0;
      unsigned int limited_cells           = 0;
      unsigned int solids_fraction_updates = 0;
      /// implicit advection: its steps, their linear solves, LU
      /// factorisations and GMRES iterations, the cell averages brought
      /// back into [0, 1] from their neighbours, the attempts halved and
      /// the steps taken again in SSP-RK3 sub-steps (averages out of
      /// [0, 1] that their neighbours could not take)
      unsigned int implicit_steps          = 0;
      unsigned int implicit_solves         = 0;
      unsigned int implicit_factorisations = 0;
      unsigned int implicit_iterations     = 0;
      unsigned int repaired_averages       = 0;
      unsigned int implicit_halvings       = 0;
      unsigned int implicit_fallbacks      = 0;
    };

    /**
     * Segregation transport (PHYSICS.md T1) of the concentration phi of
     * species 0 on the flow mesh:
     *
     *   d phi/dt + div(phi u + phi (1 - phi) V - D grad phi) = 0.
     *
     * Discontinuous Q(p) elements. The hyperbolic part uses the local
     * Lax-Friedrichs flux and SSP-RK3, followed at every stage by the
     * Zhang-Shu scaling limiter (Zhang & Shu, J. Comput. Phys. 229, 2010),
     * which moves the point values of each cell towards its average: the
     * average, hence the mass, is untouched, and with the bound-preserving
     * time step the averages stay in [0, 1], so the limited solution does
     * too. Diffusion is symmetric interior penalty, implicit in the IMEX
     * Runge-Kutta scheme ARS(2,3,2), whose steady states do not depend on
     * the time step. Walls
     * and free surfaces get zero total normal flux; periodic faces couple.
     *
     * The flow enters through a FlowField, evaluated once per flow change
     * and cached at every quadrature point.
     *
     * With a dilatant mixture (R6) the equation is weighted by
     * omega = f(I)/f, f(I) taken at the flow and phi of set_flow() and
     * fixed until the next one (seed 001 (14) assumes df/dt = 0):
     *
     *   omega d phi/dt + div(omega (phi u + phi (1 - phi) V - D grad phi)) = 0,
     *
     * which conserves the integral of f phi. It is the species' mass balance
     * only where the mixture's continuity div(f u) = 0 holds, i.e. where u
     * runs along the lines of constant f (the fully developed chutes). With
     * a constant f, omega = 1 exactly.
     *
     * The implementation is split: transport_solver.cc (setup, flow cache,
     * measures), transport_hyperbolic.cc (fluxes, limiter, SSP-RK3, time
     * step), transport_diffusion.cc (SIPG and the implicit solves),
     * transport_kinetic_stress.cc (K1-K3).
     */
    template <int dim>
    class TransportSolver
    {
    public:
      TransportSolver(
        const TransportParameters                               &parameters,
        const dealii::parallel::distributed::Triangulation<dim> &tria,
        const dealii::Mapping<dim>                              &mapping,
        const rheology::Mixture                                 &mixture,
        const SegregationModel<dim>                             &model,
        dealii::TimerOutput                                     &timer);

      void
      setup();

      /// L2 projection of phi_0(x) (cellwise, so the averages are exact).
      void
      set_concentration(const dealii::Function<dim> &phi_0);

      /// Re-read the flow (and recompute sigma_k and D that depend on it).
      void
      set_flow(const FlowField<dim> &flow);

      /**
       * Boundaries the mixture crosses: a free surface that the mesh
       * follows only approximately (its vertices move with u . n, the flow
       * between them is quadratic and a step newer), so (u - w) . n is
       * small there but not zero. phi leaves and enters with the mixture at
       * its value inside (a uniform phi stays uniform); the segregation and
       * diffusion fluxes are zero (the species do not separate across it).
       * The mass of phi then follows the granular area, which the surface
       * keeps (FreeSurfaceMesh). Elsewhere: zero total flux.
       */
      void
      set_mixture_boundaries(
        const std::vector<dealii::types::boundary_id> &boundaries);

      /**
       * A mesh that moves over [start, end] (ALE), in three calls. The
       * basis moves with the cells, so (T1) reads d/dt (M(t) phi) =
       * R(phi; u - w) with w the mesh velocity, and phi's coefficients
       * change only through R.
       *
       * prepare_for_mesh_motion(), before the vertices move: keep each
       * cell's weights at the start.
       */
      void
      prepare_for_mesh_motion();
      /**
       * After they have moved, with the mapping at the middle of the
       * motion (where R is taken) and `end_mapping` at its end: M(t) is
       * linear in t between the start's and the end's. For linear vertex
       * paths the midpoint rule is exact for the area a cell sweeps (the
       * discrete geometric conservation law), so a uniform phi has
       * M(t) phi = phi M(t) 1 at every stage and stays uniform. set_flow()
       * must follow, with the flow relative to the mesh
       * (MeshRelativeFlowField). Needs the split time integration.
       */
      void
      mesh_moved(const dealii::Mapping<dim> &end_mapping,
                 const double                start,
                 const double                end);
      /// With the mapping at the end of the motion: the cells' geometry
      /// there (phi's coefficients are already the end's).
      void
      mesh_motion_finished();

      /// A volume source s(x, t) of (T1) (manufactured solutions, T3).
      void
      set_source(dealii::Function<dim> *source);

      /// The largest step the bound-preserving condition allows, times the
      /// Courant number; with `fluxes` false, that of what the implicit
      /// advection leaves explicit (phi div u_h, where the mixture crosses a
      /// free surface).
      double
      stable_time_step(const bool fluxes = true) const;

      /// The largest step advance() takes: stable_time_step() for IMEX
      /// ARS(2,3,2), the splitting interval for the split scheme (which
      /// sub-steps within it), and for the implicit advection the
      /// splitting interval or its explicit part's stable step.
      double
      step_limit() const;

      /// Advance from `time` to `time + time_step` (time_step <=
      /// step_limit()).
      void
      advance(const double time, const double time_step);

      /// Recompute sigma_k from the current phi and the cached flow (the
      /// density in sigma_k = rho_b <v'v'> follows phi). advance() calls it
      /// when phi has moved by more than the Closure refresh tolerance.
      void
      update_kinetic_stress();

      /// True if sigma_k changes with phi: a K1 or K2 model and species that
      /// differ in diameter or density (through d_mix and rho_b).
      bool
      kinetic_stress_follows_concentration() const;

      /// integral of omega phi (of phi for a constant f): the conserved
      /// quantity f phi / f
      double
      total_mass() const;
      /// min and max of phi over the points the limiter controls
      std::pair<double, double>
      bounds() const;
      /// || phi - exact ||_L2
      double
      l2_error(const dealii::Function<dim> &exact) const;
      /// the integrals of phi (first) and of 1 (second) over each of the
      /// `n_slabs` equal slabs of `window` (for S(t), seed 003 (4.1)),
      /// summed over the ranks
      std::pair<std::vector<double>, std::vector<double>>
      bin_integrals(const SlabWindow<dim> &window,
                    const unsigned int     n_slabs) const;
      /// the means of f(x) over species 0 (weight phi) and species 1
      /// (weight 1 - phi)
      std::pair<double, double>
      species_means(
        const std::function<double(const dealii::Point<dim> &)> &f) const;
      /// centres of mass along `axis` of species 0 and 1
      std::pair<double, double>
      centres_of_mass(const unsigned int axis) const;
      /// the kinetic stress field (K1, K2; zero otherwise), ghosted
      const LA::MPI::Vector &
      kinetic_stress() const;
      /// the segregation flux F = phi (1 - phi) V - D grad phi of species 0
      /// relative to the mixture velocity (T1), projected cellwise on
      /// (Q_p)^dim over flux_dof_handler(); ghosted. Needs set_flow().
      LA::MPI::Vector
      segregation_flux() const;
      const dealii::DoFHandler<dim> &
      flux_dof_handler() const;

      /// phi at points (each owned by some rank; result on every rank)
      std::vector<double>
      point_values(const std::vector<dealii::Point<dim>> &points) const;

      const LA::MPI::Vector &
      solution() const;
      const dealii::DoFHandler<dim> &
      dof_handler() const;
      const dealii::Mapping<dim> &
      get_mapping() const;
      dealii::types::global_dof_index
      n_dofs() const;
      const TransportStatistics &
      statistics() const;

      /// phi at the points of `quadrature` on `cell` (for the mixture
      /// properties the flow solver asks for)
      void
      concentration_values(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim> &quadrature,
        std::vector<double>           &values) const;

    private:
      /// the flow at the volume and face quadrature points of one cell
      struct CellFlow
      {
        std::vector<FlowPointState<dim>>                      volume;
        std::array<std::vector<FlowPointState<dim>>, 2 * dim> faces;
      };

      /// sigma_k and its gradient at the same points
      struct CellKineticStress
      {
        std::vector<double>                      volume;
        std::vector<dealii::Tensor<1, dim>>      volume_gradient;
        std::array<std::vector<double>, 2 * dim> faces;
        std::array<std::vector<dealii::Tensor<1, dim>>, 2 * dim> faces_gradient;
      };

      SegregationPoint<dim>
      make_point(const double                  phi,
                 const FlowPointState<dim>    &flow,
                 const double                  sigma_k,
                 const dealii::Tensor<1, dim> &grad_sigma_k) const;

      /// R(phi): the hyperbolic residual (volume and face integrals) at
      /// `time`; the explicit rate is M^{-1} R
      /// (with `fluxes` false, without the flux F(phi) in the volume, on
      /// interior faces and on the faces the mixture crosses: the implicit
      /// advection's explicit part, phi div u_h and the source)
      void
      assemble_hyperbolic_residual(const LA::MPI::Vector &ghosted_phi,
                                   const double           time,
                                   LA::MPI::Vector       &residual,
                                   const bool             fluxes = true);
      /// v <- M_omega^{-1} v, block by block (M_omega the mass weighted by
      /// omega = f(I)/f)
      void
      apply_inverse_mass(LA::MPI::Vector &v) const;
      /// omega = f(I)/f at a cached flow point (1 for a constant f)
      double
      weight(const FlowPointState<dim> &flow) const;
      /// f(I) at the cached flow points from the current phi, and the
      /// omega-weighted mass blocks, shape integrals and cell volumes
      void
      update_solids_fraction();
      /// v <- B v for a block-diagonal B given cell by cell
      void
      apply_cell_blocks(const std::vector<dealii::FullMatrix<double>> &blocks,
                        LA::MPI::Vector                               &v) const;
      /// the cells' mass matrices, their inverses, shape integrals and
      /// volumes on the mapping's current points
      void
      compute_cell_geometry();
      /// Zhang-Shu's scaling about the cell averages that keep the
      /// omega-weighted integral (or the integral with the shape functions'
      /// `integrals` and the cells' `volumes`, a moving mesh's at one time)
      void
      apply_limiter(LA::MPI::Vector &phi);
      void
      apply_limiter(LA::MPI::Vector                           &phi,
                    const std::vector<dealii::Vector<double>> &integrals,
                    const std::vector<double>                 &volumes);
      /// SSP-RK3 in Shu-Osher form: D = 0
      void
      explicit_step(const double time, const double time_step);
      /// ... on a moving mesh: each stage's forward-Euler step as
      /// M(t_b) phi_b = M(t_a) phi_a + dt R(phi_a), the limiter with the
      /// averages at t_b
      void
      explicit_step_on_moving_mesh(const double time, const double time_step);
      /// IMEX ARS(2,3,2): D > 0
      void
      imex_step(const double time, const double time_step);
      /// Lie splitting: SSP-RK3 sub-steps over the interval, then backward
      /// Euler for the diffusion (D > 0, Time integration = split)
      void
      split_step(const double time, const double interval);
      /// IMEX ARS(2,2,2): the flux F = phi u + phi (1 - phi) V and the
      /// diffusion linearly implicit, the rest of R explicit; a stage's
      /// averages brought back into [0, 1] by repair_averages(), the step
      /// halved where that does not suffice, then taken as split_step() (or
      /// SSP-RK3 sub-steps with D = 0)
      void
      implicit_advection_step(const double time, const double time_step);
      /// stable_time_step(false): the step the implicit advection's
      /// explicit part (phi div u_h) allows
      double
      explicit_part_time_step() const;
      /// A(phi*) with A(phi) phi = the flux terms of R(phi): the local
      /// Lax-Friedrichs flux of phi (u + (1 - phi*) V(phi*)) with the
      /// explicit scheme's alpha, linear in phi, and where the mixture
      /// crosses a free surface its outflow (in advection_matrix) and the
      /// inflow that brings it back (the rank-one crossing_inflow
      /// crossing_outflow^T); phi* (ghosted) is clamped to [0, 1]
      void
      assemble_advection_matrix(const LA::MPI::Vector &linearisation_point);
      /// the crossing_inflow and crossing_outflow of A at phi* (gathered
      /// into cell_values); the outflow's scale s
      double
      assemble_crossing_weights();
      /// dst = A src, the rank-one part included
      void
      apply_advection_matrix(const LA::MPI::Vector &src,
                             LA::MPI::Vector       &dst) const;
      /// masses - a_dt (A - K) into advection_system, `masses` the cells'
      /// mass blocks
      void
      assemble_advection_system(
        const double                                   a_dt,
        const std::vector<dealii::FullMatrix<double>> &masses);
      /// advection_system x = b by GMRES, preconditioned by the LU factors
      /// of this or an earlier stage matrix (Trilinos: KLU) or by ILU
      /// (PETSc), then the constant shift that restores masses . x =
      /// target
      void
      solve_advection_system(LA::MPI::Vector       &x,
                             const LA::MPI::Vector &b,
                             const LA::MPI::Vector &masses,
                             const double           target);
      /// Brings every cell average (with the shape integrals and volumes
      /// given) into [0, 1]: what lies beyond is moved to the cell's owned
      /// face neighbours within their bounds, each cell's values shifted by
      /// a constant; false, with v partly repaired, if some average stays
      /// out beyond round-off
      bool
      repair_averages(LA::MPI::Vector                           &v,
                      const std::vector<dealii::Vector<double>> &integrals,
                      const std::vector<double>                 &volumes);
      /// sigma_k again if phi moved beyond the refresh tolerance
      void
      refresh_kinetic_stress();

      void
      assemble_diffusion();
      /// (M + a dt K) x = b, then the constant shift that restores
      /// 1^T M x = 1^T b, the mass balance the exact solution has
      void
      solve_implicit(const double           a_dt,
                     LA::MPI::Vector       &x,
                     const LA::MPI::Vector &b);
      /// the same, the shift taken for the integrals `masses` of the shape
      /// functions and the mass `target` (a moving mesh's at the end)
      void
      solve_implicit(const double           a_dt,
                     LA::MPI::Vector       &x,
                     const LA::MPI::Vector &b,
                     const LA::MPI::Vector &masses,
                     const double           target);

      void
      update_ghosts();

      using CellValue    = std::function<double(
        const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
        const unsigned int                                            q,
        const dealii::FEValues<dim> &fe_values)>;
      using PointVisitor = std::function<
        void(const dealii::Point<dim> &x, const double phi, const double JxW)>;
      /// call `visit` at every volume quadrature point of the owned cells
      void
      for_each_point(const PointVisitor &visit) const;

      /// cellwise L2 projection of a function of the volume quadrature points
      void
      project_cellwise(const CellValue &value, LA::MPI::Vector &result) const;
      /// K2: the upwind DG solution of n . grad w = source, w = 0 on inflow
      void
      solve_geometric_fluctuations(LA::MPI::Vector &w);
      void
      reinit_flux_matrix(LA::MPI::SparseMatrix &matrix) const;

      const TransportParameters                                parameters;
      const dealii::parallel::distributed::Triangulation<dim> &triangulation;
      const dealii::Mapping<dim>                              &mapping;
      const rheology::Mixture                                 &mixture;
      const SegregationModel<dim>                             &model;
      dealii::TimerOutput                                     &timer;
      MPI_Comm                                                 communicator;

      const dealii::FE_DGQ<dim> fe;
      dealii::DoFHandler<dim>   dofs;
      /// fe^dim and its dofs, for vector fields (the segregation flux)
      const dealii::FESystem<dim>       vector_fe;
      dealii::DoFHandler<dim>           vector_dofs;
      const dealii::Quadrature<dim>     cell_quadrature;
      const dealii::Quadrature<dim - 1> face_quadrature;
      /// where the limiter enforces the bounds: Gauss x Gauss-Lobatto in
      /// each direction (Zhang & Shu 2010, section 3)
      const dealii::Quadrature<dim> limiter_points;
      /// shape function values at the limiter points (reference cell)
      dealii::FullMatrix<double> limiter_shape_values;

      dealii::IndexSet owned_dofs;
      dealii::IndexSet relevant_dofs;

      LA::MPI::Vector phi;
      LA::MPI::Vector ghosted_phi;

      std::vector<dealii::FullMatrix<double>> cell_mass;
      std::vector<dealii::FullMatrix<double>> inverse_mass;
      /// The cells' mass blocks, their inverses, shape integrals and
      /// volumes at one time of a mesh motion.
      struct CellMasses
      {
        std::vector<dealii::FullMatrix<double>> mass;
        std::vector<dealii::FullMatrix<double>> inverse;
        std::vector<dealii::Vector<double>>     shape_integrals;
        std::vector<double>                     volumes;
      };
      /// The motion under way: its interval and each owned cell's JxW at
      /// the volume points at its start and end (omega = 1: dilatancy is
      /// not allowed with a free surface).
      struct MeshMotion
      {
        double                           start = 0.;
        double                           end   = 0.;
        std::vector<std::vector<double>> JxW_start;
        std::vector<std::vector<double>> JxW_end;
      };
      std::optional<MeshMotion> motion;
      /// the JxW kept by prepare_for_mesh_motion()
      std::vector<std::vector<double>> JxW_before_motion;
      /// M(t) of the motion under way, linear between its ends
      void
      masses_at(const double time, CellMasses &masses) const;
      /// result <- B input for a block-diagonal B given cell by cell
      /// (`result` may be `input`)
      void
      apply_blocks(const std::vector<dealii::FullMatrix<double>> &blocks,
                   const LA::MPI::Vector                         &input,
                   LA::MPI::Vector                               &result) const;
      std::array<CellMasses, 3> stage_masses;
      /// integral of phi (1 - phi) v per dof (assemble_hyperbolic_residual)
      LA::MPI::Vector mixed_moments;
      /// integral of each shape function over each owned cell, and the
      /// cell volume: the cell average is sum_j phi_j w_j / |K|
      std::vector<dealii::Vector<double>> shape_integrals;
      std::vector<double>                 cell_volumes;
      /// the same weighted by omega: what the time steppers and the limiter
      /// conserve (equal to the above for a constant f)
      std::vector<dealii::FullMatrix<double>> weighted_inverse_mass;
      std::vector<dealii::Vector<double>>     weighted_shape_integrals;
      std::vector<double>                     weighted_volumes;
      std::vector<CellFlow>                   flow_cache;
      std::vector<CellKineticStress>          kinetic_stress_cache;
      /// K1/K2: sigma_k as a discontinuous field on `dofs` (ghosted)
      LA::MPI::Vector kinetic_stress_field;
      /// phi when sigma_k was last evaluated
      LA::MPI::Vector       phi_at_kinetic_stress;
      LA::MPI::SparseMatrix geometric_matrix;
      /// K2's factors (sparse LU; ILU for GMRES in the PETSc build), kept
      /// with its matrix while the flow and the mesh stay (the matrix reads
      /// only n = -grad p/|grad p|; phi enters the source); null: the
      /// operator is to be assembled
#if !defined(GRAINFLOW_USE_PETSC)
      std::unique_ptr<SparseLU> geometric_solver;
#else
      std::unique_ptr<LA::PreconditionIncompleteLU> geometric_solver;
#endif
      bool have_flow = false;

      /// flux-sparsity matrices of the diffusion step: mass M, SIPG K
      LA::MPI::SparseMatrix                     mass_matrix;
      LA::MPI::SparseMatrix                     diffusion_matrix;
      LA::MPI::SparseMatrix                     implicit_matrix;
      std::unique_ptr<LA::MPI::PreconditionAMG> implicit_preconditioner;
      /// M_omega 1: the omega-weighted integral of each shape function
      LA::MPI::Vector shape_masses;
      LA::MPI::Vector ones;
      /// CG's iterations in the first solve after the AMG's build, and
      /// whether the last solve needed so many more that it is rebuilt
      unsigned int iterations_after_build          = 0;
      bool         rebuild_implicit_preconditioner = false;
      double       implicit_a_dt                   = 0.;
      /// the implicit advection's A and its stage matrix, and (Trilinos)
      /// the stage matrix's LU factors, valid while it stays
      LA::MPI::SparseMatrix advection_matrix;
      LA::MPI::SparseMatrix advection_system;
      /// the cell and face blocks' positions in the flux-sparsity matrices
      BlockAdder advection_blocks, system_blocks, mass_blocks, diffusion_blocks;
      /// the rank-one part of A where the mixture crosses a free surface:
      /// the inflow faces' integrals of |u.n| v, and the outflow's of
      /// u.n v over the inflow Q_in, times the outflow's scale at phi*
      /// (empty without such faces); the stage matrix's a dt
      LA::MPI::Vector crossing_inflow;
      LA::MPI::Vector crossing_outflow;
      double          advection_system_a_dt = 0.;
#if !defined(GRAINFLOW_USE_PETSC)
      SparseLU advection_lu;
#endif
      /// phi before the last implicit step and that step's size (0: none
      /// since the last setup() or set_concentration()), from which the
      /// stages' linearisation points are extrapolated
      LA::MPI::Vector previous_phi;
      double          previous_step = 0.;
      /// GMRES's iterations with the factors of an earlier stage matrix
      /// as its preconditioner, the last time
      unsigned int advection_lu_iterations = 0;
      bool         advection_lu_current    = false;
      /// stage and work vectors of the time steppers, allocated once
      std::vector<LA::MPI::Vector> work;

      /// What the explicit operator reads of a cell face, kept between
      /// mesh motions.
      struct FaceGeometry
      {
        /// active cell index across the face (interior or periodic), or
        /// invalid at a boundary
        unsigned int neighbor      = dealii::numbers::invalid_unsigned_int;
        unsigned int neighbor_face = 0;
        /// a boundary the mixture crosses (set_mixture_boundaries)
        bool crossed = false;
        /// the side an interior face's flux is computed from, the same on
        /// every rank (the smaller CellId): each face once, and the same
        /// bits on one rank as on several
        bool computed_here  = false;
        bool neighbor_owned = false;
        /// N_i and grad N_i at the face's points, [q * n + i]
        std::vector<double>                 shape;
        std::vector<dealii::Tensor<1, dim>> shape_grad;
        std::vector<dealii::Tensor<1, dim>> normals;
        std::vector<double>                 JxW;
        std::vector<dealii::Point<dim>>     points;
      };
      /// ... and of a cell: its DoFs, its points' weights and the
      /// gradients of its shape functions there
      struct CellGeometry
      {
        std::vector<dealii::types::global_dof_index> dof_indices;
        /// an owned cell's DoFs as positions in this rank's elements of an
        /// owned (not ghosted) vector: read and written without the global
        /// index's look-up
        std::vector<unsigned int> owned_positions;
        std::vector<double>       JxW;
        /// grad N_i (x_q) JxW_q, [q * n + i]
        std::vector<dealii::Tensor<1, dim>> shape_grad_JxW;
        std::vector<dealii::Point<dim>>     points;
        /// the cell's measure from its vertices (the penalty's h)
        double                            measure = 0.;
        std::array<FaceGeometry, 2 * dim> faces;
      };
      /// the operator's geometry of every owned and ghost cell
      void
      compute_operator_geometry();
      /// phi's DoF values by cell, [active cell index * n + i], owned and
      /// ghost cells
      void
      gather_cell_values(const LA::MPI::Vector &phi_ghosted);
      /// phi at point q of the cell with index k, from the values gathered
      /// last and the shape values `shape` ([q * n + i]: volume_shape or a
      /// face's)
      double
                                value_at(const unsigned int         k,
                                         const std::vector<double> &shape,
                                         const unsigned int         q) const;
      std::vector<CellGeometry> operator_geometry;
      /// active cell indices of the owned cells, in iteration order
      std::vector<unsigned int> owned_cells;
      /// N_i at the cell quadrature points, [q * n + i] (the same on every
      /// cell: the values of a Lagrange basis do not depend on the mapping)
      std::vector<double> volume_shape;
      std::vector<double> cell_values, cell_residual, cell_mixed;
      /// the numerical flux times JxW at each face point, out of the side
      /// that computes it, [(cell * 2 dim + face) * n_q + q]
      std::vector<double> face_fluxes;
      bool                diffusion_active = false;

      std::vector<dealii::types::boundary_id> mixture_boundaries;
      dealii::Function<dim>                  *source = nullptr;
      TransportStatistics                     stats;
    };

    /// The mixture properties (R3)-(R4) from the transported phi, for the
    /// flow solver (two-way coupling).
    template <int dim>
    class TransportedComposition : public rheology::CompositionField<dim>
    {
    public:
      TransportedComposition(const rheology::Mixture    &mixture,
                             const TransportSolver<dim> &transport);

      void
      mixture_properties(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim> &quadrature,
        std::vector<double>           &diameter,
        std::vector<double>           &density) const override;
      /// true when the species differ in diameter or density (R3)-(R4)
      bool
      depends_on_concentration() const override;

    private:
      const rheology::Mixture    &mixture;
      const TransportSolver<dim> &transport;
    };
  } // namespace transport
} // namespace grainflow

#endif
