#include <grainflow/dem/coarse_graining.h>
#include <grainflow/dem/dem_run.h>
#include <grainflow/io/atomic_file.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

namespace grainflow
{
  namespace dem
  {
    namespace
    {

      /// the volume of a sphere (centre height c, radius r) between the
      /// planes z = a and z = b
      double
      sphere_volume_between(const double c,
                            const double r,
                            const double a,
                            const double b)
      {
        const double lo = std::max(a, c - r) - c, hi = std::min(b, c + r) - c;
        if (hi <= lo)
          return 0.;
        return pi * (r * r * (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3.);
      }
    } // namespace



    DemRunSummary
    run_periodic_chute(const DemParameters &p, const bool verbose)
    {
      DemSystem        system = build_periodic_chute(p);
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
      if (verbose)
        std::cout << "grainflow dem: periodic chute " << p.length << " x "
                  << p.width << " m at " << p.angle * 180. / pi << " deg, "
                  << summary.n_grains << " grains (including the frozen base)\n"
                  << "  time step " << summary.time_step
                  << " s = " << p.time_step_fraction << " t_Rayleigh ("
                  << summary.rayleigh_time
                  << " s) = " << summary.time_step / summary.hertz_time
                  << " of the Hertz contact time at sqrt(g d) ("
                  << summary.hertz_time << " s)" << std::endl;

      // slabs from the base to the top of the settled bed (the depth at
      // f = 0.6, with a margin for dilation)
      const Slabs    slabs{2, 0., 1.3 * p.depth, p.slabs, p.length * p.width};
      const double   h             = slabs.width();
      ChuteProfiles &profiles      = summary.profiles;
      const unsigned int n_species = p.species.size();
      profiles.solids_fraction.assign(n_species,
                                      std::vector<double>(slabs.n, 0.));
      profiles.velocity.assign(slabs.n, 0.);
      profiles.shear_stress.assign(slabs.n, 0.);
      profiles.normal_stress.assign(slabs.n, 0.);
      for (unsigned int k = 0; k < slabs.n; ++k)
        profiles.height.push_back((k + 0.5) * h);
      std::vector<double> momentum(slabs.n), mass(slabs.n);

      // the initial configuration, for restarts and for other codes
      io::create_directories(p.directory);
      io::write_atomically(
        p.directory + "/dem_initial.csv",
        [&](std::ostream &out)
        {
          out << "# x [m], y [m], z [m], radius [m], density [kg/m^3], "
                 "species, frozen; periodic box "
              << p.length << " x " << p.width << " m\n"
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

      const auto         loop_start = std::chrono::steady_clock::now();
      const unsigned int sample_every
        = std::max(1u, static_cast<unsigned int>(1e-3 / summary.time_step));
      unsigned int samples = 0;
      double       time    = 0.;
      summary.n_steps      = 0;
      while (time < p.end_time * (1. - 1e-12))
      {
        system.step(summary.time_step);
        time += summary.time_step;
        ++summary.n_steps;
        if (summary.n_steps % sample_every != 0)
          continue;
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
        if (time < p.averaging_start)
          continue;
        ++samples;
        // slab means of this sample: velocity (by centres), then the
        // kinetic stress about them
        std::fill(momentum.begin(), momentum.end(), 0.);
        std::fill(mass.begin(), mass.end(), 0.);
        std::vector<Vector3> mean(slabs.n);
        const auto           slab_of = [&](const double z)
        {
          const int k = static_cast<int>(std::floor(z / h));
          return k < 0 || k >= static_cast<int>(slabs.n) ? -1 : k;
        };
        for (unsigned int i = 0; i < grains.size(); ++i)
        {
          if (grains.frozen[i])
            continue;
          const int k = slab_of(grains.position[i].z);
          if (k < 0)
            continue;
          mean[k] += grains.mass[i] * grains.velocity[i];
          mass[k] += grains.mass[i];
          // only the slabs the sphere reaches
          const int lowest
            = std::max(0,
                       static_cast<int>(std::floor(
                         (grains.position[i].z - grains.radius[i]) / h)));
          const int highest
            = std::min(static_cast<int>(slabs.n) - 1,
                       static_cast<int>(std::floor(
                         (grains.position[i].z + grains.radius[i]) / h)));
          for (int a = lowest; a <= highest; ++a)
            profiles.solids_fraction[grains.species[i]][a]
              += sphere_volume_between(grains.position[i].z,
                                       grains.radius[i],
                                       a * h,
                                       (a + 1) * h)
                 / (h * slabs.area);
        }
        for (unsigned int k = 0; k < slabs.n; ++k)
          if (mass[k] > 0.)
          {
            mean[k] *= 1. / mass[k];
            profiles.velocity[k] += mean[k].x;
          }
        const auto contact = slab_contact_stress(system, slabs);
        for (unsigned int k = 0; k < slabs.n; ++k)
        {
          profiles.shear_stress[k] += contact[k][2];
          profiles.normal_stress[k] += contact[k][8];
        }
        for (unsigned int i = 0; i < grains.size(); ++i)
        {
          const int k = grains.frozen[i] ? -1 : slab_of(grains.position[i].z);
          if (k < 0)
            continue;
          const Vector3 v = grains.velocity[i] - mean[k];
          profiles.shear_stress[k]
            += grains.mass[i] * v.x * v.z / (h * slabs.area);
          profiles.normal_stress[k]
            += grains.mass[i] * v.z * v.z / (h * slabs.area);
        }
      }
      summary.loop_seconds = std::chrono::duration<double>(
                               std::chrono::steady_clock::now() - loop_start)
                               .count();
      for (unsigned int k = 0; k < slabs.n; ++k)
      {
        for (auto &f : profiles.solids_fraction)
          f[k] /= samples;
        profiles.velocity[k] /= samples;
        profiles.shear_stress[k] /= samples;
        profiles.normal_stress[k] /= samples;
      }

      io::write_atomically(
        p.directory + "/dem_profiles.csv",
        [&](std::ostream &out)
        {
          out
            << "# z [m], solids fraction of each species, u_x [m/s], sigma_xz "
               "[Pa], sigma_zz [Pa] (contact + kinetic), averaged over "
            << samples << " samples from t = " << p.averaging_start << " s\n"
            << std::setprecision(8);
          for (unsigned int k = 0; k < slabs.n; ++k)
          {
            out << profiles.height[k];
            for (const auto &f : profiles.solids_fraction)
              out << ',' << f[k];
            out << ',' << profiles.velocity[k] << ','
                << profiles.shear_stress[k] << ',' << profiles.normal_stress[k]
                << '\n';
          }
        });
      io::write_atomically(
        p.directory + "/dem_series.csv",
        [&](std::ostream &out)
        {
          out << "# t [s], mean height of each species' grains [m]\n"
              << std::setprecision(8);
          for (const auto &row : summary.series)
          {
            for (unsigned int c = 0; c < row.size(); ++c)
              out << (c ? "," : "") << row[c];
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
      return summary;
    }
  } // namespace dem
} // namespace grainflow
