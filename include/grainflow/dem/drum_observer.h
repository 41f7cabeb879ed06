#ifndef grainflow_dem_drum_observer_h
#define grainflow_dem_drum_observer_h

#include <grainflow/dem/dem_parameters.h>
#include <grainflow/dem/dem_system.h>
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
      /// the surface line's distance from the axis (SurfaceLine) [m]
      double surface_offset;
      /// mean squared distance of each species' grains from the axis [m^2]
      /// (the continuum's radial moment)
      std::vector<double> radial_moment;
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

    /// The least-squares line of surface_angle moved up by the top grains'
    /// mean radius: the line through their tops, the bed's surface
    struct SurfaceLine
    {
      /// its inclination [rad] in the x-z plane (direction (cos a, sin a))
      double inclination;
      /// its signed distance from the axis along the normal (-sin a, cos a)
      double offset;
    };

    /// the line of surface_angle; NaN with fewer than two bins occupied
    SurfaceLine
    surface_line(const Particles   &grains,
                 const double       radius,
                 const unsigned int bins);

    /**
     * What `grainflow dem` measures in the rotating drum: every sample the
     * dynamic angle and each species' mean distance from the axis (the
     * radial pattern: large grains to the periphery, seed 003 figure 3),
     * the 2D grid profiles averaged from the averaging start and per time
     * window, and S(t) of species 0 (seed 003 (4.1)) with its fit (4.2):
     * each window's dense cells (f >= 0.45) binned by their centres in
     * drum_layer_window about the window's mean surface line, the window a
     * continuum drum bins its field in.
     */
    class DrumObserver
    {
    public:
      explicit DrumObserver(const DemParameters &parameters);

      /// the grains and the contacts the system recorded at its last step
      void
      add_sample(const DemSystem &system, const double time);
      /// the last window's profiles, S(t) and its fit
      void
      finish();

      std::vector<DrumState>                       series;
      GridProfiles                                 grid;
      std::vector<std::pair<double, GridProfiles>> windows;
      /// the mean angle [deg] and surface line of each window's samples
      std::vector<double>                    window_angle;
      std::vector<SurfaceLine>               window_line;
      std::vector<std::pair<double, double>> segregation;
      transport::ExponentialFit              segregation_fit;

      /// dem_grid.csv, dem_grid_windows.csv, dem_drum.csv,
      /// dem_segregation.csv
      void
      write(const std::string &directory) const;

    private:
      DemParameters p;
      /// the current sample, reused (cleared) every sample
      GridAverage steady, window, sample;
      double      window_start = 0., angle_sum = 0., inclination_sum = 0.,
             offset_sum        = 0.;
      unsigned int angle_count = 0;

      /// close the current window's sums at `time`
      void
      close_window(const double end);
    };
  } // namespace dem
} // namespace grainflow

#endif
