#include <grainflow/dem/particles.h>

namespace grainflow
{
  namespace dem
  {
    void
    Particles::add(const unsigned int species_index,
                   const double       r,
                   const double       density,
                   const Vector3     &x,
                   const Vector3     &v,
                   const bool         is_frozen)
    {
      const double m = 4. / 3. * pi * r * r * r * density;
      position.push_back(x);
      velocity.push_back(v);
      angular_velocity.push_back(Vector3());
      force.push_back(Vector3());
      torque.push_back(Vector3());
      radius.push_back(r);
      mass.push_back(m);
      moment_of_inertia.push_back(0.4 * m * r * r);
      species.push_back(species_index);
      frozen.push_back(is_frozen);
      id.push_back(id.size());
    }



    namespace
    {
      template <typename T>
      void
      reorder(std::vector<T> &values, const std::vector<unsigned int> &order)
      {
        std::vector<T> old(std::move(values));
        values.resize(old.size());
        for (unsigned int k = 0; k < order.size(); ++k)
          values[k] = old[order[k]];
      }
    } // namespace



    void
    Particles::permute(const std::vector<unsigned int> &order)
    {
      reorder(position, order);
      reorder(velocity, order);
      reorder(angular_velocity, order);
      reorder(force, order);
      reorder(torque, order);
      reorder(radius, order);
      reorder(mass, order);
      reorder(moment_of_inertia, order);
      reorder(species, order);
      reorder(frozen, order);
      reorder(id, order);
    }
  } // namespace dem
} // namespace grainflow
