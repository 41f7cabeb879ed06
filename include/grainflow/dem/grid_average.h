#ifndef grainflow_dem_grid_average_h
#define grainflow_dem_grid_average_h

#include <grainflow/dem/coarse_graining.h>
#include <grainflow/dem/particles.h>

#include <grainflow/io/csv_table.h>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// Square cells in the x-z plane, nx by nz of side `size` from (x0, z0),
    /// each a column through the periodic `depth` along y (the thin drum)
    struct Grid2D
    {
      double       x0, z0, size;
      unsigned int nx, nz;
      double       depth;

      double
      cell_volume() const
      {
        return size * size * depth;
      }
    };

    /**
     * The volume of a sphere (centre c, radius r) in the column x0 <= x <=
     * x1, z0 <= z <= z1 (all y): exact along z (sphere_volume_between); the
     * share across x integrated over the z range by 8-point Gauss-Legendre
     * in the polar angle (z = c_z + r sin t, the integrand then smooth), each
     * disc section's strip x0..x1 in closed form. The shares of a row of
     * cells that covers the sphere's x extent add up to the exact slab
     * volume.
     */
    double
    sphere_volume_in_column(const Vector3 &c,
                            const double   r,
                            const double   x0,
                            const double   x1,
                            const double   z0,
                            const double   z1);

    /// the same for the row of cells edges[m] <= x <= edges[m + 1], z0 <= z
    /// <= z1 (m < n_cells) into volumes[m], each as sphere_volume_in_column
    /// gives it, bit for bit: the row's cells share the quadrature in z and
    /// each inner edge's strip
    void
    sphere_volumes_in_row(const Vector3     &c,
                          const double       r,
                          const double      *edges,
                          const unsigned int n_cells,
                          const double       z0,
                          const double       z1,
                          double            *volumes);

    /// Time-averaged fields on the grid, per cell (index i + nx k)
    struct GridProfiles : public io::ColumnTable
    {
      Grid2D              grid;
      std::vector<double> solids_fraction;
      /// volume-weighted mean velocity (x, z components)
      std::vector<double> velocity_x, velocity_z;
      /// (<|u|^2> - |<u>|^2) / 3 about the cell's time-mean velocity
      /// (Reynolds decomposition, seed 001 section IV)
      std::vector<double> temperature;
      /// per species: f_s, phi_s = f_s / f, velocity
      std::vector<std::vector<double>> species_fraction, concentration,
        species_velocity_x, species_velocity_z;
      /// per species, the in-plane components of the partial contact stress
      /// (a, b) = sum F_a l_b / V (seed 003 (3.4)-(3.7)) and of the kinetic
      /// stress rho_s f_s <(v - v_bar)_a (v - v_bar)_b> about the cell's
      /// time-averaged mixture velocity (seed 001 (B1)); positive in
      /// compression
      std::vector<std::vector<double>> contact_xx, contact_xz, contact_zx,
        contact_zz, kinetic_xx, kinetic_xz, kinetic_zz;
      unsigned int n_samples = 0;

      /// one value per cell: x, z, f, u_x, u_z, T, the mixture's stresses
      /// sigma_c_xx, sigma_c_xz, sigma_c_zx, sigma_c_zz, sigma_k_xx,
      /// sigma_k_xz, sigma_k_zz; then per species s f_s, phi_s, u_x_s,
      /// u_z_s and the same stresses suffixed _s
      io::NamedColumns
      columns() const override;
    };

    /**
     * Sums over samples of the mobile grains' volume in each cell they reach
     * (sphere_volume_in_column), their volume-weighted velocity and squared
     * speed, their mass-weighted velocity and its second moments, per
     * species: the 2D coarse graining of the drum (seed 003 section 3: each
     * grain counted by its part in the bin); and, from a system's recorded
     * contacts, the partial contact stresses: each contact's F (x) l shared
     * between the species by `split` (as partial_contact_stress) and among
     * the cells by the part of its branch, projected on the grid's plane,
     * in each (a contact with a wall belongs to the mobile grain).
     */
    class GridAverage
    {
    public:
      GridAverage(const Grid2D      &grid,
                  const unsigned int n_species,
                  const ContactSplit split = ContactSplit::radius_ratio);

      /// the grains alone (no contact stress)
      void
      add_sample(const Particles &grains);
      /// the grains and the contacts the system recorded at its last step
      void
      add_sample(const DemSystem &system);
      void
      add(const GridAverage &other);
      void
      clear();
      unsigned int
      n_samples() const
      {
        return samples;
      }
      GridProfiles
      profiles() const;

    private:
      /// the sums kept per species and cell
      enum Sum : unsigned int
      {
        V,
        V_ux,
        V_uz,
        V_u2,
        M,
        M_ux,
        M_uz,
        M_uxux,
        M_uxuz,
        M_uzuz,
        C_xx,
        C_xz,
        C_zx,
        C_zz,
        n_sums
      };
      Grid2D       grid;
      unsigned int n_species;
      ContactSplit split;
      unsigned int samples = 0;
      /// [species][sum * n_cells + cell]
      std::vector<std::vector<double>> sums;
      /// a grain's row of cells: their edges along x and its volumes there
      std::vector<double> edges, row;
      /// the breakpoints of a branch along its length
      std::vector<double> breaks;

      double &
      sum(const unsigned int species, const Sum which, const unsigned int cell)
      {
        return sums[species][which * grid.nx * grid.nz + cell];
      }
      double
      sum(const unsigned int species,
          const Sum          which,
          const unsigned int cell) const
      {
        return sums[species][which * grid.nx * grid.nz + cell];
      }
      void
      add_grains(const Particles &grains);
      void
      add_contacts(const DemSystem &system);
    };
  } // namespace dem
} // namespace grainflow

#endif
