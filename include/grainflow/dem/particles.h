#ifndef grainflow_dem_particles_h
#define grainflow_dem_particles_h

#include <grainflow/dem/vector3.h>

#include <vector>

namespace grainflow
{
  namespace dem
  {
    /**
     * The grains, stored as arrays (structure of arrays): the force loop
     * walks positions and velocities contiguously.
     */
    struct Particles
    {
      std::vector<Vector3>      position, velocity, angular_velocity;
      std::vector<Vector3>      force, torque;
      std::vector<double>       radius, mass, moment_of_inertia;
      std::vector<unsigned int> species;
      /// a frozen grain (rough walls, seed 001/003 bases) moves only with
      /// the velocity it was given, and has infinite mass in its contacts
      std::vector<char> frozen;
      /// the grain's index when it was added: the system may store the
      /// grains in another order (DemSystem::set_spatial_sort), and each
      /// grain keeps its id
      std::vector<unsigned int> id;

      /// a solid sphere of the given density: m = 4/3 pi r^3 rho,
      /// I = 2/5 m r^2
      void
      add(const unsigned int species_index,
          const double       radius,
          const double       density,
          const Vector3     &position,
          const Vector3     &velocity  = Vector3(),
          const bool         is_frozen = false);

      /// slot k takes the grain that was in slot order[k]
      void
      permute(const std::vector<unsigned int> &order);

      std::size_t
      size() const
      {
        return position.size();
      }
    };
  } // namespace dem
} // namespace grainflow

#endif
