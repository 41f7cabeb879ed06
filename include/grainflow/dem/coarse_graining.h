#ifndef grainflow_dem_coarse_graining_h
#define grainflow_dem_coarse_graining_h

#include <grainflow/dem/dem_system.h>
#include <grainflow/io/csv_table.h>

#include <array>
#include <ostream>
#include <string>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// A stress tensor, component (a, b) at entry 3 a + b, positive in
    /// compression
    using Stress = std::array<double, 9>;

    /// Slabs normal to `axis`: n equal slabs from lower to upper, of
    /// cross-section `area` (the periodic box's, across the axis)
    struct Slabs
    {
      unsigned int axis;
      double       lower, upper;
      unsigned int n;
      double       area;

      double
      width() const
      {
        return (upper - lower) / n;
      }
      double
      volume() const
      {
        return width() * area;
      }
      /// the slab holding coordinate x along the axis, or -1 outside
      int
      index(const double x) const;
    };

    /**
     * How the force-branch tensor of a contact between grains of two
     * species is shared between them (PHYSICS.md "Coarse graining"):
     * species i takes r_i/(r_i + r_j) (seed 003 (3.5)-(3.7)),
     * r_i^3/(r_i^3 + r_j^3) (seed 002 (28)) or one half (seed 001 (B3)).
     */
    enum class ContactSplit
    {
      radius_ratio,
      volume_ratio,
      equal
    };

    /// "radius ratio", "volume ratio" or "equally"
    ContactSplit
    contact_split_from_name(const std::string &name);
    /// the pattern of the names above, for declare_entry
    std::string
    contact_split_names();

    /// the share of grain i (radius r_i) in its contact with grain j by
    /// `split`; grain j takes the rest
    double
    contact_share(const double r_i, const double r_j, const ContactSplit split);

    /// the volume of a sphere (centre c, radius r along the axis) between
    /// the planes a and b normal to it
    double
    sphere_volume_between(const double c,
                          const double r,
                          const double a,
                          const double b);

    /**
     * The partial contact stresses sigma_c,s = sum_c w_s F_c (x) l_c /
     * V_slab per species s and slab (seed 003 (3.4)-(3.7)): F_c the force
     * on grain i, l_c the branch vector to i's centre, w_s the species'
     * share by `split`. A contact with a wall or a frozen grain belongs
     * wholly to the mobile grain (the wall is not part of the mixture), so
     * the partial stresses of the mobile species add up to the mixture's
     * exactly. Each contact is shared among the slabs by the length of its
     * branch segment in each, which makes the slab average exact for a
     * static packing: the weight above, counted by grain centres.
     * Indexed [species][slab]; frozen grains' species are not listed.
     */
    std::vector<std::vector<Stress>>
    partial_contact_stress(const DemSystem   &system,
                           const Slabs       &slabs,
                           const unsigned int n_species,
                           const ContactSplit split);

    /// The profiles of one species across the slabs
    struct SpeciesProfiles
    {
      std::vector<double>  solids_fraction; ///< f_s, volume in the slab
      std::vector<double>  concentration;   ///< phi_s = f_s / f
      std::vector<Vector3> velocity;        ///< volume-weighted
      /// <u'u'>, <v'v'>, <w'w'> about the mixture's mean velocity
      std::vector<Vector3> variance;
      std::vector<Stress>  kinetic_stress, contact_stress;
      /// phi_s (u_s - u): the segregation flux (PHYSICS.md "Coarse graining")
      std::vector<Vector3> flux;
      /// psi_k,s = sigma_k,s / sigma_k and psi_c,s = sigma_c,s / sigma_c,
      /// normal components across the slabs
      std::vector<double> kinetic_partition, contact_partition;
    };

    /// Slab profiles of the mixture and of each mobile species
    struct SlabProfiles : public io::ColumnTable
    {
      unsigned int         axis;
      std::vector<double>  height; ///< slab centres
      std::vector<double>  solids_fraction;
      std::vector<Vector3> velocity; ///< volume-weighted
      /// the sums over the species
      std::vector<Stress>          kinetic_stress, contact_stress;
      std::vector<SpeciesProfiles> species;
      unsigned int                 n_samples = 0;

      /// contact + kinetic, component (a, b)
      double
      stress(const unsigned int k,
             const unsigned int a,
             const unsigned int b) const
      {
        return contact_stress[k][3 * a + b] + kinetic_stress[k][3 * a + b];
      }

      /// the named columns of the output files, one value per row: the
      /// mixture first, then each species s with names suffixed _s
      io::NamedColumns
      columns() const override;
    };

    /**
     * Sums over samples of the system from which the slab profiles of
     * PHYSICS.md "Coarse graining" follow: the volume of each mobile grain
     * in each slab it reaches (sphere cut by the slab planes), its
     * volume-weighted velocity, the kinetic stress about the mixture's
     * time-averaged volume-weighted velocity of the slab (seed 001 (B1)),
     * the partial contact stresses. Frozen grains are walls and do not count.
     */
    class SlabAverage
    {
    public:
      SlabAverage(const Slabs       &slabs,
                  const unsigned int n_species,
                  const ContactSplit split);

      void
      add_sample(const DemSystem &system);
      /// the samples of another average on the same slabs
      void
      add(const SlabAverage &other);
      void
      clear();
      unsigned int
      n_samples() const
      {
        return samples;
      }
      /// the time averages over the samples added since the last clear()
      SlabProfiles
      profiles() const;

    private:
      Slabs        slabs;
      unsigned int n_species;
      ContactSplit split;
      unsigned int samples = 0;
      /// [species][slab]
      std::vector<std::vector<double>>  volume, mass;
      std::vector<std::vector<Vector3>> volume_velocity, mass_velocity;
      /// kinetic: the raw second moment sum m v v over grains' shares and
      /// samples; contact: the partial contact stresses summed over samples
      std::vector<std::vector<Stress>> kinetic, contact;
    };

    /**
     * The mean-square non-affine displacement across the slabs, <(dz -
     * <dz>_s)^2> against the lag (PHYSICS.md "Calibration": <dz^2> = 2 D
     * dt, seed 002 App. D), of the mobile grains that start between `lower`
     * and `upper`; dz is taken about the mean displacement of the grain's
     * species, which removes the segregation drift. Origins follow one
     * another every `span`, each sampled at the interval it is given.
     */
    class MeanSquareDisplacement
    {
    public:
      MeanSquareDisplacement(const unsigned int axis,
                             const double       lower,
                             const double       upper,
                             const double       span,
                             const double       interval,
                             const unsigned int n_species);
      void
      add_sample(const Particles &grains, const double time);
      /// rows lag [s], <dz^2> [m^2], number of origins averaged
      std::vector<std::array<double, 3>>
      table() const;

    private:
      unsigned int              axis;
      double                    lower, upper, span, interval;
      unsigned int              n_species;
      double                    origin_time = -1.;
      std::vector<unsigned int> tracked;
      std::vector<double>       start;
      std::vector<double>       sum;
      std::vector<unsigned int> count;
    };
  } // namespace dem
} // namespace grainflow

#endif
