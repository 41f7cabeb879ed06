#ifndef grainflow_dem_insertion_h
#define grainflow_dem_insertion_h

#include <grainflow/dem/dem_parameters.h>
#include <grainflow/dem/dem_system.h>

#include <functional>
#include <random>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// Grains to insert: radius and species of each, largest first (they
    /// are the hardest to place)
    struct GrainDraw
    {
      std::vector<double>       radius;
      std::vector<unsigned int> species;
    };

    /// each species' grains, diameters uniform within +-polydispersity of
    /// its mean, drawn until they fill its volume fraction of `volume`
    GrainDraw
    draw_mixture(const std::vector<SpeciesParameters> &species,
                 const double                          polydispersity,
                 const double                          volume,
                 std::mt19937                         &random);

    /**
     * Random sequential insertion without overlap: centres drawn uniformly
     * in a box (along a periodic axis of the system over its whole period,
     * along the others one radius inside the bounds) until one overlaps no
     * grain placed before and satisfies the caller's region test. The
     * grains already placed are found through buckets one largest diameter
     * wide, so an insertion costs O(N).
     */
    class RandomInsertion
    {
    public:
      /// buckets over [lower, upper]; `largest_radius` bounds every grain
      RandomInsertion(const PeriodicBox &box,
                      const Vector3     &lower,
                      const Vector3     &upper,
                      const double       largest_radius);

      /// try up to 100000 centres in [lower, upper]; false if none fits
      bool
      place(Particles                                          &grains,
            const unsigned int                                  species,
            const double                                        radius,
            const double                                        density,
            const Vector3                                      &lower,
            const Vector3                                      &upper,
            const std::function<bool(const Vector3 &, double)> &inside,
            std::mt19937                                       &random);

    private:
      std::size_t
      bucket_of(const Vector3 &x, int (&index)[3]) const;
      bool
      overlaps(const Particles &grains, const Vector3 &x, const double r) const;

      PeriodicBox                            box;
      Vector3                                origin;
      double                                 size[3];
      int                                    count[3];
      std::vector<std::vector<unsigned int>> buckets;
    };

    /**
     * Brings grains inserted at a fraction of their size to full size
     * (Lubachevsky-Stillinger style growth), for beds denser than random
     * insertion reaches (about 0.3): in `growth`, a copy of the scene
     * without gravity or friction (frictionless grains pack to 0.6 and
     * beyond), the radii grow in equal steps to `full_radius`, each followed
     * by relaxation steps; the grains are then at rest at full size.
     */
    void
    grow_to_full_size(DemSystem                 &growth,
                      const std::vector<double> &full_radius,
                      const double               time_step);
  } // namespace dem
} // namespace grainflow

#endif
