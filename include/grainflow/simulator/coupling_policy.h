#ifndef grainflow_simulator_coupling_policy_h
#define grainflow_simulator_coupling_policy_h

#include <grainflow/core/linear_algebra.h>

#include <string>

namespace grainflow
{
  namespace simulator
  {
    /**
     * What the one time loop solves of the flow at each step, from what the
     * models depend on: a prescribed flow is never solved; a transient flow
     * at every step; a steady flow once, or again whenever phi has moved by
     * more than Transport/Reflow tolerance since the last solve if the
     * rheology depends on phi (rheology::CompositionField::
     * depends_on_concentration()).
     */
    class CouplingPolicy
    {
    public:
      enum class FlowSolve
      {
        never,
        once,
        every_step,
        when_concentration_moved
      };

      /// `why_independent`: for the log, why the rheology does not follow
      /// phi (ignored if it does)
      CouplingPolicy(const bool         flow_solved,
                     const bool         flow_transient,
                     const bool         flow_depends_on_concentration,
                     const double       reflow_tolerance,
                     const std::string &why_independent);

      FlowSolve
      flow_solve() const;
      /// the flow is stepped in time (and the transport sub-steps under it)
      bool
      transient() const;
      /// when_concentration_moved: max |phi - phi_at_solve| > the tolerance
      bool
      flow_outdated(const LA::MPI::Vector &phi,
                    const LA::MPI::Vector &phi_at_solve) const;
      /// one line for the log
      std::string
      description() const;

    private:
      FlowSolve   mode;
      bool        depends;
      double      tolerance;
      std::string why_independent;
    };
  } // namespace simulator
} // namespace grainflow

#endif
