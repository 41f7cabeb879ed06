#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/grid_tools.h>

#include <grainflow/geometry/rotating_drum.h>
#include <grainflow/io/atomic_file.h>
#include <grainflow/simulator/simulator.h>
#include <grainflow/transport/flow_field.h>

#include <iomanip>
#include <limits>

namespace grainflow
{
  namespace simulator
  {
    namespace
    {
      /// [min, max] of the coordinate `axis` over the mesh
      template <int dim>
      std::pair<double, double>
      extent(const dealii::parallel::distributed::Triangulation<dim> &tria,
             const unsigned int                                       axis)
      {
        double lower = std::numeric_limits<double>::max(), upper = -lower;
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const unsigned int v : cell->vertex_indices())
            {
              lower = std::min(lower, cell->vertex(v)[axis]);
              upper = std::max(upper, cell->vertex(v)[axis]);
            }
        return {dealii::Utilities::MPI::min(lower, tria.get_communicator()),
                dealii::Utilities::MPI::max(upper, tria.get_communicator())};
      }
    } // namespace



    template <int dim>
    void
    Simulator<dim>::run_segregation(RunSummary          &summary,
                                    io::FlowOutput<dim> &output)
    {
      using namespace dealii;
      const Timer wall_clock(communicator);
      const auto  prescribed = the_scene->prescribed_flow();
      // a prescribed flow is fixed: phi cannot change it
      const bool  follows = rheology_follows_concentration() && !prescribed;
      const bool  steady  = time_stepping.steady || prescribed.has_value();
      const auto &species = mixture.species;

      // What is active and why (DESIGN: the log says at start what runs).
      pcout << "  segregation: " << segregation->closure->summary() << '\n'
            << "  diffusion: " << segregation->diffusion_summary()
            << (segregation->diffusivity_varies()
                  ? "; reassembled at every step (it follows phi)"
                  : std::string())
            << '\n'
            << "  kinetic stress: ";
      if (!segregation->kinetic_stress)
        pcout << "not computed (nothing active reads it"
              << (segregation->unread_kinetic_stress.empty()
                    ? std::string(")")
                    : "; the model '" + segregation->unread_kinetic_stress
                        + "' is set but not built)")
              << '\n';
      else
      {
        pcout << segregation->kinetic_stress->summary();
        if (transport->kinetic_stress_follows_concentration())
          pcout << "; recomputed when max|phi - phi at its last evaluation| > "
                << transport_parameters.closure_refresh_tolerance
                << " (rho_b and d_mix in it follow phi)";
        else
          pcout << "; recomputed only with the flow (it does not depend on "
                   "phi)";
        pcout << '\n';
      }
      pcout << "  transport: discontinuous Q" << transport_parameters.degree
            << ", " << transport->n_dofs() << " DoFs, Courant number "
            << transport_parameters.courant_number << ", limiter "
            << (transport_parameters.limiter ? "on" : "off");
      pcout << (transport_parameters.time_integration
                    == transport::TransportParameters::TimeIntegration::split
                  ? "; where D > 0, Lie splitting: SSP-RK3 sub-steps, then "
                    "backward-Euler diffusion every "
                      + std::to_string(transport_parameters.splitting_interval)
                      + " s (or the flow's step)"
                  : "; where D > 0, IMEX ARS(2,3,2) at every step");
      pcout << '\n' << "  coupling: ";
      if (follows)
        pcout << "two-way (d_mix, rho_mix follow phi); the flow is re-solved "
                 "when max|phi - phi at the last flow solve| > "
              << transport_parameters.reflow_tolerance << '\n';
      else if (prescribed)
        pcout << "none: the flow is prescribed\n";
      else
        pcout << (transport_parameters.two_way_coupling
                    ? "none needed: both species have the same d and rho_p"
                    : "one-way (Transport/Two-way coupling = false)")
              << ", so the flow is solved "
              << (time_stepping.steady ? "once" : "once per flow step") << '\n';
      if (mixture.dilatancy)
        pcout << "  solids fraction: f(I) = " << mixture.maximum_solids_fraction
              << " - "
              << mixture.maximum_solids_fraction
                   - mixture.minimum_solids_fraction
              << " I (R6) in the closures and in the conserved f phi, taken "
                 "with each flow solve; the flow keeps f = "
              << mixture.solids_fraction << '\n';
      if (species[0].density == species[1].density)
        pcout << "  equal particle densities: rho_b does not follow phi\n";
      pcout << std::flush;

      // the flow that carries phi: prescribed, solved, or solved on a mesh
      // that moves with a free surface (relative to the mesh)
      std::unique_ptr<transport::FlowField<dim>> solved_field, flow_field;
      if (prescribed)
        flow_field = std::make_unique<transport::StreamFunctionFlowField<dim>>(
          triangulation,
          transport_mapping,
          *prescribed->stream_function,
          prescribed->pressure);
      else
        flow_field = std::make_unique<transport::SolvedFlowField<dim>>(*flow);
      if (free_surface)
      {
        solved_field = std::move(flow_field);
        flow_field   = std::make_unique<transport::MeshRelativeFlowField<dim>>(
          *solved_field,
          free_surface->dof_handler(),
          free_surface->mesh_velocity(),
          flow->mapping(),
          transport_mapping);
      }
      const auto write_fields = [&](const double time, const unsigned int index)
      {
        if (flow)
          output.write_fields(*flow, time, index, transport.get());
        else
          output.write_fields(*flow_field, *transport, time, index);
      };

      // a steady flow, or one transient step (its size from the time
      // control)
      LA::MPI::Vector phi_at_flow_solve;
      const auto      solve_flow = [&]()
      {
        if (time_stepping.steady)
        {
          summary.solves.push_back(flow->solve_steady());
          ++summary.n_flow_solves;
        }
        else
          advance_flow(summary);
        transport->set_flow(*flow_field);
        phi_at_flow_solve = transport->solution();
      };

      const auto [y_min, y_max] = extent(triangulation, 1);
      const auto [x_min, x_max] = extent(triangulation, 0);
      std::vector<Point<dim>> profile_points;
      for (unsigned int k = 0; k <= 20; ++k)
        profile_points.emplace_back(0.5 * (x_min + x_max),
                                    y_min + (y_max - y_min) * k / 20.);
      const auto velocity_profile = [&]()
      {
        // (a drum's free surface is its own profile: surface_profile.csv)
        std::vector<double> u;
        if (flow && !free_surface)
          for (const auto &v : flow->point_values(profile_points))
            u.push_back(v.velocity[0]);
        return u;
      };

      // S(t) in the scene's window (seed 003 (4.1)), by default slabs
      // across y over the whole mesh; the radial moments about the axis of
      // a rotating scene
      SlabWindow<dim> default_window;
      default_window.across[1] = 1.;
      default_window.lower     = y_min;
      default_window.upper     = y_max;
      const SlabWindow<dim> scene_window
        = the_scene->segregation_window().value_or(default_window);
      // under a moving free surface, the window of its fitted line now
      const auto window = [&]()
      {
        if (!free_surface)
          return scene_window;
        const flow::SurfaceLine line = free_surface->surface_line();
        geometry::DrumGeometry  drum;
        drum.radius = free_surface_geometry->radius;
        drum.angle  = line.angle;
        drum.surface_offset
          = (line.centre - free_surface_geometry->centre) * drum.normal();
        drum.rotation_rate    = 0.;
        SlabWindow<dim> moved = geometry::central_layer_window(drum);
        moved.origin += free_surface_geometry->centre;
        return moved;
      };
      const auto centre          = the_scene->rotation_centre();
      const auto initial_centres = transport->centres_of_mass(1);
      // <phi> of S (seed 003 (4.1)): the mass of phi over the volume, which
      // the transport conserves
      const double global_concentration
        = transport->total_mass()
          / GridTools::volume(triangulation, transport_mapping);
      const auto sample = [&](const double time)
      {
        const auto centres = transport->centres_of_mass(1);
        const auto bins
          = transport->bin_averages(window(), transport_parameters.n_bins);
        const auto radial = centre ? transport->species_means(
                              [&](const Point<dim> &x)
                              {
                                return x.distance_square(*centre);
                              })
                                   : std::pair<double, double>(
                                     std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::quiet_NaN());
        summary.segregation.push_back(
          {time,
           transport::segregation_index(bins, global_concentration),
           transport::degree_of_segregation(centres.first,
                                            centres.second,
                                            initial_centres.first,
                                            initial_centres.second,
                                            y_max - y_min),
           transport->total_mass(),
           bins,
           radial});
      };

      if (steady && flow)
        solve_flow();
      else
        transport->set_flow(*flow_field);
      summary.initial_velocity_profile = velocity_profile();
      write_fields(0., 0);
      sample(0.);
      if (free_surface)
      {
        pcout << "  t = 0";
        sample_free_surface(summary, 0., wall_clock.wall_time());
        pcout << std::endl;
      }

      double time = 0., flow_time = 0.,
             next_sample = output_parameters.sampling_interval;
      unsigned int step = 0, output_index = 0;
      const auto   sample_when_due = [&]()
      {
        if (time >= next_sample * (1. - 1e-12)
            || time >= time_stepping.end_time * (1. - 1e-12))
        {
          sample(time);
          next_sample = time + output_parameters.sampling_interval;
        }
      };
      while (time < time_stepping.end_time * (1. - 1e-12))
      {
        // Quasi-steady flow: the transport steps on its own (CFL) step and
        // the flow follows when phi has changed enough. Transient flow: one
        // BDF2 step, then transport sub-steps over it.
        double advance_to = time_stepping.end_time;
        if (!steady)
        {
          solve_flow();
          flow_time  = time_control->time();
          advance_to = flow_time;
          pcout << "  flow step " << summary.n_flow_solves
                << ", t = " << flow_time << " s: ";
          report_flow_step(summary, flow_time, wall_clock.wall_time());
          if (free_surface
              && summary.n_flow_solves % output_parameters.interval == 0)
            write_free_surface_output(summary, false);
        }
        do
        {
          const double dt
            = std::min(transport->step_limit(), advance_to - time);
          transport->advance(time, dt);
          time += dt;
          ++step;
          // on a moving mesh the samples wait for the step's end mesh, on
          // which phi's coefficients are (mesh_moved())
          if (!free_surface)
            sample_when_due();
          if (step % output_parameters.interval == 0)
          {
            write_fields(time, ++output_index);
            pcout << "  step " << step << ", t = " << time << " s, dt = " << dt
                  << " s, S = " << summary.segregation.back().segregation_index
                  << ", flow solves " << summary.n_flow_solves << std::endl;
          }
          if (follows && steady)
          {
            LA::MPI::Vector change(transport->solution());
            change -= phi_at_flow_solve;
            if (change.linfty_norm() > transport_parameters.reflow_tolerance)
              solve_flow();
          }
        } while (time < advance_to * (1. - 1e-12));
        if (free_surface)
        {
          finish_ale_transport();
          sample_when_due();
        }
      }
      // the fields at the end need the flow's cache on the final mesh
      if (free_surface)
        transport->set_flow(*flow_field);
      summary.n_transport_steps      = step;
      summary.final_velocity_profile = velocity_profile();
      summary.final_centres          = transport->centres_of_mass(1);
      write_fields(time, ++output_index);
      // the line profiles of the final flow (none in the kinematic mode)
      if (flow)
        output.write_profiles(*flow, *the_scene, output_index);
      if (free_surface)
        finish_free_surface(summary);

      // fits at the end: S* (seed 003 (4.2)) and alpha (seed 002 (12))
      std::vector<double> t, S, alpha;
      bool                alpha_defined = true;
      for (const auto &s : summary.segregation)
      {
        t.push_back(s.time);
        S.push_back(s.segregation_index);
        alpha.push_back(s.degree_of_segregation);
        alpha_defined = alpha_defined && std::isfinite(s.degree_of_segregation);
      }
      const double tau_min = std::max(t.size() > 1 ? t[1] : 1., 1e-12);
      const double tau_max = 100. * time_stepping.end_time;
      summary.segregation_index_fit
        = transport::fit_saturating_exponential(t, S, false, tau_min, tau_max);
      if (alpha_defined)
        summary.degree_of_segregation_fit
          = transport::fit_saturating_exponential(t,
                                                  alpha,
                                                  true,
                                                  tau_min,
                                                  tau_max);

      // (collective under a free surface: every rank fits the line)
      const SlabWindow<dim> last = window();
      if (Utilities::MPI::this_mpi_process(communicator) == 0)
      {
        io::write_atomically(
          output_parameters.directory + "/segregation.csv",
          [&](std::ostream &out)
          {
            out << "# time [s], S (seed 003 (4.1)), alpha (seed 002 (11); nan "
                   "for a uniform start), total mass of phi";
            if (centre)
              out << ", mean r^2 of species 0 [m^2], mean r^2 of species 1 "
                     "[m^2] (r from the rotation axis)";
            out << '\n' << std::setprecision(10);
            for (const auto &s : summary.segregation)
            {
              out << s.time << ',' << s.segregation_index << ','
                  << s.degree_of_segregation << ',' << s.mass;
              if (centre)
                out << ',' << s.radial_moments.first << ','
                    << s.radial_moments.second;
              out << '\n';
            }
          });
        // phi(y, t) in the slabs, at most about 200 times
        io::write_atomically(
          output_parameters.directory + "/segregation_profiles.csv",
          [&](std::ostream &out)
          {
            out << "# time [s], then mean phi of species 0 in "
                << transport_parameters.n_bins << " slabs of s = (x - ("
                << last.origin << ")) . (" << last.across << ") from "
                << last.lower << " to " << last.upper << " m";
            if (std::isfinite(last.half_width))
              out << ", within " << last.half_width << " m along ("
                  << last.along << ")";
            if (free_surface)
              out << " (at the end: the window follows the free surface's "
                     "fitted line)";
            out << "\n" << std::setprecision(8);
            const std::size_t n      = summary.segregation.size();
            const std::size_t stride = std::max<std::size_t>(1, n / 200);
            for (std::size_t k = 0; k < n; ++k)
              if (k % stride == 0 || k + 1 == n)
              {
                out << summary.segregation[k].time;
                for (const double b : summary.segregation[k].bins)
                  out << ',' << b;
                out << '\n';
              }
          });
        io::write_atomically(
          output_parameters.directory + "/segregation_fit.csv",
          [&](std::ostream &out)
          {
            const auto &f = summary.segregation_index_fit;
            const auto &a = summary.degree_of_segregation_fit;
            out << "# fit, final value, amplitude, time scale [s], rms "
                   "residual\n"
                << "S_f - S_o exp(-t/tau_c)," << f.final_value << ','
                << f.amplitude << ',' << f.time_scale << ',' << f.residual
                << '\n';
            if (alpha_defined)
              out << "alpha_f (1 - exp(-t/tau_s))," << a.final_value << ','
                  << a.amplitude << ',' << a.time_scale << ',' << a.residual
                  << '\n';
          });
      }

      const auto  &stats  = transport->statistics();
      const double mass_0 = summary.segregation.front().mass;
      pcout << "  segregation fit: S_f = "
            << summary.segregation_index_fit.final_value
            << ", tau_c = " << summary.segregation_index_fit.time_scale << " s";
      if (alpha_defined)
        pcout << "; alpha_f = " << summary.degree_of_segregation_fit.final_value
              << ", tau_s = " << summary.degree_of_segregation_fit.time_scale
              << " s";
      pcout << (mixture.dilatancy ? "\n  mass of f(I) phi: relative change "
                                  : "\n  mass of phi: relative change ")
            << std::abs(summary.segregation.back().mass - mass_0) / mass_0
            << '\n'
            << "  transport work: " << stats.time_steps << " steps, "
            << stats.diffusion_solves << " diffusion solves ("
            << stats.diffusion_iterations << " CG iterations, "
            << stats.preconditioner_builds << " AMG builds), "
            << stats.kinetic_stress_updates << " kinetic-stress evaluations, "
            << stats.diffusion_assemblies << " diffusion assemblies, "
            << (mixture.dilatancy
                  ? std::to_string(stats.solids_fraction_updates)
                      + " f(I) evaluations, "
                  : std::string())
            << stats.limited_cells << " limited cells" << std::endl;
    }



    template void
    Simulator<2>::run_segregation(RunSummary &, io::FlowOutput<2> &);
  } // namespace simulator
} // namespace grainflow
