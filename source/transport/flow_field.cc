#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/numerics/vector_tools.h>

#include <grainflow/transport/flow_field.h>

namespace grainflow
{
  namespace transport
  {
    template <int dim>
    PrescribedFlowField<dim>::PrescribedFlowField(
      std::shared_ptr<const dealii::Function<dim>> velocity,
      std::shared_ptr<const dealii::Function<dim>> shear_rate,
      std::shared_ptr<const dealii::Function<dim>> pressure)
        : velocity(velocity)
        , shear_rate(shear_rate)
        , pressure(pressure)
    {
    }



    template <int dim>
    void
    PrescribedFlowField<dim>::evaluate(
      const typename dealii::Triangulation<dim>::active_cell_iterator &,
      const dealii::Quadrature<dim> &,
      const std::vector<dealii::Point<dim>> &points,
      std::vector<FlowPointState<dim>>      &states) const
    {
      states.resize(points.size());
      dealii::Vector<double> u(dim);
      for (unsigned int q = 0; q < points.size(); ++q)
      {
        FlowPointState<dim> &s = states[q];
        s                      = FlowPointState<dim>();
        if (velocity)
        {
          velocity->vector_value(points[q], u);
          for (unsigned int d = 0; d < dim; ++d)
            s.velocity[d] = u(d);
        }
        if (shear_rate)
          s.shear_rate = shear_rate->value(points[q]);
        if (pressure)
        {
          s.pressure          = pressure->value(points[q]);
          s.pressure_gradient = pressure->gradient(points[q]);
        }
      }
    }



    template <int dim>
    StreamFunctionFlowField<dim>::StreamFunctionFlowField(
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const dealii::Mapping<dim>                              &mapping,
      const dealii::Function<dim>                             &stream_function,
      std::shared_ptr<const dealii::Function<dim>>             pressure,
      const unsigned int                                       degree)
        : mapping(mapping)
        , fe(degree)
        , dofs(triangulation)
        , pressure(pressure)
    {
      using namespace dealii;
      static_assert(dim == 2, "a stream function describes a 2D flow");
      dofs.distribute_dofs(fe);
      const IndexSet owned = dofs.locally_owned_dofs();
      IndexSet       relevant;
      DoFTools::extract_locally_relevant_dofs(dofs, relevant);
      LA::MPI::Vector interpolated(owned, triangulation.get_communicator());
      VectorTools::interpolate(mapping, dofs, stream_function, interpolated);
      psi.reinit(owned, relevant, triangulation.get_communicator());
      psi = interpolated;
    }



    template <int dim>
    void
    StreamFunctionFlowField<dim>::evaluate(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Quadrature<dim>         &reference_points,
      const std::vector<dealii::Point<dim>> &points,
      std::vector<FlowPointState<dim>>      &states) const
    {
      using namespace dealii;
      const typename DoFHandler<dim>::active_cell_iterator psi_cell(
        &cell->get_triangulation(),
        cell->level(),
        cell->index(),
        &dofs);
      FEValues<dim> &fe_values = pool.get(mapping,
                                          fe,
                                          reference_points,
                                          update_gradients | update_hessians);
      fe_values.reinit(psi_cell);
      const unsigned int          n = reference_points.size();
      std::vector<Tensor<1, dim>> gradients(n);
      std::vector<Tensor<2, dim>> hessians(n);
      fe_values.get_function_gradients(psi, gradients);
      fe_values.get_function_hessians(psi, hessians);
      states.resize(n);
      for (unsigned int q = 0; q < n; ++q)
      {
        FlowPointState<dim> &s = states[q];
        s                      = FlowPointState<dim>();
        s.velocity[0]          = gradients[q][1];
        s.velocity[1]          = -gradients[q][0];
        const auto &H          = hessians[q];
        s.shear_rate           = std::sqrt(4. * H[0][1] * H[0][1]
                                 + (H[1][1] - H[0][0]) * (H[1][1] - H[0][0]));
        if (pressure)
        {
          s.pressure          = pressure->value(points[q]);
          s.pressure_gradient = pressure->gradient(points[q]);
        }
      }
    }



    template <int dim>
    SolvedFlowField<dim>::SolvedFlowField(const flow::FlowSolver<dim> &flow)
        : flow(flow)
    {
    }



    template <int dim>
    void
    SolvedFlowField<dim>::evaluate(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Quadrature<dim> &reference_points,
      const std::vector<dealii::Point<dim>> &,
      std::vector<FlowPointState<dim>> &states) const
    {
      using namespace dealii;
      const typename DoFHandler<dim>::active_cell_iterator flow_cell(
        &cell->get_triangulation(),
        cell->level(),
        cell->index(),
        &flow.dof_handler());
      FEValues<dim> &fe_values = pool.get(flow.mapping(),
                                          flow.finite_element(),
                                          reference_points,
                                          update_values | update_gradients);
      fe_values.reinit(flow_cell);
      const unsigned int                   n = reference_points.size();
      std::vector<Tensor<1, dim>>          u(n), grad_p(n);
      std::vector<SymmetricTensor<2, dim>> strain(n);
      std::vector<double>                  p(n);
      const FEValuesExtractors::Vector     velocities(0);
      const FEValuesExtractors::Scalar     pressure(dim);
      fe_values[velocities].get_function_values(flow.solution(), u);
      fe_values[velocities].get_function_symmetric_gradients(flow.solution(),
                                                             strain);
      fe_values[pressure].get_function_values(flow.solution(), p);
      fe_values[pressure].get_function_gradients(flow.solution(), grad_p);
      states.resize(n);
      for (unsigned int q = 0; q < n; ++q)
      {
        states[q].velocity          = u[q];
        states[q].shear_rate        = std::sqrt(2. * strain[q] * strain[q]);
        states[q].divergence        = trace(strain[q]);
        states[q].pressure          = p[q];
        states[q].pressure_gradient = grad_p[q];
      }
    }



    template <int dim>
    MeshRelativeFlowField<dim>::MeshRelativeFlowField(
      const FlowField<dim>          &flow,
      const dealii::DoFHandler<dim> &mesh_dofs,
      const LA::MPI::Vector         &mesh_velocity)
        : flow(flow)
        , mesh_dofs(mesh_dofs)
        , mesh_velocity(mesh_velocity)
    {
    }



    template <int dim>
    MeshRelativeFlowField<dim>::MeshRelativeFlowField(
      const FlowField<dim>          &flow,
      const dealii::DoFHandler<dim> &mesh_dofs,
      const LA::MPI::Vector         &mesh_velocity,
      const dealii::Mapping<dim>    &flow_mapping,
      const dealii::Mapping<dim>    &transport_mapping)
        : flow(flow)
        , mesh_dofs(mesh_dofs)
        , mesh_velocity(mesh_velocity)
        , flow_mapping(&flow_mapping)
        , transport_mapping(&transport_mapping)
    {
    }



    template <int dim>
    void
    MeshRelativeFlowField<dim>::evaluate(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Quadrature<dim>         &reference_points,
      const std::vector<dealii::Point<dim>> &points,
      std::vector<FlowPointState<dim>>      &states) const
    {
      using namespace dealii;
      flow.evaluate(cell, reference_points, points, states);
      const typename DoFHandler<dim>::active_cell_iterator mesh_cell(
        &cell->get_triangulation(),
        cell->level(),
        cell->index(),
        &mesh_dofs);
      // shape values do not depend on the mapping: Q1 is enough
      FEValues<dim> &fe_values = pool.get(StaticMappingQ1<dim>::mapping,
                                          mesh_dofs.get_fe(),
                                          reference_points,
                                          update_values);
      fe_values.reinit(mesh_cell);
      std::vector<Tensor<1, dim>> w(reference_points.size());
      fe_values[FEValuesExtractors::Vector(0)]
        .get_function_values(mesh_velocity, w);
      if (flow_mapping != nullptr)
      {
        FEValues<dim> &from = pool.get(*flow_mapping,
                                       mesh_dofs.get_fe(),
                                       reference_points,
                                       update_jacobians);
        FEValues<dim> &to   = pool.get(*transport_mapping,
                                     mesh_dofs.get_fe(),
                                     reference_points,
                                     update_jacobians);
        from.reinit(mesh_cell);
        to.reinit(mesh_cell);
        for (unsigned int q = 0; q < w.size(); ++q)
        {
          const Tensor<2, dim> J_f(from.jacobian(q)), J_t(to.jacobian(q));
          const double         ratio = determinant(J_f) / determinant(J_t);
          states[q].velocity
            = ratio * (J_t * (invert(J_f) * states[q].velocity));
          states[q].divergence *= ratio;
        }
      }
      for (unsigned int q = 0; q < w.size(); ++q)
        states[q].velocity -= w[q];
    }



    template <int dim>
    TransverseFlowField<dim>::TransverseFlowField(
      const FlowField<dim>         &flow,
      const dealii::Tensor<1, dim> &direction)
        : flow(flow)
        , direction(direction / direction.norm())
    {
    }



    template <int dim>
    void
    TransverseFlowField<dim>::evaluate(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Quadrature<dim>         &reference_points,
      const std::vector<dealii::Point<dim>> &points,
      std::vector<FlowPointState<dim>>      &states) const
    {
      flow.evaluate(cell, reference_points, points, states);
      for (auto &state : states)
        state.velocity -= (state.velocity * direction) * direction;
    }



    template class PrescribedFlowField<2>;
    template class StreamFunctionFlowField<2>;
    template class SolvedFlowField<2>;
    template class MeshRelativeFlowField<2>;
    template class TransverseFlowField<2>;
  } // namespace transport
} // namespace grainflow
