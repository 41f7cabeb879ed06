#ifndef grainflow_dem_dem_parameters_h
#define grainflow_dem_dem_parameters_h

#include <grainflow/dem/coarse_graining.h>
#include <grainflow/dem/contact_law.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// `grainflow dem` samples its profiles and series every millisecond
    /// (of simulated time, to within a step)
    inline constexpr double sample_interval = 1e-3;

    /// One species of the DEM mixture (PHYSICS.md section 4)
    struct SpeciesParameters
    {
      double   diameter;        ///< mean diameter [m]
      double   volume_fraction; ///< share of the grain volume
      Material material;
    };

    /// The systems `grainflow dem` builds (doc/dem.md, "Scenes")
    enum class DemScene
    {
      /// periodic along x (down the slope) and y, a rough base of frozen
      /// grains, gravity g (sin theta, 0, -cos theta) (seed 003 chute)
      inclined_chute,
      /// periodic along x (down, with gravity) and y, rough walls of frozen
      /// grains at z = 0 and z = gap (seed 001)
      vertical_chute,
      /// a circular drum about the y axis, periodic along it (thin drum,
      /// seeds 003/004), smooth rotating wall with friction, gravity -z
      rotating_drum
    };

    /// The drum of the `rotating drum` scene (seed 003 section 3)
    struct DrumParameters
    {
      double       radius;
      double       thickness;        ///< periodic length along the axis
      double       fill_fraction;    ///< of the drum's area, at f = 0.6
      double       angular_velocity; ///< [rad/s], about +y
      unsigned int grid_cells;       ///< of the 2D grid, per drum diameter
      unsigned int surface_bins;     ///< for the dynamic angle
      unsigned int segregation_bins; ///< across the layer, for S(t)
    };

    /**
     * The `DEM` section of a `grainflow dem` parameter file: the mixture,
     * the contact law, the scene (inclined chute, vertical chute or rotating
     * drum), the time step and the output.
     */
    struct DemParameters
    {
      DemScene                       scene;
      std::vector<SpeciesParameters> species;
      double                         polydispersity;
      ContactCoefficients            contact;
      Material                       base_material;
      double                         angle;  ///< [rad]
      double                         length; ///< along x [m]
      double                         width;  ///< along y [m]
      double                         depth;  ///< bed depth at f = 0.6 [m]
      /// vertical chute: the distance between the walls' lattice planes
      /// and the mean solids fraction between them (seed 001's <f>)
      double         gap;
      double         mean_solids_fraction;
      DrumParameters drum;
      double         gravity;
      double         time_step_fraction; ///< of t_Rayleigh
      double         end_time;
      double         averaging_start;
      unsigned int   slabs;
      double         window;        ///< of the windowed profiles [s]
      ContactSplit   contact_split; ///< of the partial stresses
      double         msd_span;      ///< longest MSD lag [s]
      bool           write_hdf5;    ///< dem_profiles.h5 too
      unsigned int   seed;
      /// insertion: species mixed at random, or stacked in bands in the
      /// order of the mixture from the base up (seed 002's segregated start)
      bool layered;
      /// alpha(t) is taken relative to the centres at this time [s]
      double       alpha_reference;
      unsigned int threads;
      /// the neighbour list's skin over the smallest grain diameter
      double skin_fraction;
      /// the grains stored in the list's cell order at each build
      bool        spatial_sort = true;
      std::string directory;
      /// another code's dumps to sample instead of stepping (DumpReader),
      /// and its time step
      std::string grains_dump, contacts_dump;
      double      dump_time_step = 0.;
      /// the whole parameter file as parsed, written next to the output
      /// (dem_parameters.prm) so that `grainflow calibrate` knows the run
      std::string echo;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      /// parse and check; throws InputError naming the entry
      static DemParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /// "inclined chute", "vertical chute", "rotating drum"
    std::string
    scene_name(const DemScene scene);
    /**
     * Throw InputError on the scene's size entry when its grains (the
     * solids volume over the grains' volumes, plus the rough base) would
     * exceed the machine's available memory (core/resource_limits.h).
     * Called when a DEM runs or is checked, before any grain is made; not
     * when a run's parameters are read back (calibrate reads runs made on
     * other machines).
     */
    void
    require_scene_fits_memory(const DemParameters &p);
  } // namespace dem
} // namespace grainflow

#endif
