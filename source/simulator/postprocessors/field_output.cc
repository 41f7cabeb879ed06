#include <grainflow/simulator/postprocessor.h>

#include <memory>

namespace grainflow
{
  namespace simulator
  {
    namespace
    {
      /**
       * The fields as a PVTU/PVD and HDF5/XDMF time series (io::FlowOutput):
       * at the start, after every Output/Interval steps (transport steps in
       * a segregation run, flow steps otherwise) and at the end, numbered
       * 0, 1, 2, ...
       */
      template <int dim>
      class FieldOutput : public Postprocessor<dim>
      {
      public:
        void
        start(RunState<dim> &state) override
        {
          output = std::make_unique<io::FlowOutput<dim>>(state.output,
                                                         state.communicator);
          write(state);
        }

        std::string
        flow_step(RunState<dim> &state) override
        {
          if (!state.transport && state.flow_steps % state.output.interval == 0)
            write(state);
          return "";
        }

        void
        transport_step(RunState<dim> &state) override
        {
          if (state.transport_steps % state.output.interval == 0)
            write(state);
        }

        void
        finish(RunState<dim> &state) override
        {
          if (state.time != last_time)
            write(state);
        }

        /// the last good fields: the state the failed step started from
        void
        failure(RunState<dim> &state) override
        {
          if (state.time != last_time)
            write(state);
        }

      private:
        void
        write(const RunState<dim> &state)
        {
          if (state.flow)
            output->write_fields(*state.flow,
                                 state.time,
                                 index,
                                 state.transport);
          else
            output->write_fields(*state.flow_field,
                                 *state.transport,
                                 state.time,
                                 index);
          ++index;
          last_time = state.time;
        }

        std::unique_ptr<io::FlowOutput<dim>> output;
        unsigned int                         index     = 0;
        double                               last_time = -1.;
      };

      const bool registered = register_postprocessor<2, FieldOutput<2>>(
        "fields",
        "the flow's fields (velocity, pressure, shear rate, I, viscosity, "
        "mu) and the transport's (phi, sigma_k, the segregation flux) as "
        "PVTU/PVD and HDF5/XDMF time series.");
    } // namespace
  }   // namespace simulator
} // namespace grainflow
