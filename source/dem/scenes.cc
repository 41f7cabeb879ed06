#include <grainflow/core/input_error.h>
#include <grainflow/dem/insertion.h>
#include <grainflow/dem/scenes.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

namespace grainflow
{
  namespace dem
  {
    namespace
    {
      /// random insertion reaches about 0.38 at best and slows down near it
      constexpr double insertion_packing = 0.3;

      /// the mobile species (at their smallest radius, which sets the
      /// Rayleigh time), then the frozen wall grains' species
      std::vector<Species>
      scene_species(const DemParameters &p, const double wall_diameter)
      {
        std::vector<Species> species;
        for (const auto &s : p.species)
          species.push_back(
            {s.material, 0.5 * s.diameter * (1. - p.polydispersity)});
        species.push_back({p.base_material, 0.5 * wall_diameter});
        return species;
      }

      double
      smallest_diameter(const DemParameters &p)
      {
        double smallest = p.species[0].diameter;
        for (const auto &s : p.species)
          smallest = std::min(smallest, s.diameter);
        return smallest;
      }

      /// one layer of frozen grains of diameter d on a square lattice over
      /// the periodic length and width, centred on the plane z = z0 and
      /// jittered by up to a quarter diameter towards the grains (`side`
      /// +1 or -1): a rough wall (seeds 001, 003)
      void
      add_rough_wall(Particles           &grains,
                     const unsigned int   species,
                     const double         d,
                     const DemParameters &p,
                     const double         z0,
                     const double         side,
                     std::mt19937        &random)
      {
        std::uniform_real_distribution<double> unit(0., 1.);
        const unsigned int nx = std::max(1, static_cast<int>(p.length / d)),
                           ny = std::max(1, static_cast<int>(p.width / d));
        for (unsigned int i = 0; i < nx; ++i)
          for (unsigned int j = 0; j < ny; ++j)
            grains.add(species,
                       0.5 * d,
                       p.base_material.density,
                       {(i + 0.5) * p.length / nx,
                        (j + 0.5) * p.width / ny,
                        z0 + side * 0.25 * d * unit(random)},
                       Vector3(),
                       true);
      }

      /**
       * Inserts `draw` into `system` in [lower, upper] where `inside` holds,
       * species s in the band [band_lower[s], band_upper[s]] along z; grown
       * from a fraction of the size when the grains fill more than
       * insertion_packing of `region_volume`.
       */
      void
      insert_mixture(DemSystem                 &system,
                     const DemParameters       &p,
                     const GrainDraw           &draw,
                     const Vector3             &lower,
                     const Vector3             &upper,
                     const std::vector<double> &band_lower,
                     const std::vector<double> &band_upper,
                     const double               region_volume,
                     const std::function<bool(const Vector3 &, double)> &inside,
                     std::mt19937                                       &random)
      {
        double volume = 0.;
        for (const double r : draw.radius)
          volume += 4. / 3. * pi * r * r * r;
        const double scale
          = std::min(1., std::cbrt(insertion_packing * region_volume / volume));
        // grown in a copy without gravity or friction, which packs densely
        std::optional<DemSystem> growth;
        if (scale < 1.)
          growth.emplace(scene_species(p, smallest_diameter(p)),
                         p.base_material,
                         ContactCoefficients{0.5, 0., 0.5, 0.},
                         system.boundary_walls(),
                         Vector3(),
                         system.periodic_box());
        Particles &grains = growth ? growth->particles() : system.particles();
        if (growth)
          grains = system.particles();
        RandomInsertion insertion(system.periodic_box(),
                                  lower,
                                  upper,
                                  scale * draw.radius.front());
        for (unsigned int k = 0; k < draw.radius.size(); ++k)
        {
          const unsigned int s   = draw.species[k];
          Vector3            low = lower, high = upper;
          low.z  = std::max(low.z, band_lower[s]);
          high.z = std::min(high.z, band_upper[s]);
          if (!insertion.place(grains,
                               s,
                               scale * draw.radius[k],
                               p.species[s].material.density,
                               low,
                               high,
                               inside,
                               random))
            throw InputError(p.scene == DemScene::rotating_drum
                               ? "DEM/Drum/Fill fraction"
                             : p.scene == DemScene::vertical_chute
                               ? "DEM/Vertical chute/Mean solids fraction"
                               : "DEM/Chute/Depth",
                             "cannot place the grains without overlap: "
                             "make the system larger");
        }
        if (scale == 1.)
          return;
        std::vector<double> full(grains.radius);
        const unsigned int  first_mobile = grains.size() - draw.radius.size();
        for (unsigned int k = first_mobile; k < grains.size(); ++k)
          full[k] = grains.radius[k] / scale;
        grow_to_full_size(*growth, full, 0.1 * growth->rayleigh_time());
        system.particles() = growth->particles();
      }

      /// species bands along z: all of [lower, upper], or for a layered
      /// start stacked in the order of DEM/Mixture from the bottom up
      void
      species_bands(const DemParameters &p,
                    const double         lower,
                    const double         upper,
                    std::vector<double> &band_lower,
                    std::vector<double> &band_upper)
      {
        band_lower.assign(p.species.size(), lower);
        band_upper.assign(p.species.size(), upper);
        if (!p.layered)
          return;
        double below = 0.;
        for (unsigned int s = 0; s < p.species.size(); ++s)
        {
          band_lower[s] = lower + (upper - lower) * below;
          below += p.species[s].volume_fraction;
          band_upper[s] = lower + (upper - lower) * below;
        }
      }



      /**
       * A chute periodic along x and y: rough walls at the planes z = z0
       * of `walls` (z0, side: jittered towards +z or -z), the grains of
       * volume `volume` inserted between z = lower and upper.
       */
      DemSystem
      build_chute(const DemParameters                          &p,
                  const Vector3                                &gravity,
                  const std::vector<std::pair<double, double>> &walls,
                  const double                                  volume,
                  const double                                  lower,
                  const double                                  upper)
      {
        const double smallest = smallest_diameter(p);
        PeriodicBox  box;
        box.upper       = {p.length, p.width, 0.};
        box.periodic[0] = true;
        box.periodic[1] = true;
        DemSystem    system(scene_species(p, smallest),
                         p.base_material,
                         p.contact,
                         {},
                         gravity,
                         box);
        std::mt19937 random(p.seed);
        for (const auto &[z0, side] : walls)
          add_rough_wall(system.particles(),
                         p.species.size(),
                         smallest,
                         p,
                         z0,
                         side,
                         random);
        const GrainDraw draw
          = draw_mixture(p.species, p.polydispersity, volume, random);
        std::vector<double> band_lower, band_upper;
        species_bands(p, lower, upper, band_lower, band_upper);
        insert_mixture(
          system,
          p,
          draw,
          {0., 0., lower},
          {p.length, p.width, upper},
          band_lower,
          band_upper,
          (upper - lower) * p.length * p.width,
          [](const Vector3 &, double)
          {
            return true;
          },
          random);
        return system;
      }



      DemSystem
      build_inclined_chute(const DemParameters &p)
      {
        // the volume 0.6 depth L W, placed in a column of 2.5 times the
        // depth above the base (it settles under gravity)
        const double smallest = smallest_diameter(p);
        return build_chute(p,
                           {p.gravity * std::sin(p.angle),
                            0.,
                            -p.gravity * std::cos(p.angle)},
                           {{0., 1.}},
                           0.6 * p.depth * p.length * p.width,
                           smallest,
                           smallest + 2.5 * p.depth);
      }



      DemSystem
      build_vertical_chute(const DemParameters &p)
      {
        // <f> over the clear gap, between the mean tops of the walls'
        // grains (0.625 d from their lattice planes); the grains clear of
        // the walls' grains, whose tops reach 0.75 d at most
        const double d = smallest_diameter(p);
        return build_chute(p,
                           {p.gravity, 0., 0.},
                           {{0., 1.}, {p.gap, -1.}},
                           p.mean_solids_fraction * (p.gap - 1.25 * d)
                             * p.length * p.width,
                           0.75 * d,
                           p.gap - 0.75 * d);
      }



      DemSystem
      build_rotating_drum(const DemParameters &p)
      {
        const double R = p.drum.radius, T = p.drum.thickness;
        PeriodicBox  box;
        box.lower       = {-R, 0., -R};
        box.upper       = {R, T, R};
        box.periodic[1] = true;
        DemSystem system(
          scene_species(p, smallest_diameter(p)),
          p.base_material,
          p.contact,
          {Wall::cylinder(Vector3(), {0., 1., 0.}, R, p.drum.angular_velocity)},
          {0., 0., -p.gravity},
          box);
        std::mt19937    random(p.seed);
        const GrainDraw draw
          = draw_mixture(p.species,
                         p.polydispersity,
                         0.6 * p.drum.fill_fraction * pi * R * R * T,
                         random);
        std::vector<double> band_lower, band_upper;
        species_bands(p, -R, R, band_lower, band_upper);
        insert_mixture(
          system,
          p,
          draw,
          box.lower,
          box.upper,
          band_lower,
          band_upper,
          pi * R * R * T,
          [R](const Vector3 &x, const double r)
          {
            return x.x * x.x + x.z * x.z < (R - r) * (R - r);
          },
          random);
        return system;
      }
    } // namespace



    DemSystem
    build_scene(const DemParameters &p)
    {
      DemSystem system
        = p.scene == DemScene::vertical_chute  ? build_vertical_chute(p)
          : p.scene == DemScene::rotating_drum ? build_rotating_drum(p)
                                               : build_inclined_chute(p);
      system.set_threads(p.threads);
      system.set_skin(p.skin_fraction);
      system.set_spatial_sort(p.spatial_sort);
      return system;
    }
  } // namespace dem
} // namespace grainflow
