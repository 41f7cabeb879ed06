#ifndef grainflow_transport_flow_field_h
#define grainflow_transport_flow_field_h

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>

#include <grainflow/core/linear_algebra.h>
#include <grainflow/flow/flow_solver.h>
#include <grainflow/transport/fe_values_pool.h>

#include <memory>
#include <vector>

namespace grainflow
{
  namespace transport
  {
    /// The flow quantities the segregation closures read at one point.
    template <int dim>
    struct FlowPointState
    {
      dealii::Tensor<1, dim> velocity;
      double                 shear_rate = 0.;
      double                 pressure   = 0.;
      dealii::Tensor<1, dim> pressure_gradient;
      /// div u of the flow itself (not of u - w): zero for the prescribed
      /// flows, small but not zero for a solved Taylor-Hood one (its
      /// incompressibility holds against the pressure space only)
      double divergence = 0.;
      /// the local solids fraction f the closures see (R6): not the flow
      /// field's to give, the transport sets it from the mixture and phi
      double solids_fraction = 0.;
    };

    /**
     * What the transport solver asks of the flow: its state at given points
     * of a cell. The points come twice: on the reference cell (for finite
     * element fields) and in real space (for prescribed functions).
     */
    template <int dim>
    class FlowField
    {
    public:
      virtual ~FlowField() = default;

      virtual void
      evaluate(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim>         &reference_points,
        const std::vector<dealii::Point<dim>> &points,
        std::vector<FlowPointState<dim>>      &states) const = 0;
    };

    /**
     * A flow given by functions: velocity (dim components), and optionally
     * the shear rate and the pressure (whose gradient is taken from the
     * function). Used by the transport validation cases (VALIDATION.md T1-T5)
     * and by the kinematic modes.
     */
    template <int dim>
    class PrescribedFlowField : public FlowField<dim>
    {
    public:
      PrescribedFlowField(
        std::shared_ptr<const dealii::Function<dim>> velocity,
        std::shared_ptr<const dealii::Function<dim>> shear_rate,
        std::shared_ptr<const dealii::Function<dim>> pressure);

      void
      evaluate(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim>         &reference_points,
        const std::vector<dealii::Point<dim>> &points,
        std::vector<FlowPointState<dim>>      &states) const override;

    private:
      std::shared_ptr<const dealii::Function<dim>> velocity;
      std::shared_ptr<const dealii::Function<dim>> shear_rate;
      std::shared_ptr<const dealii::Function<dim>> pressure;
    };

    /**
     * A divergence-free flow from a stream function (2D): psi is
     * interpolated on continuous Q_k over the mesh and u_h = (d psi_h/dy,
     * -d psi_h/dx). Then div u_h = 0 in every cell, u_h . n is continuous
     * across faces and zero on the boundaries where psi = 0, so a uniform
     * phi stays uniform up to quadrature. The shear rate
     * sqrt(2 D:D) = sqrt(4 psi_xy^2 + (psi_yy - psi_xx)^2) comes from the
     * Hessian of psi_h; the pressure, if given, from its function.
     */
    template <int dim>
    class StreamFunctionFlowField : public FlowField<dim>
    {
    public:
      StreamFunctionFlowField(
        const dealii::parallel::distributed::Triangulation<dim> &triangulation,
        const dealii::Mapping<dim>                              &mapping,
        const dealii::Function<dim>                 &stream_function,
        std::shared_ptr<const dealii::Function<dim>> pressure,
        const unsigned int                           degree = 2);

      void
      evaluate(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim>         &reference_points,
        const std::vector<dealii::Point<dim>> &points,
        std::vector<FlowPointState<dim>>      &states) const override;

    private:
      const dealii::Mapping<dim>                  &mapping;
      const dealii::FE_Q<dim>                      fe;
      dealii::DoFHandler<dim>                      dofs;
      LA::MPI::Vector                              psi;
      std::shared_ptr<const dealii::Function<dim>> pressure;
      mutable FEValuesPool<dim>                    pool;
    };

    /// The mu(I) flow computed by a FlowSolver on the same mesh.
    template <int dim>
    class SolvedFlowField : public FlowField<dim>
    {
    public:
      SolvedFlowField(const flow::FlowSolver<dim> &flow);

      void
      evaluate(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim>         &reference_points,
        const std::vector<dealii::Point<dim>> &points,
        std::vector<FlowPointState<dim>>      &states) const override;

    private:
      const flow::FlowSolver<dim> &flow;
      mutable FEValuesPool<dim>    pool;
    };

    /**
     * A flow without its velocity along a direction e in which neither the
     * flow nor phi varies (the periodic strip of a fully developed chute):
     * there u . e carries phi into each point as much as out of it,
     * u . grad phi = (u - (u . e) e) . grad phi, so T1 is the same with
     * u - (u . e) e. The transport's explicit step is then not limited by
     * the flow along the strip, the fastest velocity and the one that moves
     * nothing. Shear rate, pressure and div u are those of `flow`.
     */
    template <int dim>
    class TransverseFlowField : public FlowField<dim>
    {
    public:
      TransverseFlowField(const FlowField<dim>         &flow,
                          const dealii::Tensor<1, dim> &direction);

      void
      evaluate(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim>         &reference_points,
        const std::vector<dealii::Point<dim>> &points,
        std::vector<FlowPointState<dim>>      &states) const override;

    private:
      const FlowField<dim>        &flow;
      const dealii::Tensor<1, dim> direction;
    };

    /**
     * A flow seen from a moving mesh (ALE): the velocity of `flow` minus the
     * mesh velocity w, the rest unchanged. On cells that move with w, phi
     * is carried across their faces by u - w (the ALE form of T1, see
     * TransportSolver::mesh_moved()). w is a finite-element field on the
     * same triangulation (ghosted), evaluated at the same reference points.
     *
     * A flow solved on another placement of the cells (`flow_mapping`, the
     * mesh at the end of the step, while the transport takes the middle,
     * `transport_mapping`) is carried to the transport's cells by the
     * contravariant Piola map u -> (det J_t / det J_f)^-1 J_t J_f^-1 u,
     * which keeps each face's flux u . n ds and scales div u by
     * det J_f / det J_t: the flux of a discretely divergence-free u through
     * the surface stays what the solve made it. Read on the transport's
     * cells unmapped, the end mesh's u has a divergence there of the order
     * of the step's mesh motion times grad u, which unbalances the
     * surface's in- and outflow of the mixture (doc/scenes/drum.md).
     */
    template <int dim>
    class MeshRelativeFlowField : public FlowField<dim>
    {
    public:
      /// `flow` evaluated at the transport's own points (a prescribed one)
      MeshRelativeFlowField(const FlowField<dim>          &flow,
                            const dealii::DoFHandler<dim> &mesh_dofs,
                            const LA::MPI::Vector         &mesh_velocity);
      /// `flow`'s values belong to the cells placed by `flow_mapping`
      MeshRelativeFlowField(const FlowField<dim>          &flow,
                            const dealii::DoFHandler<dim> &mesh_dofs,
                            const LA::MPI::Vector         &mesh_velocity,
                            const dealii::Mapping<dim>    &flow_mapping,
                            const dealii::Mapping<dim>    &transport_mapping);

      void
      evaluate(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim>         &reference_points,
        const std::vector<dealii::Point<dim>> &points,
        std::vector<FlowPointState<dim>>      &states) const override;

    private:
      const FlowField<dim>          &flow;
      const dealii::DoFHandler<dim> &mesh_dofs;
      const LA::MPI::Vector         &mesh_velocity;
      const dealii::Mapping<dim>    *flow_mapping      = nullptr;
      const dealii::Mapping<dim>    *transport_mapping = nullptr;
      mutable FEValuesPool<dim>      pool;
    };
  } // namespace transport
} // namespace grainflow

#endif
