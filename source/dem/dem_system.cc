#include <grainflow/dem/dem_system.h>

#include <algorithm>
#include <limits>

namespace grainflow
{
  namespace dem
  {
    DemSystem::DemSystem(const std::vector<Species>    &species,
                         const Material                &wall_material,
                         const ContactCoefficients     &coefficients,
                         const std::vector<PlanarWall> &walls,
                         const Vector3                 &gravity,
                         const PeriodicBox             &box)
        : species(species)
        , wall_material(wall_material)
        , coefficients(coefficients)
        , walls(walls)
        , gravity(gravity)
        , box(box)
    {
    }



    Particles &
    DemSystem::particles()
    {
      // the caller may move or add grains: the forces must be re-evaluated
      forces_current = false;
      return grains;
    }

    const Particles &
    DemSystem::particles() const
    {
      return grains;
    }



    PairConstants
    DemSystem::pair_constants(const unsigned int i, const unsigned int j) const
    {
      const unsigned int a = grains.species[i], b = grains.species[j];
      // a frozen grain has infinite mass: m_eff is the mobile one's
      const auto mass = [this](const unsigned int k)
      {
        return grains.frozen[k] ? std::numeric_limits<double>::infinity()
                                : grains.mass[k];
      };
      return PairConstants::particle_pair(species[a].material,
                                          grains.radius[i],
                                          mass(i),
                                          species[b].material,
                                          grains.radius[j],
                                          mass(j),
                                          coefficients.restitution,
                                          coefficients.friction);
    }

    PairConstants
    DemSystem::wall_constants(const unsigned int i) const
    {
      return PairConstants::wall_pair(species[grains.species[i]].material,
                                      grains.radius[i],
                                      grains.mass[i],
                                      wall_material,
                                      coefficients.wall_restitution,
                                      coefficients.wall_friction);
    }



    void
    DemSystem::compute_forces(const double time_step)
    {
      const unsigned int n = grains.size();
      for (unsigned int i = 0; i < n; ++i)
      {
        grains.force[i]  = grains.mass[i] * gravity;
        grains.torque[i] = Vector3();
      }
      elastic = 0.;
      new_springs.clear();
      open_contacts.clear();
      const auto key = [n](const std::uint64_t i, const std::uint64_t j)
      {
        return i * (n + 64) + j;
      };
      const auto spring_of = [&](const std::uint64_t k)
      {
        const auto found = springs.find(k);
        return found == springs.end() ? Vector3() : found->second;
      };

      for (const auto &[i, j] :
           search.find_pairs(grains.position, grains.radius, 0., box))
      {
        if (grains.frozen[i] && grains.frozen[j])
          continue;
        const Vector3 gap
          = box.nearest_image(grains.position[i] - grains.position[j]);
        const double distance = norm(gap);
        const double overlap  = grains.radius[i] + grains.radius[j] - distance;
        if (overlap <= 0.)
          continue;
        const Vector3 normal = (1. / distance) * gap; // from j to i
        // contact point: the middle of the overlap
        const Vector3 arm_i = -(grains.radius[i] - 0.5 * overlap) * normal;
        const Vector3 arm_j = (grains.radius[j] - 0.5 * overlap) * normal;
        const Vector3 relative
          = (grains.velocity[i] + cross(grains.angular_velocity[i], arm_i))
            - (grains.velocity[j] + cross(grains.angular_velocity[j], arm_j));
        const PairConstants pair   = pair_constants(i, j);
        const std::uint64_t k      = key(i, j);
        Vector3             spring = spring_of(k);
        const Vector3       force
          = contact_force(pair, normal, overlap, relative, time_step, spring);
        new_springs[k] = spring;
        grains.force[i] += force;
        grains.force[j] -= force;
        grains.torque[i] += cross(arm_i, force);
        grains.torque[j] -= cross(arm_j, force);
        elastic += normal_elastic_energy(pair, overlap);
        open_contacts.push_back({i, static_cast<int>(j), force, gap});
      }

      for (unsigned int w = 0; w < walls.size(); ++w)
        for (unsigned int i = 0; i < n; ++i)
        {
          if (grains.frozen[i])
            continue;
          const double distance
            = dot(grains.position[i] - walls[w].point, walls[w].normal);
          const double overlap = grains.radius[i] - distance;
          if (overlap <= 0.)
            continue;
          const Vector3 &normal = walls[w].normal;
          const Vector3  arm    = -distance * normal;
          const Vector3  relative
            = grains.velocity[i] + cross(grains.angular_velocity[i], arm);
          const PairConstants pair   = wall_constants(i);
          const std::uint64_t k      = key(i, n + w);
          Vector3             spring = spring_of(k);
          const Vector3       force
            = contact_force(pair, normal, overlap, relative, time_step, spring);
          new_springs[k] = spring;
          grains.force[i] += force;
          grains.torque[i] += cross(arm, force);
          elastic += normal_elastic_energy(pair, overlap);
          open_contacts.push_back({i, -1 - static_cast<int>(w), force, -arm});
        }
      std::swap(springs, new_springs);
    }



    void
    DemSystem::step(const double dt)
    {
      const unsigned int n    = grains.size();
      const auto         kick = [&]()
      {
        for (unsigned int i = 0; i < n; ++i)
          if (!grains.frozen[i])
          {
            grains.velocity[i] += (0.5 * dt / grains.mass[i]) * grains.force[i];
            grains.angular_velocity[i]
              += (0.5 * dt / grains.moment_of_inertia[i]) * grains.torque[i];
          }
      };
      // the forces of the previous step are those at the current positions,
      // unless the grains were changed since: then evaluate them there, with
      // no tangential increment (no time passes)
      if (!forces_current)
        compute_forces(0.);
      kick();
      for (unsigned int i = 0; i < n; ++i)
        grains.position[i]
          = box.wrap(grains.position[i] + dt * grains.velocity[i]);
      compute_forces(dt);
      kick();
      forces_current = true;
    }



    double
    DemSystem::kinetic_energy() const
    {
      double energy = 0.;
      for (unsigned int i = 0; i < grains.size(); ++i)
        if (!grains.frozen[i])
          energy += 0.5 * grains.mass[i]
                      * dot(grains.velocity[i], grains.velocity[i])
                    + 0.5 * grains.moment_of_inertia[i]
                        * dot(grains.angular_velocity[i],
                              grains.angular_velocity[i]);
      return energy;
    }

    const std::vector<Contact> &
    DemSystem::contacts() const
    {
      return open_contacts;
    }

    const PeriodicBox &
    DemSystem::periodic_box() const
    {
      return box;
    }

    double
    DemSystem::elastic_energy() const
    {
      return elastic;
    }

    double
    DemSystem::gravitational_energy() const
    {
      double energy = 0.;
      for (unsigned int i = 0; i < grains.size(); ++i)
        if (!grains.frozen[i])
          energy -= grains.mass[i] * dot(gravity, grains.position[i]);
      return energy;
    }

    double
    DemSystem::rayleigh_time() const
    {
      double t = std::numeric_limits<double>::infinity();
      for (const Species &s : species)
        t = std::min(t, dem::rayleigh_time(s.material, s.radius));
      return t;
    }
  } // namespace dem
} // namespace grainflow
