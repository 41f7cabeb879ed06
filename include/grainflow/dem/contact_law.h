#ifndef grainflow_dem_contact_law_h
#define grainflow_dem_contact_law_h

#include <grainflow/dem/vector3.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace grainflow
{
  namespace dem
  {
    /// Elastic and frictional properties of a grain or wall material
    /// (PHYSICS.md section 4; seed 001 Tables I-II, seed 003 Tables 1-2).
    struct Material
    {
      double youngs_modulus;
      double poisson_ratio;
      double density;
    };

    /**
     * The damping coefficient alpha of the Tsuji law from the coefficient of
     * restitution e: alpha = sqrt(5) |ln e| / sqrt(ln^2 e + pi^2), which
     * gives e for any impact speed (PHYSICS.md section 4; 0.0750 for
     * e = 0.9). e = 1: no damping.
     */
    double
    damping_from_restitution(const double restitution);

    /**
     * What the force of one contact of the Hertz-Mindlin law with Tsuji
     * damping and Coulomb sliding reads (PHYSICS.md section 4, seed 001
     * [2a, 2b]):
     *   F_n = k_n d^{3/2} + eta_n d^{1/4} (-d_dot)   (repulsive along n)
     *   F_t = -k_t d^{1/2} delta_t - eta_t d^{1/4} v_t, |F_t| <= mu F_n
     * (kept per neighbour pair: the contact loop streams them)
     */
    struct ContactConstants
    {
      double normal_stiffness;     ///< k_n [N/m^{3/2}]
      double tangential_stiffness; ///< k_t [N/m^{3/2}]
      double normal_damping;       ///< eta_n [kg^{1/2} N^{1/2} / m^{3/4}]
      double tangential_damping;   ///< eta_t
      double friction;             ///< Coulomb mu
    };

    /**
     * The constants of one contact pair, with k_n = (4/3) sqrt(R_eff) E_eff,
     * k_t = 8 sqrt(R_eff) G_eff, eta = alpha sqrt(m_eff k) (PHYSICS.md
     * section 4). A wall has infinite radius and mass: pass the grain's
     * alone (`wall_pair`).
     */
    struct PairConstants : ContactConstants
    {
      double effective_radius;  ///< R_eff
      double effective_mass;    ///< m_eff
      double effective_modulus; ///< E_eff

      static PairConstants
      particle_pair(const Material &a,
                    const double    radius_a,
                    const double    mass_a,
                    const Material &b,
                    const double    radius_b,
                    const double    mass_b,
                    const double    restitution,
                    const double    friction);

      static PairConstants
      wall_pair(const Material &grain,
                const double    radius,
                const double    mass,
                const Material &wall,
                const double    restitution,
                const double    friction);

      /// Hertz contact time 2.87 (m_eff^2 / (R_eff E_eff^2 v))^{1/5} of an
      /// undamped impact at normal speed v (PHYSICS.md section 4)
      double
      hertz_contact_time(const double impact_speed) const;
    };

    /**
     * What the contacts between two materials share, whatever the sizes and
     * masses of the grains: E_eff, G_eff, the Tsuji alpha of the
     * restitution and the friction coefficient (PHYSICS.md section 4). A
     * contact's constants follow from these and its R_eff and m_eff, so a
     * neighbour list computes them per species pair once.
     */
    struct MaterialPair
    {
      double effective_modulus; ///< E_eff
      double shear_modulus;     ///< G_eff
      double damping;           ///< Tsuji alpha
      double friction;          ///< Coulomb mu

      static MaterialPair
      of(const Material &a,
         const Material &b,
         const double    restitution,
         const double    friction);

      /// the constants of a contact of effective radius and mass R_eff,
      /// m_eff
      PairConstants
      contact(const double effective_radius, const double effective_mass) const;
    };

    /**
     * One evaluation of the contact force on grain i from its partner j.
     * `normal` is the unit vector from j to i at the current (full-step)
     * positions, `overlap` > 0, `relative_velocity` v_i - v_j at the contact
     * point (with the rotation terms). `tangential_spring` is the history
     * delta_t: on entry the value of the last step, on exit the new one —
     * projected onto the current contact plane with its length kept
     * (objective, Vyas et al. CPC 2025), incremented by v_t dt, and cut back
     * to the Coulomb limit when the contact slides.
     */
    inline Vector3
    contact_force(const ContactConstants &pair,
                  const Vector3          &normal,
                  const double            overlap,
                  const Vector3          &relative_velocity,
                  const double            time_step,
                  Vector3                &tangential_spring)
    {
      const double  root      = std::sqrt(overlap);
      const double  quarter   = std::sqrt(root);
      const double  v_normal  = dot(relative_velocity, normal);
      const Vector3 v_tangent = relative_velocity - v_normal * normal;

      // normal: Hertz spring and Tsuji dashpot; the overlap grows at
      // -v_normal (normal points from the partner to this grain)
      const double normal_force = pair.normal_stiffness * overlap * root
                                  - pair.normal_damping * quarter * v_normal;

      // tangential history: rotate onto the current contact plane keeping
      // its length, then add this step's tangential displacement
      const double spring_length = norm(tangential_spring);
      tangential_spring -= dot(tangential_spring, normal) * normal;
      const double projected_length = norm(tangential_spring);
      if (projected_length > 0.)
        tangential_spring *= spring_length / projected_length;
      tangential_spring += time_step * v_tangent;

      const double stiffness = pair.tangential_stiffness * root;
      const double damping   = pair.tangential_damping * quarter;
      Vector3      tangential_force
        = -stiffness * tangential_spring - damping * v_tangent;
      // Coulomb: no friction while the dashpot pulls (the end of a damped
      // contact, where the normal force is tensile)
      // (compared squared, so that a sticking contact takes no root)
      const double limit = pair.friction * std::max(normal_force, 0.);
      const double magnitude_squared = dot(tangential_force, tangential_force);
      if (magnitude_squared > limit * limit)
      {
        // sliding: the force at the Coulomb limit, the spring cut back to
        // what gives it (so that a stick resumes from the limit)
        const double magnitude = std::sqrt(magnitude_squared);
        tangential_force *= magnitude > 0. ? limit / magnitude : 0.;
        tangential_spring
          = (-1. / stiffness) * (tangential_force + damping * v_tangent);
      }
      return normal_force * normal + tangential_force;
    }



    /// The elastic energy (2/5) k_n d^{5/2} of the normal spring (the
    /// tangential one is not counted: energy tests run frictionless)
    inline double
    normal_elastic_energy(const ContactConstants &pair, const double overlap)
    {
      return 0.4 * pair.normal_stiffness * overlap * overlap
             * std::sqrt(overlap);
    }


    /// Rayleigh time pi r sqrt(rho / G) / (0.1631 nu + 0.8766) of a grain
    /// (PHYSICS.md section 4): the time step must be 0.1-0.2 of it
    double
    rayleigh_time(const Material &material, const double radius);
  } // namespace dem
} // namespace grainflow

#endif
