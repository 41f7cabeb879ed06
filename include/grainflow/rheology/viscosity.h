#ifndef grainflow_rheology_viscosity_h
#define grainflow_rheology_viscosity_h

#include <deal.II/base/parameter_handler.h>

#include <grainflow/rheology/friction_law.h>
#include <grainflow/rheology/local_fluidity.h>

#include <memory>
#include <string>
#include <utility>

namespace grainflow
{
  namespace rheology
  {
    /**
     * Regularisation of eta = mu(I) p / gdot (PHYSICS.md "Well-posedness and
     * regularisation"): shear-rate floor gdot -> sqrt(gdot^2 + gdot_min^2)
     * (Bercovier-Engelman), pressure floor p >= p_min, cap eta <= eta_max.
     */
    struct Regularisation
    {
      double minimum_shear_rate;
      double minimum_pressure;
      double maximum_viscosity;

      /// the pressure eta and I see, max(p, p_min), and its derivative by p
      std::pair<double, double>
      floored_pressure(const double p) const;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      static Regularisation
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * Everything the flow solver needs at one point: the effective viscosity
     * and its partial derivatives, for the consistent Newton Jacobian.
     */
    struct ViscosityEvaluation
    {
      double viscosity;
      /// d eta / d gdot_reg divided by gdot_reg: the factor of the Newton
      /// term, finite at gdot = 0.
      double viscosity_shear_rate_derivative_over_shear_rate;
      double viscosity_pressure_derivative;
      double inertial_number;
      double friction;
      double regularised_shear_rate;
    };

    /**
     * The effective viscosity of the mixture (R1)-(R2):
     * eta = mu(I) p / gdot with I = gdot d_mix / sqrt(p / rho_mix).
     */
    class MixtureViscosity
    {
    public:
      MixtureViscosity(std::shared_ptr<const FrictionLaw> friction_law,
                       const Regularisation              &regularisation,
                       const NonlocalFluidityParameters  &nonlocal = {});

      /**
       * `shear_rate` is gdot = sqrt(2 D:D) of the current velocity, `pressure`
       * the current pressure, `diameter` and `density` the mixture d_mix (R3)
       * and rho_mix (R4).
       */
      ViscosityEvaluation
      evaluate(const double shear_rate,
               const double pressure,
               const double diameter,
               const double density) const;

      /**
       * The nonlocal rheology (K4): eta = p / g with the fluidity g given
       * (frozen: d eta / d gdot = 0, d eta / dp = 1 / g); `friction` is the
       * stress ratio eta gdot / p that results.
       */
      ViscosityEvaluation
      evaluate_with_fluidity(const double shear_rate,
                             const double pressure,
                             const double diameter,
                             const double density,
                             const double fluidity) const;

      /// whether the flow takes the nonlocal fluidity (K4)
      bool
      is_nonlocal() const;
      const LocalFluidity &
      local_fluidity() const;

      const FrictionLaw &
      friction_law() const;
      std::shared_ptr<const FrictionLaw>
      shared_friction_law() const;

      const Regularisation regularisation;

      /// One line for the run log naming the law and active regularisation.
      std::string
      description() const;

    private:
      std::shared_ptr<const FrictionLaw> law;
      LocalFluidity                      fluidity;
    };
  } // namespace rheology
} // namespace grainflow

#endif
