#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <grainflow/flow/flow_solver.h>

#include <algorithm>
#include <vector>

namespace grainflow
{
  namespace flow
  {
    template <int dim>
    bool
    FlowSolver<dim>::uses_inertial_schur() const
    {
      return parameters.linear_solver == LinearSolver::iterative
             && parameters.inertial_schur && parameters.inertia
             && has_open_boundary && bdf_coefficients[0] > 0.;
    }



    template <int dim>
    bool
    FlowSolver<dim>::is_open_boundary(
      const dealii::types::boundary_id boundary) const
    {
      for (const auto &v : conditions.velocity)
        if (v.boundary == boundary
            && std::all_of(v.components.begin(),
                           v.components.end(),
                           [](const bool c)
                           {
                             return c;
                           }))
          return false;
      for (const auto &wall : conditions.friction_wall)
        if (wall.boundary == boundary)
          return false;
      for (const auto &pair : conditions.periodic)
        if (pair.first == boundary || pair.second == boundary)
          return false;
      return true;
    }



    /*
     * The inertial part of the Schur complement (Cahouet and Chabard 1988,
     * "Some fast 3D finite element solvers for the generalized Stokes
     * problem"). With the time derivative of (R8) by BDF2, the velocity
     * block is rho_b a0 M_u + (viscous terms), so where inertia dominates
     * S = B A^-1 B^T ~ B (rho_b a0 M_u)^-1 B^T, a pressure Laplacian
     * L_p(1/(rho_b a0)) = (grad p, grad q / (rho_b a0)). Its boundary
     * conditions are those B M_u^-1 B^T inherits: homogeneous Neumann where
     * the velocity is prescribed, Dirichlet where it may flow through the
     * boundary (a free surface, a traction, a confining wall). The
     * Dirichlet condition is imposed weakly by a penalty
     * sigma (p, q)_face / (rho_b a0), sigma = 10 (k + 1)^2 / h (a Robin
     * condition that tends to Dirichlet as h -> 0): the operator is a
     * preconditioner, and any condition that removes the constants will do,
     * but a Neumann boundary there would make the inertial term singular
     * where it matters most, at the surface.
     */
    template <int dim>
    void
    FlowSolver<dim>::assemble_inertial_schur()
    {
      using namespace dealii;
      TimerOutput::Scope t(timer, "flow: Schur assembly");

      const FEValuesExtractors::Scalar pressure(dim);
      const QGauss<dim>                quadrature(fe.degree + 1);
      const QGauss<dim - 1>            face_quadrature(fe.degree + 1);
      FEValues<dim>                    fe_values(mapping_q,
                              fe,
                              quadrature,
                              update_gradients | update_JxW_values);
      FEFaceValues<dim>                face_values(mapping_q,
                                    fe,
                                    face_quadrature,
                                    update_values | update_JxW_values);

      const unsigned int        n_dofs = fe.n_dofs_per_cell();
      std::vector<unsigned int> pressure_dofs;
      for (unsigned int i = 0; i < n_dofs; ++i)
        if (fe.system_to_component_index(i).first == dim)
          pressure_dofs.push_back(i);

      const double penalty_factor
        = 10. * (fe.degree) * (fe.degree); // (k + 1)^2, k = degree - 1
      const double a0 = bdf_coefficients[0];

      FullMatrix<double>                   cell_matrix(n_dofs, n_dofs);
      std::vector<types::global_dof_index> dof_indices(n_dofs);
      std::vector<double>                  diameter(quadrature.size()),
        density(quadrature.size());
      std::vector<Tensor<1, dim>> grad_p(n_dofs);

      inertial_schur_matrix = 0.;
      for (const auto &cell : dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        composition.mixture_properties(cell, quadrature, diameter, density);
        cell_matrix     = 0.;
        double mean_rho = 0., volume = 0.;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          const double rho_b = mixture.solids_fraction * density[q];
          const double JxW   = fe_values.JxW(q);
          mean_rho += rho_b * JxW;
          volume += JxW;
          for (const unsigned int i : pressure_dofs)
            grad_p[i] = fe_values[pressure].gradient(i, q);
          for (const unsigned int i : pressure_dofs)
            for (const unsigned int j : pressure_dofs)
              cell_matrix(i, j) += grad_p[i] * grad_p[j] / (rho_b * a0) * JxW;
        }
        mean_rho /= volume;

        for (const unsigned int f : cell->face_indices())
        {
          if (!cell->face(f)->at_boundary()
              || !is_open_boundary(cell->face(f)->boundary_id()))
            continue;
          face_values.reinit(cell, f);
          const double sigma
            = penalty_factor / cell->face(f)->measure() / (mean_rho * a0);
          for (unsigned int q = 0; q < face_quadrature.size(); ++q)
            for (const unsigned int i : pressure_dofs)
              for (const unsigned int j : pressure_dofs)
                cell_matrix(i, j) += sigma * face_values[pressure].value(i, q)
                                     * face_values[pressure].value(j, q)
                                     * face_values.JxW(q);
        }
        cell->get_dof_indices(dof_indices);
        update_constraints.distribute_local_to_global(cell_matrix,
                                                      dof_indices,
                                                      inertial_schur_matrix);
      }
      inertial_schur_matrix.compress(VectorOperation::add);

      inertial_schur_amg = std::make_unique<LA::MPI::PreconditionAMG>();
      LA::MPI::PreconditionAMG::AdditionalData data;
#ifdef GRAINFLOW_USE_PETSC
      data.symmetric_operator = true;
#else
      data.elliptic              = true;
      data.higher_order_elements = fe.degree > 2;
      data.smoother_sweeps       = 2;
#endif
      inertial_schur_amg->initialize(inertial_schur_matrix.block(1, 1), data);
      inertial_schur_stale = false;
    }



    template bool
    FlowSolver<2>::uses_inertial_schur() const;
    template bool
    FlowSolver<2>::is_open_boundary(const dealii::types::boundary_id) const;
    template void
    FlowSolver<2>::assemble_inertial_schur();
  } // namespace flow
} // namespace grainflow
