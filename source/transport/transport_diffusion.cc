#include <deal.II/base/utilities.h>
#include <deal.II/fe/fe_interface_values.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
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
      struct DiffusionScratch
      {
        DiffusionScratch(const dealii::Mapping<dim>        &mapping,
                         const dealii::FiniteElement<dim>  &fe,
                         const dealii::Quadrature<dim>     &cell_quadrature,
                         const dealii::Quadrature<dim - 1> &face_quadrature)
            : fe_values(mapping,
                        fe,
                        cell_quadrature,
                        dealii::update_values | dealii::update_gradients
                          | dealii::update_JxW_values)
            , fe_interface_values(mapping,
                                  fe,
                                  face_quadrature,
                                  dealii::update_values
                                    | dealii::update_gradients
                                    | dealii::update_JxW_values
                                    | dealii::update_normal_vectors)
        {
        }

        DiffusionScratch(const DiffusionScratch &other)
            : fe_values(other.fe_values.get_mapping(),
                        other.fe_values.get_fe(),
                        other.fe_values.get_quadrature(),
                        other.fe_values.get_update_flags())
            , fe_interface_values(other.fe_interface_values.get_mapping(),
                                  other.fe_interface_values.get_fe(),
                                  other.fe_interface_values.get_quadrature(),
                                  other.fe_interface_values.get_update_flags())
        {
        }

        dealii::FEValues<dim>          fe_values;
        dealii::FEInterfaceValues<dim> fe_interface_values;
        std::vector<double>            phi, phi_minus, phi_plus;
      };

      struct MatrixCopy
      {
        std::vector<dealii::types::global_dof_index> indices;
        dealii::FullMatrix<double>                   mass, stiffness;
        struct Face
        {
          std::vector<dealii::types::global_dof_index> indices;
          dealii::FullMatrix<double>                   stiffness;
        };
        std::vector<Face> faces;
      };

      /**
       * ARS(2,3,2) of Ascher, Ruuth & Spiteri (Appl. Numer. Math. 25, 1997):
       * second order, L-stable implicit part, and the same abscissae
       * c = (0, gamma, 1) in both tableaux, so a steady state of the
       * semi-discrete equations is a fixed point of the step. (Strang
       * splitting and IMEX-SSP3(4,3,3) lack this: their steady state moves
       * with the time step, which spoils the steady profile T1.)
       */
      namespace ars
      {
        const double gamma = 1. - 1. / std::sqrt(2.);
        const double delta = -2. * std::sqrt(2.) / 3.;
      } // namespace ars
    }   // namespace



    template <int dim>
    void
    TransportSolver<dim>::assemble_diffusion()
    {
      using namespace dealii;
      using Iterator = typename DoFHandler<dim>::active_cell_iterator;
      TimerOutput::Scope scope(timer, "transport: diffusion assembly");

      const auto diffusivity_at = [&](const double               c,
                                      const FlowPointState<dim> &flow,
                                      const double               sigma_k)
      {
        const double D = model.diffusivity(make_point(c, flow, sigma_k, {}));
        if (!(D >= 0. && std::isfinite(D)))
          throw NumericalFailure("transport: the diffusivity is "
                                 + std::to_string(D) + " at a point");
        return D;
      };

      // D = 0 everywhere (T2): no implicit step at all.
      double max_diffusivity = 0.;
      {
        FEValues<dim> fe_values(mapping, fe, cell_quadrature, update_values);
        std::vector<double> values(cell_quadrature.size());
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values.get_function_values(ghosted_phi, values);
            const auto  index = cell->active_cell_index();
            const auto &flow  = flow_cache[index].volume;
            for (unsigned int q = 0; q < values.size(); ++q)
              max_diffusivity = std::max(
                max_diffusivity,
                diffusivity_at(values[q],
                               flow[q],
                               kinetic_stress_cache[index].volume[q]));
          }
      }
      ++stats.diffusion_assemblies;
      diffusion_active
        = Utilities::MPI::max(max_diffusivity, communicator) > 0.;
      if (!diffusion_active)
        return;

      if (mass_matrix.m() == 0)
      {
        reinit_flux_matrix(mass_matrix);
        reinit_flux_matrix(diffusion_matrix);
        reinit_flux_matrix(implicit_matrix);
      }
      mass_matrix      = 0.;
      diffusion_matrix = 0.;

      const unsigned int n      = fe.n_dofs_per_cell();
      const double       degree = fe.degree;

      const auto cell_worker = [&](const Iterator        &cell,
                                   DiffusionScratch<dim> &scratch,
                                   MatrixCopy            &copy)
      {
        scratch.fe_values.reinit(cell);
        copy.indices.resize(n);
        cell->get_dof_indices(copy.indices);
        copy.mass.reinit(n, n);
        copy.stiffness.reinit(n, n);
        copy.faces.clear();
        scratch.phi.resize(cell_quadrature.size());
        scratch.fe_values.get_function_values(ghosted_phi, scratch.phi);
        const auto &flow = flow_cache[cell->active_cell_index()].volume;
        const auto &sigma_k
          = kinetic_stress_cache[cell->active_cell_index()].volume;
        // omega-weighted (omega = f(I)/f, 1 for a constant f): the mass of
        // omega d phi/dt and the flux omega D grad phi
        for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
        {
          const double omega = weight(flow[q]);
          const double D
            = omega * diffusivity_at(scratch.phi[q], flow[q], sigma_k[q]);
          const double mass_JxW = omega * scratch.fe_values.JxW(q);
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
            {
              copy.mass(i, j) += scratch.fe_values.shape_value(i, q)
                                 * scratch.fe_values.shape_value(j, q)
                                 * mass_JxW;
              copy.stiffness(i, j) += D * scratch.fe_values.shape_grad(i, q)
                                      * scratch.fe_values.shape_grad(j, q)
                                      * scratch.fe_values.JxW(q);
            }
        }
      };

      // Symmetric interior penalty on interior and periodic faces, with the
      // penalty (p + 1)^2 max(D-, D+) / h_f, h_f = min(|K-|, |K+|) / |f|.
      // No boundary terms: walls and free surfaces have zero diffusive flux.
      const auto face_worker = [&](const Iterator        &cell,
                                   const unsigned int     f,
                                   const unsigned int     sf,
                                   const Iterator        &ncell,
                                   const unsigned int     nf,
                                   const unsigned int     nsf,
                                   DiffusionScratch<dim> &scratch,
                                   MatrixCopy            &copy)
      {
        auto &fiv = scratch.fe_interface_values;
        fiv.reinit(cell, f, sf, ncell, nf, nsf);
        const unsigned int n_q = face_quadrature.size();
        scratch.phi_minus.resize(n_q);
        scratch.phi_plus.resize(n_q);
        fiv.get_fe_face_values(0).get_function_values(ghosted_phi,
                                                      scratch.phi_minus);
        fiv.get_fe_face_values(1).get_function_values(ghosted_phi,
                                                      scratch.phi_plus);
        const auto &flow_minus = flow_cache[cell->active_cell_index()].faces[f];
        const auto &flow_plus
          = flow_cache[ncell->active_cell_index()].faces[nf];

        double face_measure = 0.;
        for (unsigned int q = 0; q < n_q; ++q)
          face_measure += fiv.JxW(q);
        const double h
          = std::min(cell->measure(), ncell->measure()) / face_measure;

        auto &face           = copy.faces.emplace_back();
        face.indices         = fiv.get_interface_dof_indices();
        const unsigned int m = face.indices.size();
        face.stiffness.reinit(m, m);
        for (unsigned int q = 0; q < n_q; ++q)
        {
          const double D_minus
            = weight(flow_minus[q])
              * diffusivity_at(
                scratch.phi_minus[q],
                flow_minus[q],
                kinetic_stress_cache[cell->active_cell_index()].faces[f][q]);
          const double D_plus
            = weight(flow_plus[q])
              * diffusivity_at(
                scratch.phi_plus[q],
                flow_plus[q],
                kinetic_stress_cache[ncell->active_cell_index()].faces[nf][q]);
          const double D = 0.5 * (D_minus + D_plus);
          const double penalty
            = (degree + 1.) * (degree + 1.) * std::max(D_minus, D_plus) / h;
          const Tensor<1, dim> &normal = fiv.normal(q);
          for (unsigned int i = 0; i < m; ++i)
          {
            const double jump_i = fiv.jump_in_shape_values(i, q);
            const double flux_i
              = D * fiv.average_of_shape_gradients(i, q) * normal;
            for (unsigned int j = 0; j < m; ++j)
            {
              const double jump_j = fiv.jump_in_shape_values(j, q);
              const double flux_j
                = D * fiv.average_of_shape_gradients(j, q) * normal;
              face.stiffness(i, j) += (-flux_j * jump_i - flux_i * jump_j
                                       + penalty * jump_i * jump_j)
                                      * fiv.JxW(q);
            }
          }
        }
      };

      AffineConstraints<double> no_constraints;
      no_constraints.close();
      const auto copier = [&](const MatrixCopy &copy)
      {
        no_constraints.distribute_local_to_global(copy.mass,
                                                  copy.indices,
                                                  mass_matrix);
        no_constraints.distribute_local_to_global(copy.stiffness,
                                                  copy.indices,
                                                  diffusion_matrix);
        for (const auto &face : copy.faces)
          no_constraints.distribute_local_to_global(face.stiffness,
                                                    face.indices,
                                                    diffusion_matrix);
      };

      DiffusionScratch<dim> scratch(mapping,
                                    fe,
                                    cell_quadrature,
                                    face_quadrature);
      MeshWorker::mesh_loop(dofs.begin_active(),
                            dofs.end(),
                            cell_worker,
                            copier,
                            scratch,
                            MatrixCopy(),
                            MeshWorker::assemble_own_cells
                              | MeshWorker::assemble_own_interior_faces_once
                              | MeshWorker::assemble_ghost_faces_once,
                            {},
                            face_worker);
      mass_matrix.compress(VectorOperation::add);
      diffusion_matrix.compress(VectorOperation::add);
      // the implicit matrix is rebuilt on next use; its AMG is kept while
      // only phi changed D (it still preconditions CG well), and rebuilt
      // when the flow changes (set_flow) or the step does
      implicit_a_dt = 0.;
    }



    template <int dim>
    void
    TransportSolver<dim>::solve_implicit(const double           a_dt,
                                         LA::MPI::Vector       &x,
                                         const LA::MPI::Vector &b)
    {
      using namespace dealii;
      TimerOutput::Scope scope(timer, "transport: diffusion solve");
      // A = M + a dt K. The AMG of A is reused while a dt stays within 25%
      // of the value it was built for (CG converges regardless).
      if (implicit_a_dt != a_dt)
      {
        implicit_matrix.copy_from(mass_matrix);
        implicit_matrix.add(a_dt, diffusion_matrix);
        implicit_a_dt = a_dt;
      }
      const double ratio = a_dt / preconditioner_a_dt;
      if (!implicit_preconditioner || !(ratio > 0.8 && ratio < 1.25))
      {
        implicit_preconditioner = std::make_unique<LA::MPI::PreconditionAMG>();
        implicit_preconditioner->initialize(implicit_matrix);
        preconditioner_a_dt = a_dt;
        ++stats.preconditioner_builds;
      }
      SolverControl control(1000, parameters.diffusion_tolerance * b.l2_norm());
      SolverCG<LA::MPI::Vector> cg(control);
      cg.solve(implicit_matrix, x, b, *implicit_preconditioner);
      ++stats.diffusion_solves;
      stats.diffusion_iterations += control.last_step();

      // 1^T K = 0 (no boundary terms), so the exact x has 1^T M x = 1^T b;
      // the constant shift removes what the iteration left of it.
      const double shift
        = (b * ones - shape_masses * x) / (shape_masses * ones);
      x.add(shift, ones);
    }



    template <int dim>
    void
    TransportSolver<dim>::imex_step(const double time, const double time_step)
    {
      using namespace dealii;
      using namespace ars;
      const double dt = time_step;
      auto        &U2 = work[0], &U3 = work[1], &Mu = work[2], &R1 = work[3];
      auto        &R2 = work[4], &R3 = work[5], &KU2 = work[6], &KU3 = work[7];
      auto        &rhs = work[8];

      const auto residual
        = [&](const LA::MPI::Vector &U, const double t, LA::MPI::Vector &R)
      {
        TimerOutput::Scope scope(timer, "transport: explicit step");
        ghosted_phi = U;
        assemble_hyperbolic_residual(ghosted_phi, t, R);
      };
      // an implicit stage: (M + gamma dt K) U = rhs, the limiter, K U
      const auto stage = [&](LA::MPI::Vector &U, LA::MPI::Vector &KU)
      {
        U = phi;
        solve_implicit(gamma * dt, U, rhs);
        apply_limiter(U);
        diffusion_matrix.vmult(KU, U);
      };

      mass_matrix.vmult(Mu, phi);
      residual(phi, time, R1);

      rhs = Mu;
      rhs.add(gamma * dt, R1);
      stage(U2, KU2);

      residual(U2, time + gamma * dt, R2);
      rhs = Mu;
      rhs.add(delta * dt, R1, (1. - delta) * dt, R2);
      rhs.add(-(1. - gamma) * dt, KU2);
      stage(U3, KU3);

      residual(U3, time + dt, R3);
      // M u_new = M u + dt [(1 - gamma)(R2 - K U2) + gamma (R3 - K U3)]
      rhs = R2;
      rhs.add(-1., KU2);
      rhs.sadd(1. - gamma, gamma, R3);
      rhs.add(-gamma, KU3);
      apply_inverse_mass(rhs);
      phi.add(dt, rhs);
      apply_limiter(phi);
      update_ghosts();
    }



    template <int dim>
    void
    TransportSolver<dim>::split_step(const double time, const double interval)
    {
      // Lie splitting of T1 over the interval: the hyperbolic part (phi u +
      // phi (1 - phi) V) in SSP-RK3 sub-steps at the bound-preserving step,
      // which keep the averages in [0, 1] for Courant numbers up to 1 (Zhang
      // & Shu 2010), then (M + interval K) phi = M phi_H, which keeps the
      // mass (solve_implicit). sigma_k, like D, is taken once per interval.
      // First order in the interval, whose splitting error doc/transport.md
      // measures against the IMEX steps.
      const double end = time + interval;
      double       t   = time;
      while (end - t > 1e-12 * interval)
      {
        const double dt = std::min(stable_time_step(), end - t);
        explicit_step(t, dt);
        t += dt;
        ++stats.time_steps;
      }
      LA::MPI::Vector &rhs = work[3];
      mass_matrix.vmult(rhs, phi);
      solve_implicit(interval, phi, rhs);
      apply_limiter(phi);
      update_ghosts();
      refresh_kinetic_stress();
    }



    template void
    TransportSolver<2>::assemble_diffusion();
    template void
    TransportSolver<2>::solve_implicit(const double,
                                       LA::MPI::Vector &,
                                       const LA::MPI::Vector &);
    template void
    TransportSolver<2>::imex_step(const double, const double);
    template void
    TransportSolver<2>::split_step(const double, const double);
  } // namespace transport
} // namespace grainflow
