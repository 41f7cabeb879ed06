#include <deal.II/base/mpi.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>

#include <grainflow/core/input_error.h>
#include <grainflow/transport/transport_solver.h>

#include "face_state.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace grainflow
{
  namespace transport
  {
    namespace
    {
      /**
       * ARS(2,2,2) of Ascher, Ruuth & Spiteri (Appl. Numer. Math. 25, 1997,
       * section 2.6): second order, L-stable and stiffly accurate implicit
       * part (the step's result is the last stage), and the same abscissae
       * c = (0, gamma, 1) in both tableaux, so a steady state of the
       * semi-discrete equations is a fixed point of the step.
       *   implicit: a_22 = gamma, a_32 = 1 - gamma, a_33 = gamma;
       *   explicit: a_21 = gamma, a_31 = delta, a_32 = 1 - delta,
       * gamma = 1 - 1/sqrt(2), delta = 1 - 1/(2 gamma).
       * The flux enters linearly implicit, as A(phi*) phi, with phi* at each
       * stage's time extrapolated linearly from phi_n and the phi before
       * the last step: second-order accurate, so the step keeps ARS(2,2,2)'s
       * order, as in the linearly implicit schemes of Boscarino, Filbet &
       * Russo (J. Sci. Comput. 68, 2016), whose phi* come from the
       * explicit tableau instead (an explicit predictor, unstable at the
       * Courant numbers these steps take). Without a last step (the first)
       * phi* = phi_n.
       */
      namespace ars222
      {
        const double gamma = 1. - 1. / std::sqrt(2.);
        const double delta = 1. - 1. / (2. * gamma);
      } // namespace ars222

      /// round-off allowed on a cell average before the step is taken again
      constexpr double average_round_off = 1e-13;

      /// M - a dt (A - K) with A's rank-one part b c^T, as GMRES applies
      /// it: the sparse part, then - a dt (c . x) b
      struct StageOperator
      {
        const LA::MPI::SparseMatrix &sparse;
        const LA::MPI::Vector       &b;
        const LA::MPI::Vector       &c;
        double                       a_dt;

        void
        vmult(LA::MPI::Vector &dst, const LA::MPI::Vector &src) const
        {
          sparse.vmult(dst, src);
          if (b.size() > 0)
            dst.add(-a_dt * (c * src), b);
        }
      };
    } // namespace



    template <int dim>
    void
    TransportSolver<dim>::assemble_advection_matrix(
      const LA::MPI::Vector &linearisation_point)
    {
      using namespace dealii;
      TimerOutput::Scope scope(timer, "transport: implicit assembly");
      if (advection_matrix.m() == 0)
      {
        reinit_flux_matrix(advection_matrix);
        reinit_flux_matrix(advection_system);
#if !defined(GRAINFLOW_USE_PETSC)
        advection_lu.reset();
#endif
      }
      advection_matrix = 0.;
      advection_blocks.start(advection_matrix);

      // T1's flux F(phi) = phi u + phi (1 - phi) V(phi) written as phi g
      // with g = u + (1 - phi*) V(phi*) taken at phi* (linearly implicit:
      // A(phi) phi is the explicit residual's flux terms exactly). Volume:
      // integral of omega phi g . grad v. Faces: the explicit scheme's local
      // Lax-Friedrichs flux,
      //   omega [phi- (g-.n + alpha) + phi+ (g+.n - alpha)] / 2,
      // alpha = |u.n| + max |V.n| >= |g.n| on both sides, so the outflow
      // coefficient is >= 0 and the inflow one <= 0. Column sums vanish
      // (1^T A = 0: grad 1 = 0, and a face's flux leaves one side as it
      // enters the other; the crossed faces' outflow returns as inflow,
      // assemble_crossing_weights), which is phi's mass balance. Walls carry
      // no flux; the phi div u_h term stays explicit.
      const SegregationClosure<dim> &closure = *model.closure;
      const unsigned int             n       = fe.n_dofs_per_cell();
      const unsigned int             n_q     = cell_quadrature.size();
      const unsigned int             n_f     = face_quadrature.size();
      gather_cell_values(linearisation_point);
      const double       outflow_scale = assemble_crossing_weights();
      FullMatrix<double> cell_matrix(n, n), face_matrix(2 * n, 2 * n);
      std::vector<types::global_dof_index> face_indices(2 * n);
      for (const unsigned int k : owned_cells)
      {
        const CellGeometry &g       = operator_geometry[k];
        const auto         &flow    = flow_cache[k].volume;
        const auto         &kinetic = kinetic_stress_cache[k];
        cell_matrix                 = 0.;
        // the outflow where the mixture crosses a free surface, phi- u.n
        // scaled as in the explicit residual
        for (unsigned int f = 0; f < 2 * dim; ++f)
        {
          const FaceGeometry &face = g.faces[f];
          if (!face.crossed)
            continue;
          const auto &flow_here = flow_cache[k].faces[f];
          for (unsigned int q = 0; q < n_f; ++q)
          {
            const double un = flow_here[q].velocity * face.normals[q];
            if (un <= 0.)
              continue;
            const double c
              = outflow_scale * un * weight(flow_here[q]) * face.JxW[q];
            const double *N = &face.shape[q * n];
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                cell_matrix(i, j) -= c * N[i] * N[j];
          }
        }
        for (unsigned int q = 0; q < n_q; ++q)
        {
          const double c     = std::clamp(value_at(k, volume_shape, q), 0., 1.);
          const auto   point = make_point(c,
                                        flow[q],
                                        kinetic.volume[q],
                                        kinetic.volume_gradient[q]);
          const Tensor<1, dim> omega_g
            = weight(flow[q])
              * (flow[q].velocity + (1. - c) * closure.velocity_scale(point));
          const double *N = &volume_shape[q * n];
          for (unsigned int i = 0; i < n; ++i)
          {
            const double g_grad_v = omega_g * g.shape_grad_JxW[q * n + i];
            for (unsigned int j = 0; j < n; ++j)
              cell_matrix(i, j) += g_grad_v * N[j];
          }
        }
        advection_blocks.add(g.dof_indices, cell_matrix);

        internal::for_each_computed_face(
          operator_geometry,
          k,
          face_indices,
          [&](const unsigned int f,
              const unsigned int k_plus,
              const unsigned int f_plus)
          {
            const FaceGeometry &face  = g.faces[f];
            const FaceGeometry &other = operator_geometry[k_plus].faces[f_plus];
            const auto         &ks_minus = kinetic_stress_cache[k];
            const auto         &ks_plus  = kinetic_stress_cache[k_plus];
            face_matrix                  = 0.;
            for (unsigned int q = 0; q < n_f; ++q)
            {
              const Tensor<1, dim> &normal = face.normals[q];
              // the face's state, sigma_k and speeds as in the explicit flux
              const auto state
                = internal::face_state(flow_cache[k].faces[f][q],
                                       flow_cache[k_plus].faces[f_plus][q]);
              const auto face_sigma
                = internal::face_kinetic_stress<dim>(ks_minus,
                                                     f,
                                                     ks_plus,
                                                     f_plus,
                                                     q);
              const double cm = std::clamp(value_at(k, face.shape, q), 0., 1.);
              const double cp
                = std::clamp(value_at(k_plus, other.shape, q), 0., 1.);
              const auto [un, vm, vp, alpha]
                = internal::face_speeds(closure,
                                        state,
                                        normal,
                                        cm,
                                        cp,
                                        [&](const double c)
                                        {
                                          return make_point(c,
                                                            state,
                                                            face_sigma.first,
                                                            face_sigma.second);
                                        });
              const double scale = 0.5 * weight(state) * face.JxW[q];
              // the flux's coefficients of phi- and phi+
              const double out = scale * (un + (1. - cm) * vm + alpha);
              const double in  = scale * (un + (1. - cp) * vp - alpha);
              for (unsigned int i = 0; i < n; ++i)
                for (unsigned int j = 0; j < n; ++j)
                {
                  const double Ni = face.shape[q * n + i];
                  const double Pi = other.shape[q * n + i];
                  const double Nj = face.shape[q * n + j];
                  const double Pj = other.shape[q * n + j];
                  face_matrix(i, j) -= out * Ni * Nj;
                  face_matrix(i, n + j) -= in * Ni * Pj;
                  face_matrix(n + i, j) += out * Pi * Nj;
                  face_matrix(n + i, n + j) += in * Pi * Pj;
                }
            }
            advection_blocks.add(face_indices, face_matrix);
          });
      }
      advection_matrix.compress(VectorOperation::add);
    }



    template <int dim>
    double
    TransportSolver<dim>::assemble_crossing_weights()
    {
      using namespace dealii;
      // Where the mixture crosses a free surface, the explicit residual's
      // boundary terms (assemble_hyperbolic_residual): what flows out
      // leaves at phi-, scaled by s = min(1, Q_in / S_out), and flows back
      // in at phi_in = s S_out / Q_in (S_out the outflow of phi, Q_in the
      // mixture's inflow). Linear in phi with s taken at phi*: the outflow
      // is a block of A on its cell, the inflow the rank-one
      //   b (s a / Q_in)^T phi,  a_j = sum_out u.n v_j, b_i = sum_in |u.n|
      // v_i,
      // whose column sums, s a^T, cancel the outflow's: phi's mass is kept
      // exactly, and A(phi*) phi* is the explicit terms at phi*.
      if (mixture_boundaries.empty())
      {
        crossing_inflow.clear();
        crossing_outflow.clear();
        return 1.;
      }
      if (crossing_inflow.size() != ones.size())
      {
        crossing_inflow.reinit(ones);
        crossing_outflow.reinit(ones);
      }
      const unsigned int n = fe.n_dofs_per_cell();
      crossing_inflow      = 0.;
      crossing_outflow     = 0.;
      double out[2]        = {0., 0.}; // S_out(phi*), Q_in
      internal::for_each_crossing_point(
        owned_cells,
        operator_geometry,
        flow_cache,
        [&](const FlowPointState<dim> &state)
        {
          return weight(state);
        },
        [&](const unsigned int  k,
            const FaceGeometry &face,
            const unsigned int  q,
            const double        flux)
        {
          if (flux > 0.)
            out[0] += std::clamp(value_at(k, face.shape, q), 0., 1.) * flux;
          else
            out[1] -= flux;
          LA::MPI::Vector &weights
            = flux > 0. ? crossing_outflow : crossing_inflow;
          const auto &positions = operator_geometry[k].owned_positions;
          for (unsigned int i = 0; i < n; ++i)
            weights.begin()[positions[i]]
              += std::abs(flux) * face.shape[q * n + i];
        });
      crossing_inflow.compress(VectorOperation::insert);
      crossing_outflow.compress(VectorOperation::insert);
      Utilities::MPI::sum(ArrayView<const double>(out, 2),
                          communicator,
                          ArrayView<double>(out, 2));
      // nothing comes back without an inflow: then nothing leaves
      const double scale = out[1] <= 0.      ? 0.
                           : out[0] > out[1] ? out[1] / out[0]
                                             : 1.;
      crossing_outflow *= out[1] > 0. ? scale / out[1] : 0.;
      return scale;
    }



    template <int dim>
    void
    TransportSolver<dim>::apply_advection_matrix(const LA::MPI::Vector &src,
                                                 LA::MPI::Vector &dst) const
    {
      advection_matrix.vmult(dst, src);
      if (crossing_inflow.size() > 0)
        dst.add(crossing_outflow * src, crossing_inflow);
    }



    template <int dim>
    void
    TransportSolver<dim>::assemble_advection_system(
      const double                                   a_dt,
      const std::vector<dealii::FullMatrix<double>> &masses)
    {
      using namespace dealii;
      TimerOutput::Scope scope(timer, "transport: implicit assembly");
      // masses - a dt (A - K): the mass blocks of the cells, then the
      // operators (the three matrices share the flux sparsity)
      advection_system      = 0.;
      advection_lu_current  = false;
      advection_system_a_dt = a_dt;
      system_blocks.start(advection_system);
      for (const unsigned int k : owned_cells)
        system_blocks.add(operator_geometry[k].dof_indices, masses[k]);
      advection_system.compress(VectorOperation::add);
      advection_system.add(-a_dt, advection_matrix);
      if (diffusion_active)
        advection_system.add(a_dt, diffusion_matrix);
    }



    template <int dim>
    void
    TransportSolver<dim>::solve_advection_system(LA::MPI::Vector       &x,
                                                 const LA::MPI::Vector &b,
                                                 const LA::MPI::Vector &masses,
                                                 const double           target)
    {
      using namespace dealii;
      TimerOutput::Scope scope(timer, "transport: implicit solve");
      SolverGMRES<LA::MPI::Vector>::AdditionalData gmres_data;
      // right preconditioning: the residual GMRES tests is the system's
      gmres_data.right_preconditioning = true;
      // the stage matrix with A's rank-one part, -a dt b (s a / Q_in)^T;
      // the preconditioner factorises the sparse part only
      const StageOperator system{advection_system,
                                 crossing_inflow,
                                 crossing_outflow,
                                 advection_system_a_dt};
      const auto          gmres
        = [&](const auto &preconditioner, const unsigned int limit)
      {
        SolverControl                control(limit,
                              parameters.diffusion_tolerance * b.l2_norm());
        SolverGMRES<LA::MPI::Vector> solver(control, gmres_data);
        solver.solve(system, x, b, preconditioner);
        stats.implicit_iterations += control.last_step();
        return control.last_step();
      };
      try
      {
#ifndef GRAINFLOW_USE_PETSC
        // The upwind operator's closed streamlines (the drum's circulation)
        // have no downwind order that would make ILU(0) close to exact; a
        // sparse LU of a 2D DG matrix is. The factors of an earlier stage
        // matrix precondition the next ones (the flow, the step, D and the
        // mesh change a little from step to step): they are kept while
        // GMRES needs a few iterations, and renewed when it needs more or
        // does not converge.
        const LA::MPI::Vector guess(x);
        const auto            factorise = [&]()
        {
          advection_lu.factorise(advection_system);
          advection_lu_current = true;
          ++stats.implicit_factorisations;
        };
        if (!advection_lu.factorised()
            || (!advection_lu_current && advection_lu_iterations > 12))
          factorise();
        try
        {
          advection_lu_iterations = gmres(advection_lu, 30);
        }
        catch (const SolverControl::NoConvergence &)
        {
          if (advection_lu_current)
            throw;
          factorise();
          x                       = guess;
          advection_lu_iterations = gmres(advection_lu, 30);
        }
#else
        LA::PreconditionIncompleteLU preconditioner;
        preconditioner.initialize(advection_system);
        gmres(preconditioner, 1000);
#endif
      }
      catch (const SolverControl::NoConvergence &e)
      {
        throw NumericalFailure(
          "transport: the implicit advection's GMRES did not converge in "
          + std::to_string(e.last_step) + " iterations (residual "
          + std::to_string(e.last_residual) + ")");
      }
      ++stats.implicit_solves;
      // the constant shift removes what the iteration left of the mass:
      // 1^T A = 1^T K = 0, so the exact x has masses . x = target
      const double shift = (target - masses * x) / (masses * ones);
      x.add(shift, ones);
    }



    template <int dim>
    bool
    TransportSolver<dim>::repair_averages(
      LA::MPI::Vector                           &v,
      const std::vector<dealii::Vector<double>> &integrals,
      const std::vector<double>                 &volumes)
    {
      // The implicit step is not bound preserving: where the mixture
      // crosses the free surface at its contact points (the surface's
      // flux and div u_h are largest there) a few cell averages leave
      // [0, 1] by up to about 1e-2. Halving the step until they do not
      // costs more than the step gains, so what lies beyond the bound is
      // handed to the cell's face neighbours in proportion to what each
      // holds (below 0) or has room for (above 1): m_K = |K| a_K of each
      // cell is kept in the sum, no neighbour leaves [0, 1], and only cells
      // next to an out-of-bounds average change, by a constant (the shape
      // functions sum to 1, so the integral moves by the constant times
      // |K|). A cell whose neighbours cannot take it all takes the rest in
      // the next sweep, after its neighbours have been repaired in turn.
      const unsigned int  n = fe.n_dofs_per_cell();
      std::vector<double> average(operator_geometry.size(), 0.);
      for (const unsigned int k : owned_cells)
      {
        const auto &positions = operator_geometry[k].owned_positions;
        double      integral  = 0.;
        for (unsigned int i = 0; i < n; ++i)
          integral += v.begin()[positions[i]] * integrals[k](i);
        average[k] = integral / volumes[k];
      }
      const std::vector<double> before        = average;
      const auto                out_of_bounds = [&](const double a)
      {
        return a < -average_round_off || a > 1. + average_round_off;
      };
      constexpr unsigned int sweeps = 4;
      for (unsigned int sweep = 0; sweep < sweeps; ++sweep)
      {
        bool repaired_all = true;
        for (const unsigned int k : owned_cells)
        {
          if (!out_of_bounds(average[k]))
            continue;
          const bool low = average[k] < 0.;
          // what each owned neighbour can take: its mass above 0, or its
          // room below 1
          double available = 0.;
          for (const auto &face : operator_geometry[k].faces)
            if (face.neighbor != dealii::numbers::invalid_unsigned_int
                && face.neighbor_owned)
            {
              const double a = average[face.neighbor];
              available
                += std::max(low ? a : 1. - a, 0.) * volumes[face.neighbor];
            }
          const double need
            = (low ? -average[k] : average[k] - 1.) * volumes[k];
          if (!(available > 0.))
          {
            repaired_all = false;
            continue;
          }
          const double share = std::min(1., need / available);
          for (const auto &face : operator_geometry[k].faces)
            if (face.neighbor != dealii::numbers::invalid_unsigned_int
                && face.neighbor_owned)
            {
              double &a = average[face.neighbor];
              a -= (low ? 1. : -1.) * share * std::max(low ? a : 1. - a, 0.);
            }
          average[k] += (low ? 1. : -1.) * share * available / volumes[k];
          if (share < 1.)
            repaired_all = false;
          else
            ++stats.repaired_averages;
        }
        if (repaired_all)
          break;
      }
      double excess = 0.;
      for (const unsigned int k : owned_cells)
      {
        excess             = std::max({excess, -average[k], average[k] - 1.});
        const double shift = average[k] - before[k];
        if (shift != 0.)
          for (const auto position : operator_geometry[k].owned_positions)
            v.begin()[position] += shift;
      }
      v.compress(dealii::VectorOperation::insert);
      return dealii::Utilities::MPI::max(excess, communicator)
             <= average_round_off;
    }



    template <int dim>
    void
    TransportSolver<dim>::implicit_advection_step(const double time,
                                                  const double time_step)
    {
      using namespace dealii;
      using namespace ars222;
      auto &start = work[9], &start_moments = work[10], &masses = work[11];
      auto &R1 = work[0], &R2 = work[1], &AU2 = work[2], &rhs = work[3];
      auto &U2 = work[4], &linearisation = work[6];

      // the explicit part: phi div u_h and the source
      // (assemble_hyperbolic_residual without its fluxes)
      const auto explicit_rate
        = [&](const LA::MPI::Vector &U, const double t, LA::MPI::Vector &R)
      {
        TimerOutput::Scope scope(timer, "transport: explicit step");
        ghosted_phi = U;
        assemble_hyperbolic_residual(ghosted_phi, t, R, false);
      };

      // phi extrapolated `ahead` seconds from phi_n along the last step's
      // slope (phi_n - phi_(n-1)) / dt_(n-1); phi_n without a last step
      const auto extrapolate = [&](const double ahead, LA::MPI::Vector &result)
      {
        result = phi;
        if (previous_step > 0.)
        {
          result.add(-1., previous_phi);
          result.sadd(ahead / previous_step, 1., phi);
        }
      };

      // sigma_k and D, which a step holds fixed, at phi extrapolated to its
      // middle (second order, as the midpoint rule), or at phi_n in the
      // first step
      if (previous_step > 0.)
      {
        LA::MPI::Vector &middle = work[6];
        extrapolate(0.5 * time_step, middle);
        for (auto value = middle.begin(); value != middle.end(); ++value)
          *value = std::clamp(*value, 0., 1.);
        ghosted_phi = middle;
        if (kinetic_stress_follows_concentration())
          update_kinetic_stress();
        if (model.diffusivity_varies())
          assemble_diffusion();
        ghosted_phi = phi;
      }
      else if (model.diffusivity_varies() && stats.time_steps > 0)
        assemble_diffusion();

      // the fixed mesh's omega-weighted mass blocks, the same at every
      // stage and in every attempt
      if (!motion)
      {
        CellMasses        &fixed = stage_masses[0];
        const unsigned int n     = fe.n_dofs_per_cell();
        fixed.mass.resize(triangulation.n_active_cells());
        for (const unsigned int k : owned_cells)
        {
          const CellGeometry &g = operator_geometry[k];
          fixed.mass[k].reinit(n, n);
          for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
          {
            const double  wJxW = weight(flow_cache[k].volume[q]) * g.JxW[q];
            const double *N    = &volume_shape[q * n];
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                fixed.mass[k](i, j) += N[i] * N[j] * wJxW;
          }
        }
        fixed.shape_integrals = weighted_shape_integrals;
        fixed.volumes         = weighted_volumes;
      }

      // One step from `time` over `dt`; false, with phi as it was, if a
      // stage's averages leave [0, 1].
      const auto attempt = [&](const double time, const double dt)
      {
        start = phi;
        // A at phi* = phi_n + c dt (phi_n - phi_(n-1)) / dt_(n-1), t + c dt
        const auto linearise_at = [&](const double c)
        {
          extrapolate(c * dt, linearisation);
          ghosted_phi = linearisation;
          assemble_advection_matrix(ghosted_phi);
        };
        // The cells' masses at the stages' times c = gamma and 1 (the
        // motion's M(t), linear in t, with R(1) = dM/dt 1: a uniform phi
        // solves every stage), or the fixed mesh's omega-weighted ones.
        const CellMasses *at_stage = &stage_masses[motion ? 1 : 0],
                         *at_end   = &stage_masses[motion ? 2 : 0];
        const auto set_masses      = [&](const CellMasses &m)
        {
          for (const unsigned int k : owned_cells)
            for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
              masses.begin()[operator_geometry[k].owned_positions[i]]
                = m.shape_integrals[k](i);
          masses.compress(VectorOperation::insert);
        };
        if (motion)
        {
          masses_at(time, stage_masses[0]);
          masses_at(time + gamma * dt, stage_masses[1]);
          masses_at(time + dt, stage_masses[2]);
        }
        apply_blocks(stage_masses[0].mass, phi, start_moments);

        // stage 2: (M_2 - gamma dt (A - K)) U2 = M_1 phi + gamma dt R_E(phi)
        explicit_rate(phi, time, R1);
        linearise_at(gamma);
        assemble_advection_system(gamma * dt, at_stage->mass);
        set_masses(*at_stage);
        rhs = start_moments;
        rhs.add(gamma * dt, R1);
        U2 = phi;
        solve_advection_system(U2, rhs, masses, rhs * ones);
        bool in_bounds
          = repair_averages(U2, at_stage->shape_integrals, at_stage->volumes);
        if (in_bounds)
        {
          apply_limiter(U2, at_stage->shape_integrals, at_stage->volumes);

          // stage 3: (M_3 - gamma dt (A_3 - K)) U3 = M_1 phi + dt [delta
          // R_E(phi) + (1 - delta) R_E(U2) + (1 - gamma) (A_2 - K) U2]
          apply_advection_matrix(U2, AU2);
          if (diffusion_active)
          {
            LA::MPI::Vector &KU2 = work[5];
            diffusion_matrix.vmult(KU2, U2);
            AU2 -= KU2;
          }
          explicit_rate(U2, time + gamma * dt, R2);
          linearise_at(1.);
          rhs = start_moments;
          rhs.add(delta * dt, R1, (1. - delta) * dt, R2);
          rhs.add((1. - gamma) * dt, AU2);
          assemble_advection_system(gamma * dt, at_end->mass);
          set_masses(*at_end);
          phi = U2;
          solve_advection_system(phi, rhs, masses, rhs * ones);
          in_bounds
            = repair_averages(phi, at_end->shape_integrals, at_end->volumes);
        }
        if (!in_bounds)
        {
          phi = start;
          update_ghosts();
          return false;
        }
        apply_limiter(phi, at_end->shape_integrals, at_end->volumes);
        update_ghosts();
        previous_phi  = start;
        previous_step = dt;
        ++stats.implicit_steps;
        ++stats.time_steps;
        return true;
      };

      // Bounds first. A step whose averages leave [0, 1] beyond what their
      // neighbours can take (repair_averages) is taken again in two halves (the
      // Courant number, hence the implicit scheme's overshoot, halves), down to
      // an eighth; what still leaves them is taken in SSP-RK3 sub-steps, which
      // keep them.
      const std::function<void(double, double, unsigned int)> advance_over
        = [&](const double t, const double dt, const unsigned int halvings)
      {
        if (attempt(t, dt))
          return;
        if (halvings < 3)
        {
          ++stats.implicit_halvings;
          advance_over(t, 0.5 * dt, halvings + 1);
          advance_over(t + 0.5 * dt, 0.5 * dt, halvings + 1);
          return;
        }
        ++stats.implicit_fallbacks;
        // the slope the next step extrapolates from is this piece's
        previous_phi  = phi;
        previous_step = dt;
        if (diffusion_active)
        {
          split_step(t, dt);
          return;
        }
        double sub_time = t;
        while (t + dt - sub_time > 1e-12 * dt)
        {
          const double sub_step
            = std::min(stable_time_step(), t + dt - sub_time);
          explicit_step(sub_time, sub_step);
          sub_time += sub_step;
          ++stats.time_steps;
        }
      };
      // (no refresh of sigma_k at the end: the next step takes it at its
      // own middle)
      advance_over(time, time_step, 0);
    }



    template void
    TransportSolver<2>::assemble_advection_matrix(const LA::MPI::Vector &);
    template double
    TransportSolver<2>::assemble_crossing_weights();
    template void
    TransportSolver<2>::apply_advection_matrix(const LA::MPI::Vector &,
                                               LA::MPI::Vector &) const;
    template void
    TransportSolver<2>::assemble_advection_system(
      const double,
      const std::vector<dealii::FullMatrix<double>> &);
    template void
    TransportSolver<2>::solve_advection_system(LA::MPI::Vector &,
                                               const LA::MPI::Vector &,
                                               const LA::MPI::Vector &,
                                               const double);
    template bool
    TransportSolver<2>::repair_averages(
      LA::MPI::Vector &,
      const std::vector<dealii::Vector<double>> &,
      const std::vector<double> &);
    template void
    TransportSolver<2>::implicit_advection_step(const double, const double);
  } // namespace transport
} // namespace grainflow
