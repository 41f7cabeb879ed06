#ifndef grainflow_dem_drum_observer_h
#define grainflow_dem_drum_observer_h

#include <grainflow/dem/dem_parameters.h>
#include <grainflow/dem/grid_average.h>
#include <grainflow/transport/segregation_measures.h>

#include <string>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// One sample of the drum's bulk state
    struct DrumState
    {
      double time;
      /// dynamic angle of the surface [deg] (surface_angle)
      double angle;
      /// mean distance of each species' grains from the drum's axis [m]
      std::vector<double> radial_distance;
    };

    /**
     * The dynamic angle of the free surface [deg]: the centres of the
     * highest grain in each of `bins` equal vertical bins across the drum,
     * fitted by a least-squares line (seed 003 figure 1); positive where the
     * surface falls in the direction the drum's bottom moves (the bed
     * climbs the rising wall). NaN with fewer than two bins occupied.
     */
    double
    surface_angle(const Particles   &grains,
                  const double       radius,
                  const unsigned int bins,
                  const double       angular_velocity);

    /**
     * What `grainflow dem` measures in the rotating drum: every sample the
     * dynamic angle and each species' mean distance from the axis (the
     * radial pattern: large grains to the periphery, seed 003 figure 3),
     * the 2D grid profiles averaged from the averaging start and per time
     * window, and S(t) of species 0 over the dense cells of the central 1/7
     * of the drum across its surface (seed 003 (4.1)) with its fit (4.2).
     */
    class DrumObserver
    {
    public:
      explicit DrumObserver(const DemParameters &parameters);

      void
      add_sample(const Particles &grains, const double time);
      /// the last window's profiles, S(t) and its fit
      void
      finish();

      std::vector<DrumState>                       series;
      GridProfiles                                 grid;
      std::vector<std::pair<double, GridProfiles>> windows;
      /// the mean angle of each window's samples
      std::vector<double>                    window_angle;
      std::vector<std::pair<double, double>> segregation;
      transport::ExponentialFit              segregation_fit;

      /// dem_grid.csv, dem_grid_windows.csv, dem_drum.csv,
      /// dem_segregation.csv
      void
      write(const std::string &directory) const;

    private:
      DemParameters p;
      /// the current sample, reused (cleared) every sample
      GridAverage  steady, window, sample;
      double       window_start = 0., angle_sum = 0.;
      unsigned int angle_count = 0;
    };
  } // namespace dem
} // namespace grainflow

#endif
