#ifndef grainflow_dem_dem_system_h
#define grainflow_dem_dem_system_h

#include <grainflow/dem/contact_law.h>
#include <grainflow/dem/neighbour_search.h>
#include <grainflow/dem/particles.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    class WorkerPool;

    /// A species of grain: its material and its contact coefficients with
    /// every other species and with the walls (PHYSICS.md section 4)
    struct Species
    {
      Material material;
      double   radius;
    };

    /// The contact coefficients of the system: restitution and friction,
    /// grain-grain and grain-wall
    struct ContactCoefficients
    {
      double restitution;
      double friction;
      double wall_restitution;
      double wall_friction;
    };

    /**
     * A rigid wall of infinite mass (seed 003 section 3): an infinite plane,
     * or the inside of a circular cylinder rotating about its axis (the drum
     * of seeds 003/004). The contact is a Hertz-Mindlin contact with a flat
     * surface (PHYSICS.md section 4), the relative velocity taken against
     * the wall's own velocity at the contact point.
     */
    struct Wall
    {
      enum class Shape
      {
        plane,
        cylinder
      };
      Shape shape = Shape::plane;
      /// plane: a point of it; cylinder: a point of the axis
      Vector3 point;
      /// plane: the unit normal into the granular side; cylinder: the unit
      /// axis
      Vector3 direction;
      /// cylinder: the radius, grains inside
      double radius = 0.;
      /// cylinder: the rotation rate about the axis [rad/s], right-handed
      double angular_velocity = 0.;

      static Wall
      plane(const Vector3 &point, const Vector3 &normal);
      static Wall
      cylinder(const Vector3 &axis_point,
               const Vector3 &axis,
               const double   radius,
               const double   angular_velocity);

      /// the distance of x from the surface, positive on the granular side;
      /// `normal` is set to the unit normal into the granular side there
      double
      distance(const Vector3 &x, Vector3 &normal) const;
      /// the wall's velocity at a point of its surface
      Vector3
      velocity(const Vector3 &surface_point) const;
    };

    inline double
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

    inline Vector3
    Wall::velocity(const Vector3 &surface_point) const
    {
      if (shape == Shape::plane)
        return Vector3();
      return angular_velocity * cross(direction, surface_point - point);
    }



    /// A contact of the last force evaluation: the force on grain i and the
    /// branch vector from its partner's centre (or, for a wall, from the
    /// contact point) to i's centre, nearest image taken
    struct Contact
    {
      unsigned int i;
      /// the partner grain, or -1 - (wall index)
      int     j;
      Vector3 force;
      Vector3 branch;
    };

    /// Wall time of the phases of the steps taken so far [s] (the steady
    /// clock read between the passes, a few reads a step)
    struct PhaseTimes
    {
      /// the first half kick, the drift, gravity and the neighbour-list
      /// check (has a grain moved by half the skin since the last build?)
      double open_step = 0.;
      /// neighbour-list builds: the cell search, the pairs' constants and
      /// the springs carried over
      double list_build = 0.;
      /// the grain-grain contact loop
      double pair_forces = 0.;
      /// the threads' sums, the wall contacts and the second half kick
      double       close_step  = 0.;
      unsigned int list_builds = 0;
    };

    /**
     * Soft-sphere DEM: Hertz-Mindlin contacts with Tsuji damping and
     * Coulomb sliding between grains and with planar walls, velocity Verlet
     * with rotation (half kick, drift, forces at the full-step positions,
     * half kick), cell-list contact search, tangential histories kept per
     * contact and dropped when it opens. Grains that leave a periodic box
     * are put back into it when the neighbour list is rebuilt, so between
     * builds a position may lie outside by less than half the skin.
     */
    class DemSystem
    {
    public:
      DemSystem(const std::vector<Species> &species,
                const Material             &wall_material,
                const ContactCoefficients  &coefficients,
                const std::vector<Wall>    &walls,
                const Vector3              &gravity,
                const PeriodicBox          &box = PeriodicBox());

      Particles &
      particles();
      const Particles &
      particles() const;

      /// share the contact loop among `threads` threads (default 1); the
      /// result depends on the number of threads only through the order of
      /// the force sums
      void
      set_threads(const unsigned int threads);

      /// the neighbour list's skin over the smallest grain diameter
      /// (default 0.1); the list is rebuilt at the next step
      void
      set_skin(const double fraction_of_smallest_diameter);

      /// keep the contacts and the elastic energy of each force evaluation
      /// (on by default); a run that samples them now and then turns it on
      /// for the steps before a sample only, sparing the contact loop a
      /// store per contact
      void
      set_contact_recording(const bool record);

      /// at every list build, the grains stored in the search's cell order
      void
      set_spatial_sort(const bool sort);

      /// one velocity-Verlet step
      void
      step(const double time_step);

      /// where the steps' time went
      const PhaseTimes &
      phase_times() const
      {
        return times;
      }

      /// translational and rotational kinetic energy
      double
      kinetic_energy() const;
      /// the contacts of the last force evaluation (empty unless recorded)
      const std::vector<Contact> &
      contacts() const;
      /// a state another code sampled (DumpReader): the grains and their
      /// contacts replace the system's, as if its last step had made them;
      /// what samples the system then reads them (`grainflow dem` on dumps)
      void
      load_sampled_state(const Particles     &grains,
                         std::vector<Contact> contacts);
      const PeriodicBox &
      periodic_box() const;
      const std::vector<Wall> &
      boundary_walls() const;

      /// Hertz normal-spring energy of the contacts at the last force
      /// evaluation (0 unless recorded)
      double
      elastic_energy() const;
      /// -sum m g . x
      double
      gravitational_energy() const;

      /// the largest stable step: the smallest Rayleigh time of the species
      /// (the step should be 0.1-0.2 of it, PHYSICS.md section 4)
      double
      rayleigh_time() const;

      /// the contact constants of two species, or of a species and the wall
      /// (which take the grain's own radius and mass)
      PairConstants
      pair_constants(const unsigned int i, const unsigned int j) const;
      PairConstants
      wall_constants(const unsigned int i) const;

    private:
      /// the forces at the current positions, after a half kick of dt and a
      /// drift when dt > 0, and then the closing half kick; `time_step`
      /// increments the tangential springs (0: none)
      void
      evaluate_forces(const double time_step, const double dt);
      /// the passes of evaluate_forces, each over thread t's share of the
      /// grains or of the pairs
      bool
      open_step(const unsigned int t, const double dt, const bool list_valid);
      void
      add_pair_forces(const unsigned int t, const double time_step);
      void
      close_step(const unsigned int t, const double time_step, const double dt);
      /// has a grain in [begin, end) moved by half the skin since the last
      /// neighbour-list build?
      bool
      moved_beyond_skin(const unsigned int begin, const unsigned int end) const;
      /// thread t's contiguous share [begin, end) of `count` items
      std::pair<unsigned int, unsigned int>
      share(const std::size_t count, const unsigned int t) const;
      /// job(t) for every thread t, on the pool (job(0) on the caller)
      void
      in_parallel(const std::function<void(unsigned int)> &job);

      std::vector<Species> species;
      /// what the contacts of species a and b share (a * n + b), and of
      /// species a and the walls
      std::vector<MaterialPair> species_pairs, wall_pairs;
      Material                  wall_material;
      ContactCoefficients       coefficients;
      std::vector<Wall>         walls;
      Vector3                   gravity;
      PeriodicBox               box;
      std::vector<Contact>      open_contacts;
      Particles                 grains;
      CellList                  search;
      /// Verlet list: the pairs within the contact distance plus a skin at
      /// the last build, their constants and their tangential springs
      /// delta_t (zero while open); rebuilt once a grain has moved by half
      /// the skin
      void
      rebuild_neighbour_list();
      void
      sort_grains_in_space();
      /// neighbour_pairs from the threads' found pairs: grouped by their
      /// first grain, in the order found, without the frozen pairs
      void
      group_pairs_by_first_grain();
      /// pair_split from the list's open pairs and contacts
      void
      split_pairs_by_work();
      /// the cost of a contact against that of an open pair in the contact
      /// loop (doc/dem.md: the threads' split)
      static constexpr float                             contact_work = 4.f;
      std::vector<std::pair<unsigned int, unsigned int>> neighbour_pairs;
      std::vector<ContactConstants>                      neighbour_constants;
      std::vector<Vector3>                               neighbour_springs;
      /// the periodic image of each pair, gap = x_i - x_j + shift, as the
      /// index of its shift in `image_shifts` (empty without a periodic
      /// axis): -L, 0 or L along each axis, 27 in all, so that the list
      /// streams one byte per pair for it
      std::vector<unsigned char> neighbour_shifts;
      std::array<Vector3, 27>    image_shifts;
      std::vector<Vector3>       reference_positions;
      /// the last list and its springs while the new one is built, and the
      /// start of each grain's pairs in it
      std::vector<std::pair<unsigned int, unsigned int>> old_pairs;
      std::vector<Vector3>                               old_springs;
      std::vector<ContactConstants>                      old_constants;
      std::vector<unsigned int>                          first_pair;
      /// what the threads 1, 2, ... add to a new list (thread 0 writes
      /// into it), and every thread's pairs as the search found them
      struct ListPart
      {
        std::vector<std::pair<unsigned int, unsigned int>> found;
      };
      std::vector<ListPart>     list_parts;
      std::vector<unsigned int> group_start;
      /// per listed pair, its cost in the contact loop at the split
      std::vector<float> pair_work;
      double             skin          = 0.;
      double             skin_fraction = 0.1;
      bool               list_current  = false;
      bool               spatial_sort  = false;
      /// the listed pairs' constants are those of the grains as they are
      bool constants_current = false;
      /// per grain and wall
      std::vector<Vector3>       wall_springs;
      std::vector<PairConstants> wall_pair_constants;
      /// per wall, in increasing order, the mobile grains within a skin of
      /// it at the last list build: no other can reach it before the next
      std::vector<std::vector<unsigned int>> wall_candidates;
      double                                 elastic        = 0.;
      bool                                   forces_current = false;
      bool                                   recording      = true;
      /// per thread: the pair forces of threads 1, 2, ... (zero between
      /// steps), the elastic energy and the recorded contacts
      struct alignas(64) ThreadSums // one cache line apart
      {
        std::vector<Vector3> force, torque;
        double               elastic = 0.;
        std::vector<Contact> contacts, wall_contacts;
      };
      unsigned int            n_threads = 1;
      std::vector<ThreadSums> thread_sums;
      std::vector<char>       moved_flags;
      /// each thread's range of the list, [pair_split[t], pair_split[t + 1])
      std::vector<std::size_t> pair_split;
      /// kept across steps (a copy of the system shares it: both run on
      /// the caller's thread)
      std::shared_ptr<WorkerPool> workers;
      PhaseTimes                  times;
    };
  } // namespace dem
} // namespace grainflow

#endif
