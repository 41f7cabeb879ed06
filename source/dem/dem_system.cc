#include <grainflow/dem/dem_system.h>
#include <grainflow/dem/worker_pool.h>


#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace grainflow
{
  namespace dem
  {
    Wall
    Wall::plane(const Vector3 &point, const Vector3 &normal)
    {
      Wall w;
      w.point     = point;
      w.direction = (1. / norm(normal)) * normal;
      return w;
    }

    Wall
    Wall::cylinder(const Vector3 &axis_point,
                   const Vector3 &axis,
                   const double   radius,
                   const double   angular_velocity)
    {
      Wall w;
      w.shape            = Shape::cylinder;
      w.point            = axis_point;
      w.direction        = (1. / norm(axis)) * axis;
      w.radius           = radius;
      w.angular_velocity = angular_velocity;
      return w;
    }

    double
    Wall::distance(const Vector3 &x, Vector3 &normal) const
    {
      if (shape == Shape::plane)
      {
        normal = direction;
        return dot(x - point, direction);
      }
      // the part of x - point across the axis
      const Vector3 from_axis
        = (x - point) - dot(x - point, direction) * direction;
      const double r = norm(from_axis);
      // on the axis every direction is as near: take any across it
      normal = r > 0. ? (-1. / r) * from_axis : Vector3();
      return radius - r;
    }

    Vector3
    Wall::velocity(const Vector3 &surface_point) const
    {
      if (shape == Shape::plane)
        return Vector3();
      return angular_velocity * cross(direction, surface_point - point);
    }



    DemSystem::DemSystem(const std::vector<Species> &species,
                         const Material             &wall_material,
                         const ContactCoefficients  &coefficients,
                         const std::vector<Wall>    &walls,
                         const Vector3              &gravity,
                         const PeriodicBox          &box)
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
      // the caller may move or add grains: the forces and the neighbour
      // list must be re-evaluated
      forces_current = false;
      list_current   = false;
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
    DemSystem::rebuild_neighbour_list()
    {
      const unsigned int n = grains.size();
      // carry the springs of the open contacts over to the new list
      std::unordered_map<std::uint64_t, Vector3> open_springs;
      for (unsigned int k = 0; k < neighbour_pairs.size(); ++k)
        if (dot(neighbour_springs[k], neighbour_springs[k]) > 0.)
          open_springs[std::uint64_t(neighbour_pairs[k].first) * n
                       + neighbour_pairs[k].second]
            = neighbour_springs[k];

      double smallest = std::numeric_limits<double>::max();
      for (const double r : grains.radius)
        smallest = std::min(smallest, r);
      skin = 0.2 * smallest; // a tenth of the smallest diameter

      // grains come back into the periodic box only here, so that between
      // two builds every pair keeps the image it was found with
      for (Vector3 &x : grains.position)
        x = box.wrap(x);
      neighbour_pairs.clear();
      neighbour_constants.clear();
      neighbour_springs.clear();
      neighbour_shifts.clear();
      for (const auto &[i, j] :
           search.find_pairs(grains.position, grains.radius, skin, box))
      {
        if (grains.frozen[i] && grains.frozen[j])
          continue;
        neighbour_pairs.emplace_back(i, j);
        const Vector3 gap = grains.position[i] - grains.position[j];
        neighbour_shifts.push_back(box.nearest_image(gap) - gap);
        neighbour_constants.push_back(pair_constants(i, j));
        const auto found = open_springs.find(std::uint64_t(i) * n + j);
        neighbour_springs.push_back(
          found == open_springs.end() ? Vector3() : found->second);
      }
      if (wall_springs.size() != n * walls.size())
        wall_springs.assign(n * walls.size(), Vector3());
      wall_pair_constants.clear();
      for (unsigned int i = 0; i < n; ++i)
        wall_pair_constants.push_back(wall_constants(i));
      reference_positions = grains.position;
      list_current        = true;
    }



    bool
    DemSystem::neighbour_list_outdated() const
    {
      // no pair can have closed by more than the skin while no grain has
      // moved by more than half of it
      if (!list_current || reference_positions.size() != grains.size())
        return true;
      const double limit = 0.25 * skin * skin;
      for (unsigned int i = 0; i < grains.size(); ++i)
      {
        const Vector3 moved = grains.position[i] - reference_positions[i];
        if (dot(moved, moved) > limit)
          return true;
      }
      return false;
    }



    void
    DemSystem::compute_forces(const double time_step)
    {
      const unsigned int n = grains.size();
      if (neighbour_list_outdated())
        rebuild_neighbour_list();
      for (unsigned int i = 0; i < n; ++i)
      {
        grains.force[i]  = grains.mass[i] * gravity;
        grains.torque[i] = Vector3();
      }
      // the pairs in one contiguous share per thread: thread 0 adds into
      // the grains' forces (so one thread is the serial loop exactly), the
      // others into buffers summed afterwards in thread order, so the
      // result does not depend on the scheduling
      const unsigned int n_pairs = neighbour_pairs.size();
      // every array through a local pointer: the threads then share no
      // written cache line (the vector headers of this object sit next to
      // the ones thread 0 appends to)
      const auto pair_loop = [&](const unsigned int    t,
                                 std::vector<Vector3> &force_sum,
                                 std::vector<Vector3> &torque_sum,
                                 double               &elastic_sum,
                                 std::vector<Contact> &contacts)
      {
        const unsigned int begin = std::uint64_t(n_pairs) * t / n_threads,
                           end   = std::uint64_t(n_pairs) * (t + 1) / n_threads;
        const auto *const           pairs     = neighbour_pairs.data();
        const auto *const           shifts    = neighbour_shifts.data();
        const auto *const           constants = neighbour_constants.data();
        Vector3 *const              springs   = neighbour_springs.data();
        const Vector3 *const        position  = grains.position.data(),
                             *const velocity  = grains.velocity.data(),
                             *const spin      = grains.angular_velocity.data();
        const double *const         radius    = grains.radius.data();
        Vector3 *const              force     = force_sum.data();
        Vector3 *const              torque    = torque_sum.data();
        double                      energy    = 0.;
        std::vector<Contact>        found;
        for (unsigned int k = begin; k < end; ++k)
        {
          const auto [i, j]   = pairs[k];
          const Vector3 gap   = position[i] - position[j] + shifts[k];
          const double  reach = radius[i] + radius[j];
          if (dot(gap, gap) >= reach * reach)
          {
            springs[k] = Vector3(); // open: the history is gone
            continue;
          }
          const double  distance = norm(gap);
          const double  overlap  = reach - distance;
          const Vector3 normal   = (1. / distance) * gap; // from j to i
          // contact point: the middle of the overlap
          const Vector3 arm_i    = -(radius[i] - 0.5 * overlap) * normal;
          const Vector3 arm_j    = (radius[j] - 0.5 * overlap) * normal;
          const Vector3 relative = (velocity[i] + cross(spin[i], arm_i))
                                   - (velocity[j] + cross(spin[j], arm_j));
          const PairConstants &pair = constants[k];
          const Vector3        f    = contact_force(pair,
                                          normal,
                                          overlap,
                                          relative,
                                          time_step,
                                          springs[k]);
          force[i] += f;
          force[j] -= f;
          torque[i] += cross(arm_i, f);
          torque[j] -= cross(arm_j, f);
          energy += normal_elastic_energy(pair, overlap);
          found.push_back({i, static_cast<int>(j), f, gap});
        }
        elastic_sum += energy;
        contacts.insert(contacts.end(), found.begin(), found.end());
      };
      elastic = 0.;
      open_contacts.clear();
      thread_buffers.resize(n_threads - 1);
      if (n_threads == 1)
        pair_loop(0, grains.force, grains.torque, elastic, open_contacts);
      else
      {
        if (!workers || workers->size() != n_threads)
          workers = std::make_shared<WorkerPool>(n_threads);
        workers->run(
          [&](const unsigned int t)
          {
            if (t == 0)
              return pair_loop(0,
                               grains.force,
                               grains.torque,
                               elastic,
                               open_contacts);
            ThreadBuffer &b = thread_buffers[t - 1];
            b.force.assign(n, Vector3());
            b.torque.assign(n, Vector3());
            b.elastic = 0.;
            b.contacts.clear();
            pair_loop(t, b.force, b.torque, b.elastic, b.contacts);
          });
      }
      for (const ThreadBuffer &b : thread_buffers)
      {
        for (unsigned int i = 0; i < n; ++i)
        {
          grains.force[i] += b.force[i];
          grains.torque[i] += b.torque[i];
        }
        elastic += b.elastic;
        open_contacts.insert(open_contacts.end(),
                             b.contacts.begin(),
                             b.contacts.end());
      }

      for (unsigned int w = 0; w < walls.size(); ++w)
        for (unsigned int i = 0; i < n; ++i)
        {
          if (grains.frozen[i])
            continue;
          Vector3     &spring = wall_springs[i * walls.size() + w];
          Vector3      normal;
          const double distance = walls[w].distance(grains.position[i], normal);
          const double overlap  = grains.radius[i] - distance;
          if (overlap <= 0.)
          {
            spring = Vector3();
            continue;
          }
          const Vector3 arm = -distance * normal;
          const Vector3 relative
            = grains.velocity[i] + cross(grains.angular_velocity[i], arm)
              - walls[w].velocity(grains.position[i] + arm);
          const PairConstants &pair = wall_pair_constants[i];
          const Vector3        force
            = contact_force(pair, normal, overlap, relative, time_step, spring);
          grains.force[i] += force;
          grains.torque[i] += cross(arm, force);
          elastic += normal_elastic_energy(pair, overlap);
          open_contacts.push_back({i, -1 - static_cast<int>(w), force, -arm});
        }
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
        grains.position[i] += dt * grains.velocity[i];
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

    void
    DemSystem::set_threads(const unsigned int threads)
    {
      n_threads = std::max(1u, threads);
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

    const std::vector<Wall> &
    DemSystem::boundary_walls() const
    {
      return walls;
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
