#include <grainflow/dem/coarse_graining.h>
#include <grainflow/dem/grid_average.h>
#include <grainflow/io/csv_table.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>

namespace grainflow
{
  namespace dem
  {
    namespace
    {
      /// the area of the disc of radius rho about 0 with x <= t
      double
      disc_area_below(const double rho, const double t)
      {
        if (t <= -rho)
          return 0.;
        if (t >= rho)
          return pi * rho * rho;
        return t * std::sqrt(rho * rho - t * t) + rho * rho * std::asin(t / rho)
               + 0.5 * pi * rho * rho;
      }

      /// 8-point Gauss-Legendre on [-1, 1]
      constexpr std::array<double, 8> gauss_points  = {-0.9602898564975363,
                                                       -0.7966664774136267,
                                                       -0.5255324099163290,
                                                       -0.1834346424956498,
                                                       0.1834346424956498,
                                                       0.5255324099163290,
                                                       0.7966664774136267,
                                                       0.9602898564975363};
      constexpr std::array<double, 8> gauss_weights = {0.1012285362903763,
                                                       0.2223810344533745,
                                                       0.3137066959418806,
                                                       0.3626837833783620,
                                                       0.3626837833783620,
                                                       0.3137066959418806,
                                                       0.2223810344533745,
                                                       0.1012285362903763};
    } // namespace



    double
    sphere_volume_in_column(const Vector3 &c,
                            const double   r,
                            const double   x0,
                            const double   x1,
                            const double   z0,
                            const double   z1)
    {
      const double edges[2] = {x0, x1};
      double       volume   = 0.;
      sphere_volumes_in_row(c, r, edges, 1, z0, z1, &volume);
      return volume;
    }



    void
    sphere_volumes_in_row(const Vector3     &c,
                          const double       r,
                          const double      *edges,
                          const unsigned int n_cells,
                          const double       z0,
                          const double       z1,
                          double            *volumes)
    {
      const double slab    = sphere_volume_between(c.z, r, z0, z1);
      bool         partial = false;
      for (unsigned int m = 0; m < n_cells; ++m)
      {
        const double x0 = edges[m], x1 = edges[m + 1];
        const bool   outside = slab == 0. || x1 <= c.x - r || x0 >= c.x + r;
        const bool   whole_x = x0 <= c.x - r && x1 >= c.x + r;
        volumes[m]           = outside ? 0. : whole_x ? slab : -1.;
        partial              = partial || volumes[m] < 0.;
      }
      if (!partial)
        return;
      // the polar angles of the z range, and the quadrature over them of
      // each cell's strip and of the whole disc section
      const double a = std::asin(std::clamp((z0 - c.z) / r, -1., 1.)),
                   b = std::asin(std::clamp((z1 - c.z) / r, -1., 1.));
      constexpr unsigned int  n_q = gauss_points.size();
      std::array<double, n_q> rho, weight;
      double                  whole = 0.;
      for (unsigned int q = 0; q < n_q; ++q)
      {
        const double t = 0.5 * (a + b) + 0.5 * (b - a) * gauss_points[q];
        rho[q]         = r * std::cos(t);
        weight[q]      = gauss_weights[q] * rho[q];
        whole += weight[q] * pi * rho[q] * rho[q];
      }
      // the disc sections' areas left of each edge, computed once for the
      // two cells an inner edge bounds
      std::array<double, n_q> left, right;
      unsigned int            left_edge = n_cells + 1;
      for (unsigned int m = 0; m < n_cells; ++m)
      {
        if (volumes[m] >= 0.)
          continue;
        if (left_edge != m)
          for (unsigned int q = 0; q < n_q; ++q)
            left[q] = disc_area_below(rho[q], edges[m] - c.x);
        for (unsigned int q = 0; q < n_q; ++q)
          right[q] = disc_area_below(rho[q], edges[m + 1] - c.x);
        double strip = 0.;
        for (unsigned int q = 0; q < n_q; ++q)
          strip += weight[q] * (right[q] - left[q]);
        volumes[m] = whole > 0. ? slab * strip / whole : 0.;
        left       = right;
        left_edge  = m + 1;
      }
    }



    GridAverage::GridAverage(const Grid2D      &grid,
                             const unsigned int n_species,
                             const ContactSplit split)
        : grid(grid)
        , n_species(n_species)
        , split(split)
    {
      clear();
    }



    void
    GridAverage::clear()
    {
      samples = 0;
      sums.assign(n_species,
                  std::vector<double>(n_sums * grid.nx * grid.nz, 0.));
    }



    void
    GridAverage::add_sample(const Particles &grains)
    {
      ++samples;
      add_grains(grains);
    }



    void
    GridAverage::add_sample(const DemSystem &system)
    {
      ++samples;
      add_grains(system.particles());
      add_contacts(system);
    }



    void
    GridAverage::add_grains(const Particles &grains)
    {
      const auto cell_range = [&](const double       lo,
                                  const double       hi,
                                  const double       origin,
                                  const unsigned int n,
                                  int               &first,
                                  int               &last)
      {
        first
          = std::max(0,
                     static_cast<int>(std::floor((lo - origin) / grid.size)));
        last
          = std::min(static_cast<int>(n) - 1,
                     static_cast<int>(std::floor((hi - origin) / grid.size)));
      };
      for (unsigned int g = 0; g < grains.size(); ++g)
      {
        if (grains.frozen[g])
          continue;
        const Vector3 &x = grains.position[g], &u = grains.velocity[g];
        const double   r       = grains.radius[g];
        const double   density = grains.mass[g] / (4. / 3. * pi * r * r * r);
        const unsigned int s   = grains.species[g];
        int                i0, i1, k0, k1;
        cell_range(x.x - r, x.x + r, grid.x0, grid.nx, i0, i1);
        cell_range(x.z - r, x.z + r, grid.z0, grid.nz, k0, k1);
        if (i1 < i0)
          continue;
        const unsigned int n_row = i1 - i0 + 1;
        edges.resize(n_row + 1);
        row.resize(n_row);
        for (unsigned int m = 0; m <= n_row; ++m)
          edges[m] = grid.x0 + (i0 + static_cast<int>(m)) * grid.size;
        for (int k = k0; k <= k1; ++k)
        {
          sphere_volumes_in_row(x,
                                r,
                                edges.data(),
                                n_row,
                                grid.z0 + k * grid.size,
                                grid.z0 + (k + 1) * grid.size,
                                row.data());
          for (int i = i0; i <= i1; ++i)
          {
            const double       v    = row[i - i0];
            const double       m    = density * v;
            const unsigned int cell = i + grid.nx * k;
            sum(s, V, cell) += v;
            sum(s, V_ux, cell) += v * u.x;
            sum(s, V_uz, cell) += v * u.z;
            sum(s, V_u2, cell) += v * dot(u, u);
            sum(s, M, cell) += m;
            sum(s, M_ux, cell) += m * u.x;
            sum(s, M_uz, cell) += m * u.z;
            sum(s, M_uxux, cell) += m * u.x * u.x;
            sum(s, M_uxuz, cell) += m * u.x * u.z;
            sum(s, M_uzuz, cell) += m * u.z * u.z;
          }
        }
      }
    }



    void
    GridAverage::add_contacts(const DemSystem &system)
    {
      const Particles &grains = system.particles();
      const double     h      = grid.size;
      for (const Contact &c : system.contacts())
      {
        // the species' shares as in partial_contact_stress
        const bool i_mobile = !grains.frozen[c.i];
        const bool j_mobile = c.j >= 0 && !grains.frozen[c.j];
        if (!i_mobile && !j_mobile)
          continue;
        double share_i = i_mobile ? 1. : 0.;
        if (i_mobile && j_mobile)
          share_i
            = contact_share(grains.radius[c.i], grains.radius[c.j], split);
        // the branch from `start` to grain i's centre, in the x-z plane:
        // its parameter t in [0, 1] is cut at every grid line it crosses
        const Vector3 &end = grains.position[c.i];
        const double   sx = end.x - c.branch.x, sz = end.z - c.branch.z;
        breaks.assign({0., 1.});
        const auto crossings
          = [&](const double a, const double da, const double origin)
        {
          if (da == 0.)
            return;
          const double lo = std::min(a, a + da), hi = std::max(a, a + da);
          for (double line = origin + std::ceil((lo - origin) / h) * h;
               line < hi;
               line += h)
            breaks.push_back((line - a) / da);
        };
        crossings(sx, c.branch.x, grid.x0);
        crossings(sz, c.branch.z, grid.z0);
        std::sort(breaks.begin(), breaks.end());
        const double tensor[4] = {c.force.x * c.branch.x,
                                  c.force.x * c.branch.z,
                                  c.force.z * c.branch.x,
                                  c.force.z * c.branch.z};
        for (unsigned int b = 0; b + 1 < breaks.size(); ++b)
        {
          const double length = breaks[b + 1] - breaks[b];
          // a branch normal to the plane lies in the cell of its ends
          if (length <= 0. && breaks.size() > 2)
            continue;
          const double t = 0.5 * (breaks[b] + breaks[b + 1]);
          const int    ci
            = static_cast<int>(std::floor((sx + t * c.branch.x - grid.x0) / h));
          const int ck
            = static_cast<int>(std::floor((sz + t * c.branch.z - grid.z0) / h));
          if (ci < 0 || ck < 0 || ci >= static_cast<int>(grid.nx)
              || ck >= static_cast<int>(grid.nz))
            continue;
          const unsigned int cell = ci + grid.nx * ck;
          for (unsigned int q = 0; q < 4; ++q)
          {
            const Sum which = static_cast<Sum>(C_xx + q);
            if (i_mobile)
              sum(grains.species[c.i], which, cell)
                += share_i * length * tensor[q];
            if (j_mobile)
              sum(grains.species[c.j], which, cell)
                += (1. - share_i) * length * tensor[q];
          }
        }
      }
    }



    void
    GridAverage::add(const GridAverage &other)
    {
      samples += other.samples;
      for (unsigned int s = 0; s < n_species; ++s)
        for (unsigned int k = 0; k < sums[s].size(); ++k)
          sums[s][k] += other.sums[s][k];
    }



    GridProfiles
    GridAverage::profiles() const
    {
      GridProfiles p;
      p.grid                   = grid;
      p.n_samples              = samples;
      const unsigned int n     = grid.nx * grid.nz;
      const double       norm  = samples * grid.cell_volume();
      const auto         ratio = [](const double a, const double b)
      {
        return b > 0. ? a / b : 0.;
      };
      const std::vector<double> zero(n, 0.);
      p.species_fraction.assign(n_species, zero);
      p.concentration      = p.species_fraction;
      p.species_velocity_x = p.species_fraction;
      p.species_velocity_z = p.species_fraction;
      for (auto *field : {&p.contact_xx,
                          &p.contact_xz,
                          &p.contact_zx,
                          &p.contact_zz,
                          &p.kinetic_xx,
                          &p.kinetic_xz,
                          &p.kinetic_zz})
        field->assign(n_species, zero);
      for (unsigned int c = 0; c < n; ++c)
      {
        double v = 0., vx = 0., vz = 0., v2 = 0.;
        for (unsigned int s = 0; s < n_species; ++s)
        {
          v += sum(s, V, c);
          vx += sum(s, V_ux, c);
          vz += sum(s, V_uz, c);
          v2 += sum(s, V_u2, c);
          p.species_fraction[s][c]   = ratio(sum(s, V, c), norm);
          p.species_velocity_x[s][c] = ratio(sum(s, V_ux, c), sum(s, V, c));
          p.species_velocity_z[s][c] = ratio(sum(s, V_uz, c), sum(s, V, c));
        }
        for (unsigned int s = 0; s < n_species; ++s)
          p.concentration[s][c] = ratio(sum(s, V, c), v);
        const double ux = ratio(vx, v), uz = ratio(vz, v);
        p.solids_fraction.push_back(ratio(v, norm));
        p.velocity_x.push_back(ux);
        p.velocity_z.push_back(uz);
        // the mean velocity's y component is zero by symmetry of the thin
        // periodic drum
        p.temperature.push_back(
          v > 0. ? std::max(0., (v2 / v - ux * ux - uz * uz) / 3.) : 0.);
        for (unsigned int s = 0; s < n_species; ++s)
        {
          const auto stress = [&](const Sum which)
          {
            return samples > 0 ? sum(s, which, c) / norm : 0.;
          };
          p.contact_xx[s][c] = stress(C_xx);
          p.contact_xz[s][c] = stress(C_xz);
          p.contact_zx[s][c] = stress(C_zx);
          p.contact_zz[s][c] = stress(C_zz);
          // about the time-averaged mixture velocity (ux, uz): sum m (u_a -
          // ux_a)(u_b - ux_b) from the raw moments (seed 001 (B1))
          const double m = stress(M), px = stress(M_ux), pz = stress(M_uz);
          p.kinetic_xx[s][c] = stress(M_uxux) - 2. * ux * px + m * ux * ux;
          p.kinetic_xz[s][c] = stress(M_uxuz) - ux * pz - px * uz + m * ux * uz;
          p.kinetic_zz[s][c] = stress(M_uzuz) - 2. * uz * pz + m * uz * uz;
        }
      }
      return p;
    }



    io::NamedColumns
    GridProfiles::columns() const
    {
      std::vector<double> x, z;
      for (unsigned int k = 0; k < grid.nz; ++k)
        for (unsigned int i = 0; i < grid.nx; ++i)
        {
          x.push_back(grid.x0 + (i + 0.5) * grid.size);
          z.push_back(grid.z0 + (k + 0.5) * grid.size);
        }
      std::vector<std::pair<std::string, std::vector<double>>> out{
        {"x", x},
        {"z", z},
        {"f", solids_fraction},
        {"u_x", velocity_x},
        {"u_z", velocity_z},
        {"T", temperature}};
      const std::vector<
        std::pair<std::string, const std::vector<std::vector<double>> *>>
                         stresses{{"sigma_c_xx", &contact_xx},
                 {"sigma_c_xz", &contact_xz},
                 {"sigma_c_zx", &contact_zx},
                 {"sigma_c_zz", &contact_zz},
                 {"sigma_k_xx", &kinetic_xx},
                 {"sigma_k_xz", &kinetic_xz},
                 {"sigma_k_zz", &kinetic_zz}};
      const unsigned int n_species = species_fraction.size();
      // the mixture's: the sums over the species
      for (const auto &[name, field] : stresses)
      {
        std::vector<double> total(x.size(), 0.);
        for (unsigned int s = 0; s < field->size(); ++s)
          for (unsigned int c = 0; c < total.size(); ++c)
            total[c] += (*field)[s][c];
        out.emplace_back(name, total);
      }
      for (unsigned int s = 0; s < n_species; ++s)
      {
        const std::string suffix = "_" + std::to_string(s);
        out.emplace_back("f" + suffix, species_fraction[s]);
        out.emplace_back("phi" + suffix, concentration[s]);
        out.emplace_back("u_x" + suffix, species_velocity_x[s]);
        out.emplace_back("u_z" + suffix, species_velocity_z[s]);
        for (const auto &[name, field] : stresses)
          out.emplace_back(name + suffix,
                           s < field->size()
                             ? (*field)[s]
                             : std::vector<double>(x.size(), 0.));
      }
      return out;
    }
  } // namespace dem
} // namespace grainflow
