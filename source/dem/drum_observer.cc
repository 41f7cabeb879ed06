#include <grainflow/core/slab_window.h>
#include <grainflow/dem/drum_observer.h>
#include <grainflow/dem/hdf5_output.h>
#include <grainflow/io/atomic_file.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace grainflow
{
  namespace dem
  {
    namespace
    {
      Grid2D
      drum_grid(const DemParameters &p)
      {
        const double R = p.drum.radius;
        return {-R,
                -R,
                2. * R / p.drum.grid_cells,
                p.drum.grid_cells,
                p.drum.grid_cells,
                p.drum.thickness};
      }
    } // namespace



    namespace
    {
      /// the slope dz/dx and a point of the least-squares line through the
      /// centres of the top grain of each of `bins` vertical bins, and those
      /// grains' mean radius; false with fewer than two bins occupied
      bool
      top_grains_line(const Particles   &grains,
                      const double       radius,
                      const unsigned int bins,
                      double            &slope,
                      double            &x_mean,
                      double            &z_mean,
                      double            &radius_mean)
      {
        std::vector<double> top(bins, -std::numeric_limits<double>::infinity()),
          at(bins, 0.), size(bins, 0.);
        for (unsigned int g = 0; g < grains.size(); ++g)
        {
          if (grains.frozen[g])
            continue;
          const Vector3 &x = grains.position[g];
          const int      b = static_cast<int>(
            std::floor((x.x + radius) / (2. * radius) * bins));
          if (b < 0 || b >= static_cast<int>(bins) || x.z <= top[b])
            continue;
          top[b]  = x.z;
          at[b]   = x.x;
          size[b] = grains.radius[g];
        }
        double n = 0., sx = 0., sz = 0., sxx = 0., sxz = 0., sr = 0.;
        for (unsigned int b = 0; b < bins; ++b)
          if (std::isfinite(top[b]))
          {
            n += 1.;
            sx += at[b];
            sz += top[b];
            sxx += at[b] * at[b];
            sxz += at[b] * top[b];
            sr += size[b];
          }
        if (n < 2.)
          return false;
        slope       = (n * sxz - sx * sz) / (n * sxx - sx * sx);
        x_mean      = sx / n;
        z_mean      = sz / n;
        radius_mean = sr / n;
        return true;
      }
    } // namespace



    double
    surface_angle(const Particles   &grains,
                  const double       radius,
                  const unsigned int bins,
                  const double       angular_velocity)
    {
      double slope, x, z, r;
      if (!top_grains_line(grains, radius, bins, slope, x, z, r))
        return std::numeric_limits<double>::quiet_NaN();
      // rotating about +y, the bottom moves along -x: the bed climbs the
      // wall at -x and the surface falls towards +x
      return (angular_velocity >= 0. ? -1. : 1.) * std::atan(slope) * 180. / pi;
    }



    SurfaceLine
    surface_line(const Particles   &grains,
                 const double       radius,
                 const unsigned int bins)
    {
      double slope, x, z, r;
      if (!top_grains_line(grains, radius, bins, slope, x, z, r))
        return {std::numeric_limits<double>::quiet_NaN(),
                std::numeric_limits<double>::quiet_NaN()};
      // the line through the top grains' tops, a radius above their centres
      const double a = std::atan(slope);
      return {a, -std::sin(a) * x + std::cos(a) * (z + r)};
    }



    DrumObserver::DrumObserver(const DemParameters &parameters)
        : p(parameters)
        , steady(drum_grid(parameters),
                 parameters.species.size(),
                 parameters.contact_split)
        , window(steady)
        , sample(steady)
    {
    }



    void
    DrumObserver::add_sample(const DemSystem &system, const double time)
    {
      const Particles  &grains = system.particles();
      const SurfaceLine line
        = surface_line(grains, p.drum.radius, p.drum.surface_bins);
      const unsigned int  n_species = p.species.size();
      DrumState           state{time,
                      surface_angle(grains,
                                    p.drum.radius,
                                    p.drum.surface_bins,
                                    p.drum.angular_velocity),
                      std::vector<double>(n_species, 0.),
                      line.offset,
                      std::vector<double>(n_species, 0.)};
      std::vector<double> count(n_species, 0.);
      for (unsigned int g = 0; g < grains.size(); ++g)
        if (!grains.frozen[g])
        {
          const Vector3 &x  = grains.position[g];
          const double   r2 = x.x * x.x + x.z * x.z;
          state.radial_distance[grains.species[g]] += std::sqrt(r2);
          state.radial_moment[grains.species[g]] += r2;
          count[grains.species[g]] += 1.;
        }
      for (unsigned int s = 0; s < n_species; ++s)
      {
        state.radial_distance[s] /= std::max(1., count[s]);
        state.radial_moment[s] /= std::max(1., count[s]);
      }
      series.push_back(state);
      if (std::isfinite(state.angle) && std::isfinite(line.offset))
      {
        angle_sum += state.angle;
        inclination_sum += line.inclination;
        offset_sum += line.offset;
        ++angle_count;
      }

      sample.clear();
      sample.add_sample(system);
      if (p.window > 0.)
      {
        window.add(sample);
        if (time >= window_start + p.window * (1. - 1e-9))
          close_window(time);
      }
      if (time >= p.averaging_start)
        steady.add(sample);
    }



    void
    DrumObserver::close_window(const double end)
    {
      windows.emplace_back(0.5 * (window_start + end), window.profiles());
      const double n = std::max(1u, angle_count);
      window_angle.push_back(angle_sum / n);
      window_line.push_back({inclination_sum / n, offset_sum / n});
      window.clear();
      angle_sum = inclination_sum = offset_sum = 0.;
      angle_count                              = 0;
      window_start                             = end;
    }



    void
    DrumObserver::finish()
    {
      grid = steady.profiles();
      // the last window, cut short by the end time by less than a tenth
      // (the samples fall every 1 ms less a part of a step)
      if (p.window > 0.
          && window.n_samples() >= 0.9 * p.window / sample_interval)
        close_window(series.back().time);
      // S(t): each window's dense cells binned by their centres across the
      // layer (the window a continuum drum bins its field in), about the
      // global concentration of species 0 (seed 003 (4.1))
      const double dense = 0.45;
      for (unsigned int w = 0; w < windows.size(); ++w)
      {
        const GridProfiles &g     = windows[w].second;
        const auto          table = g.columns();
        const auto         &x = table[0].second, &z = table[1].second;
        const SlabWindow<2> layer
          = drum_layer_window(p.drum.radius,
                              window_line[w].offset,
                              window_line[w].inclination);
        const unsigned int  n = p.drum.segregation_bins;
        std::vector<double> volume(n, 0.), tracked(n, 0.);
        double              all = 0., all_tracked = 0.;
        for (unsigned int c = 0; c < g.solids_fraction.size(); ++c)
        {
          all += g.solids_fraction[c];
          all_tracked += g.species_fraction[0][c];
          if (g.solids_fraction[c] < dense)
            continue;
          const unsigned int b = layer.slab(dealii::Point<2>(x[c], z[c]), n);
          if (b == n)
            continue;
          volume[b] += g.solids_fraction[c];
          tracked[b] += g.species_fraction[0][c];
        }
        if (all > 0.)
          segregation.emplace_back(
            windows[w].first,
            transport::binned_segregation_index(tracked,
                                                volume,
                                                all_tracked / all));
      }
      if (segregation.size() > 2)
        segregation_fit
          = transport::fit_delayed_exponential(segregation,
                                               transport::early_mean_start,
                                               transport::early_mean_end,
                                               p.window,
                                               100. * p.end_time);
    }



    void
    DrumObserver::write(const std::string &directory) const
    {
      // t, angle, r_s, surface_offset, r2_s
      const unsigned int n_species = p.species.size();
      io::NamedColumns   state{{"t", {}}, {"angle", {}}};
      for (unsigned int s = 0; s < n_species; ++s)
        state.emplace_back("r_" + std::to_string(s), std::vector<double>());
      state.emplace_back("surface_offset", std::vector<double>());
      for (unsigned int s = 0; s < n_species; ++s)
        state.emplace_back("r2_" + std::to_string(s), std::vector<double>());
      for (const DrumState &d : series)
      {
        state[0].second.push_back(d.time);
        state[1].second.push_back(d.angle);
        for (unsigned int s = 0; s < n_species; ++s)
        {
          state[2 + s].second.push_back(d.radial_distance[s]);
          state[3 + n_species + s].second.push_back(d.radial_moment[s]);
        }
        state[2 + n_species].second.push_back(d.surface_offset);
      }
      if (p.write_hdf5)
      {
        std::vector<std::pair<double, io::NamedColumns>> grid_windows;
        for (const auto &[t, w] : windows)
          grid_windows.emplace_back(t, w.columns());
        write_profiles_hdf5(directory + "/dem_profiles.h5",
                            grid.columns(),
                            grid.n_samples,
                            grid_windows,
                            {{"segregation",
                              io::pair_columns(segregation, "t", "S")},
                             {"drum", state}});
      }
      io::write_atomically(
        directory + "/dem_grid.csv",
        [&](std::ostream &out)
        {
          out << "# drum grid " << p.drum.grid_cells << " x "
              << p.drum.grid_cells
              << " cells across the diameter, averaged over " << grid.n_samples
              << " samples (1 ms apart) from t = " << p.averaging_start
              << " s; x, z cell centres [m] (axis at 0), f solids fraction, "
                 "u velocity [m/s], T granular temperature [m^2/s^2]; "
                 "species 0.."
              << p.species.size() - 1 << " in the order of DEM/Mixture\n"
              << grid.csv_header() << '\n';
          grid.write_csv_rows(out);
        });
      io::write_atomically(
        directory + "/dem_grid_windows.csv",
        [&](std::ostream &out)
        {
          out << "# drum grid of time windows of " << p.window
              << " s, t their mid time; columns as dem_grid.csv\nt,"
              << grid.csv_header() << '\n';
          for (const auto &[t, profiles] : windows)
          {
            std::ostringstream prefix;
            prefix << std::setprecision(8) << t << ',';
            profiles.write_csv_rows(out, prefix.str());
          }
        });
      io::write_atomically(
        directory + "/dem_drum.csv",
        [&](std::ostream &out)
        {
          out << "# t [s], dynamic angle of the surface [deg] (top grain "
                 "of each of "
              << p.drum.surface_bins
              << " vertical bins, least-squares line), mean distance of "
                 "each species' grains from the axis [m], the surface "
                 "line's distance from the axis [m] (the line through the "
                 "top grains' tops), mean squared distance of each "
                 "species' grains from the axis [m^2]\n"
              << io::csv_header(state) << '\n';
          io::write_csv_rows(out, state);
        });
      io::write_atomically(
        directory + "/dem_segregation.csv",
        [&](std::ostream &out)
        {
          transport::write_segregation_csv(
            out,
            "the cells with f >= 0.45 binned across the layer in the "
            "central 1/7 of the surface's chord (drum_layer_window), each "
            "window",
            segregation,
            segregation_fit);
        });
    }
  } // namespace dem
} // namespace grainflow
