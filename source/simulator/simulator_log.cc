#include <grainflow/simulator/simulator.h>

namespace grainflow
{
  namespace simulator
  {
    template <int dim>
    void
    Simulator<dim>::log_segregation_setup(const CouplingPolicy &coupling) const
    {
      const auto &species = mixture.species;
      // What is active and why (DESIGN: the log says at start what runs).
      pcout << "  segregation: " << segregation->closure->summary() << '\n'
            << "  diffusion: " << segregation->diffusion_summary()
            << (segregation->diffusivity_varies()
                  ? "; reassembled at every step (it follows phi)"
                  : std::string())
            << '\n'
            << "  kinetic stress: ";
      if (!segregation->kinetic_stress)
        pcout << "not computed (nothing active reads it"
              << (segregation->unread_kinetic_stress.empty()
                    ? std::string(")")
                    : "; the model '" + segregation->unread_kinetic_stress
                        + "' is set but not built)")
              << '\n';
      else
      {
        pcout << segregation->kinetic_stress->summary();
        if (transport->kinetic_stress_follows_concentration())
          pcout << "; recomputed when max|phi - phi at its last evaluation| > "
                << transport_parameters.closure_refresh_tolerance
                << " (rho_b and d_mix in it follow phi)";
        else
          pcout << "; recomputed only with the flow (it does not depend on "
                   "phi)";
        pcout << '\n';
      }
      pcout << "  transport: discontinuous Q" << transport_parameters.degree
            << ", " << transport->n_dofs() << " DoFs, Courant number "
            << transport_parameters.courant_number << ", limiter "
            << (transport_parameters.limiter ? "on" : "off");
      using TimeIntegration = transport::TransportParameters::TimeIntegration;
      const std::string interval
        = std::to_string(transport_parameters.splitting_interval)
          + " s (or the flow's step)";
      switch (transport_parameters.time_integration)
      {
        case TimeIntegration::split:
          pcout << "; where D > 0, Lie splitting: SSP-RK3 sub-steps, then "
                   "backward-Euler diffusion every "
                << interval;
          break;
        case TimeIntegration::implicit_advection:
          pcout << "; IMEX ARS(2,2,2) steps of " << interval
                << ", the flux phi u + phi (1 - phi) V linearly implicit "
                   "with the diffusion (a step whose averages leave [0, 1] "
                   "is halved, up to 3 times, then taken in SSP-RK3 "
                   "sub-steps)";
          break;
        case TimeIntegration::imex:
          pcout << "; where D > 0, IMEX ARS(2,3,2) at every step";
          break;
      }
      pcout << '\n' << "  coupling: " << coupling.description() << '\n';
      if (mixture.dilatancy)
        pcout << "  solids fraction: f(I) = " << mixture.maximum_solids_fraction
              << " - "
              << mixture.maximum_solids_fraction
                   - mixture.minimum_solids_fraction
              << " I (R6) in the closures and in the conserved f phi, taken "
                 "with each flow solve; the flow keeps f = "
              << mixture.solids_fraction << '\n';
      if (species[0].density == species[1].density)
        pcout << "  equal particle densities: rho_b does not follow phi\n";
      pcout << std::flush;
    }



    template void
    Simulator<2>::log_segregation_setup(const CouplingPolicy &) const;
  } // namespace simulator
} // namespace grainflow
