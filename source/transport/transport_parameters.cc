#include <grainflow/core/input_error.h>
#include <grainflow/transport/transport_parameters.h>

namespace grainflow
{
  namespace transport
  {
    void
    TransportParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Transport");
      prm.declare_entry("Degree",
                        "1",
                        Patterns::Integer(0, 4),
                        "Polynomial degree p of the discontinuous elements of "
                        "phi (L2 order p + 1 for smooth solutions, T3).");
      prm.declare_entry("Courant number",
                        "0.25",
                        Patterns::Double(0., 1.),
                        "Fraction of the bound-preserving time step of Zhang "
                        "& Shu (2010): with D = 0 (SSP-RK3) up to 1 keeps 0 "
                        "<= phi <= 1; with diffusion (IMEX ARS(2,3,2)) the "
                        "step is stable up to about 0.3 (measured on T1).");
      prm.declare_entry("Limiter",
                        "true",
                        Patterns::Bool(),
                        "Bound-preserving scaling limiter (keeps cell "
                        "averages, hence mass).");
      prm.declare_entry("Diffusion tolerance",
                        "1e-12",
                        Patterns::Double(0.),
                        "Relative tolerance of the implicit diffusion solves "
                        "(it bounds the mass error they make).");
      prm.declare_entry(
        "Time integration",
        "IMEX",
        Patterns::Selection("IMEX|split|implicit advection"),
        "How diffusion is stepped with the hyperbolic part. IMEX: ARS(2,3,2) "
        "at every step, diffusion implicit (steady states do not depend on "
        "the step; Courant number up to about 0.3). split: Lie splitting "
        "over the Splitting interval, the hyperbolic part in SSP-RK3 "
        "sub-steps (bound preserving up to Courant number 1), then one "
        "backward-Euler diffusion solve; first order in the interval. "
        "implicit advection: IMEX ARS(2,2,2) over the Splitting interval "
        "(the flow's step), the flux phi u + phi (1 - phi) V linearly "
        "implicit (V and 1 - phi taken at phi extrapolated from the last "
        "step to each stage), with the diffusion and the flux through a "
        "free surface; only phi div u_h and sources explicit; second "
        "order; a step whose cell averages leave "
        "[0, 1] is halved, up to 3 times, then taken in SSP-RK3 sub-steps.");
      prm.declare_entry("Splitting interval",
                        "0.01",
                        Patterns::Double(0.),
                        "The split and implicit advection schemes' "
                        "interval [s], cut to the flow's step in a "
                        "transient run.");
      prm.declare_entry("Two-way coupling",
                        "true",
                        Patterns::Bool(),
                        "d_mix(phi) and rho_mix(phi) (R3, R4) enter the "
                        "inertial number and the bulk density of the flow.");
      prm.declare_entry("Reflow tolerance",
                        "0.02",
                        Patterns::Double(0.),
                        "Re-solve the flow when max|phi - phi at the last "
                        "flow solve| exceeds this (0: at every step).");
      prm.declare_entry("Closure refresh tolerance",
                        "0.005",
                        Patterns::Double(0.),
                        "Recompute the kinetic stress sigma_k = rho_b <v'v'> "
                        "of K1 and K2, which follows phi through rho_b and "
                        "d_mix, when max|phi - phi at its last evaluation| "
                        "exceeds this, whether or not the flow is re-solved "
                        "(0: after every step). A D that follows phi is "
                        "reassembled at every step.");
      prm.declare_entry("Initial concentration",
                        "",
                        Patterns::Anything(),
                        "phi_0(x, y) of species 0 as an expression; empty: "
                        "the uniform Mixture/Initial concentrations.");
      prm.declare_entry("Bins",
                        "20",
                        Patterns::Integer(2),
                        "Slabs across the layer (along y) for S(t).");
      prm.leave_subsection();
    }



    TransportParameters
    TransportParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Transport");
      TransportParameters p;
      p.degree                 = prm.get_integer("Degree");
      p.courant_number         = prm.get_double("Courant number");
      p.limiter                = prm.get_bool("Limiter");
      p.diffusion_tolerance    = prm.get_double("Diffusion tolerance");
      const std::string scheme = prm.get("Time integration");
      p.time_integration
        = scheme == "split" ? TransportParameters::TimeIntegration::split
          : scheme == "implicit advection"
            ? TransportParameters::TimeIntegration::implicit_advection
            : TransportParameters::TimeIntegration::imex;
      p.splitting_interval = prm.get_double("Splitting interval");
      require_input(p.splitting_interval > 0.,
                    "Transport/Splitting interval",
                    "must be positive");
      p.two_way_coupling          = prm.get_bool("Two-way coupling");
      p.reflow_tolerance          = prm.get_double("Reflow tolerance");
      p.closure_refresh_tolerance = prm.get_double("Closure refresh tolerance");
      p.initial_concentration     = prm.get("Initial concentration");
      p.n_bins                    = prm.get_integer("Bins");
      prm.leave_subsection();
      return p;
    }
  } // namespace transport
} // namespace grainflow
