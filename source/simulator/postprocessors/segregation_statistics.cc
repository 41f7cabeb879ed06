#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_tools.h>

#include <grainflow/io/atomic_file.h>
#include <grainflow/simulator/postprocessor.h>

#include <cmath>
#include <iomanip>
#include <limits>

namespace grainflow
{
  namespace simulator
  {
    namespace
    {
      /**
       * The segregation time series every Output/Sampling interval: S in
       * the scene's window (seed 003 (4.1)), alpha from the centres of mass
       * (seed 002 (11)), the mass of phi, phi in the window's bins and the
       * species' radial moments about a rotating scene's axis; at the end
       * the fits S_f - S_o exp(-t/tau_c) (seed 003 (4.2)) and
       * alpha_f (1 - exp(-t/tau_s)) (seed 002 (12)). Files
       * segregation.csv, segregation_profiles.csv, segregation_fit.csv.
       */
      template <int dim>
      class SegregationStatistics : public Postprocessor<dim>
      {
      public:
        std::string
        not_applicable(const RunState<dim> &state) const override
        {
          return state.transport ? "" : "no segregation transport";
        }

        void
        start(RunState<dim> &state) override
        {
          const auto &transport = *state.transport;
          height_range          = coordinate_range(state.triangulation, 1);
          initial_centres       = transport.centres_of_mass(1);
          // <phi> of S (seed 003 (4.1)): the mass of phi over the volume,
          // which the transport conserves
          global_concentration
            = transport.total_mass()
              / dealii::GridTools::volume(state.triangulation,
                                          *state.transport_mapping);
          sample(state);
          next_sample = state.output.sampling_interval;
        }

        void
        concentration_updated(RunState<dim> &state) override
        {
          if (state.time >= next_sample * (1. - 1e-12)
              || state.time >= state.time_stepping.end_time * (1. - 1e-12))
          {
            sample(state);
            next_sample = state.time + state.output.sampling_interval;
          }
        }

        void
        finish(RunState<dim> &state) override
        {
          auto &summary = state.summary;
          if (summary.segregation.back().time != state.time)
            sample(state);
          summary.final_centres = state.transport->centres_of_mass(1);
          fit(state);
          write(state);
          log(state);
        }

      private:
        /// S(t)'s window now: the scene's, moved with a free surface's
        /// fitted line
        SlabWindow<dim>
        window(const RunState<dim> &state) const
        {
          std::optional<SlabWindow<dim>> window;
          if (state.free_surface)
          {
            const flow::SurfaceLine line = state.free_surface->surface_line();
            window = state.scene.segregation_window(line.centre, line.angle);
          }
          else
            window = state.scene.segregation_window();
          if (window)
            return *window;
          // by default slabs across y over the whole mesh
          SlabWindow<dim> slabs;
          slabs.across[1] = 1.;
          slabs.lower     = height_range.first;
          slabs.upper     = height_range.second;
          return slabs;
        }

        void
        sample(RunState<dim> &state) const
        {
          const auto &transport = *state.transport;
          const auto  centres   = transport.centres_of_mass(1);
          // S over the bins that hold any of the mixture, the DEM's rule
          // (transport::binned_segregation_index)
          const auto [tracked, volume]
            = transport.bin_integrals(window(state),
                                      state.transport_parameters.n_bins);
          std::vector<double> bins(volume.size(), 0.);
          for (unsigned int b = 0; b < bins.size(); ++b)
            if (volume[b] > 0.)
              bins[b] = tracked[b] / volume[b];
          const auto centre = state.scene.rotation_centre();
          const auto radial = centre
                                ? transport.species_means(
                                  [&](const dealii::Point<dim> &x)
                                  {
                                    return x.distance_square(*centre);
                                  })
                                : std::pair<double, double>(
                                  std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::quiet_NaN());
          state.summary.segregation.push_back(
            {state.time,
             transport::binned_segregation_index(tracked,
                                                 volume,
                                                 global_concentration),
             transport::degree_of_segregation(centres.first,
                                              centres.second,
                                              initial_centres.first,
                                              initial_centres.second,
                                              height_range.second
                                                - height_range.first),
             transport.total_mass(),
             bins,
             radial});
          const auto &now = state.summary.segregation.back();
          state.statistics.add_value(now.time, "S", now.segregation_index);
          state.statistics.add_value(now.time,
                                     "alpha",
                                     now.degree_of_segregation);
          state.statistics.add_value(now.time, "mass of phi", now.mass);
        }

        void
        fit(RunState<dim> &state)
        {
          auto               &summary = state.summary;
          std::vector<double> t, S, alpha;
          alpha_defined = true;
          for (const auto &s : summary.segregation)
          {
            t.push_back(s.time);
            S.push_back(s.segregation_index);
            alpha.push_back(s.degree_of_segregation);
            alpha_defined
              = alpha_defined && std::isfinite(s.degree_of_segregation);
          }
          const double tau_min = std::max(t.size() > 1 ? t[1] : 1., 1e-12);
          const double tau_max = 100. * state.time_stepping.end_time;
          std::vector<std::pair<double, double>> series;
          for (unsigned int k = 0; k < t.size(); ++k)
            series.emplace_back(t[k], S[k]);
          summary.segregation_index_fit
            = transport::fit_delayed_exponential(series,
                                                 transport::early_mean_start,
                                                 transport::early_mean_end,
                                                 tau_min,
                                                 tau_max);
          if (alpha_defined)
            summary.degree_of_segregation_fit
              = transport::fit_saturating_exponential(t,
                                                      alpha,
                                                      true,
                                                      tau_min,
                                                      tau_max);
        }

        void
        write(const RunState<dim> &state) const
        {
          // (collective under a free surface: every rank fits the line)
          const SlabWindow<dim> last    = window(state);
          const auto           &summary = state.summary;
          const bool radial = state.scene.rotation_centre().has_value();
          if (dealii::Utilities::MPI::this_mpi_process(state.communicator) != 0)
            return;
          const std::string directory = state.output.directory;
          io::write_atomically(
            directory + "/segregation.csv",
            [&](std::ostream &out)
            {
              out << "# time [s], S (seed 003 (4.1)), alpha (seed 002 (11); "
                     "nan for a uniform start), total mass of phi";
              if (radial)
                out << ", mean r^2 of species 0 [m^2], mean r^2 of species 1 "
                       "[m^2] (r from the rotation axis)";
              out << '\n' << std::setprecision(10);
              for (const auto &s : summary.segregation)
              {
                out << s.time << ',' << s.segregation_index << ','
                    << s.degree_of_segregation << ',' << s.mass;
                if (radial)
                  out << ',' << s.radial_moments.first << ','
                      << s.radial_moments.second;
                out << '\n';
              }
            });
          // phi(y, t) in the slabs, at most about 200 times
          io::write_atomically(
            directory + "/segregation_profiles.csv",
            [&](std::ostream &out)
            {
              out << "# time [s], then mean phi of species 0 in "
                  << state.transport_parameters.n_bins << " slabs of s = (x - ("
                  << last.origin << ")) . (" << last.across << ") from "
                  << last.lower << " to " << last.upper << " m";
              if (std::isfinite(last.half_width))
                out << ", within " << last.half_width << " m along ("
                    << last.along << ")";
              if (state.free_surface)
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
            directory + "/segregation_fit.csv",
            [&](std::ostream &out)
            {
              const auto &f = summary.segregation_index_fit;
              const auto &a = summary.degree_of_segregation_fit;
              out << "# fit, final value, amplitude, time scale [s], rms "
                     "residual, delay [s], value before the delay (S: seed "
                     "003 (4.2) with S_f - S_o the mean of S over 0.5-1 s)\n"
                  << "S_f - S_o exp(-(t - t_d)/tau_c)," << f.final_value << ','
                  << f.amplitude << ',' << f.time_scale << ',' << f.residual
                  << ',' << f.delay << ',' << f.early_value << '\n';
              if (alpha_defined)
                out << "alpha_f (1 - exp(-t/tau_s))," << a.final_value << ','
                    << a.amplitude << ',' << a.time_scale << ',' << a.residual
                    << ",0,0\n";
            });
        }

        void
        log(const RunState<dim> &state) const
        {
          const auto  &summary   = state.summary;
          const auto  &stats     = state.transport->statistics();
          const bool   dilatancy = state.mixture.dilatancy;
          const double mass_0    = summary.segregation.front().mass;
          auto        &pcout     = state.pcout;
          pcout << "  segregation fit: S_f = "
                << summary.segregation_index_fit.final_value
                << ", tau_c = " << summary.segregation_index_fit.time_scale
                << " s, t_d = " << summary.segregation_index_fit.delay << " s";
          if (alpha_defined)
            pcout << "; alpha_f = "
                  << summary.degree_of_segregation_fit.final_value
                  << ", tau_s = "
                  << summary.degree_of_segregation_fit.time_scale << " s";
          pcout << (dilatancy ? "\n  mass of f(I) phi: relative change "
                              : "\n  mass of phi: relative change ")
                << std::abs(summary.segregation.back().mass - mass_0) / mass_0
                << '\n'
                << "  transport work: " << stats.time_steps << " steps, "
                << stats.diffusion_solves << " diffusion solves ("
                << stats.diffusion_iterations << " CG iterations, "
                << stats.preconditioner_builds << " AMG builds), "
                << stats.kinetic_stress_updates
                << " kinetic-stress evaluations, " << stats.diffusion_assemblies
                << " diffusion assemblies, "
                << (dilatancy ? std::to_string(stats.solids_fraction_updates)
                                  + " f(I) evaluations, "
                              : std::string())
                << stats.limited_cells << " limited cells";
          if (stats.implicit_steps + stats.implicit_fallbacks > 0)
            pcout << "; implicit advection: " << stats.implicit_steps
                  << " steps (" << stats.implicit_solves << " linear solves, "
                  << stats.implicit_factorisations << " LU factorisations, "
                  << stats.implicit_iterations << " GMRES iterations), "
                  << stats.repaired_averages
                  << " cell averages brought back into [0, 1], "
                  << stats.implicit_halvings << " steps halved, "
                  << stats.implicit_fallbacks
                  << " taken again in SSP-RK3 sub-steps (out of bounds)";
          pcout << std::endl;
        }

        std::pair<double, double> height_range;
        std::pair<double, double> initial_centres;
        double                    global_concentration = 0.;
        double                    next_sample          = 0.;
        bool                      alpha_defined        = true;
      };

      const bool registered
        = register_postprocessor<2, SegregationStatistics<2>>(
          "segregation statistics",
          "S(t) (seed 003 (4.1)), alpha(t) (seed 002 (11)), the mass of phi, "
          "phi in the window's bins, and the fits of S and alpha at the end "
          "(segregation.csv, segregation_profiles.csv, segregation_fit.csv).");
    } // namespace
  }   // namespace simulator
} // namespace grainflow
