#include <grainflow/dem/dem_system.h>
#include <grainflow/dem/worker_pool.h>


#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>

namespace grainflow
{
  namespace dem
  {
    namespace
    {
      using Clock = std::chrono::steady_clock;

      /// seconds from `start` to now, added to `total`; returns now
      Clock::time_point
      add_elapsed(const Clock::time_point start, double &total)
      {
        const Clock::time_point now = Clock::now();
        total += std::chrono::duration<double>(now - start).count();
        return now;
      }
    } // namespace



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
      const unsigned int n = species.size();
      for (unsigned int a = 0; a < n; ++a)
      {
        for (unsigned int b = 0; b < n; ++b)
          species_pairs.push_back(MaterialPair::of(species[a].material,
                                                   species[b].material,
                                                   coefficients.restitution,
                                                   coefficients.friction));
        wall_pairs.push_back(MaterialPair::of(species[a].material,
                                              wall_material,
                                              coefficients.wall_restitution,
                                              coefficients.wall_friction));
      }
      // the 27 image shifts, -L, 0 or L along each periodic axis: what
      // PeriodicBox::nearest_image subtracts, exactly, for a pair within the
      // reach of a box wider than three reaches
      for (unsigned int c = 0; c < 27; ++c)
        for (unsigned int d = 0, code = c; d < 3; ++d, code /= 3)
          image_shifts[c][d] = box.periodic[d]
                                 ? -(static_cast<double>(code % 3) - 1.)
                                     * (box.upper[d] - box.lower[d])
                                 : 0.;
    }



    Particles &
    DemSystem::particles()
    {
      // the caller may move or add grains: the forces and the neighbour
      // list must be re-evaluated
      forces_current    = false;
      list_current      = false;
      constants_current = false; // the radii or masses may change too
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
      return species_pairs[a * species.size() + b].contact(
        1. / (1. / grains.radius[i] + 1. / grains.radius[j]),
        1. / (1. / mass(i) + 1. / mass(j)));
    }

    PairConstants
    DemSystem::wall_constants(const unsigned int i) const
    {
      return wall_pairs[grains.species[i]].contact(grains.radius[i],
                                                   grains.mass[i]);
    }



    void
    DemSystem::rebuild_neighbour_list()
    {
      const unsigned int n = grains.size();
      // the springs of the closed contacts and the constants of the listed
      // pairs go over to the new list (the constants are the grains': only
      // a new pair needs its roots): the old list holds each grain's pairs
      // (i, j > i) together, in increasing i, so first_pair[i] ..
      // first_pair[i + 1] are i's and a few compares find (i, j) there
      old_pairs.swap(neighbour_pairs);
      old_springs.swap(neighbour_springs);
      old_constants.swap(neighbour_constants);

      double smallest = std::numeric_limits<double>::max();
      for (const double r : grains.radius)
        smallest = std::min(smallest, r);
      skin = skin_fraction * 2. * smallest;

      // grains come back into the periodic box only here, so that between
      // two builds every pair keeps the image it was found with
      for (Vector3 &x : grains.position)
        x = box.wrap(x);
      const bool periodic
        = box.periodic[0] || box.periodic[1] || box.periodic[2];
      // the index in image_shifts of the shift to the nearest image,
      // -L round(gap / L) along each periodic axis
      const auto image_index = [&](const Vector3 &gap)
      {
        unsigned int code = 0;
        for (unsigned int d = 3; d-- > 0;)
        {
          const double k
            = box.periodic[d]
                ? std::round(gap[d] / (box.upper[d] - box.lower[d]))
                : 0.;
          code = 3 * code + static_cast<unsigned int>(k + 1.);
        }
        return static_cast<unsigned char>(code);
      };
      // each thread searches its share of the grains and lists their pairs
      // with their constants and springs, thread 0 into the list itself,
      // the others into their parts, appended in thread order: the list is
      // the one thread's, whatever the threads
      search.sort(grains.position, grains.radius, skin, box);
      if (spatial_sort)
        sort_grains_in_space();
      first_pair.assign(n + 1, 0);
      for (const auto &[i, j] : old_pairs)
        if (i < n)
          ++first_pair[i + 1];
      for (unsigned int i = 0; i < n; ++i)
        first_pair[i + 1] += first_pair[i];
      constexpr unsigned int not_listed = static_cast<unsigned int>(-1);
      const auto old_index = [&](const unsigned int i, const unsigned int j)
      {
        for (unsigned int k = first_pair[i]; k < first_pair[i + 1]; ++k)
          if (old_pairs[k].second == j)
            return k;
        return not_listed;
      };
      // each thread searches its share of the cells' grains; the pairs,
      // grouped by their first grain in the order found (a stable counting
      // sort), make the list the one thread's, whatever the threads
      list_parts.resize(n_threads);
      in_parallel(
        [&](const unsigned int t)
        {
          list_parts[t].found.clear();
          const auto [begin, end] = share(n, t);
          search.pairs_of(begin, end, list_parts[t].found);
        });
      group_pairs_by_first_grain();
      // then each thread its share of the list: the image, the spring and
      // the constants of every pair
      const std::size_t n_pairs = neighbour_pairs.size();
      neighbour_shifts.resize(periodic ? n_pairs : 0);
      neighbour_springs.resize(n_pairs);
      neighbour_constants.resize(n_pairs);
      in_parallel(
        [&](const unsigned int t)
        {
          const auto [begin, end] = share(n_pairs, t);
          for (std::size_t p = begin; p < end; ++p)
          {
            const auto [i, j] = neighbour_pairs[p];
            if (periodic)
              neighbour_shifts[p]
                = image_index(grains.position[i] - grains.position[j]);
            const unsigned int k = old_index(i, j);
            neighbour_springs[p] = k == not_listed ? Vector3() : old_springs[k];
            neighbour_constants[p] = k != not_listed && constants_current
                                       ? old_constants[k]
                                       : ContactConstants(pair_constants(i, j));
          }
        });
      split_pairs_by_work();
      if (wall_springs.size() != n * walls.size())
        wall_springs.assign(n * walls.size(), Vector3());
      wall_pair_constants.clear();
      if (!walls.empty())
        for (unsigned int i = 0; i < n; ++i)
          wall_pair_constants.push_back(wall_constants(i));
      // a grain more than a skin from a wall now stays clear of it while no
      // grain moves by half a skin (the walls keep their shape); its spring
      // is zero, as the step would have left it
      wall_candidates.resize(walls.size());
      for (unsigned int w = 0; w < walls.size(); ++w)
      {
        wall_candidates[w].clear();
        for (unsigned int i = 0; i < n; ++i)
        {
          Vector3 normal;
          if (!grains.frozen[i]
              && walls[w].distance(grains.position[i], normal)
                     - grains.radius[i]
                   < skin)
            wall_candidates[w].push_back(i);
          else
            wall_springs[i * walls.size() + w] = Vector3();
        }
      }
      reference_positions = grains.position;
      list_current        = true;
      constants_current   = true;
    }



    void
    DemSystem::group_pairs_by_first_grain()
    {
      const unsigned int n = grains.size();
      // grains stored in the cells' order find their pairs grouped already
      // (each from its own position, towards the grains after it): the
      // stable sort is then the identity
      bool         grouped = true;
      unsigned int last    = 0;
      for (const ListPart &part : list_parts)
        for (const auto &[i, j] : part.found)
        {
          grouped = grouped && i >= last;
          last    = i;
        }
      if (grouped)
      {
        neighbour_pairs.clear();
        for (const ListPart &part : list_parts)
          for (const auto &[i, j] : part.found)
            if (!(grains.frozen[i] && grains.frozen[j]))
              neighbour_pairs.emplace_back(i, j);
        return;
      }
      group_start.assign(n + 1, 0);
      for (const ListPart &part : list_parts)
        for (const auto &[i, j] : part.found)
          if (!(grains.frozen[i] && grains.frozen[j]))
            ++group_start[i + 1];
      for (unsigned int i = 0; i < n; ++i)
        group_start[i + 1] += group_start[i];
      neighbour_pairs.resize(group_start[n]);
      for (const ListPart &part : list_parts)
        for (const auto &[i, j] : part.found)
          if (!(grains.frozen[i] && grains.frozen[j]))
            neighbour_pairs[group_start[i]++] = {i, j};
    }



    void
    DemSystem::split_pairs_by_work()
    {
      // a pair in contact costs the contact law, an open one a distance:
      // the threads share the list so that each has as many of both as the
      // list's last contacts predict (the pairs of the large grains, listed
      // first, touch more often than those of the small ones)
      const std::size_t n_pairs = neighbour_pairs.size();
      pair_split.assign(n_threads + 1, n_pairs);
      pair_split[0] = 0;
      if (n_threads == 1)
        return;
      std::vector<float> &work = pair_work;
      work.resize(n_pairs);
      in_parallel(
        [&](const unsigned int t)
        {
          const auto [begin, end] = share(n_pairs, t);
          for (std::size_t k = begin; k < end; ++k)
          {
            const auto [i, j]   = neighbour_pairs[k];
            const Vector3 gap   = neighbour_shifts.empty()
                                    ? grains.position[i] - grains.position[j]
                                    : grains.position[i] - grains.position[j]
                                      + image_shifts[neighbour_shifts[k]];
            const double  reach = grains.radius[i] + grains.radius[j];
            work[k] = dot(gap, gap) < reach * reach ? contact_work : 1.f;
          }
        });
      double total = 0.;
      for (const float w : work)
        total += w;
      double       done = 0.;
      unsigned int t    = 1;
      for (std::size_t k = 0; k < n_pairs && t < n_threads; ++k)
      {
        done += work[k];
        while (t < n_threads && done >= total * t / n_threads)
          pair_split[t++] = k + 1;
      }
    }



    void
    DemSystem::sort_grains_in_space()
    {
      const unsigned int        n     = grains.size();
      std::vector<unsigned int> order = search.cell_order();
      if (order.size() != n)
        return;
      std::vector<unsigned int> slot(n);
      for (unsigned int k = 0; k < n; ++k)
        slot[order[k]] = k;
      grains.permute(order);
      const unsigned int n_walls = walls.size();
      if (wall_springs.size() == n * n_walls)
      {
        std::vector<Vector3> old(std::move(wall_springs));
        wall_springs.resize(old.size());
        for (unsigned int k = 0; k < n; ++k)
          for (unsigned int w = 0; w < n_walls; ++w)
            wall_springs[k * n_walls + w] = old[order[k] * n_walls + w];
      }
      // the old pairs in the new numbers, (i, j > i), grouped by i in a
      // stable counting sort, as the spring lookup reads them
      // (a pair whose grains change places changes sides: its tangential
      // spring, i's displacement against j, changes sign)
      std::vector<unsigned int> start(n + 1, 0);
      for (unsigned int k = 0; k < old_pairs.size(); ++k)
      {
        auto &[i, j] = old_pairs[k];
        if (i < n && j < n)
        {
          i = slot[i];
          j = slot[j];
          if (j < i)
          {
            std::swap(i, j);
            old_springs[k] = -1. * old_springs[k];
          }
          ++start[i + 1];
        }
        else
          i = j = n; // a grain that is gone: dropped below
      }
      for (unsigned int i = 0; i < n; ++i)
        start[i + 1] += start[i];
      std::vector<std::pair<unsigned int, unsigned int>> pairs(start[n]);
      std::vector<Vector3>                               springs(start[n]);
      if (old_constants.size() != old_pairs.size())
        constants_current = false;
      std::vector<ContactConstants> constants(constants_current ? start[n] : 0);
      for (unsigned int k = 0; k < old_pairs.size(); ++k)
        if (old_pairs[k].first < n)
        {
          const unsigned int to = start[old_pairs[k].first]++;
          pairs[to]             = old_pairs[k];
          springs[to]           = old_springs[k];
          if (constants_current)
            constants[to] = old_constants[k];
        }
      old_pairs.swap(pairs);
      old_springs.swap(springs);
      old_constants.swap(constants);
      search.follow_cell_order();
    }



    bool
    DemSystem::moved_beyond_skin(const unsigned int begin,
                                 const unsigned int end) const
    {
      // no pair can have closed by more than the skin while no grain has
      // moved by more than half of it
      const double limit = 0.25 * skin * skin;
      for (unsigned int i = begin; i < end; ++i)
      {
        const Vector3 moved = grains.position[i] - reference_positions[i];
        if (dot(moved, moved) > limit)
          return true;
      }
      return false;
    }



    std::pair<unsigned int, unsigned int>
    DemSystem::share(const std::size_t count, const unsigned int t) const
    {
      return {static_cast<unsigned int>(count * t / n_threads),
              static_cast<unsigned int>(count * (t + 1) / n_threads)};
    }



    void
    DemSystem::in_parallel(const std::function<void(unsigned int)> &job)
    {
      if (n_threads == 1)
        return job(0);
      if (!workers || workers->size() != n_threads)
        workers = std::make_shared<WorkerPool>(n_threads);
      workers->run(job);
    }



    bool
    DemSystem::open_step(const unsigned int t,
                         const double       dt,
                         const bool         list_valid)
    {
      const auto [begin, end] = share(grains.size(), t);
      for (unsigned int i = begin; i < end; ++i)
      {
        if (dt > 0.)
        {
          if (!grains.frozen[i])
          {
            grains.velocity[i] += (0.5 * dt / grains.mass[i]) * grains.force[i];
            grains.angular_velocity[i]
              += (0.5 * dt / grains.moment_of_inertia[i]) * grains.torque[i];
          }
          grains.position[i] += dt * grains.velocity[i];
        }
        grains.force[i]  = grains.mass[i] * gravity;
        grains.torque[i] = Vector3();
      }
      return list_valid && moved_beyond_skin(begin, end);
    }



    void
    DemSystem::add_pair_forces(const unsigned int t, const double time_step)
    {
      ThreadSums &sums = thread_sums[t];
      // thread 0 adds into the grains' forces (so one thread is the serial
      // loop exactly), the others into their buffers, summed in thread
      // order afterwards, so that the result does not depend on the
      // scheduling; every array through a local pointer, so that the threads
      // share no written cache line
      const std::size_t          begin = pair_split[t], end = pair_split[t + 1];
      const auto *const          pairs = neighbour_pairs.data();
      const unsigned char *const shifts
        = neighbour_shifts.empty() ? nullptr : neighbour_shifts.data();
      const Vector3 *const        image     = image_shifts.data();
      const auto *const           constants = neighbour_constants.data();
      Vector3 *const              springs   = neighbour_springs.data();
      const Vector3 *const        position  = grains.position.data(),
                           *const velocity  = grains.velocity.data(),
                           *const spin      = grains.angular_velocity.data();
      const double *const         radius    = grains.radius.data();
      Vector3 *const force = t == 0 ? grains.force.data() : sums.force.data();
      Vector3 *const torque
        = t == 0 ? grains.torque.data() : sums.torque.data();
      std::vector<Contact> &contacts = t == 0 ? open_contacts : sums.contacts;
      const bool            record   = recording;
      double                energy   = 0.;
      for (unsigned int k = begin; k < end; ++k)
      {
        const auto [i, j]   = pairs[k];
        const Vector3 gap   = shifts != nullptr
                                ? position[i] - position[j] + image[shifts[k]]
                                : position[i] - position[j];
        const double  reach = radius[i] + radius[j];
        if (dot(gap, gap) >= reach * reach)
        {
          springs[k] = Vector3(); // open: the history is gone
          continue;
        }
        const double  distance = norm(gap);
        const double  overlap  = reach - distance;
        const Vector3 normal   = (1. / distance) * gap; // from j to i
        // contact point: the middle of the overlap, at arm_i = -a_i n from
        // i and arm_j = a_j n from j; the rotation terms w x arm of both
        // grains are then one cross product with n, and so are the torques
        // arm x f
        const double  a_i      = radius[i] - 0.5 * overlap;
        const double  a_j      = radius[j] - 0.5 * overlap;
        const Vector3 relative = (velocity[i] - velocity[j])
                                 - cross(a_i * spin[i] + a_j * spin[j], normal);
        const ContactConstants &pair = constants[k];
        const Vector3           f    = contact_force(pair,
                                        normal,
                                        overlap,
                                        relative,
                                        time_step,
                                        springs[k]);
        const Vector3           n_f  = cross(normal, f);
        force[i] += f;
        force[j] -= f;
        torque[i] -= a_i * n_f;
        torque[j] -= a_j * n_f;
        if (record)
        {
          energy += normal_elastic_energy(pair, overlap);
          contacts.push_back({i, static_cast<int>(j), f, gap});
        }
      }
      sums.elastic = energy;
    }



    void
    DemSystem::close_step(const unsigned int t,
                          const double       time_step,
                          const double       dt)
    {
      ThreadSums &sums        = thread_sums[t];
      const auto [begin, end] = share(grains.size(), t);
      // the other threads' pair sums, in thread order, each buffer left
      // zero for the next step
      for (unsigned int u = 1; u < n_threads; ++u)
      {
        ThreadSums &other = thread_sums[u];
        for (unsigned int i = begin; i < end; ++i)
        {
          grains.force[i] += other.force[i];
          grains.torque[i] += other.torque[i];
          other.force[i]  = Vector3();
          other.torque[i] = Vector3();
        }
      }
      for (unsigned int w = 0; w < walls.size(); ++w)
      {
        const std::vector<unsigned int> &near = wall_candidates[w];
        for (auto c = std::lower_bound(near.begin(), near.end(), begin);
             c != near.end() && *c < end;
             ++c)
        {
          const unsigned int i      = *c;
          Vector3           &spring = wall_springs[i * walls.size() + w];
          Vector3            normal;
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
          if (recording)
          {
            sums.elastic += normal_elastic_energy(pair, overlap);
            sums.wall_contacts.push_back(
              {i, -1 - static_cast<int>(w), force, -arm});
          }
        }
      }
      if (dt > 0.)
        for (unsigned int i = begin; i < end; ++i)
          if (!grains.frozen[i])
          {
            grains.velocity[i] += (0.5 * dt / grains.mass[i]) * grains.force[i];
            grains.angular_velocity[i]
              += (0.5 * dt / grains.moment_of_inertia[i]) * grains.torque[i];
          }
    }



    void
    DemSystem::evaluate_forces(const double time_step, const double dt)
    {
      // the grains in one contiguous share per thread (kicks, drift,
      // gravity, the list check, the wall contacts, the sums), the pairs in
      // another: three passes, the list rebuilt between the first two
      const unsigned int n = grains.size();
      if (thread_sums.size() != n_threads)
        thread_sums.assign(n_threads, ThreadSums());
      for (unsigned int t = 1; t < n_threads; ++t)
        if (thread_sums[t].force.size() != n)
        {
          thread_sums[t].force.assign(n, Vector3());
          thread_sums[t].torque.assign(n, Vector3());
        }
      Clock::time_point start = Clock::now();
      const bool        valid = list_current && reference_positions.size() == n;
      std::vector<char> &moved = moved_flags;
      moved.assign(n_threads, 0);
      in_parallel(
        [&](const unsigned int t)
        {
          moved[t] = open_step(t, dt, valid);
        });
      start = add_elapsed(start, times.open_step);
      if (!valid || std::find(moved.begin(), moved.end(), 1) != moved.end())
      {
        rebuild_neighbour_list();
        ++times.list_builds;
        start = add_elapsed(start, times.list_build);
      }
      open_contacts.clear();
      for (ThreadSums &sums : thread_sums)
      {
        sums.contacts.clear();
        sums.wall_contacts.clear();
      }
      if (pair_split.size() != n_threads + 1)
        split_pairs_by_work(); // the threads changed since the list's build
      in_parallel(
        [&](const unsigned int t)
        {
          add_pair_forces(t, time_step);
        });
      start = add_elapsed(start, times.pair_forces);
      in_parallel(
        [&](const unsigned int t)
        {
          close_step(t, time_step, dt);
        });
      add_elapsed(start, times.close_step);
      // the energy and the contacts in thread order: the pairs', then the
      // walls'
      elastic = 0.;
      for (const ThreadSums &sums : thread_sums)
        elastic += sums.elastic;
      if (recording)
      {
        for (unsigned int t = 1; t < n_threads; ++t)
          open_contacts.insert(open_contacts.end(),
                               thread_sums[t].contacts.begin(),
                               thread_sums[t].contacts.end());
        for (const ThreadSums &sums : thread_sums)
          open_contacts.insert(open_contacts.end(),
                               sums.wall_contacts.begin(),
                               sums.wall_contacts.end());
      }
    }



    void
    DemSystem::step(const double dt)
    {
      // the forces of the previous step are those at the current positions,
      // unless the grains were changed since: then evaluate them there, with
      // no tangential increment (no time passes)
      if (!forces_current)
        evaluate_forces(0., 0.);
      // half kick and drift, the forces at the new positions, half kick
      evaluate_forces(dt, dt);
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
    DemSystem::set_skin(const double fraction_of_smallest_diameter)
    {
      skin_fraction = fraction_of_smallest_diameter;
      list_current  = false;
    }

    void
    DemSystem::set_contact_recording(const bool record)
    {
      recording = record;
    }

    void
    DemSystem::set_spatial_sort(const bool sort)
    {
      spatial_sort = sort;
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

    void
    DemSystem::load_sampled_state(const Particles     &state,
                                  std::vector<Contact> sampled)
    {
      grains         = state;
      open_contacts  = std::move(sampled);
      forces_current = false;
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
