#include <deal.II/base/utilities.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

#include <grainflow/core/input_error.h>
#include <grainflow/transport/transport_solver.h>

#include "face_state.h"

namespace grainflow
{
  namespace transport
  {
    namespace
    {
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
      const unsigned int n   = fe.n_dofs_per_cell();
      const unsigned int n_q = cell_quadrature.size();
      const unsigned int n_f = face_quadrature.size();
      gather_cell_values(ghosted_phi);
      double max_diffusivity = 0.;
      for (const unsigned int k : owned_cells)
        for (unsigned int q = 0; q < n_q; ++q)
          max_diffusivity
            = std::max(max_diffusivity,
                       diffusivity_at(value_at(k, volume_shape, q),
                                      flow_cache[k].volume[q],
                                      kinetic_stress_cache[k].volume[q]));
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
      mass_blocks.start(mass_matrix);
      diffusion_blocks.start(diffusion_matrix);

      const double       degree = fe.degree;
      FullMatrix<double> mass(n, n), stiffness(n, n), face_matrix(2 * n, 2 * n);
      std::vector<types::global_dof_index> face_indices(2 * n);
      std::vector<double>                  jump(2 * n), flux(2 * n);
      for (const unsigned int k : owned_cells)
      {
        const CellGeometry &g = operator_geometry[k];
        // omega-weighted (omega = f(I)/f, 1 for a constant f): the mass of
        // omega d phi/dt and the flux omega D grad phi
        mass      = 0.;
        stiffness = 0.;
        for (unsigned int q = 0; q < n_q; ++q)
        {
          const auto  &flow  = flow_cache[k].volume[q];
          const double omega = weight(flow);
          const double D     = omega
                           * diffusivity_at(value_at(k, volume_shape, q),
                                            flow,
                                            kinetic_stress_cache[k].volume[q]);
          const double *N  = &volume_shape[q * n];
          const auto   *GJ = &g.shape_grad_JxW[q * n];
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
            {
              mass(i, j) += N[i] * N[j] * omega * g.JxW[q];
              stiffness(i, j) += D * (GJ[i] * GJ[j]) / g.JxW[q];
            }
        }
        mass_blocks.add(g.dof_indices, mass);
        diffusion_blocks.add(g.dof_indices, stiffness);

        // Symmetric interior penalty on interior and periodic faces, with the
        // penalty (p + 1)^2 max(D-, D+) / h_f, h_f = min(|K-|, |K+|) / |f|.
        // No boundary terms: walls and free surfaces have zero diffusive
        // flux. Each face once, on the rank that owns its computing side.
        internal::for_each_computed_face(
          operator_geometry,
          k,
          face_indices,
          [&](const unsigned int f,
              const unsigned int k_plus,
              const unsigned int f_plus)
          {
            const FaceGeometry &face         = g.faces[f];
            const CellGeometry &h_plus       = operator_geometry[k_plus];
            const FaceGeometry &other        = h_plus.faces[f_plus];
            double              face_measure = 0.;
            for (unsigned int q = 0; q < n_f; ++q)
              face_measure += face.JxW[q];
            const double h = std::min(g.measure, h_plus.measure) / face_measure;
            face_matrix    = 0.;
            for (unsigned int q = 0; q < n_f; ++q)
            {
              const auto  &flow_minus = flow_cache[k].faces[f][q];
              const auto  &flow_plus  = flow_cache[k_plus].faces[f_plus][q];
              const double values[2]  = {value_at(k, face.shape, q),
                                         value_at(k_plus, other.shape, q)};
              const double D_minus
                = weight(flow_minus)
                  * diffusivity_at(values[0],
                                   flow_minus,
                                   kinetic_stress_cache[k].faces[f][q]);
              const double D_plus
                = weight(flow_plus)
                  * diffusivity_at(
                    values[1],
                    flow_plus,
                    kinetic_stress_cache[k_plus].faces[f_plus][q]);
              const double D = 0.5 * (D_minus + D_plus);
              const double penalty
                = (degree + 1.) * (degree + 1.) * std::max(D_minus, D_plus) / h;
              const Tensor<1, dim> &normal = face.normals[q];
              for (unsigned int i = 0; i < n; ++i)
              {
                jump[i]     = face.shape[q * n + i];
                jump[n + i] = -other.shape[q * n + i];
                flux[i]     = D * 0.5 * (face.shape_grad[q * n + i] * normal);
                flux[n + i] = D * 0.5 * (other.shape_grad[q * n + i] * normal);
              }
              for (unsigned int i = 0; i < 2 * n; ++i)
                for (unsigned int j = 0; j < 2 * n; ++j)
                  face_matrix(i, j) += (-flux[j] * jump[i] - flux[i] * jump[j]
                                        + penalty * jump[i] * jump[j])
                                       * face.JxW[q];
            }
            diffusion_blocks.add(face_indices, face_matrix);
          });
      }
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
      // 1^T K = 0 (no boundary terms), so the exact x has 1^T M x = 1^T b
      solve_implicit(a_dt, x, b, shape_masses, b * ones);
    }



    template <int dim>
    void
    TransportSolver<dim>::solve_implicit(const double           a_dt,
                                         LA::MPI::Vector       &x,
                                         const LA::MPI::Vector &b,
                                         const LA::MPI::Vector &masses,
                                         const double           target)
    {
      using namespace dealii;
      TimerOutput::Scope scope(timer, "transport: diffusion solve");
      // A = M + a dt K. An AMG built for an earlier A (another step, flow,
      // mesh position or D) still preconditions CG on this one: it is kept
      // while CG needs at most twice the iterations it needed right after
      // the build, plus two, and rebuilt when a solve needed more or did not
      // converge.
      if (implicit_a_dt != a_dt)
      {
        implicit_matrix.copy_from(mass_matrix);
        implicit_matrix.add(a_dt, diffusion_matrix);
        implicit_a_dt = a_dt;
      }
      const auto build = [&]()
      {
        implicit_preconditioner = std::make_unique<LA::MPI::PreconditionAMG>();
        implicit_preconditioner->initialize(implicit_matrix);
        iterations_after_build = 0;
        ++stats.preconditioner_builds;
      };
      if (!implicit_preconditioner || rebuild_implicit_preconditioner)
        build();
      const LA::MPI::Vector start(x);
      SolverControl control(1000, parameters.diffusion_tolerance * b.l2_norm());
      SolverCG<LA::MPI::Vector> cg(control);
      try
      {
        cg.solve(implicit_matrix, x, b, *implicit_preconditioner);
      }
      catch (const SolverControl::NoConvergence &)
      {
        if (iterations_after_build == 0)
          throw;
        build();
        x = start;
        cg.solve(implicit_matrix, x, b, *implicit_preconditioner);
      }
      if (iterations_after_build == 0)
        iterations_after_build = std::max(control.last_step(), 1u);
      rebuild_implicit_preconditioner
        = control.last_step() > 2 * iterations_after_build + 2;
      ++stats.diffusion_solves;
      stats.diffusion_iterations += control.last_step();

      // the constant shift removes what the iteration left of the mass
      const double shift = (target - masses * x) / (masses * ones);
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
      if (motion)
      {
        // K on the motion's middle, the mass that is kept the end's: the
        // shift restores M(end) 1 . phi to its value before the solve (the
        // solve alone keeps the middle's, which differs at second order in
        // the motion)
        CellMasses &at_end = stage_masses[1];
        masses_at(end, at_end);
        LA::MPI::Vector &masses = work[4];
        for (const unsigned int k : owned_cells)
          for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
            masses(operator_geometry[k].dof_indices[i])
              = at_end.shape_integrals[k](i);
        masses.compress(dealii::VectorOperation::insert);
        solve_implicit(interval, phi, rhs, masses, masses * phi);
        apply_limiter(phi, at_end.shape_integrals, at_end.volumes);
      }
      else
      {
        solve_implicit(interval, phi, rhs);
        apply_limiter(phi);
      }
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
    TransportSolver<2>::solve_implicit(const double,
                                       LA::MPI::Vector &,
                                       const LA::MPI::Vector &,
                                       const LA::MPI::Vector &,
                                       const double);
    template void
    TransportSolver<2>::imex_step(const double, const double);
    template void
    TransportSolver<2>::split_step(const double, const double);
  } // namespace transport
} // namespace grainflow
