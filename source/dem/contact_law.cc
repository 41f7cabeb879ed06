#include <grainflow/dem/contact_law.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace dem
  {
    namespace
    {
      /// 1/E_eff term of one material, (1 - nu^2)/E
      double
      normal_compliance(const Material &m)
      {
        return (1. - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
      }

      /// 1/G_eff term of one material, 2 (1 + nu)(2 - nu)/E
      double
      shear_compliance(const Material &m)
      {
        return 2. * (1. + m.poisson_ratio) * (2. - m.poisson_ratio)
               / m.youngs_modulus;
      }

      PairConstants
      make_pair(const Material &a,
                const Material &b,
                const double    effective_radius,
                const double    effective_mass,
                const double    restitution,
                const double    friction)
      {
        return MaterialPair::of(a, b, restitution, friction)
          .contact(effective_radius, effective_mass);
      }
    } // namespace



    MaterialPair
    MaterialPair::of(const Material &a,
                     const Material &b,
                     const double    restitution,
                     const double    friction)
    {
      // PHYSICS.md section 4
      MaterialPair m;
      m.effective_modulus = 1. / (normal_compliance(a) + normal_compliance(b));
      m.shear_modulus     = 1. / (shear_compliance(a) + shear_compliance(b));
      m.damping           = damping_from_restitution(restitution);
      m.friction          = friction;
      return m;
    }



    PairConstants
    MaterialPair::contact(const double effective_radius,
                          const double effective_mass) const
    {
      // PHYSICS.md section 4: k_n = (4/3) sqrt(R_eff) E_eff,
      // k_t = 8 sqrt(R_eff) G_eff, eta = alpha sqrt(m_eff k)
      PairConstants p;
      p.effective_radius  = effective_radius;
      p.effective_mass    = effective_mass;
      p.effective_modulus = effective_modulus;
      p.normal_stiffness
        = 4. / 3. * std::sqrt(effective_radius) * effective_modulus;
      p.tangential_stiffness = 8. * std::sqrt(effective_radius) * shear_modulus;
      p.normal_damping
        = damping * std::sqrt(effective_mass * p.normal_stiffness);
      p.tangential_damping
        = damping * std::sqrt(effective_mass * p.tangential_stiffness);
      p.friction = friction;
      return p;
    }



    double
    damping_from_restitution(const double restitution)
    {
      if (restitution >= 1.)
        return 0.;
      const double log_e = std::log(restitution);
      return std::sqrt(5.) * std::abs(log_e)
             / std::sqrt(log_e * log_e + pi * pi);
    }



    PairConstants
    PairConstants::particle_pair(const Material &a,
                                 const double    radius_a,
                                 const double    mass_a,
                                 const Material &b,
                                 const double    radius_b,
                                 const double    mass_b,
                                 const double    restitution,
                                 const double    friction)
    {
      return make_pair(a,
                       b,
                       1. / (1. / radius_a + 1. / radius_b),
                       1. / (1. / mass_a + 1. / mass_b),
                       restitution,
                       friction);
    }



    PairConstants
    PairConstants::wall_pair(const Material &grain,
                             const double    radius,
                             const double    mass,
                             const Material &wall,
                             const double    restitution,
                             const double    friction)
    {
      return make_pair(grain, wall, radius, mass, restitution, friction);
    }



    double
    PairConstants::hertz_contact_time(const double impact_speed) const
    {
      return 2.87
             * std::pow(effective_mass * effective_mass
                          / (effective_radius * effective_modulus
                             * effective_modulus * impact_speed),
                        0.2);
    }



    double
    rayleigh_time(const Material &material, const double radius)
    {
      const double shear_modulus
        = material.youngs_modulus / (2. * (1. + material.poisson_ratio));
      return pi * radius * std::sqrt(material.density / shear_modulus)
             / (0.1631 * material.poisson_ratio + 0.8766);
    }
  } // namespace dem
} // namespace grainflow
