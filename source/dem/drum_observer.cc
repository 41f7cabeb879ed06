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



    double
    surface_angle(const Particles   &grains,
                  const double       radius,
                  const unsigned int bins,
                  const double       angular_velocity)
    {
      std::vector<double> top(bins, -std::numeric_limits<double>::infinity()),
        at(bins, 0.);
      for (unsigned int g = 0; g < grains.size(); ++g)
      {
        if (grains.frozen[g])
          continue;
        const Vector3 &x = grains.position[g];
        const int      b
          = static_cast<int>(std::floor((x.x + radius) / (2. * radius) * bins));
        if (b < 0 || b >= static_cast<int>(bins) || x.z <= top[b])
          continue;
        top[b] = x.z;
        at[b]  = x.x;
      }
      double n = 0., sx = 0., sz = 0., sxx = 0., sxz = 0.;
      for (unsigned int b = 0; b < bins; ++b)
        if (std::isfinite(top[b]))
        {
          n += 1.;
          sx += at[b];
          sz += top[b];
          sxx += at[b] * at[b];
          sxz += at[b] * top[b];
        }
      if (n < 2.)
        return std::numeric_limits<double>::quiet_NaN();
      const double slope = (n * sxz - sx * sz) / (n * sxx - sx * sx);
      // rotating about +y, the bottom moves along -x: the bed climbs the
      // wall at -x and the surface falls towards +x
      return (angular_velocity >= 0. ? -1. : 1.) * std::atan(slope) * 180. / pi;
    }



    DrumObserver::DrumObserver(const DemParameters &parameters)
        : p(parameters)
        , steady(drum_grid(parameters), parameters.species.size())
        , window(steady)
        , sample(steady)
    {
    }



    void
    DrumObserver::add_sample(const Particles &grains, const double time)
    {
      DrumState           state{time,
                      surface_angle(grains,
                                    p.drum.radius,
                                    p.drum.surface_bins,
                                    p.drum.angular_velocity),
                      std::vector<double>(p.species.size(), 0.)};
      std::vector<double> count(p.species.size(), 0.);
      for (unsigned int g = 0; g < grains.size(); ++g)
        if (!grains.frozen[g])
        {
          const Vector3 &x = grains.position[g];
          state.radial_distance[grains.species[g]]
            += std::sqrt(x.x * x.x + x.z * x.z);
          count[grains.species[g]] += 1.;
        }
      for (unsigned int s = 0; s < count.size(); ++s)
        state.radial_distance[s] /= std::max(1., count[s]);
      series.push_back(state);
      if (std::isfinite(state.angle))
      {
        angle_sum += state.angle;
        ++angle_count;
      }

      sample.clear();
      sample.add_sample(grains);
      if (p.window > 0.)
      {
        window.add(sample);
        if (time >= window_start + p.window * (1. - 1e-9))
        {
          windows.emplace_back(0.5 * (window_start + time), window.profiles());
          window_angle.push_back(angle_count > 0 ? angle_sum / angle_count
                                                 : 0.);
          window.clear();
          angle_sum    = 0.;
          angle_count  = 0;
          window_start = time;
        }
      }
      if (time >= p.averaging_start)
        steady.add(sample);
    }



    void
    DrumObserver::finish()
    {
      grid = steady.profiles();
      // the last window, cut short by the end time by less than a tenth
      // (the samples fall every 1 ms less a part of a step)
      if (p.window > 0.
          && window.n_samples() >= 0.9 * p.window / sample_interval)
      {
        const double end = series.back().time;
        windows.emplace_back(0.5 * (window_start + end), window.profiles());
        window_angle.push_back(angle_count > 0 ? angle_sum / angle_count : 0.);
      }
      // S(t) over the dense cells of the strip of width D/7 across the
      // surface through the axis (seed 003: the central 1/7 of the drum)
      const double dense = 0.45, half_width = p.drum.radius / 7.;
      const double sign = p.drum.angular_velocity >= 0. ? -1. : 1.;
      for (unsigned int w = 0; w < windows.size(); ++w)
      {
        const GridProfiles &g     = windows[w].second;
        const double        beta  = window_angle[w] * pi / 180.;
        const auto          table = g.columns();
        const auto         &x = table[0].second, &z = table[1].second;
        std::vector<double> bins;
        double              volume = 0., species0 = 0.;
        for (unsigned int c = 0; c < g.solids_fraction.size(); ++c)
        {
          // the coordinate along the surface line
          const double along
            = x[c] * std::cos(beta) + sign * z[c] * std::sin(beta);
          if (std::abs(along) > half_width || g.solids_fraction[c] < dense)
            continue;
          bins.push_back(g.concentration[0][c]);
          volume += g.solids_fraction[c];
          species0 += g.species_fraction[0][c];
        }
        if (bins.size() > 1)
          segregation.emplace_back(
            windows[w].first,
            transport::segregation_index(bins, species0 / volume));
      }
      if (segregation.size() > 2)
        segregation_fit
          = transport::fit_saturating_exponential(segregation,
                                                  false,
                                                  p.window,
                                                  100. * p.end_time);
    }



    void
    DrumObserver::write(const std::string &directory) const
    {
      if (p.write_hdf5)
      {
        std::vector<std::pair<double, io::NamedColumns>> grid_windows;
        for (const auto &[t, w] : windows)
          grid_windows.emplace_back(t, w.columns());
        io::NamedColumns state{{"t", {}}, {"angle", {}}};
        for (unsigned int s = 0; s < p.species.size(); ++s)
          state.emplace_back("r_" + std::to_string(s), std::vector<double>());
        for (const DrumState &d : series)
        {
          state[0].second.push_back(d.time);
          state[1].second.push_back(d.angle);
          for (unsigned int s = 0; s < d.radial_distance.size(); ++s)
            state[2 + s].second.push_back(d.radial_distance[s]);
        }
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
                 "each species' grains from the axis [m]\nt,angle";
          for (unsigned int s = 0; s < p.species.size(); ++s)
            out << ",r_" << s;
          out << '\n' << std::setprecision(8);
          for (const DrumState &state : series)
          {
            out << state.time << ',' << state.angle;
            for (const double r : state.radial_distance)
              out << ',' << r;
            out << '\n';
          }
        });
      io::write_atomically(
        directory + "/dem_segregation.csv",
        [&](std::ostream &out)
        {
          transport::write_segregation_csv(
            out,
            "the cells with f >= 0.45 in the central 1/7 of the drum across "
            "its surface, each window",
            segregation,
            segregation_fit);
        });
    }
  } // namespace dem
} // namespace grainflow
