#include <deal.II/base/function.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/lac/block_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <grainflow/flow/flow_solver.h>

#include <algorithm>

namespace grainflow
{
  namespace flow
  {
    unsigned int
    NonlinearSolveStatistics::total_linear_iterations() const
    {
      unsigned int sum = 0;
      for (const unsigned int n : linear_iterations)
        sum += n;
      return sum;
    }



    namespace
    {
      /// a velocity function (dim components) as one of (u, p) with p = 0,
      /// for interpolation on the Taylor-Hood system
      template <int dim>
      class VelocityAndZeroPressure : public dealii::Function<dim>
      {
      public:
        VelocityAndZeroPressure(const dealii::Function<dim> &u)
            : dealii::Function<dim>(dim + 1)
            , u(u)
        {
        }
        double
        value(const dealii::Point<dim> &p, const unsigned int c) const override
        {
          return c < dim ? u.value(p, c) : 0.;
        }

      private:
        const dealii::Function<dim> &u;
      };
    } // namespace



    template <int dim>
    FlowSolver<dim>::FlowSolver(
      const FlowSolverParameters                              &parameters,
      const dealii::parallel::distributed::Triangulation<dim> &tria,
      const geometry::Scene<dim>                              &scene,
      const geometry::FlowBoundaryConditions<dim>             &conditions,
      const rheology::MixtureViscosity                        &viscosity,
      const rheology::Mixture                                 &mixture,
      const rheology::CompositionField<dim>                   &composition,
      dealii::ConditionalOStream                              &pcout,
      dealii::TimerOutput                                     &timer)
        : parameters(parameters)
        , triangulation(tria)
        , scene(scene)
        , conditions(conditions)
        , viscosity(viscosity)
        , mixture(mixture)
        , composition(composition)
        , mpi_communicator(tria.get_communicator())
        , pcout(pcout)
        , timer(timer)
        , fe(dealii::FE_Q<dim>(parameters.pressure_degree + 1),
             dim,
             dealii::FE_Q<dim>(parameters.pressure_degree),
             1)
        , mapping_q(parameters.pressure_degree + 1)
        , dofs(tria)
        , active_viscosity(&viscosity)
    {
    }



    template <int dim>
    void
    FlowSolver<dim>::setup()
    {
      dealii::TimerOutput::Scope t(timer, "flow: setup");
      distribute_dofs();
      // the first iterate satisfies the Dirichlet values
      current_solution = 0.;
      solution_constraints.distribute(current_solution);
      ghosted_solution = current_solution;
      n_time_steps     = 0;
      history          = 1;
    }



    template <int dim>
    void
    FlowSolver<dim>::prepare_for_refinement()
    {
      solution_transfer
        = std::make_unique<dealii::parallel::distributed::
                             SolutionTransfer<dim, LA::MPI::BlockVector>>(dofs);
      solution_transfer->prepare_for_coarsening_and_refinement(
        {&ghosted_solution, &old_solution, &older_solution});
    }



    template <int dim>
    void
    FlowSolver<dim>::mesh_refined()
    {
      Assert(solution_transfer != nullptr,
             dealii::ExcMessage("prepare_for_refinement() was not called"));
      dealii::TimerOutput::Scope t(timer, "flow: setup");
      distribute_dofs();
      // the iterate and both time levels of BDF2 on the new mesh: the next
      // step goes on from where the coarser mesh left off
      std::vector<LA::MPI::BlockVector> transferred(
        3,
        LA::MPI::BlockVector(owned_partitioning, mpi_communicator));
      std::vector<LA::MPI::BlockVector *> out;
      for (auto &v : transferred)
        out.push_back(&v);
      solution_transfer->interpolate(out);
      solution_transfer.reset();
      current_solution = transferred[0];
      solution_constraints.distribute(current_solution);
      ghosted_solution = current_solution;
      old_solution     = transferred[1];
      older_solution   = transferred[2];
      // the error estimate's third level is not carried over
      history = std::min(history, 2u);
    }



    template <int dim>
    void
    FlowSolver<dim>::distribute_dofs()
    {
      using namespace dealii;
      dofs.distribute_dofs(fe);
      if (viscosity.is_nonlocal())
      {
        if (fluidity == nullptr)
        {
          // K4's rough walls: where the velocity is prescribed in every
          // component, and the Coulomb walls
          std::vector<types::boundary_id> walls;
          for (const auto &bc : conditions.velocity)
            if (std::all_of(bc.components.begin(),
                            bc.components.end(),
                            [](const bool b)
                            {
                              return b;
                            }))
              walls.push_back(bc.boundary);
          for (const auto &wall : conditions.friction_wall)
            walls.push_back(wall.boundary);
          std::vector<typename rheology::NonlocalFluidity<dim>::PeriodicPair>
            periodic;
          for (const auto &pair : conditions.periodic)
            periodic.push_back({pair.first, pair.second, pair.direction});
          fluidity = std::make_unique<rheology::NonlocalFluidity<dim>>(
            viscosity.local_fluidity(),
            triangulation,
            mapping_q,
            fe.degree,
            periodic,
            walls);
        }
        fluidity->setup();
      }
      std::vector<unsigned int> block_component(dim + 1, 0);
      block_component[dim] = 1;
      DoFRenumbering::component_wise(dofs, block_component);

      const std::vector<types::global_dof_index> dofs_per_block
        = DoFTools::count_dofs_per_fe_block(dofs, block_component);
      const types::global_dof_index n_u = dofs_per_block[0],
                                    n_p = dofs_per_block[1];
      owned_partitioning      = {dofs.locally_owned_dofs().get_view(0, n_u),
                                 dofs.locally_owned_dofs().get_view(n_u, n_u + n_p)};
      const IndexSet relevant = DoFTools::extract_locally_relevant_dofs(dofs);
      relevant_partitioning
        = {relevant.get_view(0, n_u), relevant.get_view(n_u, n_u + n_p)};

      setup_constraints();
      setup_matrices();

      current_solution.reinit(owned_partitioning, mpi_communicator);
      update.reinit(owned_partitioning, mpi_communicator);
      system_rhs.reinit(owned_partitioning, mpi_communicator);
      load_vector.reinit(owned_partitioning, mpi_communicator);
      ghosted_solution.reinit(owned_partitioning,
                              relevant_partitioning,
                              mpi_communicator);
      old_solution.reinit(ghosted_solution);
      older_solution.reinit(ghosted_solution);
      oldest_solution.reinit(ghosted_solution);
    }



    template <int dim>
    void
    FlowSolver<dim>::set_initial_velocity(const dealii::Function<dim> &u0)
    {
      using namespace dealii;
      AssertDimension(u0.n_components, dim);
      VectorTools::interpolate(mapping_q,
                               dofs,
                               VelocityAndZeroPressure<dim>(u0),
                               current_solution);
      solution_constraints.distribute(current_solution);
      ghosted_solution = current_solution;
    }



    template <int dim>
    void
    FlowSolver<dim>::mesh_moved()
    {
      // a normal-flux constraint eliminates the velocity component along
      // the larger component of the normal, which can change as a wall
      // vertex slides: the sparsity pattern follows the constrained set
      const dealii::IndexSet constrained_before = constrained_dofs();
      setup_constraints();
      // (collective: every rank rebuilds if one's set changed)
      if (dealii::Utilities::MPI::max(constrained_dofs() != constrained_before
                                        ? 1
                                        : 0,
                                      mpi_communicator))
        setup_matrices();
      solution_constraints.distribute(current_solution);
      ghosted_solution = current_solution;
    }



    template <int dim>
    void
    FlowSolver<dim>::setup_constraints()
    {
      using namespace dealii;
      const IndexSet relevant = DoFTools::extract_locally_relevant_dofs(dofs);
      for (AffineConstraints<double> *c :
           {&solution_constraints, &update_constraints})
      {
        c->clear();
        c->reinit(relevant);
        DoFTools::make_hanging_node_constraints(dofs, *c);
        for (const auto &pair : conditions.periodic)
          DoFTools::make_periodicity_constraints(dofs,
                                                 pair.first,
                                                 pair.second,
                                                 pair.direction,
                                                 *c);
      }

      for (const auto &bc : conditions.velocity)
      {
        std::vector<bool> mask(dim + 1, false);
        for (unsigned int d = 0; d < dim; ++d)
          mask[d] = bc.components[d];
        // the velocity function has dim components; extend it by a
        // pressure component for interpolation on the FESystem
        const Functions::ZeroFunction<dim> zero(dim + 1);
        VectorTools::interpolate_boundary_values(mapping_q,
                                                 dofs,
                                                 bc.boundary,
                                                 VelocityAndZeroPressure<dim>(
                                                   *bc.velocity),
                                                 solution_constraints,
                                                 ComponentMask(mask));
        VectorTools::interpolate_boundary_values(mapping_q,
                                                 dofs,
                                                 bc.boundary,
                                                 zero,
                                                 update_constraints,
                                                 ComponentMask(mask));
      }
      // Coulomb walls: u . n = U_w . n (the update: u . n = 0); the normal
      // is the mapped one, so the constraint follows a curved wall
      for (const auto &wall : conditions.friction_wall)
      {
        const std::map<types::boundary_id, const Function<dim> *> velocity{
          {wall.boundary, wall.velocity.get()}};
        VectorTools::compute_nonzero_normal_flux_constraints(
          dofs,
          0,
          {wall.boundary},
          velocity,
          solution_constraints,
          mapping_q);
        VectorTools::compute_no_normal_flux_constraints(dofs,
                                                        0,
                                                        {wall.boundary},
                                                        update_constraints,
                                                        mapping_q);
      }
      solution_constraints.close();
      update_constraints.close();
    }



    template <int dim>
    dealii::IndexSet
    FlowSolver<dim>::constrained_dofs() const
    {
      dealii::IndexSet constrained(dofs.n_dofs());
      for (const auto &line : update_constraints.get_lines())
        constrained.add_index(line.index);
      return constrained;
    }



    template <int dim>
    void
    FlowSolver<dim>::setup_matrices()
    {
      using namespace dealii;
      const IndexSet relevant = DoFTools::extract_locally_relevant_dofs(dofs);

      // The sparsity pattern (block or not) of the couplings `couples(c, d)`
      // says, distributed over the ranks.
      auto make_pattern = [&](auto &dsp, const auto &couples)
      {
        Table<2, DoFTools::Coupling> coupling(dim + 1, dim + 1);
        for (unsigned int c = 0; c < dim + 1; ++c)
          for (unsigned int d = 0; d < dim + 1; ++d)
            coupling[c][d] = couples(c, d) ? DoFTools::always : DoFTools::none;
        DoFTools::make_sparsity_pattern(dofs,
                                        coupling,
                                        dsp,
                                        update_constraints,
                                        false);
        SparsityTools::distribute_sparsity_pattern(dsp,
                                                   dofs.locally_owned_dofs(),
                                                   mpi_communicator,
                                                   relevant);
      };
      auto make_matrix
        = [&](LA::MPI::BlockSparseMatrix &matrix, const auto &couples)
      {
        matrix.clear();
        BlockDynamicSparsityPattern dsp(relevant_partitioning);
        make_pattern(dsp, couples);
        matrix.reinit(owned_partitioning, dsp, mpi_communicator);
      };
      // system: full velocity coupling (the Newton term couples components),
      // velocity-pressure, no pressure-pressure
      const auto system_coupling = [](unsigned int c, unsigned int d)
      {
        return !(c == dim && d == dim);
      };
      if (parameters.linear_solver == LinearSolver::direct)
      {
        // the whole system in one matrix (Trilinos: FlowSolverParameters
        // refuses the direct solver in the PETSc build)
        DynamicSparsityPattern dsp(relevant);
        make_pattern(dsp, system_coupling);
        // (the factorisation reads its matrix when it is destroyed)
        factorisation.reset();
        direct_matrix.reinit(dofs.locally_owned_dofs(),
                             dofs.locally_owned_dofs(),
                             dsp,
                             mpi_communicator);
        return;
      }
      make_matrix(system_matrix, system_coupling);
      // preconditioner: the weighted pressure mass matrix only
      const auto pressure_coupling = [](unsigned int c, unsigned int d)
      {
        return c == dim && d == dim;
      };
      make_matrix(preconditioner_matrix, pressure_coupling);
      inertial_schur_matrix.clear();
      inertial_schur_amg.reset();
      inertial_schur_stale = true;
      if (parameters.inertial_schur && parameters.inertia)
      {
        bool local_open = false;
        for (const auto &face : triangulation.active_face_iterators())
          if (face->at_boundary() && is_open_boundary(face->boundary_id()))
            local_open = true;
        has_open_boundary
          = Utilities::MPI::max(local_open ? 1 : 0, mpi_communicator) > 0;
        if (has_open_boundary)
          make_matrix(inertial_schur_matrix, pressure_coupling);
      }
    }



    template <int dim>
    const LA::MPI::BlockVector &
    FlowSolver<dim>::solution() const
    {
      return ghosted_solution;
    }



    template <int dim>
    const dealii::DoFHandler<dim> &
    FlowSolver<dim>::dof_handler() const
    {
      return dofs;
    }



    template <int dim>
    const dealii::FESystem<dim> &
    FlowSolver<dim>::finite_element() const
    {
      return fe;
    }



    template <int dim>
    const dealii::Mapping<dim> &
    FlowSolver<dim>::mapping() const
    {
      return mapping_q;
    }



    template <int dim>
    dealii::types::global_dof_index
    FlowSolver<dim>::n_dofs() const
    {
      return dofs.n_dofs();
    }



    template <int dim>
    void
    FlowSolver<dim>::set_mesh_velocity(const dealii::DoFHandler<dim> &dofs_w,
                                       const LA::MPI::Vector         &w)
    {
      mesh_dofs     = &dofs_w;
      mesh_velocity = &w;
    }



    template class FlowSolver<2>;
  } // namespace flow
} // namespace grainflow
