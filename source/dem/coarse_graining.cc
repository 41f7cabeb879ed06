#include <grainflow/core/input_error.h>
#include <grainflow/dem/coarse_graining.h>
#include <grainflow/io/csv_table.h>

#include <algorithm>
#include <cmath>
#include <iomanip>

namespace grainflow
{
  namespace dem
  {
    int
    Slabs::index(const double x) const
    {
      const int k = static_cast<int>(std::floor((x - lower) / width()));
      return k < 0 || k >= static_cast<int>(n) ? -1 : k;
    }



    ContactSplit
    contact_split_from_name(const std::string &name)
    {
      if (name == "radius ratio")
        return ContactSplit::radius_ratio;
      if (name == "volume ratio")
        return ContactSplit::volume_ratio;
      if (name == "equally")
        return ContactSplit::equal;
      throw InputError("", "unknown contact split '" + name + "'");
    }



    std::string
    contact_split_names()
    {
      return "radius ratio|volume ratio|equally";
    }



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



    double
    contact_share(const double ri, const double rj, const ContactSplit split)
    {
      // seed 003 (3.6), seed 002 (28), seed 001 (B3)
      return split == ContactSplit::radius_ratio ? ri / (ri + rj)
             : split == ContactSplit::volume_ratio
               ? ri * ri * ri / (ri * ri * ri + rj * rj * rj)
               : 0.5;
    }



    std::vector<std::vector<Stress>>
    partial_contact_stress(const DemSystem   &system,
                           const Slabs       &slabs,
                           const unsigned int n_species,
                           const ContactSplit split)
    {
      std::vector<std::vector<Stress>> stress(n_species,
                                              std::vector<Stress>(slabs.n));
      for (auto &species : stress)
        for (auto &s : species)
          s.fill(0.);
      const Particles &grains = system.particles();
      const double     h      = slabs.width();
      for (const Contact &c : system.contacts())
      {
        // the share of grain i's species; its partner's takes the rest.
        // F (x) l is the same seen from either grain (both change sign),
        // so a frozen i hands it all to its mobile partner.
        const bool i_mobile = !grains.frozen[c.i];
        const bool j_mobile = c.j >= 0 && !grains.frozen[c.j];
        if (!i_mobile && !j_mobile)
          continue;
        const bool with_grain = i_mobile && j_mobile;
        double     share_i    = i_mobile ? 1. : 0.;
        if (with_grain)
          share_i
            = contact_share(grains.radius[c.i], grains.radius[c.j], split);
        // the branch runs from `start` to `end` along the slab axis
        const double end   = grains.position[c.i][slabs.axis];
        const double start = end - c.branch[slabs.axis];
        const double low = std::min(start, end), high = std::max(start, end);
        const double length = high - low;
        const int    first
          = std::max(0, static_cast<int>(std::floor((low - slabs.lower) / h)));
        const int last
          = std::min(static_cast<int>(slabs.n) - 1,
                     static_cast<int>(std::floor((high - slabs.lower) / h)));
        for (int k = first; k <= last; ++k)
        {
          const double a = slabs.lower + k * h, b = a + h;
          // a branch lying in the slab plane belongs to the slab that holds
          // it
          const double in_slab
            = length > 0.
                ? std::max(0., std::min(high, b) - std::max(low, a)) / length
                : 1.;
          if (in_slab == 0.)
            continue;
          for (unsigned int p = 0; p < 3; ++p)
            for (unsigned int q = 0; q < 3; ++q)
            {
              const double term
                = in_slab * c.force[p] * c.branch[q] / slabs.volume();
              if (i_mobile)
                stress[grains.species[c.i]][k][3 * p + q] += share_i * term;
              if (j_mobile)
                stress[grains.species[c.j]][k][3 * p + q]
                  += (1. - share_i) * term;
            }
        }
      }
      return stress;
    }



    io::NamedColumns
    SlabProfiles::columns() const
    {
      // the flow is along x, the slabs across `axis`
      const std::string  axes = "xyz", n(1, axes[axis]);
      const unsigned int nn   = 4 * axis;
      std::vector<std::pair<std::string, std::vector<double>>> out;
      const auto add = [&](const std::string &name, const auto &value)
      {
        std::vector<double> column;
        for (unsigned int k = 0; k < height.size(); ++k)
          column.push_back(value(k));
        out.emplace_back(name, column);
      };
      add(n,
          [&](const unsigned int k)
          {
            return height[k];
          });
      add("f",
          [&](const unsigned int k)
          {
            return solids_fraction[k];
          });
      for (unsigned int a = 0; a < 3; ++a)
        add(std::string("u_") + axes[a],
            [&](const unsigned int k)
            {
              return velocity[k][a];
            });
      add("sigma_x" + n,
          [&](const unsigned int k)
          {
            return stress(k, 0, axis);
          });
      add("sigma_" + n + n,
          [&](const unsigned int k)
          {
            return stress(k, axis, axis);
          });
      add("sigma_k_" + n + n,
          [&](const unsigned int k)
          {
            return kinetic_stress[k][nn];
          });
      add("sigma_c_" + n + n,
          [&](const unsigned int k)
          {
            return contact_stress[k][nn];
          });
      for (unsigned int s = 0; s < species.size(); ++s)
      {
        const SpeciesProfiles &p = species[s];
        const std::string      i = "_" + std::to_string(s);
        add("f" + i,
            [&](const unsigned int k)
            {
              return p.solids_fraction[k];
            });
        add("phi" + i,
            [&](const unsigned int k)
            {
              return p.concentration[k];
            });
        add("u_x" + i,
            [&](const unsigned int k)
            {
              return p.velocity[k].x;
            });
        add("u_" + n + i,
            [&](const unsigned int k)
            {
              return p.velocity[k][axis];
            });
        for (unsigned int a = 0; a < 3; ++a)
          add(std::string("var_") + axes[a] + i,
              [&](const unsigned int k)
              {
                return p.variance[k][a];
              });
        add("flux_" + n + i,
            [&](const unsigned int k)
            {
              return p.flux[k][axis];
            });
        add("sigma_k_" + n + n + i,
            [&](const unsigned int k)
            {
              return p.kinetic_stress[k][nn];
            });
        add("sigma_c_" + n + n + i,
            [&](const unsigned int k)
            {
              return p.contact_stress[k][nn];
            });
        add("psi_k" + i,
            [&](const unsigned int k)
            {
              return p.kinetic_partition[k];
            });
        add("psi_c" + i,
            [&](const unsigned int k)
            {
              return p.contact_partition[k];
            });
      }
      return out;
    }



    SlabAverage::SlabAverage(const Slabs       &slabs,
                             const unsigned int n_species,
                             const ContactSplit split)
        : slabs(slabs)
        , n_species(n_species)
        , split(split)
    {
      clear();
    }



    void
    SlabAverage::clear()
    {
      samples = 0;
      volume.assign(n_species, std::vector<double>(slabs.n, 0.));
      mass = volume;
      volume_velocity
        = std::vector<std::vector<Vector3>>(n_species,
                                            std::vector<Vector3>(slabs.n));
      mass_velocity = volume_velocity;
      Stress zero;
      zero.fill(0.);
      kinetic.assign(n_species, std::vector<Stress>(slabs.n, zero));
      contact = kinetic;
    }



    void
    SlabAverage::add_sample(const DemSystem &system)
    {
      const Particles   &grains = system.particles();
      const double       h      = slabs.width();
      const unsigned int axis   = slabs.axis;
      // each grain's volume in every slab it reaches (sphere cut by the
      // slab planes), its velocity and second moment weighted by it
      for (unsigned int i = 0; i < grains.size(); ++i)
      {
        if (grains.frozen[i])
          continue;
        const double c = grains.position[i][axis], r = grains.radius[i];
        const double density = grains.mass[i] / (4. / 3. * pi * r * r * r);
        const int    lowest
          = std::max(0,
                     static_cast<int>(std::floor((c - r - slabs.lower) / h)));
        const int highest
          = std::min(static_cast<int>(slabs.n) - 1,
                     static_cast<int>(std::floor((c + r - slabs.lower) / h)));
        const unsigned int s = grains.species[i];
        const Vector3     &u = grains.velocity[i];
        for (int k = lowest; k <= highest; ++k)
        {
          const double a = slabs.lower + k * h;
          const double v = sphere_volume_between(c, r, a, a + h);
          if (v == 0.)
            continue;
          volume[s][k] += v;
          mass[s][k] += density * v;
          volume_velocity[s][k] += v * u;
          mass_velocity[s][k] += density * v * u;
          // the raw second moment: the fluctuation is taken about the
          // time-averaged velocity in profiles() (seed 001 (B1))
          Stress &m2 = kinetic[s][k];
          for (unsigned int p = 0; p < 3; ++p)
            for (unsigned int q = 0; q < 3; ++q)
              m2[3 * p + q] += density * v * u[p] * u[q];
        }
      }
      const auto partial
        = partial_contact_stress(system, slabs, n_species, split);
      for (unsigned int s = 0; s < n_species; ++s)
        for (unsigned int k = 0; k < slabs.n; ++k)
          for (unsigned int c = 0; c < 9; ++c)
            contact[s][k][c] += partial[s][k][c];
      ++samples;
    }



    void
    SlabAverage::add(const SlabAverage &other)
    {
      for (unsigned int s = 0; s < n_species; ++s)
        for (unsigned int k = 0; k < slabs.n; ++k)
        {
          volume[s][k] += other.volume[s][k];
          mass[s][k] += other.mass[s][k];
          volume_velocity[s][k] += other.volume_velocity[s][k];
          mass_velocity[s][k] += other.mass_velocity[s][k];
          for (unsigned int c = 0; c < 9; ++c)
          {
            kinetic[s][k][c] += other.kinetic[s][k][c];
            contact[s][k][c] += other.contact[s][k][c];
          }
        }
      samples += other.samples;
    }



    SlabProfiles
    SlabAverage::profiles() const
    {
      SlabProfiles out;
      out.axis          = slabs.axis;
      out.n_samples     = samples;
      const double norm = samples > 0 ? 1. / (samples * slabs.volume()) : 0.;
      const double per_sample = samples > 0 ? 1. / samples : 0.;
      const unsigned int n    = slabs.n;
      Stress             zero;
      zero.fill(0.);
      out.solids_fraction.assign(n, 0.);
      out.velocity.assign(n, Vector3());
      out.kinetic_stress.assign(n, zero);
      out.contact_stress.assign(n, zero);
      std::vector<double> total_volume(n, 0.);
      for (unsigned int k = 0; k < n; ++k)
      {
        out.height.push_back(slabs.lower + (k + 0.5) * slabs.width());
        for (unsigned int s = 0; s < n_species; ++s)
        {
          total_volume[k] += volume[s][k];
          out.velocity[k] += volume_velocity[s][k];
          for (unsigned int c = 0; c < 9; ++c)
            out.contact_stress[k][c] += per_sample * contact[s][k][c];
        }
        out.solids_fraction[k] = norm * total_volume[k];
        if (total_volume[k] > 0.)
          out.velocity[k] *= 1. / total_volume[k];
      }
      // sigma_k,s = rho_s f_s <(v - v_bar)(v - v_bar)>, v_bar the
      // time-averaged volume-weighted mixture velocity of the slab (seed
      // 001 (B1)): from the raw moments, sum m v v - v_bar P - P v_bar + M
      // v_bar v_bar over the samples and the slab's volume
      std::vector<std::vector<Stress>> kinetic_about_mean = kinetic;
      for (unsigned int s = 0; s < n_species; ++s)
        for (unsigned int k = 0; k < n; ++k)
        {
          const Vector3 &v_bar = out.velocity[k];
          const Vector3 &P     = mass_velocity[s][k];
          Stress        &sk    = kinetic_about_mean[s][k];
          for (unsigned int a = 0; a < 3; ++a)
            for (unsigned int b = 0; b < 3; ++b)
              sk[3 * a + b]
                = norm
                  * (sk[3 * a + b] - v_bar[a] * P[b] - P[a] * v_bar[b]
                     + mass[s][k] * v_bar[a] * v_bar[b]);
          for (unsigned int c = 0; c < 9; ++c)
            out.kinetic_stress[k][c] += sk[c];
        }
      const unsigned int nn = 4 * slabs.axis;
      for (unsigned int s = 0; s < n_species; ++s)
      {
        SpeciesProfiles p;
        for (unsigned int k = 0; k < n; ++k)
        {
          const double f = norm * volume[s][k];
          p.solids_fraction.push_back(f);
          const double phi
            = total_volume[k] > 0. ? volume[s][k] / total_volume[k] : 0.;
          p.concentration.push_back(phi);
          const Vector3 u = volume[s][k] > 0.
                              ? (1. / volume[s][k]) * volume_velocity[s][k]
                              : Vector3();
          p.velocity.push_back(u);
          p.flux.push_back(volume[s][k] > 0. ? phi * (u - out.velocity[k])
                                             : Vector3());
          const Stress &kinetic_s = kinetic_about_mean[s][k];
          Stress        contact_s = contact[s][k];
          for (unsigned int c = 0; c < 9; ++c)
            contact_s[c] *= per_sample;
          // <u'u'> = sigma_k,aa / (f_s rho_s), mass per volume of slab
          const double bulk_density = norm * mass[s][k];
          Vector3      variance;
          if (bulk_density > 0.)
            for (unsigned int a = 0; a < 3; ++a)
              variance[a] = kinetic_s[4 * a] / bulk_density;
          p.variance.push_back(variance);
          p.kinetic_stress.push_back(kinetic_s);
          p.contact_stress.push_back(contact_s);
          const double kinetic_total = out.kinetic_stress[k][nn],
                       contact_total = out.contact_stress[k][nn];
          p.kinetic_partition.push_back(
            kinetic_total != 0. ? kinetic_s[nn] / kinetic_total : 0.);
          p.contact_partition.push_back(
            contact_total != 0. ? contact_s[nn] / contact_total : 0.);
        }
        out.species.push_back(p);
      }
      return out;
    }



    MeanSquareDisplacement::MeanSquareDisplacement(const unsigned int axis,
                                                   const double       lower,
                                                   const double       upper,
                                                   const double       span,
                                                   const double       interval,
                                                   const unsigned int n_species)
        : axis(axis)
        , lower(lower)
        , upper(upper)
        , span(span)
        , interval(interval)
        , n_species(n_species)
        , sum(static_cast<unsigned int>(std::round(span / interval)) + 1, 0.)
        , count(sum.size(), 0)
    {
    }



    void
    MeanSquareDisplacement::add_sample(const Particles &grains,
                                       const double     time)
    {
      const int lag
        = origin_time < 0.
            ? -1
            : static_cast<int>(std::round((time - origin_time) / interval));
      if (lag < 0 || lag >= static_cast<int>(sum.size()))
      {
        // a new origin: the grains that start in the bulk
        origin_time = time;
        tracked.clear();
        start.clear();
        for (unsigned int i = 0; i < grains.size(); ++i)
          if (!grains.frozen[i] && grains.position[i][axis] >= lower
              && grains.position[i][axis] <= upper)
          {
            tracked.push_back(grains.id[i]);
            start.push_back(grains.position[i][axis]);
          }
        count[0] += 1;
        return;
      }
      // the tracked grains by id: the system may have reordered them
      std::vector<unsigned int> slot(grains.size());
      for (unsigned int i = 0; i < grains.size(); ++i)
        if (grains.id[i] < slot.size())
          slot[grains.id[i]] = i;
      std::vector<double> drift(n_species, 0.), n(n_species, 0.);
      for (unsigned int t = 0; t < tracked.size(); ++t)
      {
        const unsigned int i = slot[tracked[t]];
        const unsigned int s = grains.species[i];
        drift[s] += grains.position[i][axis] - start[t];
        n[s] += 1.;
      }
      for (unsigned int s = 0; s < n_species; ++s)
        if (n[s] > 0.)
          drift[s] /= n[s];
      double msd = 0.;
      for (unsigned int t = 0; t < tracked.size(); ++t)
      {
        const unsigned int i = slot[tracked[t]];
        const double       dz
          = grains.position[i][axis] - start[t] - drift[grains.species[i]];
        msd += dz * dz;
      }
      if (!tracked.empty())
      {
        sum[lag] += msd / tracked.size();
        count[lag] += 1;
      }
    }



    std::vector<std::array<double, 3>>
    MeanSquareDisplacement::table() const
    {
      std::vector<std::array<double, 3>> rows;
      for (unsigned int l = 0; l < sum.size(); ++l)
        if (count[l] > 0)
          rows.push_back({{l * interval, sum[l] / count[l], double(count[l])}});
      return rows;
    }
  } // namespace dem
} // namespace grainflow
