#include <grainflow/simulator/postprocessor.h>

namespace grainflow
{
  namespace simulator
  {
    namespace
    {
      /**
       * The scene's line profiles of the final flow (CSV, with the exact
       * solution where the scene has one), and the flow's u_x along y at
       * the middle of the mesh at the start and the end of a segregation
       * run on a fixed mesh (RunSummary's velocity profiles).
       */
      template <int dim>
      class LineProfiles : public Postprocessor<dim>
      {
      public:
        std::string
        not_applicable(const RunState<dim> &state) const override
        {
          return state.flow ? "" : "the flow is prescribed, not solved";
        }

        void
        start(RunState<dim> &state) override
        {
          const auto [y_min, y_max] = coordinate_range(state.triangulation, 1);
          const auto [x_min, x_max] = coordinate_range(state.triangulation, 0);
          for (unsigned int k = 0; k <= 20; ++k)
            points.emplace_back(0.5 * (x_min + x_max),
                                y_min + (y_max - y_min) * k / 20.);
          state.summary.initial_velocity_profile = velocity_profile(state);
        }

        void
        finish(RunState<dim> &state) override
        {
          state.summary.final_velocity_profile = velocity_profile(state);
          io::FlowOutput<dim>(state.output, state.communicator)
            .write_profiles(*state.flow, state.scene, state.flow_steps);
        }

      private:
        std::vector<double>
        velocity_profile(const RunState<dim> &state) const
        {
          // (a drum's free surface is its own profile: surface_profile.csv)
          std::vector<double> u;
          if (state.transport && !state.free_surface)
            for (const auto &v : state.flow->point_values(points))
              u.push_back(v.velocity[0]);
          return u;
        }

        std::vector<dealii::Point<dim>> points;
      };

      const bool registered = register_postprocessor<2, LineProfiles<2>>(
        "profiles",
        "the scene's line profiles of the final flow (CSV, with the exact "
        "solution where known).");
    } // namespace
  }   // namespace simulator
} // namespace grainflow
