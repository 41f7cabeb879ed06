#include <deal.II/dofs/dof_tools.h>

#include <grainflow/core/input_error.h>
#include <grainflow/transport/transport_solver.h>

namespace grainflow
{
  namespace transport
  {
    template <int dim>
    LA::MPI::Vector
    TransportSolver<dim>::segregation_flux() const
    {
      using namespace dealii;
      AssertThrow(have_flow,
                  ExcMessage("segregation_flux() before set_flow()"));
      // F = phi (1 - phi) V - D grad phi (T1) at the volume quadrature
      // points, projected per component with the scalar inverse mass: the
      // components of vector_fe are copies of fe.
      const SegregationClosure<dim> &closure = *model.closure;
      FEValues<dim>                  fe_values(mapping,
                              fe,
                              cell_quadrature,
                              update_values | update_gradients
                                | update_JxW_values);
      const unsigned int n = fe.n_dofs_per_cell(), n_q = cell_quadrature.size();
      std::vector<double>                  values(n_q);
      std::vector<Tensor<1, dim>>          gradients(n_q);
      std::vector<Vector<double>>          rhs(dim, Vector<double>(n));
      Vector<double>                       local(n);
      std::vector<types::global_dof_index> indices(vector_fe.n_dofs_per_cell());
      const IndexSet  owned_vector_dofs = vector_dofs.locally_owned_dofs();
      LA::MPI::Vector owned(owned_vector_dofs, communicator);
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          const unsigned int index = cell->active_cell_index();
          const auto        &flow  = flow_cache[index].volume;
          const auto        &sigma = kinetic_stress_cache[index];
          fe_values.reinit(cell);
          fe_values.get_function_values(ghosted_phi, values);
          fe_values.get_function_gradients(ghosted_phi, gradients);
          for (auto &r : rhs)
            r = 0.;
          for (unsigned int q = 0; q < n_q; ++q)
          {
            const auto           point = make_point(values[q],
                                          flow[q],
                                          sigma.volume[q],
                                          sigma.volume_gradient[q]);
            const Tensor<1, dim> flux
              = values[q] * (1. - values[q]) * closure.velocity_scale(point)
                - model.diffusivity(point) * gradients[q];
            for (unsigned int d = 0; d < dim; ++d)
              for (unsigned int i = 0; i < n; ++i)
                rhs[d](i)
                  += flux[d] * fe_values.shape_value(i, q) * fe_values.JxW(q);
          }
          const typename DoFHandler<dim>::active_cell_iterator vector_cell(
            &triangulation,
            cell->level(),
            cell->index(),
            &vector_dofs);
          vector_cell->get_dof_indices(indices);
          for (unsigned int d = 0; d < dim; ++d)
          {
            inverse_mass[index].vmult(local, rhs[d]);
            for (unsigned int i = 0; i < n; ++i)
              owned(indices[vector_fe.component_to_system_index(d, i)])
                = local(i);
          }
        }
      owned.compress(VectorOperation::insert);
      IndexSet relevant_vector_dofs;
      DoFTools::extract_locally_relevant_dofs(vector_dofs,
                                              relevant_vector_dofs);
      LA::MPI::Vector flux(owned_vector_dofs,
                           relevant_vector_dofs,
                           communicator);
      flux = owned;
      return flux;
    }



    template <int dim>
    const dealii::DoFHandler<dim> &
    TransportSolver<dim>::flux_dof_handler() const
    {
      return vector_dofs;
    }



    template LA::MPI::Vector
    TransportSolver<2>::segregation_flux() const;
    template const dealii::DoFHandler<2> &
    TransportSolver<2>::flux_dof_handler() const;
  } // namespace transport
} // namespace grainflow
