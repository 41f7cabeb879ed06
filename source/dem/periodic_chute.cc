#include <grainflow/core/input_error.h>
#include <grainflow/dem/periodic_chute.h>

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
      using dealii::Patterns::Double;
      using dealii::Patterns::Integer;
      using dealii::Patterns::List;
      prm.enter_subsection("DEM");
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
                        "(issue 5: 10 %).");
      prm.leave_subsection();
      prm.enter_subsection("Contact");
      prm.declare_entry("Restitution",
                        "0.9",
                        Double(0., 1.),
                        "Normal coefficient of restitution e; the Tsuji "
                        "damping follows from it (PHYSICS.md section 4).");
      prm.declare_entry("Friction", "0.4", Double(0.), "Grain-grain mu.");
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
      prm.declare_entry("Gravity", "9.81", Double(0.), "g [m/s^2].");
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
                        "Threads sharing the contact loop (the result "
                        "changes with them only in the order of the force "
                        "sums).");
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



    DemParameters
    DemParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      DemParameters      p;
      std::ostringstream echo;
      prm.print_parameters(echo, dealii::ParameterHandler::ShortPRM);
      p.echo = echo.str();
      prm.enter_subsection("DEM");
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
      p.contact.wall_friction    = p.contact.friction;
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
      require_input(p.depth > 0.,
                    "DEM/Chute/Depth",
                    "the bed must have a positive depth");
      double largest = 0.;
      for (const auto &s : p.species)
        largest = std::max(largest, s.diameter * (1. + p.polydispersity));
      // the periodic search meets a pair through one image only
      require_input(p.length > 3. * largest,
                    "DEM/Chute/Length",
                    "the periodic length must exceed 3 grain diameters");
      require_input(p.width > 3. * largest,
                    "DEM/Chute/Width",
                    "the periodic width must exceed 3 grain diameters");
      prm.enter_subsection("Time stepping");
      p.time_step_fraction = prm.get_double("Time step");
      p.end_time           = prm.get_double("End time");
      p.averaging_start    = prm.get_double("Averaging start");
      p.seed               = prm.get_integer("Random seed");
      p.threads            = prm.get_integer("Threads");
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



    DemSystem
    build_periodic_chute(const DemParameters &p)
    {
      std::vector<Species> species;
      double               smallest = p.species[0].diameter;
      for (const auto &s : p.species)
      {
        species.push_back(
          {s.material, 0.5 * s.diameter * (1. - p.polydispersity)});
        smallest = std::min(smallest, s.diameter);
      }
      // the frozen base grains are a species of their own
      species.push_back({p.base_material, 0.5 * smallest});
      PeriodicBox box;
      box.upper       = {p.length, p.width, 0.};
      box.periodic[0] = true;
      box.periodic[1] = true;
      DemSystem                              system(species,
                       p.base_material,
                       p.contact,
                       {},
                       {p.gravity * std::sin(p.angle),
                                                     0.,
                                                     -p.gravity * std::cos(p.angle)},
                       box);
      Particles                             &grains = system.particles();
      std::mt19937                           random(p.seed);
      std::uniform_real_distribution<double> unit(0., 1.);

      // base: one layer of frozen grains of the smallest diameter, jittered
      // vertically by a quarter diameter (rough, seed 003)
      const unsigned int nx
        = std::max(1, static_cast<int>(p.length / smallest)),
        ny = std::max(1, static_cast<int>(p.width / smallest));
      for (unsigned int i = 0; i < nx; ++i)
        for (unsigned int j = 0; j < ny; ++j)
          grains.add(species.size() - 1,
                     0.5 * smallest,
                     p.base_material.density,
                     {(i + 0.5) * p.length / nx,
                      (j + 0.5) * p.width / ny,
                      0.25 * smallest * unit(random)},
                     Vector3(),
                     true);

      // mobile grains: the volume 0.6 depth L W shared by fraction, placed
      // at random in a column of twice the depth, rejecting overlaps
      const double              column = 2.5 * p.depth;
      const double              floor  = smallest;
      std::vector<double>       radii;
      std::vector<unsigned int> kinds;
      for (unsigned int s = 0; s < p.species.size(); ++s)
      {
        const double target
          = 0.6 * p.depth * p.length * p.width * p.species[s].volume_fraction;
        double volume = 0.;
        while (volume < target)
        {
          const double r = 0.5 * p.species[s].diameter
                           * (1. + p.polydispersity * (2. * unit(random) - 1.));
          radii.push_back(r);
          kinds.push_back(s);
          volume += 4. / 3. * pi * r * r * r;
        }
      }
      // largest first: they are the hardest to place
      std::vector<unsigned int> order(radii.size());
      for (unsigned int k = 0; k < order.size(); ++k)
        order[k] = k;
      std::sort(order.begin(),
                order.end(),
                [&](unsigned int a, unsigned int b)
                {
                  return radii[a] > radii[b];
                });
      // rejection sampling against the grains already placed, found through
      // a grid of buckets one largest diameter wide (periodic in x and y),
      // so that the insertion costs O(N)
      const double bucket = 2. * radii[order.front()];
      const int    bx     = std::max(1, static_cast<int>(p.length / bucket)),
                by        = std::max(1, static_cast<int>(p.width / bucket)),
                bz        = static_cast<int>(column / bucket) + 2;
      std::vector<std::vector<unsigned int>> buckets(
        static_cast<std::size_t>(bx) * by * bz);
      const auto bucket_of = [&](const Vector3 &x, int &i, int &j, int &k)
      {
        i = std::min(bx - 1, static_cast<int>(x.x / p.length * bx));
        j = std::min(by - 1, static_cast<int>(x.y / p.width * by));
        k = std::min(bz - 1, static_cast<int>(x.z / bucket));
      };
      const auto flat = [&](const int i, const int j, const int k)
      {
        return (static_cast<std::size_t>(k) * by + ((j + by) % by)) * bx
               + ((i + bx) % bx);
      };
      const auto overlaps = [&](const Vector3 &x, const double r)
      {
        int i, j, k;
        bucket_of(x, i, j, k);
        for (int dk = -1; dk <= 1; ++dk)
        {
          if (k + dk < 0 || k + dk >= bz)
            continue;
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di)
              for (const unsigned int m : buckets[flat(i + di, j + dj, k + dk)])
              {
                const double  reach = r + grains.radius[m];
                const Vector3 gap   = box.nearest_image(x - grains.position[m]);
                if (dot(gap, gap) < reach * reach)
                  return true;
              }
        }
        return false;
      };
      // the band of the column each species is placed in
      std::vector<double> band_bottom(p.species.size(), floor),
        band_top(p.species.size(), floor + column);
      if (p.layered)
      {
        double below = 0.;
        for (unsigned int s = 0; s < p.species.size(); ++s)
        {
          band_bottom[s] = floor + column * below;
          below += p.species[s].volume_fraction;
          band_top[s] = floor + column * below;
        }
      }
      for (const unsigned int k : order)
      {
        const double r = radii[k], bottom = band_bottom[kinds[k]],
                     top = band_top[kinds[k]];
        bool placed      = false;
        for (unsigned int attempt = 0; attempt < 100000 && !placed; ++attempt)
        {
          const Vector3 x{unit(random) * p.length,
                          unit(random) * p.width,
                          bottom + r + unit(random) * (top - bottom - 2. * r)};
          if (overlaps(x, r))
            continue;
          int i, j, l;
          bucket_of(x, i, j, l);
          buckets[flat(i, j, l)].push_back(grains.size());
          grains.add(kinds[k], r, p.species[kinds[k]].material.density, x);
          placed = true;
        }
        if (!placed)
          throw InputError("DEM/Chute/Depth",
                           "cannot place the grains without overlap in the "
                           "insertion column: make the chute longer or wider");
      }
      system.set_threads(p.threads);
      return system;
    }
  } // namespace dem
} // namespace grainflow
