#ifndef grainflow_transport_transport_parameters_h
#define grainflow_transport_transport_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace grainflow
{
  namespace transport
  {
    /// Subsection "Transport": the discretisation of (T1).
    struct TransportParameters
    {
      /// polynomial degree p of the discontinuous elements
      unsigned int degree;
      /// fraction of the bound-preserving step (Zhang & Shu 2010); <= 1
      /// keeps 0 <= phi <= 1
      double courant_number;
      /// the bound-preserving scaling limiter (off only to show what it does)
      bool limiter;
      /// relative tolerance of the implicit diffusion solves
      double diffusion_tolerance;
      /// how diffusion and the hyperbolic part are stepped together
      enum class TimeIntegration
      {
        /// IMEX ARS(2,3,2) at every step (steady states independent of
        /// the step; the explicit part stable to a Courant number ~0.3)
        imex,
        /// Lie splitting: SSP-RK3 sub-steps of the hyperbolic part (bound
        /// preserving up to a Courant number 1), then one backward-Euler
        /// diffusion solve over the splitting interval
        split,
        /// IMEX ARS(2,2,2) over the splitting interval: the flux linearly
        /// implicit with the diffusion; a step whose cell averages leave
        /// [0, 1] is halved, then taken in SSP-RK3 sub-steps
        implicit_advection
      } time_integration;
      /// the split and implicit schemes' interval [s]
      double splitting_interval;

      /// Simulator coupling: d_mix(phi) and rho_mix(phi) enter the flow
      bool two_way_coupling;
      /// re-solve the flow when max|phi - phi at the last flow solve| exceeds
      double reflow_tolerance;
      /// recompute sigma_k (K1, K2) when max|phi - phi at its last
      /// evaluation| exceeds this: rho_b and d_mix in it follow phi
      double closure_refresh_tolerance;
      /// phi_0(x, y) of species 0; empty: the Mixture's initial value
      std::string initial_concentration;
      /// slabs across the layer (y) for S(t)
      unsigned int n_bins;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      static TransportParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };
  } // namespace transport
} // namespace grainflow

#endif
