#ifndef grainflow_rheology_local_fluidity_h
#define grainflow_rheology_local_fluidity_h

#include <deal.II/base/parameter_handler.h>

#include <grainflow/rheology/friction_law.h>

#include <vector>

namespace grainflow
{
  namespace rheology
  {
    /**
     * The parameters of the nonlocal granular fluidity (PHYSICS.md K4;
     * Kamrin & Koval, PRL 2012; Henann & Kamrin, PNAS 2013), in
     * Rheology/Nonlocal fluidity.
     */
    struct NonlocalFluidityParameters
    {
      bool enabled = false;
      /// A of the cooperativity length xi = A d / sqrt(|mu - mu_s|)
      double amplitude = 0.48;
      /**
       * The fluidity a rough wall imposes as a multiple of the local one
       * there, g_w = beta g_loc(mu_w, p_w): the agitation of grains against
       * a bumpy base; negative: no wall condition, n . grad g = 0 there as
       * on every other boundary.
       */
      double wall_fluidity_ratio = -1.;
      /// |mu - mu_s| >= this in xi, which diverges at mu = mu_s
      double minimum_friction_excess = 1e-3;
      /// the steady flow's fixed point between flow and fluidity stops when
      /// the fluidity changes by less than this (relative l2)
      double       tolerance          = 1e-4;
      unsigned int maximum_iterations = 30;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      /// in the Rheology subsection
      static NonlocalFluidityParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * The pointwise relations of K4, plain functions testable without a
     * mesh. With mu = |tau| / p the stress ratio and the local law mu(I)
     * inverted, I_loc(mu):
     *   g_loc = I_loc(mu) sqrt(p / rho) / (d mu)   (gdot = mu g where local)
     *   xi    = A d / sqrt(|mu - mu_s|)
     * which for mu(I) = mu_s + b I is Henann & Kamrin's
     * g_loc = sqrt(p / (rho d^2)) (mu - mu_s) / (b mu).
     */
    class LocalFluidity
    {
    public:
      LocalFluidity(const FrictionLaw                &law,
                    const NonlocalFluidityParameters &parameters,
                    const double                      minimum_pressure);

      /// I with mu(I) = mu; 0 for mu <= mu(0); at most 1, the end of the
      /// dense regime
      double
      local_inertial_number(const double friction) const;
      double
      local_fluidity(const double friction,
                     const double pressure,
                     const double diameter,
                     const double density) const;
      double
      cooperativity_length(const double friction, const double diameter) const;
      /// g_w = beta g_loc
      double
      wall_fluidity(const double friction,
                    const double pressure,
                    const double diameter,
                    const double density) const;

      const NonlocalFluidityParameters parameters;

    private:
      const FrictionLaw &law;
      const double       minimum_pressure;
    };

    /// The flow state K4 reads at the points of one quadrature on a cell.
    struct FluidityInput
    {
      std::vector<double> friction;
      std::vector<double> pressure;
      std::vector<double> diameter;
      std::vector<double> density;
      void
      resize(const unsigned int n);
    };

  } // namespace rheology
} // namespace grainflow

#endif
