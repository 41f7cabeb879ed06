#ifndef grainflow_calibration_layer_profile_h
#define grainflow_calibration_layer_profile_h

#include <grainflow/dem/dem_parameters.h>
#include <grainflow/io/csv_table.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace calibration
  {
    /**
     * A DEM profile across a flowing layer, what the closure fits read: a
     * chute's slabs, or a drum's bins along the surface's normal in the
     * central 1/7 of its chord. z is the height across the layer (up, out
     * of the bed), u the velocity along the flow, sigma_xz and sigma_zz the
     * total shear and normal stress on planes of constant z (contact and
     * kinetic), sigma_k the normal kinetic stress; phi, psi_k, psi_c and
     * the segregation flux across the layer of the tracked species.
     */
    struct LayerProfile
    {
      std::vector<double> z, f, u, sigma_xz, sigma_zz, sigma_k;
      std::vector<double> phi, psi_k, psi_c, flux; // tracked species
      std::vector<double> d_mix, rho_mix;
      /// the material densities of the tracked species and of the other
      /// one (binary mixtures)
      double rho_tracked = 0., rho_other = 0.;
      /// gravity's component along z (-g cos of the inclination)
      double gravity_normal = 0.;
      /// the bins the fits use (select_bulk and, in a drum, the flowing
      /// layer)
      std::vector<unsigned int> bulk;
      /// a drum's: the bulk ends where the flowing layer does
      bool flowing_layer_only = false;

      double
      h() const
      {
        return z[1] - z[0];
      }
      /// d/dz of `v` at slab k: central inside, one-sided at the ends
      double
      derivative(const std::vector<double> &v, const unsigned int k) const
      {
        const unsigned int a = k > 0 ? k - 1 : k,
                           b = std::min<unsigned int>(k + 1, z.size() - 1);
        return (v[b] - v[a]) / (z[b] - z[a]);
      }
    };

    /**
     * The profiles of a rotating-drum DEM run across its flowing layer:
     * each grid (rows [begin, end) of a dem_grid.csv or one window of
     * dem_grid_windows.csv) binned by its cells' centres in
     * drum_layer_window (the window of S(t)) about the mean surface line of
     * the samples of dem_drum.csv from `start` to `end` time, in
     * `DEM/Drum/Segregation bins` bins; the tensors rotated into the
     * surface's frame (t along the surface, n = z across it). Each bin's
     * values are the means of its cells' (f, stresses) and the
     * volume-weighted means of their velocities.
     */
    LayerProfile
    drum_layer_profile(const io::CsvTable       &grid,
                       const unsigned int        begin,
                       const unsigned int        end,
                       const io::CsvTable       &drum,
                       const double              start,
                       const double              stop,
                       const dem::DemParameters &parameters,
                       const unsigned int        tracked_species);
  } // namespace calibration
} // namespace grainflow

#endif
