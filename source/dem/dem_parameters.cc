#include <grainflow/core/input_error.h>
#include <grainflow/core/resource_limits.h>
#include <grainflow/dem/dem_parameters.h>

#include <deal.II/base/patterns.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace grainflow
{
  namespace dem
  {
    void
    DemParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Bool;
      using dealii::Patterns::Double;
      using dealii::Patterns::Integer;
      using dealii::Patterns::List;
      prm.enter_subsection("DEM");
      prm.declare_entry("Scene",
                        "inclined chute",
                        dealii::Patterns::Selection(
                          "inclined chute|vertical chute|rotating drum"),
                        "inclined chute: periodic along x and y, rough base, "
                        "gravity at the inclination angle (seed 003); "
                        "vertical chute: periodic along x (gravity) and y, "
                        "rough walls at z = 0 and z = gap (seed 001); "
                        "rotating drum: thin drum about the y axis, periodic "
                        "along it (seeds 003/004).");
      prm.enter_subsection("Mixture");
      prm.declare_entry("Diameters",
                        "3e-3, 2e-3",
                        List(Double(0.)),
                        "Mean grain diameter of each species [m] (seed 003: "
                        "3 and 2 mm).");
      prm.declare_entry("Volume fractions",
                        "0.5, 0.5",
                        List(Double(0., 1.)),
                        "Share of the grain volume of each species; they "
                        "must add up to 1.");
      prm.declare_entry("Densities",
                        "2500, 2500",
                        List(Double(0.)),
                        "Grain density of each species [kg/m^3].");
      prm.declare_entry("Young's modulus",
                        "1e7",
                        Double(0.),
                        "E of the grains [Pa]; softened values 1e7-1e9 do "
                        "not change steady flow or segregation (seed 002 "
                        "section 3.1).");
      prm.declare_entry("Poisson ratio", "0.22", Double(0., 0.5), "nu.");
      prm.declare_entry("Polydispersity",
                        "0.1",
                        Double(0., 0.5),
                        "Half-width of the uniform spread of each "
                        "species' diameters, as a fraction of the mean "
                        "(default 10 %).");
      prm.leave_subsection();
      prm.enter_subsection("Contact");
      prm.declare_entry("Restitution",
                        "0.9",
                        Double(0., 1.),
                        "Normal coefficient of restitution e; the Tsuji "
                        "damping follows from it (PHYSICS.md section 4).");
      prm.declare_entry("Friction", "0.4", Double(0.), "Grain-grain mu.");
      prm.declare_entry("Wall friction",
                        "0.3",
                        Double(0.),
                        "Grain-wall mu of the smooth drum wall (seed 003 "
                        "table 2: 0.3 against steel); the rough walls of the "
                        "chutes are frozen grains and take DEM/Contact/"
                        "Friction.");
      prm.leave_subsection();
      prm.enter_subsection("Chute");
      prm.declare_entry("Inclination angle",
                        "24",
                        Double(0., 60.),
                        "theta [deg].");
      prm.declare_entry("Length",
                        "0.03",
                        Double(0.),
                        "Periodic length along x [m].");
      prm.declare_entry("Width",
                        "0.015",
                        Double(0.),
                        "Periodic width along y [m].");
      prm.declare_entry("Initial arrangement",
                        "mixed",
                        dealii::Patterns::Selection("mixed|layered"),
                        "mixed: the species placed at random; layered: "
                        "stacked in bands in the order of DEM/Mixture from "
                        "the base up (seed 002's segregated start; the "
                        "default mixture has its large grains below).");
      prm.declare_entry("Depth",
                        "0.03",
                        Double(0.),
                        "Depth of the bed at a solids fraction of 0.6 [m]; "
                        "sets the number of grains.");
      prm.declare_entry("Gravity",
                        "9.81",
                        Double(0.),
                        "g [m/s^2], of every scene.");
      prm.leave_subsection();
      prm.enter_subsection("Vertical chute");
      prm.declare_entry("Gap",
                        "0.05",
                        Double(0.),
                        "Distance between the two rough walls [m] (seed "
                        "001: 50 mm); the periodic length along the flow and "
                        "the width are DEM/Chute/Length and Width.");
      prm.declare_entry("Mean solids fraction",
                        "0.6",
                        Double(0., 0.62),
                        "<f> between the mean tops of the walls' grains: "
                        "sets the number of grains (seed 001: 0.2-0.6).");
      prm.leave_subsection();
      prm.enter_subsection("Drum");
      prm.declare_entry("Radius",
                        "0.036",
                        Double(0.),
                        "R [m] (seed 003: 72 mm diameter).");
      prm.declare_entry("Thickness",
                        "0.03",
                        Double(0.),
                        "Periodic length along the axis [m] (seed 003: 30 "
                        "mm).");
      prm.declare_entry("Fill fraction",
                        "0.5",
                        Double(0., 1.),
                        "Share of the drum's cross-section the bed fills at "
                        "a solids fraction of 0.6.");
      prm.declare_entry("Rotation rate",
                        "16",
                        Double(0.),
                        "[rpm] about +y (seed 003: 16 rpm); the wall's "
                        "friction is DEM/Contact/Wall friction.");
      prm.declare_entry("Grid cells",
                        "36",
                        Integer(2),
                        "Cells of the 2D coarse-graining grid across the "
                        "drum's diameter, each way (dem_grid.csv).");
      prm.declare_entry("Surface bins",
                        "15",
                        Integer(2),
                        "Vertical bins across the drum whose top grains "
                        "give the dynamic angle by a least-squares line "
                        "(seed 003 figure 1).");
      prm.declare_entry("Segregation bins",
                        "18",
                        Integer(2),
                        "Bins along the normal of the surface, from the "
                        "surface line to the wall, in the central 1/7 of "
                        "the chord, for S(t) (seed 003 (4.1)); the same "
                        "window as a continuum drum's with Transport/Bins "
                        "the same.");
      prm.leave_subsection();
      prm.enter_subsection("Time stepping");
      prm.declare_entry("Time step",
                        "0.1",
                        Double(0.),
                        "As a fraction of the Rayleigh time of the smallest "
                        "grains; at most 0.2 (PHYSICS.md section 4).");
      prm.declare_entry("End time", "1", Double(0.), "[s].");
      prm.declare_entry("Averaging start",
                        "0.5",
                        Double(0.),
                        "Profiles are averaged from this time to the end [s].");
      prm.declare_entry("Random seed", "1", Integer(0), "Of the insertion.");
      prm.declare_entry("Threads",
                        "1",
                        Integer(1),
                        "Threads sharing the step: each integrates its share "
                        "of the grains and evaluates its share of the "
                        "contacts (the result changes with them only in "
                        "the order of the force sums).");
      prm.declare_entry("Neighbour skin",
                        "0.1",
                        Double(0.),
                        "The neighbour list holds the pairs within their "
                        "contact distance plus this fraction of the "
                        "smallest grain diameter, and is rebuilt once a "
                        "grain has moved by half of it.");
      prm.declare_entry("Sort grains in space",
                        "true",
                        Bool(),
                        "At every neighbour-list build, store the grains in "
                        "the order of the search's cells, so that a grain's "
                        "partners lie near it in memory (doc/dem.md: what "
                        "it gains, on one thread and on two).");
      prm.leave_subsection();
      prm.enter_subsection("Dumps");
      prm.declare_entry("Grains",
                        "",
                        dealii::Patterns::Anything(),
                        "A LAMMPS/LIGGGHTS `dump custom` of id type radius x "
                        "y z vx vy vz (sorted by id): given with Contacts, "
                        "`grainflow dem` samples these states instead of "
                        "stepping its own scene (the scene's parameters "
                        "still describe the box, the species and gravity; "
                        "type t is species t - 1, a higher type frozen).");
      prm.declare_entry("Contacts",
                        "",
                        dealii::Patterns::Anything(),
                        "The `dump local` of compute pair/gran/local pos id "
                        "force written at the same steps as Grains.");
      prm.declare_entry("Time step",
                        "0",
                        Double(0.),
                        "The dumping code's time step [s]: a frame's time is "
                        "its timestep times this.");
      prm.leave_subsection();
      prm.enter_subsection("Output");
      prm.declare_entry("Directory",
                        "output/dem",
                        dealii::Patterns::DirectoryName(),
                        "Where the run writes.");
      prm.declare_entry("Slabs",
                        "20",
                        Integer(1),
                        "Slabs across the depth for the profiles.");
      prm.declare_entry("Window",
                        "0.1",
                        Double(0.),
                        "Duration of the time windows of dem_windows.csv "
                        "[s] (S(t), the early-time fluxes of `grainflow "
                        "calibrate`); 0: no windows.");
      prm.declare_entry("Contact split",
                        "radius ratio",
                        dealii::Patterns::Selection(contact_split_names()),
                        "How a contact between two species is shared in the "
                        "partial stresses: r_i/(r_i + r_j) (seed 003), "
                        "r_i^3/(r_i^3 + r_j^3) (seed 002) or equally (seed "
                        "001).");
      prm.declare_entry("HDF5",
                        "true",
                        dealii::Patterns::Bool(),
                        "Also write the profiles, windows, S(t) and MSD to "
                        "dem_profiles.h5.");
      prm.declare_entry("Alpha reference time",
                        "0.3",
                        Double(0.),
                        "alpha(t) of a layered start (seed 002 (11)) is "
                        "taken relative to the species' centres at this time "
                        "[s], when the grains have landed.");
      prm.declare_entry("MSD lag",
                        "0.05",
                        Double(0.),
                        "Longest lag of the mean-square displacement across "
                        "the bed, dem_msd.csv [s], from the averaging start.");
      prm.leave_subsection();
      prm.leave_subsection();
    }



    void
    require_scene_fits_memory(const DemParameters &p)
    {
      // one smallest grain per d^2 of the rough base (two walls for the
      // vertical chute)
      double per_volume = 0., smallest = p.species.front().diameter;
      for (const auto &s : p.species)
      {
        per_volume += s.volume_fraction
                      / (pi / 6. * s.diameter * s.diameter * s.diameter);
        smallest = std::min(smallest, s.diameter);
      }
      const double base = p.length * p.width / (smallest * smallest);
      if (p.scene == DemScene::inclined_chute)
        require_grains_fit_memory(0.6 * p.length * p.width * p.depth
                                      * per_volume
                                    + base,
                                  "DEM/Chute/Length");
      else if (p.scene == DemScene::vertical_chute)
        require_grains_fit_memory(p.mean_solids_fraction * p.length * p.width
                                      * p.gap * per_volume
                                    + 2. * base,
                                  "DEM/Vertical chute/Gap");
      else
        require_grains_fit_memory(0.6 * p.drum.fill_fraction * pi
                                    * p.drum.radius * p.drum.radius
                                    * p.drum.thickness * per_volume,
                                  "DEM/Drum/Radius");
    }



    DemParameters
    DemParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      DemParameters      p;
      std::ostringstream echo;
      prm.print_parameters(echo, dealii::ParameterHandler::ShortPRM);
      p.echo = echo.str();
      prm.enter_subsection("DEM");
      const std::string scene = prm.get("Scene");
      p.scene = scene == "vertical chute"  ? DemScene::vertical_chute
                : scene == "rotating drum" ? DemScene::rotating_drum
                                           : DemScene::inclined_chute;
      prm.enter_subsection("Mixture");
      const auto diameters = dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get("Diameters")));
      const auto fractions = dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get("Volume fractions")));
      const auto densities = dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get("Densities")));
      const double E   = prm.get_double("Young's modulus"),
                   nu  = prm.get_double("Poisson ratio");
      p.polydispersity = prm.get_double("Polydispersity");
      prm.leave_subsection();
      const std::string mixture = "DEM/Mixture/";
      require_input(fractions.size() == diameters.size(),
                    mixture + "Volume fractions",
                    "give one fraction per diameter");
      require_input(densities.size() == diameters.size(),
                    mixture + "Densities",
                    "give one density per diameter");
      double sum = 0.;
      for (const double f : fractions)
        sum += f;
      require_input(std::abs(sum - 1.) < 1e-9,
                    mixture + "Volume fractions",
                    "the fractions add up to " + std::to_string(sum)
                      + ", not 1");
      for (unsigned int s = 0; s < diameters.size(); ++s)
      {
        require_input(diameters[s] > 0.,
                      mixture + "Diameters",
                      "diameters must be positive");
        require_input(densities[s] > 0.,
                      mixture + "Densities",
                      "densities must be positive");
        p.species.push_back(
          {diameters[s], fractions[s], {E, nu, densities[s]}});
      }
      prm.enter_subsection("Contact");
      p.contact.restitution      = prm.get_double("Restitution");
      p.contact.friction         = prm.get_double("Friction");
      p.contact.wall_restitution = p.contact.restitution;
      p.contact.wall_friction    = prm.get_double("Wall friction");
      require_input(p.contact.restitution > 0.,
                    "DEM/Contact/Restitution",
                    "e must be positive (e = 0 needs infinite damping)");
      prm.leave_subsection();
      p.base_material = p.species.back().material;
      prm.enter_subsection("Chute");
      p.angle   = prm.get_double("Inclination angle") * pi / 180.;
      p.length  = prm.get_double("Length");
      p.width   = prm.get_double("Width");
      p.depth   = prm.get_double("Depth");
      p.layered = prm.get("Initial arrangement") == "layered";
      p.gravity = prm.get_double("Gravity");
      prm.leave_subsection();
      double largest = 0.;
      for (const auto &s : p.species)
        largest = std::max(largest, s.diameter * (1. + p.polydispersity));
      if (p.scene == DemScene::inclined_chute)
        require_input(p.depth > 0.,
                      "DEM/Chute/Depth",
                      "the bed must have a positive depth");
      prm.enter_subsection("Vertical chute");
      p.gap                  = prm.get_double("Gap");
      p.mean_solids_fraction = prm.get_double("Mean solids fraction");
      prm.leave_subsection();
      if (p.scene == DemScene::vertical_chute)
      {
        require_input(p.gap > 6. * largest,
                      "DEM/Vertical chute/Gap",
                      "the walls must be more than 6 grain diameters apart");
        require_input(p.mean_solids_fraction > 0.,
                      "DEM/Vertical chute/Mean solids fraction",
                      "<f> must be positive");
      }
      prm.enter_subsection("Drum");
      p.drum.radius           = prm.get_double("Radius");
      p.drum.thickness        = prm.get_double("Thickness");
      p.drum.fill_fraction    = prm.get_double("Fill fraction");
      p.drum.angular_velocity = prm.get_double("Rotation rate") * 2. * pi / 60.;
      p.drum.grid_cells       = prm.get_integer("Grid cells");
      p.drum.surface_bins     = prm.get_integer("Surface bins");
      p.drum.segregation_bins = prm.get_integer("Segregation bins");
      prm.leave_subsection();
      if (p.scene == DemScene::rotating_drum)
      {
        require_input(p.drum.fill_fraction > 0. && p.drum.fill_fraction < 1.,
                      "DEM/Drum/Fill fraction",
                      "the fill fraction must lie in (0, 1)");
        require_input(p.drum.radius > 5. * largest,
                      "DEM/Drum/Radius",
                      "the drum must be more than 10 grain diameters across");
        require_input(p.drum.thickness > 3. * largest,
                      "DEM/Drum/Thickness",
                      "the periodic thickness must exceed 3 grain diameters");
        // Froude number omega^2 R / g: at 1 the bed centrifuges
        const double froude = p.drum.angular_velocity * p.drum.angular_velocity
                              * p.drum.radius / p.gravity;
        require_input(froude < 1.,
                      "DEM/Drum/Rotation rate",
                      "omega^2 R / g = " + std::to_string(froude)
                        + ": at 1 or more the grains centrifuge");
      }
      // the periodic search meets a pair through one image only
      if (p.scene != DemScene::rotating_drum)
      {
        require_input(p.length > 3. * largest,
                      "DEM/Chute/Length",
                      "the periodic length must exceed 3 grain diameters");
        require_input(p.width > 3. * largest,
                      "DEM/Chute/Width",
                      "the periodic width must exceed 3 grain diameters");
      }
      prm.enter_subsection("Time stepping");
      p.time_step_fraction = prm.get_double("Time step");
      p.end_time           = prm.get_double("End time");
      p.averaging_start    = prm.get_double("Averaging start");
      p.seed               = prm.get_integer("Random seed");
      p.threads            = prm.get_integer("Threads");
      p.skin_fraction      = prm.get_double("Neighbour skin");
      p.spatial_sort       = prm.get_bool("Sort grains in space");
      prm.leave_subsection();
      require_input(p.time_step_fraction > 0. && p.time_step_fraction <= 0.2,
                    "DEM/Time stepping/Time step",
                    "the step must be a fraction in (0, 0.2] of the Rayleigh "
                    "time (PHYSICS.md section 4); got "
                      + std::to_string(p.time_step_fraction));
      // profiles are sampled every millisecond
      require_input(p.averaging_start + 1e-3 <= p.end_time,
                    "DEM/Time stepping/Averaging start",
                    "the averaging must start at least 1 ms (one sample) "
                    "before the end time");
      prm.enter_subsection("Dumps");
      p.grains_dump    = prm.get("Grains");
      p.contacts_dump  = prm.get("Contacts");
      p.dump_time_step = prm.get_double("Time step");
      prm.leave_subsection();
      require_input(p.grains_dump.empty() == p.contacts_dump.empty(),
                    "DEM/Dumps/Contacts",
                    "the grains' and the contacts' dumps go together");
      require_input(p.grains_dump.empty() || p.dump_time_step > 0.,
                    "DEM/Dumps/Time step",
                    "the dumps need the time step they count steps in");
      prm.enter_subsection("Output");
      p.directory       = prm.get("Directory");
      p.slabs           = prm.get_integer("Slabs");
      p.window          = prm.get_double("Window");
      p.contact_split   = contact_split_from_name(prm.get("Contact split"));
      p.msd_span        = prm.get_double("MSD lag");
      p.write_hdf5      = prm.get_bool("HDF5");
      p.alpha_reference = prm.get_double("Alpha reference time");
      prm.leave_subsection();
      // profiles are sampled every millisecond
      require_input(p.window == 0. || p.window >= 1e-3,
                    "DEM/Output/Window",
                    "a window must hold at least one sample (1 ms)");
      require_input(p.msd_span >= 2e-3,
                    "DEM/Output/MSD lag",
                    "the lag must span at least two samples (2 ms)");
      prm.leave_subsection();
      return p;
    }



    std::string
    scene_name(const DemScene scene)
    {
      switch (scene)
      {
        case DemScene::vertical_chute:
          return "vertical chute";
        case DemScene::rotating_drum:
          return "rotating drum";
        default:
          return "inclined chute";
      }
    }
  } // namespace dem
} // namespace grainflow
