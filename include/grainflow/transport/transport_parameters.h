#ifndef grainflow_transport_transport_parameters_h
#define grainflow_transport_transport_parameters_h

#include <deal.II/base/parameter_handler.h>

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

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      static TransportParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };
  } // namespace transport
} // namespace grainflow

#endif
