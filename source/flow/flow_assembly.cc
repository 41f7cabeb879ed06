#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/meshworker/mesh_loop.h>

#include <grainflow/flow/flow_solver.h>

#include <algorithm>
#include <memory>

namespace grainflow
{
  namespace flow
  {
    namespace
    {
      template <int dim>
      struct AssemblyScratch
      {
        AssemblyScratch(const dealii::Mapping<dim>        &mapping,
                        const dealii::FiniteElement<dim>  &fe,
                        const dealii::Quadrature<dim>     &quadrature,
                        const dealii::Quadrature<dim - 1> &face_quadrature,
                        const dealii::FiniteElement<dim>  *mesh_fe)
            : mesh_fe(mesh_fe)
            , fe_values(mapping,
                        fe,
                        quadrature,
                        dealii::update_values | dealii::update_gradients
                          | dealii::update_quadrature_points
                          | dealii::update_JxW_values)
            , face_values(mapping,
                          fe,
                          face_quadrature,
                          dealii::update_values | dealii::update_normal_vectors
                            | dealii::update_quadrature_points
                            | dealii::update_JxW_values)
        {
          resize(quadrature.size(), fe.n_dofs_per_cell());
          make_mesh_values(mapping, quadrature);
        }

        AssemblyScratch(const AssemblyScratch &other)
            : mesh_fe(other.mesh_fe)
            , fe_values(other.fe_values.get_mapping(),
                        other.fe_values.get_fe(),
                        other.fe_values.get_quadrature(),
                        other.fe_values.get_update_flags())
            , face_values(other.face_values.get_mapping(),
                          other.face_values.get_fe(),
                          other.face_values.get_quadrature(),
                          other.face_values.get_update_flags())
        {
          resize(other.fe_values.get_quadrature().size(),
                 other.fe_values.get_fe().n_dofs_per_cell());
          make_mesh_values(other.fe_values.get_mapping(),
                           other.fe_values.get_quadrature());
        }

        /// values of the ALE mesh velocity, if the mesh moves
        void
        make_mesh_values(const dealii::Mapping<dim>    &mapping,
                         const dealii::Quadrature<dim> &quadrature)
        {
          if (mesh_fe)
          {
            mesh_values
              = std::make_unique<dealii::FEValues<dim>>(mapping,
                                                        *mesh_fe,
                                                        quadrature,
                                                        dealii::update_values);
            mesh_face_values = std::make_unique<dealii::FEFaceValues<dim>>(
              mapping,
              *mesh_fe,
              face_values.get_quadrature(),
              dealii::update_values);
          }
        }

        void
        resize(const unsigned int n_q, const unsigned int n_dofs)
        {
          velocity_gradient.resize(n_q);
          velocity.resize(n_q);
          mesh_velocity.resize(n_q);
          old_velocity.resize(n_q);
          older_velocity.resize(n_q);
          pressure.resize(n_q);
          diameter.resize(n_q);
          density.resize(n_q);
          fluidity.resize(n_q);
          phi_u.resize(n_dofs);
          grad_phi_u.resize(n_dofs);
          sym_grad_phi_u.resize(n_dofs);
          div_phi_u.resize(n_dofs);
          phi_p.resize(n_dofs);
        }

        const dealii::FiniteElement<dim>          *mesh_fe;
        dealii::FEValues<dim>                      fe_values;
        dealii::FEFaceValues<dim>                  face_values;
        std::unique_ptr<dealii::FEValues<dim>>     mesh_values;
        std::unique_ptr<dealii::FEFaceValues<dim>> mesh_face_values;

        std::vector<dealii::Tensor<2, dim>> velocity_gradient;
        std::vector<dealii::Tensor<1, dim>> velocity, mesh_velocity,
          old_velocity, older_velocity, face_velocity, face_old_velocity,
          face_mesh_velocity;
        std::vector<double>                 pressure, face_pressure;
        std::vector<double>                 diameter, density, fluidity;
        std::vector<dealii::Tensor<1, dim>> phi_u;
        std::vector<dealii::Tensor<2, dim>> grad_phi_u;
        std::vector<dealii::SymmetricTensor<2, dim>> sym_grad_phi_u;
        std::vector<double>                          div_phi_u;
        std::vector<double>                          phi_p;
      };

      struct AssemblyCopy
      {
        dealii::FullMatrix<double>                   matrix;
        dealii::FullMatrix<double>                   preconditioner;
        dealii::Vector<double>                       rhs;
        dealii::Vector<double>                       load;
        std::vector<dealii::types::global_dof_index> dof_indices;
        double                                       max_shear_rate = 0.;
      };
    } // namespace



    template <int dim>
    void
    FlowSolver<dim>::assemble(const Linearisation linearisation,
                              const bool          assemble_matrix)
    {
      dealii::TimerOutput::Scope t(timer, "flow: assembly");
      using namespace dealii;

      const bool direct = parameters.linear_solver == LinearSolver::direct;
      if (assemble_matrix && direct)
        direct_matrix = 0.;
      else if (assemble_matrix)
      {
        system_matrix         = 0.;
        preconditioner_matrix = 0.;
      }
      system_rhs  = 0.;
      load_vector = 0.;

      const FEValuesExtractors::Vector velocities(0);
      const FEValuesExtractors::Scalar pressure_extractor(dim);
      const QGauss<dim>                quadrature(fe.degree + 1);
      const QGauss<dim - 1>            face_quadrature(fe.degree + 1);

      const bool   newton   = linearisation == Linearisation::newton;
      const bool   inertia  = parameters.inertia;
      const double a0       = bdf_coefficients[0];
      const double a1       = bdf_coefficients[1];
      const double a2       = bdf_coefficients[2];
      const bool   unsteady = a0 != 0.;

      auto cell_worker
        = [&](const typename DoFHandler<dim>::active_cell_iterator &cell,
              AssemblyScratch<dim>                                 &scratch,
              AssemblyCopy                                         &copy)
      {
        const unsigned int n_dofs = fe.n_dofs_per_cell();
        const unsigned int n_q    = quadrature.size();
        copy.matrix.reinit(n_dofs, n_dofs);
        copy.preconditioner.reinit(n_dofs, n_dofs);
        copy.rhs.reinit(n_dofs);
        copy.load.reinit(n_dofs);
        copy.dof_indices.resize(n_dofs);
        copy.max_shear_rate = 0.;
        cell->get_dof_indices(copy.dof_indices);

        auto &fe_values = scratch.fe_values;
        fe_values.reinit(cell);
        fe_values[velocities].get_function_gradients(ghosted_solution,
                                                     scratch.velocity_gradient);
        fe_values[velocities].get_function_values(ghosted_solution,
                                                  scratch.velocity);
        fe_values[pressure_extractor].get_function_values(ghosted_solution,
                                                          scratch.pressure);
        if (unsteady)
        {
          fe_values[velocities].get_function_values(old_solution,
                                                    scratch.old_velocity);
          fe_values[velocities].get_function_values(older_solution,
                                                    scratch.older_velocity);
        }
        composition.mixture_properties(cell,
                                       quadrature,
                                       scratch.diameter,
                                       scratch.density);
        if (fluidity != nullptr && fluidity->has_solution())
          fluidity->values(cell, quadrature.get_points(), scratch.fluidity);
        else
          scratch.fluidity.assign(n_q, 0.);
        // ALE: convection relative to the moving mesh (this cell on the
        // mesh velocity's DoFHandler, also for the surface faces below)
        const typename DoFHandler<dim>::active_cell_iterator mesh_cell
          = mesh_velocity != nullptr
              ? typename DoFHandler<dim>::active_cell_iterator(&triangulation,
                                                               cell->level(),
                                                               cell->index(),
                                                               mesh_dofs)
              : typename DoFHandler<dim>::active_cell_iterator();
        if (mesh_velocity != nullptr)
        {
          scratch.mesh_values->reinit(mesh_cell);
          (*scratch.mesh_values)[velocities]
            .get_function_values(*mesh_velocity, scratch.mesh_velocity);
        }
        else
          std::fill(scratch.mesh_velocity.begin(),
                    scratch.mesh_velocity.end(),
                    Tensor<1, dim>());

        for (unsigned int q = 0; q < n_q; ++q)
        {
          const SymmetricTensor<2, dim> strain_rate
            = symmetrize(scratch.velocity_gradient[q]); // D(u)
          const double shear_rate = std::sqrt(2. * strain_rate * strain_rate);
          copy.max_shear_rate     = std::max(copy.max_shear_rate, shear_rate);
          const double bulk_density
            = mixture.solids_fraction * scratch.density[q];

          rheology::ViscosityEvaluation eval;
          if (linearisation == Linearisation::stokes_initial)
          {
            eval           = {};
            eval.viscosity = parameters.initial_viscosity;
          }
          else
            eval = viscosity_at(shear_rate,
                                scratch.pressure[q],
                                scratch.diameter[q],
                                scratch.density[q],
                                scratch.fluidity[q]);
          const double eta = eval.viscosity;

          const Tensor<1, dim> force
            = scene.body_force(fe_values.quadrature_point(q), bulk_density);
          // rho_b (du/dt + u.grad u): the inertia of (R8)
          Tensor<1, dim> acceleration;
          if (inertia)
          {
            acceleration = scratch.velocity_gradient[q]
                           * (scratch.velocity[q] - scratch.mesh_velocity[q]);
            if (unsteady)
              acceleration += a0 * scratch.velocity[q]
                              + a1 * scratch.old_velocity[q]
                              + a2 * scratch.older_velocity[q];
          }
          const double div_u = trace(scratch.velocity_gradient[q]);

          for (unsigned int k = 0; k < n_dofs; ++k)
          {
            scratch.phi_u[k]      = fe_values[velocities].value(k, q);
            scratch.grad_phi_u[k] = fe_values[velocities].gradient(k, q);
            scratch.sym_grad_phi_u[k]
              = fe_values[velocities].symmetric_gradient(k, q);
            scratch.div_phi_u[k] = fe_values[velocities].divergence(k, q);
            scratch.phi_p[k]     = fe_values[pressure_extractor].value(k, q);
          }

          const double JxW = fe_values.JxW(q);
          for (unsigned int i = 0; i < n_dofs; ++i)
          {
            // -R: the residual of (R8) and of div u = 0, with sigma =
            // -p I + 2 eta D (R1)
            copy.rhs(i) -= (2. * eta * (strain_rate * scratch.sym_grad_phi_u[i])
                            - scratch.pressure[q] * scratch.div_phi_u[i]
                            - force * scratch.phi_u[i]
                            + bulk_density * acceleration * scratch.phi_u[i]
                            - scratch.phi_p[i] * div_u)
                           * JxW;
            copy.load(i) += force * scratch.phi_u[i] * JxW;
          }

          if (!assemble_matrix)
            continue;

          // Newton: d(2 eta D) = 2 eta D(du) + 2 (d eta) D with
          // d eta = (eta'/gdot) 2 D:D(du) + (d eta/dp) dp
          const double shear_factor
            = newton ? 4. * eval.viscosity_shear_rate_derivative_over_shear_rate
                     : 0.;
          const double pressure_factor
            = newton ? 2. * eval.viscosity_pressure_derivative : 0.;
          for (unsigned int j = 0; j < n_dofs; ++j)
          {
            const double D_dot_phi_j = strain_rate * scratch.sym_grad_phi_u[j];
            Tensor<1, dim> inertia_j;
            if (inertia)
            {
              inertia_j = scratch.grad_phi_u[j]
                          * (scratch.velocity[q] - scratch.mesh_velocity[q]);
              if (newton)
                inertia_j += scratch.velocity_gradient[q] * scratch.phi_u[j];
              if (unsteady)
                inertia_j += a0 * scratch.phi_u[j];
            }
            for (unsigned int i = 0; i < n_dofs; ++i)
            {
              const double D_dot_phi_i
                = strain_rate * scratch.sym_grad_phi_u[i];
              copy.matrix(i, j)
                += (2. * eta
                      * (scratch.sym_grad_phi_u[j] * scratch.sym_grad_phi_u[i])
                    + shear_factor * D_dot_phi_j * D_dot_phi_i
                    + pressure_factor * scratch.phi_p[j] * D_dot_phi_i
                    - scratch.phi_p[j] * scratch.div_phi_u[i]
                    - scratch.phi_p[i] * scratch.div_phi_u[j]
                    + bulk_density * inertia_j * scratch.phi_u[i])
                   * JxW;
              // Schur complement approximation -M_p(1/eta)
              copy.preconditioner(i, j)
                += scratch.phi_p[i] * scratch.phi_p[j] / eta * JxW;
            }
          }
        }

        // free-surface stabilisation (Kaus et al. 2010): the weight on the
        // surface where it will be after theta dt, -theta dt (rho_b g . n)
        // r (v . n), a restoring spring for a sloshing surface. r is the
        // surface's normal rate of motion in the coming step: u . n, and
        // what the surface's own step adds to it (its upwinding, the end
        // regions' mass balance, FreeSurfaceMesh::advance), lagged by one
        // step as (w - u_old) . n, w the mesh velocity of the step just
        // taken with u_old. A steady surface has w = 0 and u = u_old, so
        // r = 0 and the steady state does not depend on dt through the
        // spring; with u . n alone the spring stays where the upwinding
        // holds a steady surface against u . n, and D1's angle did not
        // converge under refinement (doc/scenes/drum.md). Only u . n is
        // implicit: the spring's stabilising part.
        const double theta_dt
          = parameters.free_surface_stabilisation * current_time_step;
        if (unsteady && theta_dt > 0.)
          for (const auto f : cell->face_indices())
            if (cell->at_boundary(f)
                && std::find(conditions.free_surface.begin(),
                             conditions.free_surface.end(),
                             cell->face(f)->boundary_id())
                     != conditions.free_surface.end())
            {
              double mean_density = 0.;
              for (const double rho : scratch.density)
                mean_density += rho / scratch.density.size();
              auto &face = scratch.face_values;
              face.reinit(cell, f);
              scratch.face_velocity.resize(face.n_quadrature_points);
              face[velocities].get_function_values(ghosted_solution,
                                                   scratch.face_velocity);
              // the lag (w - u_old) . n of the surface's own step
              scratch.face_old_velocity.resize(face.n_quadrature_points);
              scratch.face_mesh_velocity.assign(face.n_quadrature_points,
                                                Tensor<1, dim>());
              face[velocities].get_function_values(old_solution,
                                                   scratch.face_old_velocity);
              if (mesh_velocity != nullptr)
              {
                scratch.mesh_face_values->reinit(mesh_cell, f);
                (*scratch.mesh_face_values)[velocities].get_function_values(
                  *mesh_velocity,
                  scratch.face_mesh_velocity);
              }
              for (unsigned int q = 0; q < face.n_quadrature_points; ++q)
              {
                const Tensor<1, dim> &n = face.normal_vector(q);
                const double          rate
                  = (scratch.face_velocity[q] + scratch.face_mesh_velocity[q]
                     - scratch.face_old_velocity[q])
                    * n;
                const double weight_n
                  = scene.body_force(face.quadrature_point(q),
                                     mixture.solids_fraction * mean_density)
                    * n;
                const double spring = -theta_dt * weight_n * face.JxW(q);
                for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  const double vi = face[velocities].value(i, q) * n;
                  copy.rhs(i) -= spring * rate * vi;
                  if (assemble_matrix)
                    for (unsigned int j = 0; j < n_dofs; ++j)
                      copy.matrix(i, j)
                        += spring * (face[velocities].value(j, q) * n) * vi;
                }
              }
            }

        // prescribed tractions (confining pressure, manufactured stress)
        for (const auto f : cell->face_indices())
          if (cell->at_boundary(f))
            for (const auto &traction : conditions.traction)
              if (cell->face(f)->boundary_id() == traction.boundary)
              {
                scratch.face_values.reinit(cell, f);
                for (unsigned int q = 0;
                     q < scratch.face_values.n_quadrature_points;
                     ++q)
                {
                  const Tensor<1, dim> t
                    = traction.traction(scratch.face_values.quadrature_point(q),
                                        scratch.face_values.normal_vector(q));
                  for (unsigned int i = 0; i < n_dofs; ++i)
                  {
                    const double contribution
                      = t * scratch.face_values[velocities].value(i, q)
                        * scratch.face_values.JxW(q);
                    copy.rhs(i) += contribution;
                    copy.load(i) += contribution;
                  }
                }
              }

        // Coulomb walls (PHYSICS.md R8): the traction -mu_w p_+ s / r
        // against the slip s = (I - n n)(u - U_w), r = sqrt(|s|^2 + s_0^2).
        // -R gains its work on v; the Picard operator lags the slip
        // coefficient mu_w p_+ / r, Newton adds the derivatives of s / r and
        // of p_+.
        for (const auto f : cell->face_indices())
          if (cell->at_boundary(f))
            for (const auto &wall : conditions.friction_wall)
              if (cell->face(f)->boundary_id() == wall.boundary)
              {
                auto &face = scratch.face_values;
                face.reinit(cell, f);
                const unsigned int n_face_q = face.n_quadrature_points;
                scratch.face_velocity.resize(n_face_q);
                scratch.face_pressure.resize(n_face_q);
                face[velocities].get_function_values(ghosted_solution,
                                                     scratch.face_velocity);
                face[pressure_extractor]
                  .get_function_values(ghosted_solution, scratch.face_pressure);
                for (unsigned int q = 0; q < n_face_q; ++q)
                {
                  const Tensor<1, dim> &n = face.normal_vector(q);
                  const auto tangential   = [&n](const Tensor<1, dim> &a)
                  {
                    return a - (a * n) * n;
                  };
                  Tensor<1, dim> wall_velocity;
                  for (unsigned int d = 0; d < dim; ++d)
                    wall_velocity[d]
                      = wall.velocity->value(face.quadrature_point(q), d);
                  const Tensor<1, dim> slip
                    = tangential(scratch.face_velocity[q] - wall_velocity);
                  const double r       = std::sqrt(slip.norm_square()
                                             + wall.slip_regularisation
                                                 * wall.slip_regularisation);
                  const bool   pressed = scratch.face_pressure[q] > 0.;
                  const double beta
                    = pressed ? wall.friction * scratch.face_pressure[q] / r
                              : 0.;
                  const double JxW = face.JxW(q);
                  for (unsigned int k = 0; k < n_dofs; ++k)
                  {
                    scratch.phi_u[k] = face[velocities].value(k, q);
                    scratch.phi_p[k] = face[pressure_extractor].value(k, q);
                  }
                  for (unsigned int i = 0; i < n_dofs; ++i)
                    copy.rhs(i) -= beta * (slip * scratch.phi_u[i]) * JxW;
                  if (!assemble_matrix)
                    continue;
                  for (unsigned int j = 0; j < n_dofs; ++j)
                  {
                    const Tensor<1, dim> slip_j = tangential(scratch.phi_u[j]);
                    for (unsigned int i = 0; i < n_dofs; ++i)
                    {
                      const double slip_i = slip * scratch.phi_u[i];
                      double       entry  = beta * (slip_j * scratch.phi_u[i]);
                      if (newton && pressed)
                        entry += wall.friction
                                 * (scratch.phi_p[j]
                                    - scratch.face_pressure[q] * (slip * slip_j)
                                        / (r * r))
                                 * slip_i / r;
                      copy.matrix(i, j) += entry * JxW;
                    }
                  }
                }
              }
      };

      double local_max_shear_rate = 0.;
      auto   copier               = [&](const AssemblyCopy &copy)
      {
        local_max_shear_rate
          = std::max(local_max_shear_rate, copy.max_shear_rate);
        if (assemble_matrix && direct)
          // the update constraints are homogeneous: matrix and rhs may be
          // distributed apart
          update_constraints.distribute_local_to_global(copy.matrix,
                                                        copy.dof_indices,
                                                        direct_matrix);
        if (assemble_matrix && !direct)
        {
          update_constraints.distribute_local_to_global(copy.matrix,
                                                        copy.rhs,
                                                        copy.dof_indices,
                                                        system_matrix,
                                                        system_rhs);
          update_constraints.distribute_local_to_global(copy.preconditioner,
                                                        copy.dof_indices,
                                                        preconditioner_matrix);
        }
        else
          update_constraints.distribute_local_to_global(copy.rhs,
                                                        copy.dof_indices,
                                                        system_rhs);
        update_constraints.distribute_local_to_global(copy.load,
                                                      copy.dof_indices,
                                                      load_vector);
      };

      MeshWorker::mesh_loop(dofs.begin_active(),
                            dofs.end(),
                            cell_worker,
                            copier,
                            AssemblyScratch<dim>(mapping_q,
                                                 fe,
                                                 quadrature,
                                                 face_quadrature,
                                                 mesh_dofs
                                                   ? &mesh_dofs->get_fe()
                                                   : nullptr),
                            AssemblyCopy(),
                            MeshWorker::assemble_own_cells);

      if (assemble_matrix && direct)
        direct_matrix.compress(VectorOperation::add);
      else if (assemble_matrix)
      {
        system_matrix.compress(VectorOperation::add);
        preconditioner_matrix.compress(VectorOperation::add);
      }
      system_rhs.compress(VectorOperation::add);
      load_vector.compress(VectorOperation::add);
      max_shear_rate
        = Utilities::MPI::max(local_max_shear_rate, mpi_communicator);
    }



    template void
    FlowSolver<2>::assemble(const Linearisation, const bool);
  } // namespace flow
} // namespace grainflow
