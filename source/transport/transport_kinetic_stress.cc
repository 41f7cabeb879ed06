#include <deal.II/fe/fe_interface_values.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/meshworker/mesh_loop.h>

#include <grainflow/core/input_error.h>
#include <grainflow/transport/transport_solver.h>

namespace grainflow
{
  namespace transport
  {
    namespace
    {
      template <int dim>
      struct UpwindScratch
      {
        UpwindScratch(const dealii::Mapping<dim>        &mapping,
                      const dealii::FiniteElement<dim>  &fe,
                      const dealii::Quadrature<dim>     &cell_quadrature,
                      const dealii::Quadrature<dim - 1> &face_quadrature)
            : fe_values(mapping,
                        fe,
                        cell_quadrature,
                        dealii::update_values | dealii::update_gradients
                          | dealii::update_JxW_values)
            , fe_face_values(mapping,
                             fe,
                             face_quadrature,
                             dealii::update_values | dealii::update_JxW_values
                               | dealii::update_normal_vectors)
            , fe_interface_values(mapping,
                                  fe,
                                  face_quadrature,
                                  dealii::update_values
                                    | dealii::update_JxW_values
                                    | dealii::update_normal_vectors)
        {
        }

        UpwindScratch(const UpwindScratch &other)
            : UpwindScratch(other.fe_values.get_mapping(),
                            other.fe_values.get_fe(),
                            other.fe_values.get_quadrature(),
                            other.fe_face_values.get_quadrature())
        {
        }

        dealii::FEValues<dim>          fe_values;
        dealii::FEFaceValues<dim>      fe_face_values;
        dealii::FEInterfaceValues<dim> fe_interface_values;
      };

      struct UpwindCopy
      {
        std::vector<dealii::types::global_dof_index> indices;
        dealii::FullMatrix<double>                   matrix;
        struct Face
        {
          std::vector<dealii::types::global_dof_index> indices;
          dealii::FullMatrix<double>                   matrix;
        };
        std::vector<Face> faces;
      };
    } // namespace



    template <int dim>
    void
    TransportSolver<dim>::solve_geometric_fluctuations(LA::MPI::Vector &w)
    {
      using namespace dealii;
      using Iterator = typename DoFHandler<dim>::active_cell_iterator;
      const KineticStressModel<dim> &kinetic = *model.kinetic_stress;
      const unsigned int             n       = fe.n_dofs_per_cell();
      // the operator only with a new flow or mesh; the source every time
      const bool assemble_operator = geometric_solver == nullptr;
      if (geometric_matrix.m() == 0)
        reinit_flux_matrix(geometric_matrix);
      if (assemble_operator)
        geometric_matrix = 0.;
      LA::MPI::Vector rhs(owned_dofs, communicator);

      // K2 (PHYSICS.md section 3, seed 004): n . grad w = (xi_v^2 / 2) d gdot^2
      // with w = <v'v'> = 0 where n enters the domain (the static base), in
      // the advective (non-conservative) form PHYSICS.md states: w grows by
      // the source along each line of n, whether or not the lines spread
      // (div n != 0 where the isobars curve). Upwind DG: on each cell
      //   int_K (n . grad w) v + int_{inflow faces} |n . nu| (w - w_up) v
      //     = int_K s v,
      // with w_up = 0 on the inflow boundary.
      const auto cell_worker =
        [&](const Iterator &cell, UpwindScratch<dim> &scratch, UpwindCopy &copy)
      {
        scratch.fe_values.reinit(cell);
        copy.indices.resize(n);
        cell->get_dof_indices(copy.indices);
        copy.matrix.reinit(n, n);
        copy.faces.clear();
        const auto &flow = flow_cache[cell->active_cell_index()].volume;
        for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
        {
          const Tensor<1, dim> direction
            = kinetic.accumulation_direction(flow[q].pressure_gradient);
          const double JxW = scratch.fe_values.JxW(q);
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
              copy.matrix(i, j)
                += (direction * scratch.fe_values.shape_grad(j, q))
                   * scratch.fe_values.shape_value(i, q) * JxW;
        }
      };

      // inflow boundary (n . nu < 0): |n . nu| (w - 0) v
      const auto boundary_worker = [&](const Iterator     &cell,
                                       const unsigned int  f,
                                       UpwindScratch<dim> &scratch,
                                       UpwindCopy         &copy)
      {
        scratch.fe_face_values.reinit(cell, f);
        const auto &flow = flow_cache[cell->active_cell_index()].faces[f];
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
        {
          const double inflow
            = -kinetic.accumulation_direction(flow[q].pressure_gradient)
              * scratch.fe_face_values.normal_vector(q);
          if (inflow > 0.)
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                copy.matrix(i, j) += inflow
                                     * scratch.fe_face_values.shape_value(j, q)
                                     * scratch.fe_face_values.shape_value(i, q)
                                     * scratch.fe_face_values.JxW(q);
        }
      };

      // interior faces: the downwind cell gets |n . nu| (w_down - w_up) v_down
      const auto face_worker = [&](const Iterator     &cell,
                                   const unsigned int  f,
                                   const unsigned int  sf,
                                   const Iterator     &ncell,
                                   const unsigned int  nf,
                                   const unsigned int  nsf,
                                   UpwindScratch<dim> &scratch,
                                   UpwindCopy         &copy)
      {
        auto &fiv = scratch.fe_interface_values;
        fiv.reinit(cell, f, sf, ncell, nf, nsf);
        const auto &flow_minus = flow_cache[cell->active_cell_index()].faces[f];
        const auto &flow_plus
          = flow_cache[ncell->active_cell_index()].faces[nf];
        auto &face           = copy.faces.emplace_back();
        face.indices         = fiv.get_interface_dof_indices();
        const unsigned int m = face.indices.size();
        face.matrix.reinit(m, m);
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
        {
          const double flux = kinetic.accumulation_direction(
                                0.5
                                * (flow_minus[q].pressure_gradient
                                   + flow_plus[q].pressure_gradient))
                              * fiv.normal(q);
          // shape_value(true, ...) is the first cell's: it is upwind when n
          // leaves it
          const bool upwind_is_first = flux > 0.;
          for (unsigned int i = 0; i < m; ++i)
          {
            const double v_down = fiv.shape_value(!upwind_is_first, i, q);
            if (v_down == 0.)
              continue;
            for (unsigned int j = 0; j < m; ++j)
              face.matrix(i, j) += std::abs(flux)
                                   * (fiv.shape_value(!upwind_is_first, j, q)
                                      - fiv.shape_value(upwind_is_first, j, q))
                                   * v_down * fiv.JxW(q);
          }
        }
      };

      // the source, every time: int_K s v from the kept geometry
      gather_cell_values(ghosted_phi);
      for (const unsigned int k : owned_cells)
      {
        const CellGeometry &g = operator_geometry[k];
        for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
        {
          const double source
            = kinetic.fluctuation_term(make_point(value_at(k, volume_shape, q),
                                                  flow_cache[k].volume[q],
                                                  0.,
                                                  {}));
          for (unsigned int i = 0; i < n; ++i)
            rhs(g.dof_indices[i])
              += source * volume_shape[q * n + i] * g.JxW[q];
        }
      }
      rhs.compress(VectorOperation::add);

      if (assemble_operator)
      {
        AffineConstraints<double> no_constraints;
        no_constraints.close();
        const auto copier = [&](const UpwindCopy &copy)
        {
          no_constraints.distribute_local_to_global(copy.matrix,
                                                    copy.indices,
                                                    geometric_matrix);
          for (const auto &face : copy.faces)
            no_constraints.distribute_local_to_global(face.matrix,
                                                      face.indices,
                                                      geometric_matrix);
        };
        UpwindScratch<dim> scratch(mapping,
                                   fe,
                                   cell_quadrature,
                                   face_quadrature);
        MeshWorker::mesh_loop(dofs.begin_active(),
                              dofs.end(),
                              cell_worker,
                              copier,
                              scratch,
                              UpwindCopy(),
                              MeshWorker::assemble_own_cells
                                | MeshWorker::assemble_boundary_faces
                                | MeshWorker::assemble_own_interior_faces_once
                                | MeshWorker::assemble_ghost_faces_once,
                              boundary_worker,
                              face_worker);
        geometric_matrix.compress(VectorOperation::add);
#if !defined(GRAINFLOW_USE_PETSC)
        geometric_solver = std::make_unique<SparseLU>();
        geometric_solver->factorise(geometric_matrix);
#else
        geometric_solver = std::make_unique<LA::PreconditionIncompleteLU>();
        geometric_solver->initialize(geometric_matrix);
#endif
      }

      LA::MPI::Vector solution(owned_dofs, communicator);
#if !defined(GRAINFLOW_USE_PETSC)
      // the operator changes only with the flow or the mesh, the source at
      // every evaluation: one back substitution with the kept factors of
      // the 2D DG upwind matrix instead of a GMRES solve to 1e-12 from zero
      geometric_solver->solve(solution, rhs);
#else
      SolverControl control(1000, 1e-12 * rhs.l2_norm());
      // right preconditioning: the residual the test reads is b - A w itself,
      // not its image under the (block-)ILU, which on several ranks is far
      // from A^-1 and let the left-preconditioned iteration stop early
      SolverGMRES<LA::MPI::Vector> gmres(
        control,
        SolverGMRES<LA::MPI::Vector>::AdditionalData(30, true));
      gmres.solve(geometric_matrix, solution, rhs, *geometric_solver);
#endif
      w = solution;
    }



    template <int dim>
    void
    TransportSolver<dim>::update_kinetic_stress()
    {
      using namespace dealii;
      if (!have_flow)
        return;
      TimerOutput::Scope             scope(timer, "transport: kinetic stress");
      const KineticStressModel<dim> *kinetic = model.kinetic_stress.get();
      using Kind = typename KineticStressModel<dim>::Kind;

      const unsigned int n = fe.n_dofs_per_cell();
      if (kinetic != nullptr && kinetic->kind() != Kind::prescribed)
      {
        // sigma_k = rho_b <v'v'>, with rho_b from the current phi, projected
        // cellwise (the mass matrix is block diagonal)
        LA::MPI::Vector w(owned_dofs, relevant_dofs, communicator);
        const bool      geometric = kinetic->kind() == Kind::geometric;
        if (geometric)
          solve_geometric_fluctuations(w);
        gather_cell_values(ghosted_phi);
        LA::MPI::Vector owned(owned_dofs, communicator);
        Vector<double>  rhs(n), local(n);
        for (const unsigned int k : owned_cells)
        {
          const CellGeometry &g = operator_geometry[k];
          rhs                   = 0.;
          for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
          {
            const auto point        = make_point(value_at(k, volume_shape, q),
                                          flow_cache[k].volume[q],
                                          0.,
                                          {});
            double     fluctuations = 0.;
            if (geometric)
              for (unsigned int i = 0; i < n; ++i)
                fluctuations += volume_shape[q * n + i] * w(g.dof_indices[i]);
            else
              fluctuations = kinetic->fluctuation_term(point);
            const double value = point.bulk_density * fluctuations * g.JxW[q];
            for (unsigned int i = 0; i < n; ++i)
              rhs(i) += value * volume_shape[q * n + i];
          }
          inverse_mass[k].vmult(local, rhs);
          for (unsigned int i = 0; i < n; ++i)
            owned(g.dof_indices[i]) = local(i);
        }
        owned.compress(VectorOperation::insert);
        kinetic_stress_field = owned;
      }

      // sigma_k and its gradient at every kept point; the volume's shape
      // gradients are kept times JxW (divided out here)
      const auto fill = [&](const unsigned int                 k,
                            const std::vector<double>         &shape,
                            const std::vector<Tensor<1, dim>> &shape_grad,
                            const std::vector<double>         *JxW,
                            const std::vector<Point<dim>>     &points,
                            std::vector<double>               &sigma,
                            std::vector<Tensor<1, dim>>       &gradient)
      {
        const unsigned int n_q = points.size();
        sigma.assign(n_q, 0.);
        gradient.assign(n_q, Tensor<1, dim>());
        if (kinetic == nullptr)
          return;
        if (kinetic->kind() == Kind::prescribed)
        {
          for (unsigned int q = 0; q < n_q; ++q)
            kinetic->prescribed_value(points[q], sigma[q], gradient[q]);
          return;
        }
        const auto &indices = operator_geometry[k].dof_indices;
        for (unsigned int q = 0; q < n_q; ++q)
        {
          const double scale = JxW == nullptr ? 1. : 1. / (*JxW)[q];
          for (unsigned int i = 0; i < n; ++i)
          {
            const double s = kinetic_stress_field(indices[i]);
            sigma[q] += shape[q * n + i] * s;
            gradient[q] += scale * s * shape_grad[q * n + i];
          }
        }
      };
      for (unsigned int k = 0; k < operator_geometry.size(); ++k)
      {
        const CellGeometry &g = operator_geometry[k];
        if (g.dof_indices.empty())
          continue;
        auto &data = kinetic_stress_cache[k];
        fill(k,
             volume_shape,
             g.shape_grad_JxW,
             &g.JxW,
             g.points,
             data.volume,
             data.volume_gradient);
        for (unsigned int f = 0; f < 2 * dim; ++f)
          fill(k,
               g.faces[f].shape,
               g.faces[f].shape_grad,
               nullptr,
               g.faces[f].points,
               data.faces[f],
               data.faces_gradient[f]);
      }
      if (kinetic != nullptr)
        ++stats.kinetic_stress_updates;
      phi_at_kinetic_stress = phi;
    }



    template <int dim>
    bool
    TransportSolver<dim>::kinetic_stress_follows_concentration() const
    {
      const KineticStressModel<dim> *kinetic = model.kinetic_stress.get();
      const auto                    &species = mixture.species;
      return kinetic != nullptr
             && kinetic->kind() != KineticStressModel<dim>::Kind::prescribed
             && (species[0].diameter != species[1].diameter
                 || species[0].density != species[1].density);
    }



    template void
    TransportSolver<2>::solve_geometric_fluctuations(LA::MPI::Vector &);
    template void
    TransportSolver<2>::update_kinetic_stress();
    template bool
    TransportSolver<2>::kinetic_stress_follows_concentration() const;
  } // namespace transport
} // namespace grainflow
