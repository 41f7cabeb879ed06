#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_values.h>

#include <grainflow/transport/transport_solver.h>

namespace grainflow
{
  namespace transport
  {
    template <int dim>
    void
    TransportSolver<dim>::prepare_for_mesh_motion()
    {
      JxW_before_motion.assign(triangulation.n_active_cells(), {});
      for (const unsigned int k : owned_cells)
        JxW_before_motion[k] = operator_geometry[k].JxW;
    }



    template <int dim>
    void
    TransportSolver<dim>::mesh_moved(const dealii::Mapping<dim> &end_mapping,
                                     const double                start,
                                     const double                end)
    {
      using namespace dealii;
      AssertThrow(end > start
                    && JxW_before_motion.size()
                         == triangulation.n_active_cells(),
                  ExcMessage("mesh_moved() without prepare_for_mesh_motion()"));
      geometric_solver.reset();
      // R is taken on the middle of the motion (the mapping now): the
      // midpoint rule integrates the area a cell sweeps exactly for
      // straight vertex paths, so dt R(1) = M(end) 1 - M(start) 1 and a
      // uniform phi stays uniform (the ALE form of T1, geometric
      // conservation). Masses, inverses and the limiter's averages on the
      // middle serve only what is not stepped (projections of sigma_k).
      compute_cell_geometry();
      MeshMotion m;
      m.start     = start;
      m.end       = end;
      m.JxW_start = std::move(JxW_before_motion);
      m.JxW_end.assign(triangulation.n_active_cells(), {});
      FEValues<dim> fe_values(end_mapping,
                              fe,
                              cell_quadrature,
                              update_JxW_values);
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          m.JxW_end[cell->active_cell_index()] = fe_values.get_JxW_values();
        }
      motion = std::move(m);
      JxW_before_motion.clear();
      have_flow = false;
    }



    template <int dim>
    void
    TransportSolver<dim>::mesh_motion_finished()
    {
      geometric_solver.reset();
      compute_cell_geometry();
      motion.reset();
      have_flow = false;
    }



    template <int dim>
    void
    TransportSolver<dim>::masses_at(const double time, CellMasses &masses) const
    {
      using namespace dealii;
      Assert(motion, ExcInternalError());
      const double s
        = std::clamp((time - motion->start) / (motion->end - motion->start),
                     0.,
                     1.);
      const unsigned int n   = fe.n_dofs_per_cell();
      const unsigned int n_q = cell_quadrature.size();
      masses.mass.resize(triangulation.n_active_cells());
      masses.inverse.resize(triangulation.n_active_cells());
      masses.shape_integrals.resize(triangulation.n_active_cells());
      masses.volumes.assign(triangulation.n_active_cells(), 0.);
      for (const unsigned int k : owned_cells)
      {
        FullMatrix<double> &M = masses.mass[k];
        Vector<double>     &m = masses.shape_integrals[k];
        M.reinit(n, n);
        m.reinit(n);
        const std::vector<double> &J0 = motion->JxW_start[k];
        const std::vector<double> &J1 = motion->JxW_end[k];
        for (unsigned int q = 0; q < n_q; ++q)
        {
          const double  JxW = (1. - s) * J0[q] + s * J1[q];
          const double *N   = &volume_shape[q * n];
          masses.volumes[k] += JxW;
          for (unsigned int i = 0; i < n; ++i)
          {
            m(i) += N[i] * JxW;
            for (unsigned int j = 0; j < n; ++j)
              M(i, j) += N[i] * N[j] * JxW;
          }
        }
        masses.inverse[k].reinit(n, n);
        masses.inverse[k].invert(M);
      }
    }



    template <int dim>
    void
    TransportSolver<dim>::apply_blocks(
      const std::vector<dealii::FullMatrix<double>> &blocks,
      const LA::MPI::Vector                         &input,
      LA::MPI::Vector                               &result) const
    {
      using namespace dealii;
      const unsigned int n = fe.n_dofs_per_cell();
      Vector<double>     local(n), product(n);
      Assert(!input.has_ghost_elements() && !result.has_ghost_elements(),
             ExcInternalError());
      for (const unsigned int k : owned_cells)
      {
        const auto &positions = operator_geometry[k].owned_positions;
        for (unsigned int i = 0; i < n; ++i)
          local(i) = input.begin()[positions[i]];
        blocks[k].vmult(product, local);
        for (unsigned int i = 0; i < n; ++i)
          result.begin()[positions[i]] = product(i);
      }
      result.compress(VectorOperation::insert);
    }



    template <int dim>
    void
    TransportSolver<dim>::explicit_step_on_moving_mesh(const double time,
                                                       const double time_step)
    {
      using namespace dealii;
      TimerOutput::Scope scope(timer, "transport: explicit step");
      // SSP-RK3 (Shu & Osher 1988) in the moments M(t) phi: the stages end
      // at t + dt, t + dt/2 and t + dt, each a convex combination of
      // forward-Euler steps M(t_b) phi_b = M(t_a) phi_a + dt R(phi_a), so the
      // moments' sum (the mass) changes only through R, whose face fluxes
      // cancel.
      CellMasses &at_start = stage_masses[0], &at_end = stage_masses[1],
                 &at_half = stage_masses[2];
      masses_at(time, at_start);
      masses_at(time + time_step, at_end);
      masses_at(time + 0.5 * time_step, at_half);
      LA::MPI::Vector &start_moments = work[0], &moments = work[1],
                      &rate = work[2], &stage = work[3];
      apply_blocks(at_start.mass, phi, start_moments);
      // M(t_a) phi_a + dt R(phi_a) from the stage phi_a with masses `from`
      const auto forward_euler = [&](const CellMasses &from, const double t)
      {
        ghosted_phi = stage;
        assemble_hyperbolic_residual(ghosted_phi, t, rate);
        apply_blocks(from.mass, stage, moments);
        moments.add(time_step, rate);
      };
      const auto finish_stage = [&](const CellMasses &to, LA::MPI::Vector &v)
      {
        apply_blocks(to.inverse, moments, v);
        apply_limiter(v, to.shape_integrals, to.volumes);
      };
      stage = phi;
      forward_euler(at_start, time);
      finish_stage(at_end, stage);
      forward_euler(at_end, time + time_step);
      moments.sadd(0.25, 0.75, start_moments);
      finish_stage(at_half, stage);
      forward_euler(at_half, time + 0.5 * time_step);
      moments.sadd(2. / 3., 1. / 3., start_moments);
      finish_stage(at_end, phi);
      update_ghosts();
    }



    template void
    TransportSolver<2>::prepare_for_mesh_motion();
    template void
    TransportSolver<2>::mesh_moved(const dealii::Mapping<2> &,
                                   const double,
                                   const double);
    template void
    TransportSolver<2>::mesh_motion_finished();
    template void
    TransportSolver<2>::masses_at(const double, CellMasses &) const;
    template void
    TransportSolver<2>::apply_blocks(
      const std::vector<dealii::FullMatrix<double>> &,
      const LA::MPI::Vector &,
      LA::MPI::Vector &) const;
    template void
    TransportSolver<2>::explicit_step_on_moving_mesh(const double,
                                                     const double);
  } // namespace transport
} // namespace grainflow
