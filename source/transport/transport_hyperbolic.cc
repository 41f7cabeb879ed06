#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_values.h>

#include <grainflow/transport/transport_solver.h>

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

      template <int dim>
      FlowPointState<dim>
      average(const FlowPointState<dim> &a, const FlowPointState<dim> &b)
      {
        FlowPointState<dim> m;
        m.velocity          = 0.5 * (a.velocity + b.velocity);
        m.shear_rate        = 0.5 * (a.shear_rate + b.shear_rate);
        m.pressure          = 0.5 * (a.pressure + b.pressure);
        m.pressure_gradient = 0.5 * (a.pressure_gradient + b.pressure_gradient);
        m.divergence        = 0.5 * (a.divergence + b.divergence);
        m.solids_fraction   = 0.5 * (a.solids_fraction + b.solids_fraction);
        return m;
      }
    } // namespace



    template <int dim>
    void
    TransportSolver<dim>::assemble_hyperbolic_residual(
      const LA::MPI::Vector &phi_ghosted,
      const double           time,
      LA::MPI::Vector       &residual)
    {
      using namespace dealii;
      const SegregationClosure<dim> &closure = *model.closure;
      if (source != nullptr)
        source->set_time(time);
      Evaluators &ev = *evaluators;

      // Each owned cell computes its own residual from its values and its
      // neighbours' (ghosted), so nothing is written to other ranks' dofs.
      // A face shared by two owned cells is evaluated from both sides; the
      // two fluxes are equal and opposite (the flux formula is symmetric),
      // which is what conserves mass.
      const unsigned int n   = fe.n_dofs_per_cell();
      const unsigned int n_q = face_quadrature.size();

      // Boundaries the mixture crosses (set_mixture_boundaries): what
      // flows out leaves at its value inside; what flows in brings back what
      // went out, at phi_in = S_out / Q_in (S_out the outflow of phi, Q_in
      // the inflow of the mixture): the mixture that left through the
      // surface where it is not material, near the contact points, is put
      // back where the surface takes it in, as FreeSurfaceMesh's uniform
      // shift puts back its volume. phi's mass is then kept exactly; a
      // uniform phi stays uniform up to Q_out / Q_in - 1 (the wall's and
      // div u_h's share of the surface's net flux).
      const auto crossed = [&](const auto &cell, const unsigned int f)
      {
        return cell->at_boundary(f) && !cell->has_periodic_neighbor(f)
               && std::find(mixture_boundaries.begin(),
                            mixture_boundaries.end(),
                            cell->face(f)->boundary_id())
                    != mixture_boundaries.end();
      };
      double inflow_concentration = 0., outflow_scale = 1.;
      if (!mixture_boundaries.empty())
      {
        double out[2] = {0., 0.}; // S_out, Q_in
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const unsigned int f : cell->face_indices())
              if (crossed(cell, f))
              {
                ev.face.reinit(cell, f);
                ev.face.get_function_values(phi_ghosted, ev.phi_minus);
                const auto &flow_here
                  = flow_cache[cell->active_cell_index()].faces[f];
                for (unsigned int q = 0; q < n_q; ++q)
                {
                  const double un
                    = flow_here[q].velocity * ev.face.normal_vector(q);
                  out[un > 0. ? 0 : 1] += (un > 0. ? ev.phi_minus[q] : -1.) * un
                                          * weight(flow_here[q])
                                          * ev.face.JxW(q);
                }
              }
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

      // integral of phi div u_h and of phi (1 - phi)
      double     balance[2] = {0., 0.};
      const bool advective  = !mixture_boundaries.empty();
      for (const auto &cell : dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        const unsigned int index = cell->active_cell_index();
        ev.local                 = 0.;
        ev.mixed                 = 0.;

        // Volume term: integral of omega [F(phi) . grad v + (s + phi div u)
        // v], with F = phi u + phi (1 - phi) V (T1), omega = f(I)/f. T1's div u
        // = 0 makes div(phi u) = u . grad phi; the phi div u term keeps that
        // for a discrete u whose divergence is not zero pointwise (a solved
        // flow), so a uniform phi stays uniform. Its integral, the mass it
        // would make, is taken back below in proportion to phi (1 - phi). Only
        // with a free surface (mixture boundaries): the fixed, closed meshes
        // of the chutes keep the conservative form as it was.
        ev.cell.reinit(cell);
        ev.cell.get_function_values(phi_ghosted, ev.phi);
        const auto &flow    = flow_cache[index].volume;
        const auto &kinetic = kinetic_stress_cache[index];
        for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
        {
          const double         c     = ev.phi[q];
          const auto           point = make_point(c,
                                        flow[q],
                                        kinetic.volume[q],
                                        kinetic.volume_gradient[q]);
          const double         omega = weight(flow[q]);
          const Tensor<1, dim> flux
            = omega
              * (c * flow[q].velocity
                 + c * (1. - c) * closure.velocity_scale(point));
          const double s = omega
                           * ((source == nullptr
                                 ? 0.
                                 : source->value(ev.cell.quadrature_point(q)))
                              + (advective ? c * flow[q].divergence : 0.));
          const double mixed = omega * std::max(c * (1. - c), 0.);
          balance[0] += (advective ? omega * c * flow[q].divergence : 0.)
                        * ev.cell.JxW(q);
          balance[1] += mixed * ev.cell.JxW(q);
          for (unsigned int i = 0; i < n; ++i)
          {
            ev.local(i) += (flux * ev.cell.shape_grad(i, q)
                            + s * ev.cell.shape_value(i, q))
                           * ev.cell.JxW(q);
            ev.mixed(i) += mixed * ev.cell.shape_value(i, q) * ev.cell.JxW(q);
          }
        }

        // Interior and periodic faces: local Lax-Friedrichs flux
        //   F^ = (F(phi-) + F(phi+)) . n / 2 + alpha (phi- - phi+) / 2,
        // alpha >= |dF/dphi . n| = |u.n + (1 - 2 phi) V.n|, with the flow
        // state averaged over the two sides. Boundaries the mixture crosses:
        // phi- u.n. Walls: zero total normal flux, no term at all.
        for (const unsigned int f : cell->face_indices())
        {
          if (cell->at_boundary(f) && !cell->has_periodic_neighbor(f))
          {
            if (!crossed(cell, f))
              continue;
            ev.face.reinit(cell, f);
            ev.face.get_function_values(phi_ghosted, ev.phi_minus);
            const auto &flow_here = flow_cache[index].faces[f];
            for (unsigned int q = 0; q < n_q; ++q)
            {
              const double un
                = flow_here[q].velocity * ev.face.normal_vector(q);
              const double flux = (un > 0. ? outflow_scale * ev.phi_minus[q]
                                           : inflow_concentration)
                                  * un * weight(flow_here[q]);
              for (unsigned int i = 0; i < n; ++i)
                ev.local(i)
                  -= flux * ev.face.shape_value(i, q) * ev.face.JxW(q);
            }
            continue;
          }
          const auto         neighbor = cell->neighbor_or_periodic_neighbor(f);
          const unsigned int nf       = cell->has_periodic_neighbor(f)
                                          ? cell->periodic_neighbor_face_no(f)
                                          : cell->neighbor_face_no(f);
          ev.face.reinit(cell, f);
          ev.neighbor_face.reinit(neighbor, nf);
          ev.face.get_function_values(phi_ghosted, ev.phi_minus);
          ev.neighbor_face.get_function_values(phi_ghosted, ev.phi_plus);
          const auto &flow_minus = flow_cache[index].faces[f];
          const auto &flow_plus
            = flow_cache[neighbor->active_cell_index()].faces[nf];
          const auto &ks_plus
            = kinetic_stress_cache[neighbor->active_cell_index()];
          for (unsigned int q = 0; q < n_q; ++q)
          {
            const Tensor<1, dim> &normal = ev.face.normal_vector(q);
            const auto            state  = average(flow_minus[q], flow_plus[q]);
            const double          sigma
              = 0.5 * (kinetic.faces[f][q] + ks_plus.faces[nf][q]);
            const Tensor<1, dim> grad_sigma
              = 0.5
                * (kinetic.faces_gradient[f][q]
                   + ks_plus.faces_gradient[nf][q]);
            const double cm = ev.phi_minus[q], cp = ev.phi_plus[q];
            const double un = state.velocity * normal;
            const double vm
              = closure.velocity_scale(make_point(cm, state, sigma, grad_sigma))
                * normal;
            const double vp
              = closure.velocity_scale(make_point(cp, state, sigma, grad_sigma))
                * normal;
            const double alpha
              = std::abs(un) + std::max(std::abs(vm), std::abs(vp));
            const double numerical_flux
              = weight(state)
                * (0.5
                     * ((cm * un + cm * (1. - cm) * vm)
                        + (cp * un + cp * (1. - cp) * vp))
                   + 0.5 * alpha * (cm - cp));
            for (unsigned int i = 0; i < n; ++i)
              ev.local(i)
                -= numerical_flux * ev.face.shape_value(i, q) * ev.face.JxW(q);
          }
        }
        cell->get_dof_indices(ev.indices);
        for (unsigned int i = 0; i < n; ++i)
        {
          residual(ev.indices[i])      = ev.local(i);
          mixed_moments(ev.indices[i]) = ev.mixed(i);
        }
      }
      residual.compress(VectorOperation::insert);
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
      using namespace dealii;
      const unsigned int                   n = fe.n_dofs_per_cell();
      std::vector<types::global_dof_index> indices(n);
      Vector<double>                       local(n), result(n);
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < n; ++i)
            local(i) = rate(indices[i]);
          blocks[cell->active_cell_index()].vmult(result, local);
          for (unsigned int i = 0; i < n; ++i)
            rate(indices[i]) = result(i);
        }
      rate.compress(VectorOperation::insert);
    }



    template <int dim>
    void
    TransportSolver<dim>::apply_limiter(LA::MPI::Vector &phi_owned)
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
      FullMatrix<double> shape(limiter_points.size(), n);
      for (unsigned int k = 0; k < limiter_points.size(); ++k)
        for (unsigned int j = 0; j < n; ++j)
          shape(k, j) = fe.shape_value(j, limiter_points.point(k));
      std::vector<types::global_dof_index> indices(n);
      Vector<double> local(n), values(limiter_points.size());
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          const unsigned int index = cell->active_cell_index();
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < n; ++i)
            local(i) = phi_owned(indices[i]);
          const double average = (local * weighted_shape_integrals[index])
                                 / weighted_volumes[index];
          shape.vmult(values, local);
          const double lower = *std::min_element(values.begin(), values.end());
          const double upper = *std::max_element(values.begin(), values.end());
          double       theta = 1.;
          if (lower < 0.)
            theta = std::min(theta,
                             average > 0. ? average / (average - lower) : 0.);
          if (upper > 1.)
            theta = std::min(theta,
                             average < 1. ? (1. - average) / (upper - average)
                                          : 0.);
          if (theta < 1.)
          {
            ++stats.limited_cells;
            for (unsigned int i = 0; i < n; ++i)
              phi_owned(indices[i]) = average + theta * (local(i) - average);
          }
        }
      phi_owned.compress(VectorOperation::insert);
    }



    template <int dim>
    double
    TransportSolver<dim>::stable_time_step() const
    {
      using namespace dealii;
      // Zhang & Shu (2010): the averages stay in [0, 1] if
      //   dt sum_faces alpha_f |f| / |K| <= 2 w_1
      // on every cell (w_1 the Gauss-Lobatto end weight). With a weight
      // omega = f(I)/f the face rates are taken with the face's largest
      // omega over the cell's smallest (a margin, not Zhang & Shu's proof,
      // which is for omega = 1; the limiter keeps the points' bounds).
      const SegregationClosure<dim> &closure = *model.closure;
      FEFaceValues<dim>              fe_face_values(mapping,
                                       fe,
                                       face_quadrature,
                                       update_values | update_JxW_values
                                         | update_normal_vectors);
      std::vector<double>            values(face_quadrature.size());
      double                         rate = 0.;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          const auto &kinetic = kinetic_stress_cache[cell->active_cell_index()];
          double      sum     = 0.;
          double      lightest = std::numeric_limits<double>::max();
          for (const auto &state : flow_cache[cell->active_cell_index()].volume)
            lightest = std::min(lightest, weight(state));
          for (const unsigned int f : cell->face_indices())
          {
            fe_face_values.reinit(cell, f);
            fe_face_values.get_function_values(ghosted_phi, values);
            const auto &flow  = flow_cache[cell->active_cell_index()].faces[f];
            double      alpha = 0., length = 0.;
            for (unsigned int q = 0; q < values.size(); ++q)
            {
              const Tensor<1, dim> &normal = fe_face_values.normal_vector(q);
              const auto            point  = make_point(values[q],
                                            flow[q],
                                            kinetic.faces[f][q],
                                            kinetic.faces_gradient[f][q]);
              alpha                        = std::max(alpha,
                               weight(flow[q])
                                 * (std::abs(flow[q].velocity * normal)
                                    + std::abs(closure.velocity_scale(point)
                                               * normal)));
              length += fe_face_values.JxW(q);
            }
            sum += alpha * length;
          }
          rate = std::max(
            rate,
            sum / (lightest * cell_volumes[cell->active_cell_index()]));
        }
      rate = Utilities::MPI::max(rate, communicator);
      if (rate == 0.)
        return std::numeric_limits<double>::infinity();
      return parameters.courant_number * 2. * lobatto_end_weight(fe.degree)
             / rate;
    }



    template <int dim>
    void
    TransportSolver<dim>::explicit_step(const double time,
                                        const double time_step)
    {
      using namespace dealii;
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
      if (diffusion_active
          && parameters.time_integration
               == TransportParameters::TimeIntegration::split)
        return parameters.splitting_interval;
      return stable_time_step();
    }



    template <int dim>
    void
    TransportSolver<dim>::advance(const double time, const double time_step)
    {
      // A D that follows phi (through d_mix, sigma_k or the local viscosity)
      // is frozen over the step.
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
    TransportSolver<2>::assemble_hyperbolic_residual(const LA::MPI::Vector &,
                                                     const double,
                                                     LA::MPI::Vector &);
    template void
    TransportSolver<2>::apply_inverse_mass(LA::MPI::Vector &) const;
    template void
    TransportSolver<2>::apply_cell_blocks(
      const std::vector<dealii::FullMatrix<double>> &,
      LA::MPI::Vector &) const;
    template void
    TransportSolver<2>::apply_limiter(LA::MPI::Vector &);
    template double
    TransportSolver<2>::stable_time_step() const;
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
