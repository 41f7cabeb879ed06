#include <deal.II/base/qprojector.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/reference_cell.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>

#include <grainflow/rheology/nonlocal_fluidity.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace rheology
  {
    template <int dim>
    NonlocalFluidity<dim>::NonlocalFluidity(
      const LocalFluidity                                     &local,
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const dealii::Mapping<dim>                              &mapping,
      const unsigned int                                       degree,
      std::vector<PeriodicPair>                                periodic,
      std::vector<dealii::types::boundary_id>                  walls)
        : local(local)
        , triangulation(triangulation)
        , mapping(mapping)
        , fe(degree)
        , periodic(std::move(periodic))
        , walls(local.parameters.wall_fluidity_ratio >= 0.
                  ? std::move(walls)
                  : std::vector<dealii::types::boundary_id>())
        , dofs(triangulation)
    {
    }



    template <int dim>
    void
    NonlocalFluidity<dim>::setup()
    {
      using namespace dealii;
      const MPI_Comm comm = triangulation.get_communicator();
      dofs.distribute_dofs(fe);
      const IndexSet owned_dofs = dofs.locally_owned_dofs();
      const IndexSet relevant   = DoFTools::extract_locally_relevant_dofs(dofs);
      constraints.clear();
      constraints.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dofs, constraints);
      for (const auto &pair : periodic)
        DoFTools::make_periodicity_constraints(dofs,
                                               pair.first,
                                               pair.second,
                                               pair.direction,
                                               constraints);
      constraints.close();

      DynamicSparsityPattern pattern(relevant);
      DoFTools::make_sparsity_pattern(dofs, pattern, constraints, false);
      SparsityTools::distribute_sparsity_pattern(pattern,
                                                 owned_dofs,
                                                 comm,
                                                 relevant);
      matrix.reinit(owned_dofs, owned_dofs, pattern, comm);
      rhs.reinit(owned_dofs, comm);
      owned.reinit(owned_dofs, comm);
      ghosted.reinit(owned_dofs, relevant, comm);
      solved = false;
    }



    template <int dim>
    void
    NonlocalFluidity<dim>::assemble(const FlowState &state)
    {
      using namespace dealii;
      matrix = 0.;
      rhs    = 0.;
      const QGauss<dim>                    quadrature(fe.degree + 1);
      const QGauss<dim - 1>                face_quadrature(fe.degree + 1);
      FEValues<dim>                        values(mapping,
                           fe,
                           quadrature,
                           update_values | update_gradients
                             | update_JxW_values);
      FEFaceValues<dim>                    face_values(mapping,
                                    fe,
                                    face_quadrature,
                                    update_values | update_JxW_values);
      const unsigned int                   n = fe.n_dofs_per_cell();
      FullMatrix<double>                   cell_matrix(n, n);
      Vector<double>                       cell_rhs(n);
      std::vector<types::global_dof_index> indices(n);
      FluidityInput                        input, face_input;
      const double penalty = 10. * (fe.degree + 1.) * (fe.degree + 1.);

      for (const auto &cell : dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        values.reinit(cell);
        input.resize(quadrature.size());
        state(cell, quadrature, input);
        cell_matrix = 0.;
        cell_rhs    = 0.;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          const double xi
            = local.cooperativity_length(input.friction[q], input.diameter[q]);
          const double g_loc = local.local_fluidity(input.friction[q],
                                                    input.pressure[q],
                                                    input.diameter[q],
                                                    input.density[q]);
          // (K4) weakly: xi^2 (grad g, grad v) + (g, v) = (g_loc, v)
          for (unsigned int i = 0; i < n; ++i)
          {
            for (unsigned int j = 0; j < n; ++j)
              cell_matrix(i, j)
                += (xi * xi * values.shape_grad(i, q) * values.shape_grad(j, q)
                    + values.shape_value(i, q) * values.shape_value(j, q))
                   * values.JxW(q);
            cell_rhs(i) += g_loc * values.shape_value(i, q) * values.JxW(q);
          }
        }
        for (const unsigned int f : cell->face_indices())
        {
          if (!cell->face(f)->at_boundary()
              || std::find(walls.begin(),
                           walls.end(),
                           cell->face(f)->boundary_id())
                   == walls.end())
            continue;
          face_values.reinit(cell, f);
          const Quadrature<dim> on_cell = QProjector<dim>::project_to_face(
            ReferenceCells::get_hypercube<dim>(),
            face_quadrature,
            f);
          face_input.resize(face_quadrature.size());
          state(cell, on_cell, face_input);
          // the cell's extent normal to the wall (strip cells are long)
          const double h = cell->measure() / cell->face(f)->measure();
          for (unsigned int q = 0; q < face_quadrature.size(); ++q)
          {
            const double xi
              = local.cooperativity_length(face_input.friction[q],
                                           face_input.diameter[q]);
            const double kappa = penalty * xi * xi / h;
            const double g_w   = local.wall_fluidity(face_input.friction[q],
                                                   face_input.pressure[q],
                                                   face_input.diameter[q],
                                                   face_input.density[q]);
            for (unsigned int i = 0; i < n; ++i)
            {
              for (unsigned int j = 0; j < n; ++j)
                cell_matrix(i, j) += kappa * face_values.shape_value(i, q)
                                     * face_values.shape_value(j, q)
                                     * face_values.JxW(q);
              cell_rhs(i) += kappa * g_w * face_values.shape_value(i, q)
                             * face_values.JxW(q);
            }
          }
        }
        cell->get_dof_indices(indices);
        constraints.distribute_local_to_global(cell_matrix,
                                               cell_rhs,
                                               indices,
                                               matrix,
                                               rhs);
      }
      matrix.compress(VectorOperation::add);
      rhs.compress(VectorOperation::add);
    }



    template <int dim>
    double
    NonlocalFluidity<dim>::solve(const FlowState &state)
    {
      using namespace dealii;
      assemble(state);
      LA::MPI::Vector                          previous(owned);
      LA::MPI::PreconditionAMG                 amg;
      LA::MPI::PreconditionAMG::AdditionalData data;
      amg.initialize(matrix, data);
      SolverControl control(1000, 1e-10 * std::max(rhs.l2_norm(), 1e-300));
      SolverCG<LA::MPI::Vector> cg(control);
      if (rhs.l2_norm() > 0.)
        cg.solve(matrix, owned, rhs, amg);
      else
        owned = 0.;
      iterations = control.last_step();
      constraints.distribute(owned);
      ghosted = owned;

      const double norm = owned.l2_norm();
      previous -= owned;
      const double change
        = !solved ? 1. : (norm > 0. ? previous.l2_norm() / norm : 0.);
      solved = true;
      return change;
    }



    template <int dim>
    bool
    NonlocalFluidity<dim>::has_solution() const
    {
      return solved;
    }



    template <int dim>
    void
    NonlocalFluidity<dim>::values(
      const CellIterator                    &cell,
      const std::vector<dealii::Point<dim>> &unit_points,
      std::vector<double>                   &g) const
    {
      const typename dealii::DoFHandler<dim>::active_cell_iterator
        dof_cell(&triangulation, cell->level(), cell->index(), &dofs);
      std::vector<dealii::types::global_dof_index> indices(
        fe.n_dofs_per_cell());
      dof_cell->get_dof_indices(indices);
      g.assign(unit_points.size(), 0.);
      for (unsigned int q = 0; q < unit_points.size(); ++q)
        for (unsigned int i = 0; i < indices.size(); ++i)
          g[q] += ghosted[indices[i]] * fe.shape_value(i, unit_points[q]);
    }



    template <int dim>
    const dealii::DoFHandler<dim> &
    NonlocalFluidity<dim>::dof_handler() const
    {
      return dofs;
    }



    template <int dim>
    const LA::MPI::Vector &
    NonlocalFluidity<dim>::solution() const
    {
      return ghosted;
    }



    template <int dim>
    unsigned int
    NonlocalFluidity<dim>::last_iterations() const
    {
      return iterations;
    }



    template class NonlocalFluidity<2>;
  } // namespace rheology
} // namespace grainflow
