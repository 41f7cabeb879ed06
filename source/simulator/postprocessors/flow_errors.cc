#include <grainflow/simulator/postprocessor.h>

namespace grainflow
{
  namespace simulator
  {
    namespace
    {
      /// The final flow's errors against the scene's exact solution.
      template <int dim>
      class FlowErrors : public Postprocessor<dim>
      {
      public:
        std::string
        not_applicable(const RunState<dim> &state) const override
        {
          if (!state.flow)
            return "the flow is prescribed, not solved";
          return state.scene.exact_flow_solution()
                   ? ""
                   : "the scene has no exact solution";
        }

        void
        finish(RunState<dim> &state) override
        {
          const auto errors
            = state.flow->compute_errors(*state.scene.exact_flow_solution());
          state.summary.errors = errors;
          state.statistics.add_value(state.time,
                                     "velocity L2 error",
                                     errors.velocity_l2);
          state.statistics.add_value(state.time,
                                     "velocity H1 seminorm error",
                                     errors.velocity_h1_seminorm);
          state.statistics.add_value(state.time,
                                     "pressure L2 error",
                                     errors.pressure_l2);
          state.pcout
            << "  errors against the exact solution: ||u - u_h||_L2 = "
            << errors.velocity_l2
            << ", |u - u_h|_H1 = " << errors.velocity_h1_seminorm
            << ", ||p - p_h||_L2 = " << errors.pressure_l2 << std::endl;
        }
      };

      const bool registered = register_postprocessor<2, FlowErrors<2>>(
        "errors",
        "the final flow's L2 and H1 errors against the scene's exact "
        "solution.");
    } // namespace
  }   // namespace simulator
} // namespace grainflow
