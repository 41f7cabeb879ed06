#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_values.h>

#include <grainflow/transport/transport_solver.h>

#include "face_state.h"

#include <algorithm>
#include <limits>

namespace grainflow
{
  namespace transport
  {
    namespace
    {
      /// Gauss-Lobatto end weight on [0, 1], the w_1 of Zhang & Shu (2010)
      /// that sets the bound-preserving time step.
      double
      lobatto_end_weight(const unsigned int degree)
      {
        return degree == 0 ? 1. : 1. / (degree * (degree + 1.));
      }
    } // namespace



    template <int dim>
    void
    TransportSolver<dim>::compute_operator_geometry()
    {
      using namespace dealii;
      const unsigned int n = fe.n_dofs_per_cell();
      volume_shape.resize(cell_quadrature.size() * n);
      for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
        for (unsigned int i = 0; i < n; ++i)
          volume_shape[q * n + i] = fe.shape_value(i, cell_quadrature.point(q));

      FEValues<dim>      fe_values(mapping,
                              fe,
                              cell_quadrature,
                              update_gradients | update_quadrature_points
                                | update_JxW_values);
      FEFaceValues<dim>  fe_face_values(mapping,
                                       fe,
                                       face_quadrature,
                                       update_values | update_gradients
                                         | update_JxW_values
                                         | update_normal_vectors
                                         | update_quadrature_points);
      const unsigned int n_q = cell_quadrature.size();
      const unsigned int n_f = face_quadrature.size();
      operator_geometry.assign(triangulation.n_active_cells(), CellGeometry());
      owned_cells.clear();
      for (const auto &cell : dofs.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        if (cell->is_locally_owned())
          owned_cells.push_back(cell->active_cell_index());
        CellGeometry &g = operator_geometry[cell->active_cell_index()];
        g.dof_indices.resize(n);
        cell->get_dof_indices(g.dof_indices);
        if (cell->is_locally_owned())
          for (const auto dof : g.dof_indices)
            g.owned_positions.push_back(
              dofs.locally_owned_dofs().index_within_set(dof));
        g.measure = cell->measure();
        fe_values.reinit(cell);
        g.JxW.resize(n_q);
        g.points = fe_values.get_quadrature_points();
        g.shape_grad_JxW.resize(n_q * n);
        for (unsigned int q = 0; q < n_q; ++q)
        {
          g.JxW[q] = fe_values.JxW(q);
          for (unsigned int i = 0; i < n; ++i)
            g.shape_grad_JxW[q * n + i]
              = fe_values.shape_grad(i, q) * fe_values.JxW(q);
        }
        for (const unsigned int f : cell->face_indices())
        {
          FaceGeometry &face = g.faces[f];
          fe_face_values.reinit(cell, f);
          face.shape.resize(n_f * n);
          face.shape_grad.resize(n_f * n);
          face.normals.resize(n_f);
          face.JxW.resize(n_f);
          face.points = fe_face_values.get_quadrature_points();
          for (unsigned int q = 0; q < n_f; ++q)
          {
            face.normals[q] = fe_face_values.normal_vector(q);
            face.JxW[q]     = fe_face_values.JxW(q);
            for (unsigned int i = 0; i < n; ++i)
            {
              face.shape[q * n + i]      = fe_face_values.shape_value(i, q);
              face.shape_grad[q * n + i] = fe_face_values.shape_grad(i, q);
            }
          }
          if (cell->at_boundary(f) && !cell->has_periodic_neighbor(f))
          {
            face.crossed = std::find(mixture_boundaries.begin(),
                                     mixture_boundaries.end(),
                                     cell->face(f)->boundary_id())
                           != mixture_boundaries.end();
            continue;
          }
          const auto neighbor = cell->neighbor_or_periodic_neighbor(f);
          face.neighbor       = neighbor->active_cell_index();
          face.neighbor_face  = cell->has_periodic_neighbor(f)
                                  ? cell->periodic_neighbor_face_no(f)
                                  : cell->neighbor_face_no(f);
          face.neighbor_owned = neighbor->is_locally_owned();
          face.computed_here
            = cell->id() < neighbor->id()
              || (cell->id() == neighbor->id() && f < face.neighbor_face);
        }
      }
    }



    template <int dim>
    void
    TransportSolver<dim>::gather_cell_values(const LA::MPI::Vector &phi_ghosted)
    {
      const unsigned int n = fe.n_dofs_per_cell();
      cell_values.resize(operator_geometry.size() * n);
      for (unsigned int k = 0; k < operator_geometry.size(); ++k)
        for (unsigned int i = 0; i < operator_geometry[k].dof_indices.size();
             ++i)
          cell_values[k * n + i]
            = phi_ghosted(operator_geometry[k].dof_indices[i]);
    }



    template <int dim>
    double
    TransportSolver<dim>::value_at(const unsigned int         k,
                                   const std::vector<double> &shape,
                                   const unsigned int         q) const
    {
      const unsigned int n   = fe.n_dofs_per_cell();
      const double      *v   = &cell_values[k * n];
      double             sum = 0.;
      for (unsigned int i = 0; i < n; ++i)
        sum += shape[q * n + i] * v[i];
      return sum;
    }



    template <int dim>
    void
    TransportSolver<dim>::assemble_hyperbolic_residual(
      const LA::MPI::Vector &phi_ghosted,
      const double           time,
      LA::MPI::Vector       &residual,
      const bool             fluxes)
    {
      using namespace dealii;
      const SegregationClosure<dim> &closure = *model.closure;
      if (source != nullptr)
        source->set_time(time);

      // Each face's flux is computed once and added to both sides' owned
      // residuals; a face to another rank's cell is computed by both ranks
      // from the same (ghosted) values, so each side gets the same flux.
      // The flux formula is symmetric: the two sides' fluxes are equal and
      // opposite, which is what conserves mass.
      const unsigned int n   = fe.n_dofs_per_cell();
      const unsigned int n_q = cell_quadrature.size();
      const unsigned int n_f = face_quadrature.size();
      gather_cell_values(phi_ghosted);
      cell_residual.assign(cell_values.size(), 0.);

      // Boundaries the mixture crosses (set_mixture_boundaries): what
      // flows out leaves at its value inside; what flows in brings back what
      // went out, at phi_in = S_out / Q_in (S_out the outflow of phi, Q_in
      // the inflow of the mixture): the mixture that left through the
      // surface where it is not material, near the contact points, is put
      // back where the surface takes it in, as FreeSurfaceMesh's uniform
      // shift puts back its volume. phi's mass is then kept exactly; a
      // uniform phi stays uniform up to Q_out / Q_in - 1 (the wall's and
      // div u_h's share of the surface's net flux).
      const bool advective            = !mixture_boundaries.empty();
      double     inflow_concentration = 0., outflow_scale = 1.;
      if (advective && fluxes)
      {
        double out[2] = {0., 0.}; // S_out, Q_in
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
              out[0] += value_at(k, face.shape, q) * flux;
            else
              out[1] -= flux;
          });
        Utilities::MPI::sum(ArrayView<const double>(out, 2),
                            communicator,
                            ArrayView<double>(out, 2));
        // when more phi leaves than the returning mixture can hold
        // (S_out > Q_in, nearly pure phi = 1 leaving faster than the mixture
        // comes back), the inflow is pure and the outflow of phi is scaled
        // down to what returns, so the balance and the bounds both hold
        inflow_concentration = out[1] > 0. ? std::min(1., out[0] / out[1]) : 0.;
        outflow_scale        = out[0] > out[1] ? out[1] / out[0] : 1.;
      }
      if (advective)
        cell_mixed.assign(cell_values.size(), 0.);

      // Face pass, interior and periodic faces: local Lax-Friedrichs flux
      //   F^ = (F(phi-) + F(phi+)) . n / 2 + alpha (phi- - phi+) / 2,
      // alpha >= |dF/dphi . n| = |u.n + (1 - 2 phi) V.n|, with the flow
      // state averaged over the two sides, out of the side that computes
      // it (which may be a ghost cell)
      face_fluxes.resize(operator_geometry.size() * 2 * dim * n_f);
      const auto compute_face_flux
        = [&](const unsigned int k, const unsigned int f)
      {
        const FaceGeometry &face   = operator_geometry[k].faces[f];
        const unsigned int  k_plus = face.neighbor;
        const unsigned int  f_plus = face.neighbor_face;
        const FaceGeometry &other  = operator_geometry[k_plus].faces[f_plus];
        const auto         &flow_minus = flow_cache[k].faces[f];
        const auto         &flow_plus  = flow_cache[k_plus].faces[f_plus];
        const auto         &ks_minus   = kinetic_stress_cache[k];
        const auto         &ks_plus    = kinetic_stress_cache[k_plus];
        double             *flux       = &face_fluxes[(k * 2 * dim + f) * n_f];
        for (unsigned int q = 0; q < n_f; ++q)
        {
          const Tensor<1, dim> &normal = face.normals[q];
          const auto state = internal::face_state(flow_minus[q], flow_plus[q]);
          const auto face_sigma = internal::face_kinetic_stress<dim>(ks_minus,
                                                                     f,
                                                                     ks_plus,
                                                                     f_plus,
                                                                     q);
          const double cm       = value_at(k, face.shape, q);
          const double cp       = value_at(k_plus, other.shape, q);
          const auto [un, vm, vp, alpha] = internal::face_speeds(
            closure,
            state,
            normal,
            cm,
            cp,
            [&](const double c)
            {
              return make_point(c, state, face_sigma.first, face_sigma.second);
            });
          flux[q] = weight(state)
                    * (0.5
                         * ((cm * un + cm * (1. - cm) * vm)
                            + (cp * un + cp * (1. - cp) * vp))
                       + 0.5 * alpha * (cm - cp))
                    * face.JxW[q];
        }
      };
      for (const unsigned int k : owned_cells)
        for (unsigned int f = 0; f < 2 * dim && fluxes; ++f)
        {
          const FaceGeometry &face = operator_geometry[k].faces[f];
          if (face.neighbor == numbers::invalid_unsigned_int)
            continue;
          if (face.computed_here)
            compute_face_flux(k, f);
          else if (!face.neighbor_owned)
            compute_face_flux(face.neighbor, face.neighbor_face);
        }

      // integral of phi div u_h and of phi (1 - phi)
      double balance[2] = {0., 0.};
      for (const unsigned int k : owned_cells)
      {
        const CellGeometry &g     = operator_geometry[k];
        double             *local = &cell_residual[k * n];

        // Volume term: integral of omega [F(phi) . grad v + (s + phi div u)
        // v], with F = phi u + phi (1 - phi) V (T1), omega = f(I)/f. T1's div u
        // = 0 makes div(phi u) = u . grad phi; the phi div u term keeps that
        // for a discrete u whose divergence is not zero pointwise (a solved
        // flow), so a uniform phi stays uniform. Its integral, the mass it
        // would make, is taken back below in proportion to phi (1 - phi). Only
        // with a free surface (mixture boundaries): the fixed, closed meshes
        // of the chutes keep the conservative form as it was.
        const auto &flow    = flow_cache[k].volume;
        const auto &kinetic = kinetic_stress_cache[k];
        for (unsigned int q = 0; q < n_q; ++q)
        {
          const double         c     = value_at(k, volume_shape, q);
          const auto           point = make_point(c,
                                        flow[q],
                                        kinetic.volume[q],
                                        kinetic.volume_gradient[q]);
          const double         omega = weight(flow[q]);
          const Tensor<1, dim> flux
            = omega
              * (c * flow[q].velocity
                 + c * (1. - c) * closure.velocity_scale(point));
          const double s
            = omega
              * ((source == nullptr ? 0. : source->value(g.points[q]))
                 + (advective ? c * flow[q].divergence : 0.));
          for (unsigned int i = 0; i < n; ++i)
            local[i] += (fluxes ? flux * g.shape_grad_JxW[q * n + i] : 0.)
                        + s * volume_shape[q * n + i] * g.JxW[q];
          if (advective)
          {
            const double mixed = omega * std::max(c * (1. - c), 0.);
            balance[0] += omega * c * flow[q].divergence * g.JxW[q];
            balance[1] += mixed * g.JxW[q];
            for (unsigned int i = 0; i < n; ++i)
              cell_mixed[k * n + i]
                += mixed * volume_shape[q * n + i] * g.JxW[q];
          }
        }

        // Interior and periodic faces: the fluxes of the face pass below,
        // added in the cell's face order. Boundaries the mixture crosses:
        // phi- u.n. Walls: zero total normal flux, no term at all.
        for (unsigned int f = 0; f < 2 * dim; ++f)
        {
          const FaceGeometry &face = g.faces[f];
          if (face.crossed && !fluxes)
            continue;
          if (face.crossed)
          {
            const auto &flow_here = flow_cache[k].faces[f];
            for (unsigned int q = 0; q < n_f; ++q)
            {
              const double un = flow_here[q].velocity * face.normals[q];
              const double flux
                = (un > 0. ? outflow_scale * value_at(k, face.shape, q)
                           : inflow_concentration)
                  * un * weight(flow_here[q]) * face.JxW[q];
              for (unsigned int i = 0; i < n; ++i)
                local[i] -= flux * face.shape[q * n + i];
            }
            continue;
          }
          if (face.neighbor == numbers::invalid_unsigned_int || !fluxes)
            continue;
          // the flux out of this cell, or minus the flux out of the other
          const double *flux
            = face.computed_here
                ? &face_fluxes[(k * 2 * dim + f) * n_f]
                : &face_fluxes[(face.neighbor * 2 * dim + face.neighbor_face)
                               * n_f];
          const double sign = face.computed_here ? -1. : 1.;
          for (unsigned int q = 0; q < n_f; ++q)
            for (unsigned int i = 0; i < n; ++i)
              local[i] += sign * flux[q] * face.shape[q * n + i];
        }
      }
      Assert(!residual.has_ghost_elements(), ExcInternalError());
      Assert(!mixed_moments.has_ghost_elements(), ExcInternalError());
      for (const unsigned int k : owned_cells)
        for (unsigned int i = 0; i < n; ++i)
        {
          const auto position        = operator_geometry[k].owned_positions[i];
          residual.begin()[position] = cell_residual[k * n + i];
          if (advective)
            mixed_moments.begin()[position] = cell_mixed[k * n + i];
        }
      residual.compress(VectorOperation::insert);
      if (!advective)
        return;
      mixed_moments.compress(VectorOperation::insert);

      // The mass the phi div u_h term made, integral of phi div u_h, taken
      // back where the mixture is mixed: - lambda phi (1 - phi) with lambda
      // = integral of phi div u_h / integral of phi (1 - phi). phi's mass
      // is kept, a uniform phi gets lambda phi (1 - phi) = phi times the
      // mean of div u_h (which is the surface's net flux, about zero), and
      // pure regions get nothing, so the bounds hold.
      Utilities::MPI::sum(ArrayView<const double>(balance, 2),
                          communicator,
                          ArrayView<double>(balance, 2));
      if (balance[0] != 0. && balance[1] > 0.)
        residual.add(-balance[0] / balance[1], mixed_moments);
    }



    template <int dim>
    void
    TransportSolver<dim>::apply_inverse_mass(LA::MPI::Vector &rate) const
    {
      apply_cell_blocks(weighted_inverse_mass, rate);
    }



    template <int dim>
    void
    TransportSolver<dim>::apply_cell_blocks(
      const std::vector<dealii::FullMatrix<double>> &blocks,
      LA::MPI::Vector                               &rate) const
    {
      // each cell's values are read before its results are written
      apply_blocks(blocks, rate, rate);
    }



    template <int dim>
    void
    TransportSolver<dim>::apply_limiter(LA::MPI::Vector &phi_owned)
    {
      apply_limiter(phi_owned, weighted_shape_integrals, weighted_volumes);
    }



    template <int dim>
    void
    TransportSolver<dim>::apply_limiter(
      LA::MPI::Vector                           &phi_owned,
      const std::vector<dealii::Vector<double>> &integrals,
      const std::vector<double>                 &volumes)
    {
      using namespace dealii;
      if (!parameters.limiter)
        return;
      // Zhang-Shu scaling: phi <- avg + theta (phi - avg) with the largest
      // theta in [0, 1] that puts every limiter point in [0, 1]. For
      // Lagrange elements the constant avg has all nodal values avg, and
      // the cell integral is unchanged (avg the omega-weighted average, so
      // it is the integral of omega phi that is kept).
      const unsigned int n = fe.n_dofs_per_cell();
      Vector<double>     local(n), values(limiter_points.size());
      for (const unsigned int k : owned_cells)
      {
        const auto &positions = operator_geometry[k].owned_positions;
        for (unsigned int i = 0; i < n; ++i)
          local(i) = phi_owned.begin()[positions[i]];
        const double average = (local * integrals[k]) / volumes[k];
        limiter_shape_values.vmult(values, local);
        const double lower = *std::min_element(values.begin(), values.end());
        const double upper = *std::max_element(values.begin(), values.end());
        double       theta = 1.;
        if (lower < 0.)
          theta
            = std::min(theta, average > 0. ? average / (average - lower) : 0.);
        if (upper > 1.)
          theta
            = std::min(theta,
                       average < 1. ? (1. - average) / (upper - average) : 0.);
        if (theta < 1.)
        {
          ++stats.limited_cells;
          for (unsigned int i = 0; i < n; ++i)
            phi_owned.begin()[positions[i]]
              = average + theta * (local(i) - average);
        }
      }
      phi_owned.compress(VectorOperation::insert);
    }



    template <int dim>
    double
    TransportSolver<dim>::stable_time_step(const bool fluxes) const
    {
      using namespace dealii;
      if (!fluxes)
        return explicit_part_time_step();
      // Zhang & Shu (2010): the averages stay in [0, 1] if
      //   dt sum_faces alpha_f |f| / |K| <= 2 w_1
      // on every cell (w_1 the Gauss-Lobatto end weight). With a weight
      // omega = f(I)/f the face rates are taken with the face's largest
      // omega over the cell's smallest (a margin, not Zhang & Shu's proof,
      // which is for omega = 1; the limiter keeps the points' bounds).
      const SegregationClosure<dim> &closure = *model.closure;
      const unsigned int             n       = fe.n_dofs_per_cell();
      double                         rate    = 0.;
      for (const unsigned int k : owned_cells)
      {
        const auto &kinetic  = kinetic_stress_cache[k];
        const auto &indices  = operator_geometry[k].dof_indices;
        double      sum      = 0.;
        double      lightest = std::numeric_limits<double>::max();
        for (const auto &state : flow_cache[k].volume)
          lightest = std::min(lightest, weight(state));
        for (unsigned int f = 0; f < 2 * dim; ++f)
        {
          const FaceGeometry &face  = operator_geometry[k].faces[f];
          const auto         &flow  = flow_cache[k].faces[f];
          double              alpha = 0., length = 0.;
          for (unsigned int q = 0; q < face.JxW.size(); ++q)
          {
            double value = 0.;
            for (unsigned int i = 0; i < n; ++i)
              value += face.shape[q * n + i] * ghosted_phi(indices[i]);
            const Tensor<1, dim> &normal = face.normals[q];
            const auto            point  = make_point(value,
                                          flow[q],
                                          kinetic.faces[f][q],
                                          kinetic.faces_gradient[f][q]);
            alpha                        = std::max(alpha,
                             weight(flow[q])
                               * (std::abs(flow[q].velocity * normal)
                                  + std::abs(closure.velocity_scale(point)
                                             * normal)));
            length += face.JxW[q];
          }
          sum += alpha * length;
        }
        rate = std::max(rate, sum / (lightest * cell_volumes[k]));
      }
      rate = Utilities::MPI::max(rate, communicator);
      if (rate == 0.)
        return std::numeric_limits<double>::infinity();
      return parameters.courant_number * 2. * lobatto_end_weight(fe.degree)
             / rate;
    }



    template <int dim>
    double
    TransportSolver<dim>::explicit_part_time_step() const
    {
      using namespace dealii;
      // What the implicit advection leaves explicit: phi div u_h (with a
      // free surface) and the source. phi div u_h is a rate proportional to
      // phi; a forward-Euler stage keeps phi >= 0 while dt omega |div u_h|
      // <= omega_min, the cell's weights as in stable_time_step(). The mass
      // it makes is taken back in proportion to phi (1 - phi), which keeps
      // the bounds.
      double rate = 0.;
      if (!mixture_boundaries.empty())
        for (const unsigned int k : owned_cells)
        {
          double lightest = std::numeric_limits<double>::max(), largest = 0.;
          for (const auto &state : flow_cache[k].volume)
          {
            lightest = std::min(lightest, weight(state));
            largest
              = std::max(largest, weight(state) * std::abs(state.divergence));
          }
          rate = std::max(rate, largest / lightest);
        }
      rate = Utilities::MPI::max(rate, communicator);
      if (rate == 0.)
        return std::numeric_limits<double>::infinity();
      return parameters.courant_number / rate;
    }



    template <int dim>
    void
    TransportSolver<dim>::explicit_step(const double time,
                                        const double time_step)
    {
      using namespace dealii;
      if (motion)
      {
        explicit_step_on_moving_mesh(time, time_step);
        return;
      }
      TimerOutput::Scope scope(timer, "transport: explicit step");
      // SSP-RK3 (Shu & Osher 1988), the limiter after every stage: each
      // stage is a convex combination of forward-Euler steps, so the
      // bound-preserving property of one step carries over.
      LA::MPI::Vector &start = work[0], &stage = work[1], &rate = work[2];
      start                    = phi;
      stage                    = phi;
      const auto forward_euler = [&](const double t)
      {
        ghosted_phi = stage;
        assemble_hyperbolic_residual(ghosted_phi, t, rate);
        apply_inverse_mass(rate);
        stage.add(time_step, rate);
      };
      forward_euler(time);
      apply_limiter(stage);
      forward_euler(time + time_step);
      stage.sadd(0.25, 0.75, start);
      apply_limiter(stage);
      forward_euler(time + 0.5 * time_step);
      phi = start;
      phi.sadd(1. / 3., 2. / 3., stage);
      apply_limiter(phi);
      update_ghosts();
    }



    template <int dim>
    double
    TransportSolver<dim>::step_limit() const
    {
      using TimeIntegration = TransportParameters::TimeIntegration;
      if (parameters.time_integration == TimeIntegration::implicit_advection)
        return std::min(parameters.splitting_interval, stable_time_step(false));
      if (diffusion_active
          && parameters.time_integration == TimeIntegration::split)
        return parameters.splitting_interval;
      return stable_time_step();
    }



    template <int dim>
    void
    TransportSolver<dim>::advance(const double time, const double time_step)
    {
      // A D that follows phi (through d_mix, sigma_k or the local viscosity)
      // is frozen over the step.
      if (parameters.time_integration
          == TransportParameters::TimeIntegration::implicit_advection)
      {
        implicit_advection_step(time, time_step);
        return;
      }
      if (model.diffusivity_varies() && stats.time_steps > 0)
        assemble_diffusion();
      if (!diffusion_active)
        explicit_step(time, time_step);
      else if (parameters.time_integration
               == TransportParameters::TimeIntegration::split)
      {
        split_step(time, time_step);
        return;
      }
      else
        imex_step(time, time_step);
      ++stats.time_steps;
      refresh_kinetic_stress();
    }



    template <int dim>
    void
    TransportSolver<dim>::refresh_kinetic_stress()
    {
      // sigma_k = rho_b <v'v'> follows phi between flow solves too (the
      // kinematic drum and one-way runs have only the first)
      if (have_flow && kinetic_stress_follows_concentration())
      {
        LA::MPI::Vector &change = work[0];
        change                  = phi;
        change -= phi_at_kinetic_stress;
        if (change.linfty_norm() > parameters.closure_refresh_tolerance)
          update_kinetic_stress();
      }
    }



    template void
    TransportSolver<2>::compute_operator_geometry();
    template void
    TransportSolver<2>::gather_cell_values(const LA::MPI::Vector &);
    template double
    TransportSolver<2>::value_at(const unsigned int,
                                 const std::vector<double> &,
                                 const unsigned int) const;
    template void
    TransportSolver<2>::assemble_hyperbolic_residual(const LA::MPI::Vector &,
                                                     const double,
                                                     LA::MPI::Vector &,
                                                     const bool);
    template void
    TransportSolver<2>::apply_inverse_mass(LA::MPI::Vector &) const;
    template void
    TransportSolver<2>::apply_cell_blocks(
      const std::vector<dealii::FullMatrix<double>> &,
      LA::MPI::Vector &) const;
    template void
    TransportSolver<2>::apply_limiter(LA::MPI::Vector &);
    template void
    TransportSolver<2>::apply_limiter(
      LA::MPI::Vector &,
      const std::vector<dealii::Vector<double>> &,
      const std::vector<double> &);
    template double
    TransportSolver<2>::stable_time_step(const bool) const;
    template double
    TransportSolver<2>::explicit_part_time_step() const;
    template void
    TransportSolver<2>::explicit_step(const double, const double);
    template double
    TransportSolver<2>::step_limit() const;
    template void
    TransportSolver<2>::advance(const double, const double);
    template void
    TransportSolver<2>::refresh_kinetic_stress();
  } // namespace transport
} // namespace grainflow
