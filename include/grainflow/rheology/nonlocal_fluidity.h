#ifndef grainflow_rheology_nonlocal_fluidity_h
#define grainflow_rheology_nonlocal_fluidity_h

#include <deal.II/base/quadrature.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>

#include <grainflow/core/linear_algebra.h>
#include <grainflow/rheology/local_fluidity.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace grainflow
{
  namespace rheology
  {
    /**
     * The fluidity field g of K4 on the flow's mesh: continuous Q_k, solved
     * from
     *   -div(xi^2 grad g) + g = g_loc,
     * n . grad g = 0 on the boundary except on the walls, where (if a wall
     * fluidity ratio is given) g = g_w is imposed by a penalty
     * kappa (g - g_w) with kappa = 10 (k+1)^2 xi^2 / h. The flow's state
     * comes from a function, so that this module does not know the flow
     * solver. Periodic pairs as the flow's.
     */
    template <int dim>
    class NonlocalFluidity
    {
    public:
      using CellIterator =
        typename dealii::Triangulation<dim>::active_cell_iterator;
      /// Fill `input` at the points of `quadrature` on `cell` (a cell or a
      /// face quadrature projected onto the cell).
      using FlowState = std::function<void(const CellIterator &,
                                           const dealii::Quadrature<dim> &,
                                           FluidityInput &)>;
      struct PeriodicPair
      {
        dealii::types::boundary_id first, second;
        unsigned int               direction;
      };

      NonlocalFluidity(
        const LocalFluidity                                     &local,
        const dealii::parallel::distributed::Triangulation<dim> &triangulation,
        const dealii::Mapping<dim>                              &mapping,
        const unsigned int                                       degree,
        std::vector<PeriodicPair>                                periodic,
        std::vector<dealii::types::boundary_id>                  walls);

      /// DoFs, constraints, matrix; forgets the solution
      void
      setup();
      /// Solve K4 with the flow's current state; returns the relative l2
      /// change of g (1 on the first solve).
      double
      solve(const FlowState &state);
      bool
      has_solution() const;
      /// g at points of the reference cell of `cell` (locally owned)
      void
      values(const CellIterator                    &cell,
             const std::vector<dealii::Point<dim>> &unit_points,
             std::vector<double>                   &g) const;
      const dealii::DoFHandler<dim> &
      dof_handler() const;
      /// the ghosted g
      const LA::MPI::Vector &
      solution() const;
      /// CG iterations of the last solve
      unsigned int
      last_iterations() const;

    private:
      void
      assemble(const FlowState &state);

      const LocalFluidity                                     &local;
      const dealii::parallel::distributed::Triangulation<dim> &triangulation;
      const dealii::Mapping<dim>                              &mapping;
      const dealii::FE_Q<dim>                                  fe;
      const std::vector<PeriodicPair>                          periodic;
      const std::vector<dealii::types::boundary_id>            walls;
      dealii::DoFHandler<dim>                                  dofs;
      dealii::AffineConstraints<double>                        constraints;
      LA::MPI::SparseMatrix                                    matrix;
      LA::MPI::Vector                                          rhs;
      LA::MPI::Vector                                          owned;
      LA::MPI::Vector                                          ghosted;
      bool                                                     solved = false;
      unsigned int                                             iterations = 0;
    };
  } // namespace rheology
} // namespace grainflow

#endif
