#include <grainflow/core/input_error.h>
#include <grainflow/rheology/viscosity.h>

#include <cmath>
#include <sstream>

namespace grainflow
{
  namespace rheology
  {
    void
    Regularisation::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Regularisation");
      prm.declare_entry("Minimum shear rate",
                        "1e-3",
                        dealii::Patterns::Double(0.),
                        "gdot_min of the shear-rate floor gdot -> sqrt(gdot^2 "
                        "+ gdot_min^2) (Bercovier & Engelman 1980), in 1/s. "
                        "Must be positive unless the flow never stops.");
      prm.declare_entry("Minimum pressure",
                        "1e-3",
                        dealii::Patterns::Double(0.),
                        "p_min of the pressure floor p >= p_min used in eta "
                        "and I (R1)-(R2), in Pa.");
      prm.declare_entry("Maximum viscosity",
                        "1e8",
                        dealii::Patterns::Double(0.),
                        "Cap eta <= eta_max on the effective viscosity, in "
                        "Pa s.");
      prm.leave_subsection();
    }



    Regularisation
    Regularisation::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Regularisation");
      Regularisation r;
      r.minimum_shear_rate = prm.get_double("Minimum shear rate");
      r.minimum_pressure   = prm.get_double("Minimum pressure");
      r.maximum_viscosity  = prm.get_double("Maximum viscosity");
      prm.leave_subsection();
      require_input(r.maximum_viscosity > 0.,
                    "Rheology/Regularisation/Maximum viscosity",
                    "the viscosity cap must be positive");
      require_input(r.minimum_shear_rate > 0. || r.maximum_viscosity < 1e300,
                    "Rheology/Regularisation/Minimum shear rate",
                    "without a shear-rate floor the viscosity is unbounded");
      return r;
    }



    std::pair<double, double>
    Regularisation::floored_pressure(const double p) const
    {
      return p < minimum_pressure ? std::make_pair(minimum_pressure, 0.)
                                  : std::make_pair(p, 1.);
    }



    namespace
    {
      /// gdot_reg = sqrt(gdot^2 + gdot_min^2) and I (R2) at the floored
      /// pressure p
      ViscosityEvaluation
      regularised_point(const Regularisation &regularisation,
                        const double          shear_rate,
                        const double          p,
                        const double          diameter,
                        const double          density)
      {
        const double        gdot_min = regularisation.minimum_shear_rate;
        ViscosityEvaluation result{};
        result.regularised_shear_rate
          = std::sqrt(shear_rate * shear_rate + gdot_min * gdot_min);
        result.inertial_number = result.regularised_shear_rate * diameter
                                 / std::sqrt(p / density); // (R2)
        return result;
      }
    } // namespace



    MixtureViscosity::MixtureViscosity(
      std::shared_ptr<const FrictionLaw> friction_law,
      const Regularisation              &regularisation,
      const NonlocalFluidityParameters  &nonlocal)
        : regularisation(regularisation)
        , law(std::move(friction_law))
        , fluidity(*law, nonlocal, regularisation.minimum_pressure)
    {
    }



    ViscosityEvaluation
    MixtureViscosity::evaluate(const double shear_rate,
                               const double pressure,
                               const double diameter,
                               const double density) const
    {
      const auto [p, dp_dpressure] = regularisation.floored_pressure(pressure);
      ViscosityEvaluation result
        = regularised_point(regularisation, shear_rate, p, diameter, density);
      const double gdot_reg = result.regularised_shear_rate;
      result.friction       = law->friction(result.inertial_number);
      result.viscosity      = result.friction * p / gdot_reg; // (R1)

      if (result.viscosity > regularisation.maximum_viscosity)
      {
        result.viscosity = regularisation.maximum_viscosity;
        result.viscosity_shear_rate_derivative_over_shear_rate = 0.;
        result.viscosity_pressure_derivative                   = 0.;
        return result;
      }

      // nu = I mu'(I)/mu; with dI/dgdot = I/gdot and dI/dp = -I/(2p):
      // d eta/d gdot_reg = eta (nu - 1)/gdot_reg, d eta/dp = eta (1 - nu/2)/p
      const double nu = (result.friction > 0.)
                          ? result.inertial_number
                              * law->friction_derivative(result.inertial_number)
                              / result.friction
                          : 0.;
      result.viscosity_shear_rate_derivative_over_shear_rate
        = result.viscosity * (nu - 1.) / (gdot_reg * gdot_reg);
      result.viscosity_pressure_derivative
        = result.viscosity * (1. - nu / 2.) / p * dp_dpressure;
      return result;
    }



    ViscosityEvaluation
    MixtureViscosity::evaluate_with_fluidity(const double shear_rate,
                                             const double pressure,
                                             const double diameter,
                                             const double density,
                                             const double fluidity) const
    {
      const auto [p, dp_dpressure] = regularisation.floored_pressure(pressure);
      ViscosityEvaluation result
        = regularised_point(regularisation, shear_rate, p, diameter, density);
      const double gdot_reg = result.regularised_shear_rate;
      result.viscosity_shear_rate_derivative_over_shear_rate = 0.;
      // (K4): gdot = mu g, so eta = mu p / gdot = p / g
      const double eta_max = regularisation.maximum_viscosity;
      if (!(fluidity * eta_max > p))
      {
        result.viscosity                     = eta_max;
        result.viscosity_pressure_derivative = 0.;
      }
      else
      {
        result.viscosity                     = p / fluidity;
        result.viscosity_pressure_derivative = dp_dpressure / fluidity;
      }
      result.friction = result.viscosity * gdot_reg / p;
      return result;
    }



    bool
    MixtureViscosity::is_nonlocal() const
    {
      return fluidity.parameters.enabled;
    }



    const LocalFluidity &
    MixtureViscosity::local_fluidity() const
    {
      return fluidity;
    }



    const FrictionLaw &
    MixtureViscosity::friction_law() const
    {
      return *law;
    }



    std::shared_ptr<const FrictionLaw>
    MixtureViscosity::shared_friction_law() const
    {
      return law;
    }



    std::string
    MixtureViscosity::description() const
    {
      std::ostringstream s;
      s << "friction law '" << law->name() << "'";
      if (const auto *pr
          = dynamic_cast<const PartiallyRegularisedFrictionLaw *>(law.get()))
        s << " (I_1 = " << pr->transition_inertial_number() << ")";
      s << "; regularisation: gdot_min = " << regularisation.minimum_shear_rate
        << " 1/s, p_min = " << regularisation.minimum_pressure
        << " Pa, eta_max = " << regularisation.maximum_viscosity << " Pa s";
      if (is_nonlocal())
      {
        const auto &k = fluidity.parameters;
        s << "; nonlocal fluidity (K4): A = " << k.amplitude << ", walls ";
        if (k.wall_fluidity_ratio >= 0.)
          s << "g_w = " << k.wall_fluidity_ratio << " g_loc";
        else
          s << "n . grad g = 0";
      }
      return s.str();
    }
  } // namespace rheology
} // namespace grainflow
