#include <grainflow/core/input_error.h>
#include <grainflow/rheology/local_fluidity.h>

#include <algorithm>
#include <cmath>

namespace grainflow
{
  namespace rheology
  {
    void
    NonlocalFluidityParameters::declare_parameters(
      dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Bool;
      using dealii::Patterns::Double;
      using dealii::Patterns::Integer;
      prm.enter_subsection("Nonlocal fluidity");
      prm.declare_entry("Enabled",
                        "false",
                        Bool(),
                        "The nonlocal granular fluidity (PHYSICS.md K4; "
                        "Henann & Kamrin 2013): eta = p / g with g from "
                        "xi^2 lap g = g - g_loc instead of the local mu(I).");
      prm.declare_entry("Amplitude",
                        "0.48",
                        Double(0.),
                        "A of the cooperativity length xi = A d / sqrt(|mu - "
                        "mu_s|); 0.48 is Henann & Kamrin's (2013) for glass "
                        "beads.");
      prm.declare_entry("Wall fluidity ratio",
                        "-1",
                        Double(),
                        "beta of g_w = beta g_loc, the fluidity a rough wall "
                        "(a boundary where the velocity is prescribed, or a "
                        "Coulomb wall) imposes; negative: n . grad g = 0 "
                        "there as on the other boundaries.");
      prm.declare_entry("Minimum friction excess",
                        "1e-3",
                        Double(0.),
                        "The floor on |mu - mu_s| in xi, which diverges at "
                        "mu = mu_s.");
      prm.declare_entry("Tolerance",
                        "1e-4",
                        Double(0.),
                        "A steady flow's iteration between flow and "
                        "fluidity stops when g changes by less than this "
                        "(relative l2).");
      prm.declare_entry("Maximum iterations",
                        "30",
                        Integer(1),
                        "The most flow-fluidity iterations of a steady "
                        "flow.");
      prm.leave_subsection();
    }



    NonlocalFluidityParameters
    NonlocalFluidityParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      NonlocalFluidityParameters p;
      prm.enter_subsection("Nonlocal fluidity");
      p.enabled                 = prm.get_bool("Enabled");
      p.amplitude               = prm.get_double("Amplitude");
      p.wall_fluidity_ratio     = prm.get_double("Wall fluidity ratio");
      p.minimum_friction_excess = prm.get_double("Minimum friction excess");
      p.tolerance               = prm.get_double("Tolerance");
      p.maximum_iterations      = prm.get_integer("Maximum iterations");
      prm.leave_subsection();
      if (p.enabled)
      {
        require_input(p.amplitude > 0.,
                      "Rheology/Nonlocal fluidity/Amplitude",
                      "the cooperativity length needs A > 0");
        require_input(p.minimum_friction_excess > 0.,
                      "Rheology/Nonlocal fluidity/Minimum friction excess",
                      "must be positive: xi diverges at mu = mu_s");
      }
      return p;
    }



    LocalFluidity::LocalFluidity(const FrictionLaw                &law,
                                 const NonlocalFluidityParameters &parameters,
                                 const double minimum_pressure)
        : parameters(parameters)
        , law(law)
        , minimum_pressure(std::max(minimum_pressure, 1e-12))
    {
    }



    double
    LocalFluidity::local_inertial_number(const double friction) const
    {
      // the dense inertial regime ends near I = 1 (GDR MiDi 2004): a
      // stress ratio beyond mu(1), as at a free surface where p -> 0, is
      // not read as faster flow
      const double I_max = 1.;
      if (friction <= law.friction(0.))
        return 0.;
      if (friction >= law.friction(I_max))
        return I_max;
      return inertial_number_for_friction(law, friction, I_max);
    }



    double
    LocalFluidity::local_fluidity(const double friction,
                                  const double pressure,
                                  const double diameter,
                                  const double density) const
    {
      // (K4): where the local law holds gdot = mu g, so g_loc = I_loc(mu)
      // sqrt(p/rho) / (d mu) with I = gdot d / sqrt(p/rho) (R2)
      const double I = local_inertial_number(friction);
      if (I <= 0.)
        return 0.;
      const double p = std::max(pressure, minimum_pressure);
      return I * std::sqrt(p / density) / (diameter * friction);
    }



    double
    LocalFluidity::cooperativity_length(const double friction,
                                        const double diameter) const
    {
      const double excess = std::max(std::abs(friction - law.friction(0.)),
                                     parameters.minimum_friction_excess);
      return parameters.amplitude * diameter / std::sqrt(excess);
    }



    double
    LocalFluidity::wall_fluidity(const double friction,
                                 const double pressure,
                                 const double diameter,
                                 const double density) const
    {
      return parameters.wall_fluidity_ratio
             * local_fluidity(friction, pressure, diameter, density);
    }



    void
    FluidityInput::resize(const unsigned int n)
    {
      friction.resize(n);
      pressure.resize(n);
      diameter.resize(n);
      density.resize(n);
    }
  } // namespace rheology
} // namespace grainflow
