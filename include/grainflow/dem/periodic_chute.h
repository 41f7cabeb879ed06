#ifndef grainflow_dem_periodic_chute_h
#define grainflow_dem_periodic_chute_h

#include <grainflow/dem/coarse_graining.h>
#include <grainflow/dem/dem_system.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// One species of the DEM mixture (PHYSICS.md section 4)
    struct SpeciesParameters
    {
      double   diameter;        ///< mean diameter [m]
      double   volume_fraction; ///< share of the grain volume
      Material material;
    };

    /**
     * The `DEM` section of a `grainflow dem` parameter file: the mixture,
     * the contact law, the periodic inclined chute (seed 003 style: periodic
     * along x (down the slope) and y, a rough base of frozen grains,
     * gravity g (sin theta, 0, -cos theta)), the time step and the output.
     */
    struct DemParameters
    {
      std::vector<SpeciesParameters> species;
      double                         polydispersity;
      ContactCoefficients            contact;
      Material                       base_material;
      double                         angle;  ///< [rad]
      double                         length; ///< along x [m]
      double                         width;  ///< along y [m]
      double                         depth;  ///< bed depth at f = 0.6 [m]
      double                         gravity;
      double                         time_step_fraction; ///< of t_Rayleigh
      double                         end_time;
      double                         averaging_start;
      unsigned int                   slabs;
      double                         window; ///< of the windowed profiles [s]
      ContactSplit                   contact_split; ///< of the partial stresses
      double                         msd_span;      ///< longest MSD lag [s]
      bool                           write_hdf5;    ///< dem_profiles.h5 too
      unsigned int                   seed;
      /// insertion: species mixed at random, or stacked in bands in the
      /// order of the mixture from the base up (seed 002's segregated start)
      bool layered;
      /// alpha(t) is taken relative to the centres at this time [s]
      double       alpha_reference;
      unsigned int threads;
      std::string  directory;
      /// the whole parameter file as parsed, written next to the output
      /// (dem_parameters.prm) so that `grainflow calibrate` knows the run
      std::string echo;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      /// parse and check; throws InputError naming the entry
      static DemParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * The system of the periodic chute: a base of frozen grains (diameter
     * of the smallest species, on a jittered square lattice), and the
     * mobile grains of each species (10 % polydisperse by default) placed at
     * random without overlap in a column above it, at rest.
     */
    DemSystem
    build_periodic_chute(const DemParameters &parameters);
  } // namespace dem
} // namespace grainflow

#endif
