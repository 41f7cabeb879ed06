#include <grainflow/calibration/layer_profile.h>
#include <grainflow/core/input_error.h>
#include <grainflow/core/slab_window.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace grainflow
{
  namespace calibration
  {
    namespace
    {
      /// the in-plane tensor (xx, xz, zx, zz) of `prefix` + `suffix` at a
      /// row: components (a, b) as dem_grid.csv names them
      struct PlaneTensor
      {
        double xx = 0., xz = 0., zx = 0., zz = 0.;

        /// a_i T_ij b_j
        double
        project(const double ax,
                const double az,
                const double bx,
                const double bz) const
        {
          return ax * (xx * bx + xz * bz) + az * (zx * bx + zz * bz);
        }
      };
    } // namespace



    LayerProfile
    drum_layer_profile(const io::CsvTable       &grid,
                       const unsigned int        begin,
                       const unsigned int        end,
                       const io::CsvTable       &drum,
                       const double              start,
                       const double              stop,
                       const dem::DemParameters &p,
                       const unsigned int        tracked)
    {
      // the mean surface line over the samples of [start, stop]
      const auto &t = drum.column("t"), &angle = drum.column("angle"),
                 &offset = drum.column("surface_offset");
      const double turn  = p.drum.angular_velocity >= 0. ? -1. : 1.;
      double       a_sum = 0., h_sum = 0.;
      unsigned int n_line = 0;
      for (unsigned int r = 0; r < drum.n_rows(); ++r)
        if (t[r] >= start && t[r] <= stop && std::isfinite(angle[r])
            && std::isfinite(offset[r]))
        {
          // the reported angle is positive in the sense of the rotation
          a_sum += turn * angle[r] * dem::pi / 180.;
          h_sum += offset[r];
          ++n_line;
        }
      require_input(n_line > 0,
                    "Calibration/DEM runs",
                    "dem_drum.csv has no surface line between t = "
                      + std::to_string(start) + " and " + std::to_string(stop)
                      + " s");
      const double       a = a_sum / n_line, h = h_sum / n_line;
      const double       tx = std::cos(a), tz = std::sin(a);
      const double       nx = -std::sin(a), nz = std::cos(a);
      const auto         window    = drum_layer_window(p.drum.radius, h, a);
      const unsigned int n         = p.drum.segregation_bins;
      const unsigned int n_species = p.species.size();
      const std::string  s_tr      = "_" + std::to_string(tracked);

      const auto column = [&](const std::string &name)
      {
        return grid.column(name).data();
      };
      const double *x = column("x"), *z = column("z"), *f = column("f"),
                   *ux = column("u_x"), *uz = column("u_z");
      // the columns of a tensor (contact: xx, xz, zx, zz; kinetic: xx, xz,
      // zz, symmetric)
      const auto tensor_columns
        = [&](const std::string &kind, const std::string &suffix)
      {
        const std::string             base = "sigma_" + kind + "_";
        std::array<const double *, 4> c{
          {column(base + "xx" + suffix),
           column(base + "xz" + suffix),
           column(base + (kind == "c" ? "zx" : "xz") + suffix),
           column(base + "zz" + suffix)}};
        return c;
      };
      const auto tensor_at
        = [](const std::array<const double *, 4> &c, const unsigned int r)
      {
        return PlaneTensor{c[0][r], c[1][r], c[2][r], c[3][r]};
      };
      const auto contact_all     = tensor_columns("c", ""),
                 kinetic_all     = tensor_columns("k", ""),
                 contact_tracked = tensor_columns("c", s_tr),
                 kinetic_tracked = tensor_columns("k", s_tr);
      std::vector<const double *> species_fraction;
      for (unsigned int s = 0; s < n_species; ++s)
        species_fraction.push_back(column("f_" + std::to_string(s)));
      const double *f_t_column = column("f" + s_tr),
                   *ux_t = column("u_x" + s_tr), *uz_t = column("u_z" + s_tr);

      // per bin: cells, sum f, sum f u, per species sum f_s, sum f_s u_s,
      // the tensors' projections
      std::vector<double> cells(n, 0.), f_sum(n, 0.), fu_t(n, 0.), fu_n(n, 0.),
        f_tr(n, 0.), fu_n_tr(n, 0.), shear(n, 0.), normal(n, 0.),
        kinetic(n, 0.), kinetic_tr(n, 0.), contact(n, 0.), contact_tr(n, 0.);
      std::vector<std::vector<double>> f_species(n_species,
                                                 std::vector<double>(n, 0.));
      for (unsigned int r = begin; r < end; ++r)
      {
        const unsigned int b = window.slab(dealii::Point<2>(x[r], z[r]), n);
        if (b == n)
          continue;
        cells[b] += 1.;
        f_sum[b] += f[r];
        fu_t[b] += f[r] * (tx * ux[r] + tz * uz[r]);
        fu_n[b] += f[r] * (nx * ux[r] + nz * uz[r]);
        for (unsigned int s = 0; s < n_species; ++s)
          f_species[s][b] += species_fraction[s][r];
        const double f_t = f_t_column[r];
        f_tr[b] += f_t;
        fu_n_tr[b] += f_t * (nx * ux_t[r] + nz * uz_t[r]);
        const PlaneTensor c   = tensor_at(contact_all, r),
                          k   = tensor_at(kinetic_all, r),
                          c_t = tensor_at(contact_tracked, r),
                          k_t = tensor_at(kinetic_tracked, r);
        // traction on the plane of normal n: along t (shear), along n
        shear[b] += c.project(tx, tz, nx, nz) + k.project(tx, tz, nx, nz);
        normal[b] += c.project(nx, nz, nx, nz) + k.project(nx, nz, nx, nz);
        kinetic[b] += k.project(nx, nz, nx, nz);
        kinetic_tr[b] += k_t.project(nx, nz, nx, nz);
        contact[b] += c.project(nx, nz, nx, nz);
        contact_tr[b] += c_t.project(nx, nz, nx, nz);
      }

      LayerProfile profile;
      const double depth = window.upper - window.lower;
      const auto   ratio = [](const double a, const double b)
      {
        return b != 0. ? a / b : 0.;
      };
      // every bin, so that the windows' profiles share their bins (an
      // empty bin has f = 0 and is not dense)
      for (unsigned int b = 0; b < n; ++b)
      {
        cells[b] = std::max(cells[b], 1.);
        profile.z.push_back((b + 0.5) * depth / n);
        profile.f.push_back(f_sum[b] / cells[b]);
        const double u_n = ratio(fu_n[b], f_sum[b]);
        profile.u.push_back(ratio(fu_t[b], f_sum[b]));
        profile.sigma_xz.push_back(shear[b] / cells[b]);
        profile.sigma_zz.push_back(normal[b] / cells[b]);
        profile.sigma_k.push_back(kinetic[b] / cells[b]);
        const double phi = ratio(f_tr[b], f_sum[b]);
        profile.phi.push_back(phi);
        profile.psi_k.push_back(ratio(kinetic_tr[b], kinetic[b]));
        profile.psi_c.push_back(ratio(contact_tr[b], contact[b]));
        // phi (u_tracked - u) . n
        profile.flux.push_back(phi * (ratio(fu_n_tr[b], f_tr[b]) - u_n));
        double d_mix = 0., rho_mix = 0.;
        for (unsigned int s = 0; s < n_species; ++s)
        {
          const double phi_s = ratio(f_species[s][b], f_sum[b]);
          d_mix += phi_s * p.species[s].diameter;
          rho_mix += phi_s * p.species[s].material.density;
        }
        profile.d_mix.push_back(d_mix);
        profile.rho_mix.push_back(rho_mix);
      }
      profile.rho_tracked = p.species[tracked].material.density;
      profile.rho_other   = p.species[n_species - 1 - tracked].material.density;
      profile.gravity_normal = -p.gravity * std::cos(a);
      return profile;
    }
  } // namespace calibration
} // namespace grainflow
