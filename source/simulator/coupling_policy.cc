#include <grainflow/simulator/coupling_policy.h>

#include <sstream>

namespace grainflow
{
  namespace simulator
  {
    CouplingPolicy::CouplingPolicy(const bool         flow_solved,
                                   const bool         flow_transient,
                                   const bool         depends_on_concentration,
                                   const double       reflow_tolerance,
                                   const std::string &why_independent)
        : mode(!flow_solved               ? FlowSolve::never
               : flow_transient           ? FlowSolve::every_step
               : depends_on_concentration ? FlowSolve::when_concentration_moved
                                          : FlowSolve::once)
        , depends(flow_solved && depends_on_concentration)
        , tolerance(reflow_tolerance)
        , why_independent(why_independent)
    {
    }



    CouplingPolicy::FlowSolve
    CouplingPolicy::flow_solve() const
    {
      return mode;
    }



    bool
    CouplingPolicy::transient() const
    {
      return mode == FlowSolve::every_step;
    }



    bool
    CouplingPolicy::flow_outdated(const LA::MPI::Vector &phi,
                                  const LA::MPI::Vector &phi_at_solve) const
    {
      if (mode != FlowSolve::when_concentration_moved)
        return false;
      LA::MPI::Vector change(phi);
      change -= phi_at_solve;
      return change.linfty_norm() > tolerance;
    }



    std::string
    CouplingPolicy::description() const
    {
      std::ostringstream text;
      if (mode == FlowSolve::never)
        return "none: the flow is prescribed";
      if (depends)
        text << "two-way (d_mix, rho_mix follow phi)";
      else
        text << why_independent;
      switch (mode)
      {
        case FlowSolve::once:
          text << ", so the flow is solved once";
          break;
        case FlowSolve::every_step:
          text << "; the flow is solved at every flow step";
          break;
        default:
          text << "; the flow is re-solved when max|phi - phi at the last "
                  "flow solve| > "
               << tolerance;
      }
      return text.str();
    }
  } // namespace simulator
} // namespace grainflow
