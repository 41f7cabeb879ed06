#include <grainflow/dem/insertion.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace dem
  {
    GrainDraw
    draw_mixture(const std::vector<SpeciesParameters> &species,
                 const double                          polydispersity,
                 const double                          volume,
                 std::mt19937                         &random)
    {
      std::uniform_real_distribution<double> unit(0., 1.);
      GrainDraw                              drawn;
      for (unsigned int s = 0; s < species.size(); ++s)
      {
        const double target = volume * species[s].volume_fraction;
        double       placed = 0.;
        while (placed < target)
        {
          const double r = 0.5 * species[s].diameter
                           * (1. + polydispersity * (2. * unit(random) - 1.));
          drawn.radius.push_back(r);
          drawn.species.push_back(s);
          placed += 4. / 3. * pi * r * r * r;
        }
      }
      std::vector<unsigned int> order(drawn.radius.size());
      for (unsigned int k = 0; k < order.size(); ++k)
        order[k] = k;
      std::stable_sort(order.begin(),
                       order.end(),
                       [&](unsigned int a, unsigned int b)
                       {
                         return drawn.radius[a] > drawn.radius[b];
                       });
      GrainDraw sorted;
      for (const unsigned int k : order)
      {
        sorted.radius.push_back(drawn.radius[k]);
        sorted.species.push_back(drawn.species[k]);
      }
      return sorted;
    }



    RandomInsertion::RandomInsertion(const PeriodicBox &box,
                                     const Vector3     &lower,
                                     const Vector3     &upper,
                                     const double       largest_radius)
        : box(box)
        , origin(lower)
    {
      const double bucket = 2. * largest_radius;
      std::size_t  total  = 1;
      for (unsigned int d = 0; d < 3; ++d)
      {
        const double extent = upper[d] - lower[d];
        if (box.periodic[d])
        {
          count[d] = std::max(1, static_cast<int>(extent / bucket));
          size[d]  = extent / count[d];
        }
        else
        {
          count[d] = static_cast<int>(extent / bucket) + 1;
          size[d]  = bucket;
        }
        total *= count[d];
      }
      buckets.resize(total);
    }



    std::size_t
    RandomInsertion::bucket_of(const Vector3 &x, int (&index)[3]) const
    {
      for (unsigned int d = 0; d < 3; ++d)
        index[d] = std::clamp(static_cast<int>(
                                std::floor((x[d] - origin[d]) / size[d])),
                              0,
                              count[d] - 1);
      return (static_cast<std::size_t>(index[2]) * count[1] + index[1])
               * count[0]
             + index[0];
    }



    bool
    RandomInsertion::overlaps(const Particles &grains,
                              const Vector3   &x,
                              const double     r) const
    {
      int centre[3];
      bucket_of(x, centre);
      int neighbour[3];
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di)
          {
            const int shift[3] = {di, dj, dk};
            bool      outside  = false;
            for (unsigned int d = 0; d < 3; ++d)
            {
              neighbour[d] = centre[d] + shift[d];
              if (box.periodic[d])
                neighbour[d] = (neighbour[d] + count[d]) % count[d];
              else if (neighbour[d] < 0 || neighbour[d] >= count[d])
                outside = true;
            }
            if (outside)
              continue;
            const std::size_t flat
              = (static_cast<std::size_t>(neighbour[2]) * count[1]
                 + neighbour[1])
                  * count[0]
                + neighbour[0];
            for (const unsigned int m : buckets[flat])
            {
              const double  reach = r + grains.radius[m];
              const Vector3 gap   = box.nearest_image(x - grains.position[m]);
              if (dot(gap, gap) < reach * reach)
                return true;
            }
          }
      return false;
    }



    bool
    RandomInsertion::place(
      Particles                                          &grains,
      const unsigned int                                  species,
      const double                                        r,
      const double                                        density,
      const Vector3                                      &lower,
      const Vector3                                      &upper,
      const std::function<bool(const Vector3 &, double)> &inside,
      std::mt19937                                       &random)
    {
      std::uniform_real_distribution<double> unit(0., 1.);
      for (unsigned int attempt = 0; attempt < 100000; ++attempt)
      {
        Vector3 x;
        for (unsigned int d = 0; d < 3; ++d)
          x[d]
            = box.periodic[d]
                ? lower[d] + unit(random) * (upper[d] - lower[d])
                : lower[d] + r + unit(random) * (upper[d] - lower[d] - 2. * r);
        if (!inside(x, r) || overlaps(grains, x, r))
          continue;
        int index[3];
        buckets[bucket_of(x, index)].push_back(grains.size());
        grains.add(species, r, density, x);
        return true;
      }
      return false;
    }



    void
    grow_to_full_size(DemSystem                 &growth,
                      const std::vector<double> &full_radius,
                      const double               time_step)
    {
      const unsigned int stages = 40, relaxation = 200;
      // by grain id (`full_radius` too): the growth may reorder the grains
      const Particles    &initial = growth.particles();
      std::vector<double> start(initial.size());
      for (unsigned int i = 0; i < initial.size(); ++i)
        start[initial.id[i]] = initial.radius[i];
      for (unsigned int stage = 1; stage <= stages + 5; ++stage)
      {
        if (stage <= stages)
        {
          Particles &grains = growth.particles();
          for (unsigned int i = 0; i < grains.size(); ++i)
            if (!grains.frozen[i])
            {
              const unsigned int g = grains.id[i]; // the grains may move
              const double       r
                = start[g] + (full_radius[g] - start[g]) * stage / stages,
                scale          = r / grains.radius[i];
              grains.radius[i] = r;
              grains.mass[i] *= scale * scale * scale;
              grains.moment_of_inertia[i]
                *= scale * scale * scale * scale * scale;
            }
        }
        // the last stages only relax
        for (unsigned int k = 0; k < relaxation; ++k)
          growth.step(time_step);
      }
      Particles &grains = growth.particles();
      for (unsigned int i = 0; i < grains.size(); ++i)
      {
        grains.velocity[i]         = Vector3();
        grains.angular_velocity[i] = Vector3();
      }
    }
  } // namespace dem
} // namespace grainflow
