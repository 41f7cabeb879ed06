#include <grainflow/core/input_error.h>
#include <grainflow/dem/coarse_graining.h>
#include <grainflow/dem/dem_run.h>
#include <grainflow/dem/dump_reader.h>
#include <grainflow/dem/hdf5_output.h>
#include <grainflow/dem/scenes.h>
#include <grainflow/io/atomic_file.h>


#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace grainflow
{
  namespace dem
  {
    namespace
    {
      /// the loop's wall time by phase, each with its share
      void
      print_phase_times(const DemRunSummary &summary)
      {
        const PhaseTimes &t     = summary.phases;
        const double      total = summary.loop_seconds;
        const double      rest
          = total - t.open_step - t.list_build - t.pair_forces - t.close_step;
        const auto share = [total](const double seconds)
        {
          std::ostringstream text;
          text << std::setprecision(3) << seconds << " s ("
               << std::setprecision(2)
               << (total > 0. ? 100. * seconds / total : 0.) << " %)";
          return text.str();
        };
        std::ostringstream line;
        line << "  where the loop's " << std::setprecision(4) << total
             << " s went: kick, drift and neighbour-list check "
             << share(t.open_step) << ", " << t.list_builds
             << " neighbour-list builds " << share(t.list_build)
             << ", contact forces " << share(t.pair_forces)
             << ", sums, wall contacts and kick " << share(t.close_step)
             << ", sampling and coarse graining " << share(rest);
        std::cout << line.str() << std::endl;
      }
      /// the grains' state as CSV: one row per grain
      void
      write_grains(const std::string &path,
                   const Particles   &grains,
                   const std::string &scene)
      {
        io::write_atomically(
          path,
          [&](std::ostream &out)
          {
            out << "# x [m], y [m], z [m], radius [m], density [kg/m^3], "
                   "species, frozen; "
                << scene << "\n"
                << std::setprecision(12);
            for (unsigned int i = 0; i < grains.size(); ++i)
              out << grains.position[i].x << ',' << grains.position[i].y << ','
                  << grains.position[i].z << ',' << grains.radius[i] << ','
                  << grains.mass[i]
                       / (4. / 3. * pi * grains.radius[i] * grains.radius[i]
                          * grains.radius[i])
                  << ',' << grains.species[i] << ','
                  << static_cast<int>(grains.frozen[i]) << '\n';
          });
      }
    } // namespace



    void
    check_dem_state(const DemSystem   &system,
                    const double       time,
                    const unsigned int step,
                    const std::string &directory,
                    const std::string &scene,
                    double            &largest)
    {
      const Particles &g    = system.particles();
      const auto       fail = [&](const std::string &what)
      {
        write_grains(directory + "/dem_failed.csv", g, scene);
        std::ostringstream message;
        message << "DEM: " << what << " at t = " << time << " s (step " << step
                << "); the grains' state is in " << directory
                << "/dem_failed.csv";
        throw NumericalFailure(message.str());
      };
      const auto finite = [](const Vector3 &v)
      {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
      };
      for (unsigned int i = 0; i < g.size(); ++i)
        if (!g.frozen[i] && !(finite(g.position[i]) && finite(g.velocity[i])))
          fail("grain " + std::to_string(g.id[i])
               + "'s position or velocity is not finite");
      for (const Contact &c : system.contacts())
      {
        if (c.j < 0)
          continue;
        const double r_i = g.radius[c.i], r_j = g.radius[c.j];
        const double overlap
          = (r_i + r_j - norm(c.branch)) / std::min(r_i, r_j);
        largest = std::max(largest, overlap);
        if (!(overlap <= overlap_bound))
        {
          std::ostringstream what;
          what.precision(3);
          what << "grains " << g.id[c.i] << " and " << g.id[c.j]
               << " overlap by " << overlap << " of the smaller radius (bound "
               << overlap_bound
               << "): the time step is too large for the contacts' "
                  "stiffness, or the grains were driven through each "
                  "other";
          fail(what.str());
        }
      }
    }



    DemRunSummary
    run_dem(const DemParameters &p, const bool verbose)
    {
      // checked here rather than with the parameters: calibrate reads the
      // parameters of runs made elsewhere, whose directories need not be
      // writable here
      io::require_writable_directory(p.directory, "DEM/Output/Directory");
      if (p.grains_dump.empty())
        require_scene_fits_memory(p);
      DemSystem        system = build_scene(p);
      const Particles &grains = system.particles();
      DemRunSummary    summary;
      summary.n_grains      = grains.size();
      summary.rayleigh_time = system.rayleigh_time();
      summary.time_step     = p.time_step_fraction * summary.rayleigh_time;
      // the Hertz contact time of the smallest grains at the speed of a
      // fall through one diameter, sqrt(g d)
      const double d_min
        = 2. * *std::min_element(grains.radius.begin(), grains.radius.end());
      const Material &m    = p.species.front().material;
      PairConstants   pair = PairConstants::particle_pair(m,
                                                        0.5 * d_min,
                                                        pi / 6. * d_min * d_min
                                                          * d_min * m.density,
                                                        m,
                                                        0.5 * d_min,
                                                        pi / 6. * d_min * d_min
                                                          * d_min * m.density,
                                                        p.contact.restitution,
                                                        p.contact.friction);
      summary.hertz_time
        = pair.hertz_contact_time(std::sqrt(p.gravity * d_min));
      const bool         drum = p.scene == DemScene::rotating_drum;
      std::ostringstream scene;
      if (drum)
        scene << "rotating drum R = " << p.drum.radius << " m, "
              << p.drum.thickness << " m thick, "
              << p.drum.angular_velocity * 60. / (2. * pi) << " rpm";
      else if (p.scene == DemScene::vertical_chute)
        scene << "vertical chute " << p.length << " x " << p.width
              << " m, walls " << p.gap
              << " m apart, <f> = " << p.mean_solids_fraction;
      else
        scene << "inclined chute " << p.length << " x " << p.width << " m at "
              << p.angle * 180. / pi << " deg";
      if (verbose)
        std::cout << "grainflow dem: " << scene.str() << ", "
                  << summary.n_grains << " grains (frozen ones included)\n"
                  << "  time step " << summary.time_step
                  << " s = " << p.time_step_fraction << " t_Rayleigh ("
                  << summary.rayleigh_time
                  << " s) = " << summary.time_step / summary.hertz_time
                  << " of the Hertz contact time at sqrt(g d) ("
                  << summary.hertz_time << " s)" << std::endl;

      // slabs from the base to the top of the settled bed (the depth at
      // f = 0.6, with a margin for dilation), or wall to wall
      const bool   vertical = p.scene == DemScene::vertical_chute;
      const double bed      = vertical ? p.gap : p.depth;
      const Slabs  slabs{2,
                        0.,
                        vertical ? p.gap : 1.3 * p.depth,
                        p.slabs,
                        p.length * p.width};
      std::optional<DrumObserver> drum_observer;
      if (drum)
        drum_observer.emplace(p);
      const unsigned int n_species = p.species.size();
      // each sample is coarse-grained once and added to the window and,
      // from the averaging start, to the steady average
      SlabAverage sample(slabs, n_species, p.contact_split), steady = sample,
                                                             window = sample;
      // the slabs of the dense bed, for S(t)
      const double           dense_bed = 0.45;
      MeanSquareDisplacement msd(2,
                                 0.25 * bed,
                                 0.75 * bed,
                                 p.msd_span,
                                 sample_interval,
                                 n_species);

      // another code's states to sample instead of stepping (DumpReader)
      std::optional<DumpReader> dumps;
      DumpFrame                 frame;
      if (!p.grains_dump.empty())
      {
        std::vector<double> densities;
        for (const auto &s : p.species)
          densities.push_back(s.material.density);
        // the frozen grains' (their mass counts in no average)
        densities.push_back(p.species.front().material.density);
        dumps.emplace(p.grains_dump,
                      p.contacts_dump,
                      n_species,
                      densities,
                      "DEM/Dumps/Grains");
        require_input(dumps->next(frame),
                      "DEM/Dumps/Grains",
                      p.grains_dump + " holds no frame");
        system.load_sampled_state(frame.grains, frame.contacts);
        summary.n_grains = grains.size();
        if (verbose)
          std::cout << "  sampling the dumps " << p.grains_dump << " and "
                    << p.contacts_dump << " (" << grains.size()
                    << " grains), not stepping the scene" << std::endl;
      }

      io::create_directories(p.directory);
      io::write_atomically(p.directory + "/dem_parameters.prm",
                           [&](std::ostream &out)
                           {
                             out << p.echo;
                           });
      // the initial configuration, for restarts and for other codes
      write_grains(p.directory + "/dem_initial.csv", grains, scene.str());

      const auto         loop_start = std::chrono::steady_clock::now();
      const unsigned int sample_every
        = std::max(1u,
                   static_cast<unsigned int>(sample_interval
                                             / summary.time_step));
      double time = 0., window_start = 0.;
      summary.n_steps = 0;
      // the samples read the contacts of the step before them
      const auto sampled_next = [&]()
      {
        return (summary.n_steps + 1) % sample_every == 0;
      };
      // the steps from the averaging start on (the flow landed and
      // developing, in a chute that starts from its insertion), timed apart
      std::optional<std::chrono::steady_clock::time_point> averaging_start;
      unsigned int                                         steps_before = 0;
      // the next state to sample: a step of the scene, or the next frame
      // of another code's dumps (each frame a sample); false at the end
      bool       first_frame = true;
      const auto advance     = [&]()
      {
        if (dumps)
        {
          if (!first_frame)
          {
            if (!dumps->next(frame))
              return false;
            system.load_sampled_state(frame.grains, std::move(frame.contacts));
          }
          first_frame = false;
          time        = frame.timestep * p.dump_time_step;
          ++summary.n_steps;
          return true;
        }
        if (!(time < p.end_time * (1. - 1e-12)))
          return false;
        system.set_contact_recording(sampled_next());
        system.step(summary.time_step);
        time += summary.time_step;
        ++summary.n_steps;
        return true;
      };
      while (true)
      {
        if (!averaging_start && time >= p.averaging_start * (1. - 1e-12))
        {
          averaging_start = std::chrono::steady_clock::now();
          steps_before    = summary.n_steps;
        }
        if (!advance())
          break;
        if (!dumps && summary.n_steps % sample_every != 0)
          continue;
        if (!dumps)
          check_dem_state(system,
                          time,
                          summary.n_steps,
                          p.directory,
                          scene.str(),
                          summary.largest_overlap);
        if (drum)
        {
          drum_observer->add_sample(system, time);
          continue;
        }
        std::vector<double> row{time};
        for (unsigned int s = 0; s < n_species; ++s)
        {
          double z = 0., n = 0.;
          for (unsigned int i = 0; i < grains.size(); ++i)
            if (!grains.frozen[i] && grains.species[i] == s)
            {
              z += grains.position[i].z;
              n += 1.;
            }
          row.push_back(z / n);
        }
        summary.series.push_back(row);
        const bool averaging = time >= p.averaging_start;
        if (p.window > 0. || averaging)
        {
          sample.clear();
          sample.add_sample(system);
        }
        if (p.window > 0.)
        {
          window.add(sample);
          if (time >= window_start + p.window * (1. - 1e-9))
          {
            summary.windows.emplace_back(0.5 * (window_start + time),
                                         window.profiles());
            window.clear();
            window_start = time;
          }
        }
        if (!averaging)
          continue;
        steady.add(sample);
        msd.add_sample(grains, time);
      }
      // the last window, cut short by the end time by less than a tenth
      // (the samples fall every 1 ms less a part of a step)
      if (!drum && p.window > 0.
          && window.n_samples() >= 0.9 * p.window / sample_interval)
        summary.windows.emplace_back(0.5 * (window_start + time),
                                     window.profiles());
      summary.loop_seconds = std::chrono::duration<double>(
                               std::chrono::steady_clock::now() - loop_start)
                               .count();
      summary.phases = system.phase_times();
      if (averaging_start)
      {
        summary.averaging_steps = summary.n_steps - steps_before;
        summary.averaging_seconds
          = std::chrono::duration<double>(std::chrono::steady_clock::now()
                                          - *averaging_start)
              .count();
      }
      if (verbose)
      {
        print_phase_times(summary);
        std::cout << "  from the averaging start: " << summary.averaging_steps
                  << " steps, " << summary.averaging_seconds << " s of wall ("
                  << (summary.averaging_seconds > 0.
                        ? summary.n_grains * double(summary.averaging_steps)
                            / summary.averaging_seconds
                        : 0.)
                  << " grain-steps/s)" << std::endl;
        if (!dumps)
          std::cout << "  the largest overlap at the samples: "
                    << summary.largest_overlap
                    << " of the smaller grain's radius" << std::endl;
      }
      // the final configuration: the pattern the run ends in
      write_grains(p.directory + "/dem_final.csv", grains, scene.str());
      if (drum)
      {
        drum_observer->finish();
        drum_observer->write(p.directory);
        summary.drum_series     = drum_observer->series;
        summary.grid            = drum_observer->grid;
        summary.grid_windows    = drum_observer->windows;
        summary.segregation     = drum_observer->segregation;
        summary.segregation_fit = drum_observer->segregation_fit;
        if (verbose)
        {
          const DrumState &last = summary.drum_series.back();
          std::cout << "  " << summary.n_steps << " steps in "
                    << summary.loop_seconds << " s; at t = " << last.time
                    << " s the surface at " << last.angle
                    << " deg; grid, angle and S(t) in " << p.directory
                    << std::endl;
        }
        return summary;
      }
      summary.profiles = steady.profiles();
      summary.msd      = msd.table();

      // S(t) over the dense slabs of each window, about the global
      // concentration of species 0 (seed 003 (4.1)), as the continuum's
      for (const auto &[t, w] : summary.windows)
      {
        std::vector<double> volume, tracked;
        double              all = 0., all_tracked = 0.;
        for (unsigned int k = 0; k < w.height.size(); ++k)
        {
          all += w.solids_fraction[k];
          all_tracked += w.species[0].solids_fraction[k];
          if (w.solids_fraction[k] >= dense_bed)
          {
            volume.push_back(w.solids_fraction[k]);
            tracked.push_back(w.species[0].solids_fraction[k]);
          }
        }
        if (volume.size() > 1)
          summary.segregation.emplace_back(
            t,
            transport::binned_segregation_index(tracked,
                                                volume,
                                                all_tracked / all));
      }
      if (summary.segregation.size() > 2)
        summary.segregation_fit
          = transport::fit_delayed_exponential(summary.segregation,
                                               transport::early_mean_start,
                                               transport::early_mean_end,
                                               p.window,
                                               100. * p.end_time);

      // alpha(t) relative to the centres once the layered bed has landed
      if (p.layered && n_species == 2)
      {
        const auto reference
          = std::find_if(summary.series.begin(),
                         summary.series.end(),
                         [&](const std::vector<double> &row)
                         {
                           return row[0] >= p.alpha_reference;
                         });
        std::vector<double> t, alpha;
        for (auto row = reference; row != summary.series.end(); ++row)
        {
          const double a = transport::degree_of_segregation((*row)[1],
                                                            (*row)[2],
                                                            (*reference)[1],
                                                            (*reference)[2],
                                                            bed);
          summary.alpha.emplace_back((*row)[0], a);
          t.push_back((*row)[0] - (*reference)[0]);
          alpha.push_back(a);
        }
        if (t.size() > 2)
          summary.alpha_fit
            = transport::fit_saturating_exponential(t,
                                                    alpha,
                                                    true,
                                                    sample_interval,
                                                    100. * p.end_time);
      }

      const std::string averaged
        = std::to_string(summary.profiles.n_samples) + " samples (1 ms apart)";
      io::write_atomically(
        p.directory + "/dem_profiles.csv",
        [&](std::ostream &out)
        {
          out << "# slab profiles across the depth, averaged over " << averaged
              << " from t = " << p.averaging_start
              << " s; stresses [Pa] positive in compression, contact + "
                 "kinetic unless _k/_c; species 0.."
              << n_species - 1 << " in the order of DEM/Mixture\n"
              << summary.profiles.csv_header() << '\n';
          summary.profiles.write_csv_rows(out);
        });
      io::write_atomically(
        p.directory + "/dem_windows.csv",
        [&](std::ostream &out)
        {
          out << "# slab profiles of time windows of " << p.window
              << " s, t their mid time; columns as dem_profiles.csv\n"
              << "t," << summary.profiles.csv_header() << '\n';
          for (const auto &[t, profiles] : summary.windows)
          {
            std::ostringstream prefix;
            prefix << std::setprecision(8) << t << ',';
            profiles.write_csv_rows(out, prefix.str());
          }
        });
      if (p.write_hdf5)
      {
        std::vector<std::pair<double, io::NamedColumns>> windows;
        for (const auto &[t, w] : summary.windows)
          windows.emplace_back(t, w.columns());
        std::vector<std::pair<double, double>> msd;
        for (const auto &row : summary.msd)
          msd.emplace_back(row[0], row[1]);
        write_profiles_hdf5(p.directory + "/dem_profiles.h5",
                            summary.profiles.columns(),
                            summary.profiles.n_samples,
                            windows,
                            {{"segregation",
                              io::pair_columns(summary.segregation, "t", "S")},
                             {"msd", io::pair_columns(msd, "lag", "msd")}});
      }
      io::write_atomically(p.directory + "/dem_segregation.csv",
                           [&](std::ostream &out)
                           {
                             transport::write_segregation_csv(
                               out,
                               "the slabs with f >= "
                                 + std::to_string(dense_bed)
                                 + " of each window",
                               summary.segregation,
                               summary.segregation_fit);
                           });
      io::write_atomically(
        p.directory + "/dem_msd.csv",
        [&](std::ostream &out)
        {
          out << "# mean-square displacement across the bed about each "
                 "species' mean drift, grains starting in the middle half of "
                 "the depth, from t = "
              << p.averaging_start << " s\nlag,msd,origins\n"
              << std::setprecision(8);
          for (const auto &r : summary.msd)
            out << r[0] << ',' << r[1] << ',' << r[2] << '\n';
        });
      io::write_atomically(
        p.directory + "/dem_series.csv",
        [&](std::ostream &out)
        {
          out << "# t [s], mean z of each species' grains [m] (height above "
                 "the base, or distance from the first wall)";
          if (!summary.alpha.empty())
            out << ", alpha from t = " << summary.alpha.front().first
                << " s (seed 002 (11)); fit alpha_f (1 - exp(-(t - t_ref)/"
                   "tau_s)): alpha_f = "
                << summary.alpha_fit.final_value
                << ", tau_s = " << summary.alpha_fit.time_scale << " s";
          out << '\n' << std::setprecision(8);
          const std::size_t first_alpha
            = summary.series.size() - summary.alpha.size();
          for (std::size_t r = 0; r < summary.series.size(); ++r)
          {
            const auto &row = summary.series[r];
            for (unsigned int c = 0; c < row.size(); ++c)
              out << (c ? "," : "") << row[c];
            if (!summary.alpha.empty())
              out << ','
                  << (r >= first_alpha
                        ? summary.alpha[r - first_alpha].second
                        : std::numeric_limits<double>::quiet_NaN());
            out << '\n';
          }
        });
      if (verbose)
        std::cout << "  " << summary.n_steps << " steps in "
                  << summary.loop_seconds << " s ("
                  << summary.n_grains * double(summary.n_steps)
                       / summary.loop_seconds
                  << " grain-steps/s); profiles and series in " << p.directory
                  << std::endl;
      if (verbose && !summary.alpha.empty())
        std::cout << "  alpha(t) " << summary.alpha.back().second
                  << " at t = " << summary.alpha.back().first
                  << " s; fit alpha_f = " << summary.alpha_fit.final_value
                  << ", tau_s = " << summary.alpha_fit.time_scale << " s"
                  << std::endl;
      if (verbose && !summary.segregation.empty())
        std::cout << "  S(t) " << summary.segregation.front().second << " -> "
                  << summary.segregation.back().second
                  << "; fit S_f = " << summary.segregation_fit.final_value
                  << ", tau_c = " << summary.segregation_fit.time_scale << " s"
                  << std::endl;
      return summary;
    }
  } // namespace dem
} // namespace grainflow
