#ifndef grainflow_simulator_postprocessor_h
#define grainflow_simulator_postprocessor_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/mapping.h>

#include <grainflow/core/registry.h>
#include <grainflow/flow/flow_solver.h>
#include <grainflow/flow/free_surface_mesh.h>
#include <grainflow/geometry/scene.h>
#include <grainflow/io/flow_output.h>
#include <grainflow/io/statistics_table.h>
#include <grainflow/simulator/run_summary.h>
#include <grainflow/simulator/time_control.h>
#include <grainflow/transport/flow_field.h>
#include <grainflow/transport/transport_parameters.h>
#include <grainflow/transport/transport_solver.h>

#include <memory>
#include <string>
#include <vector>

namespace grainflow
{
  namespace simulator
  {
    /**
     * What a postprocessor may read of the run (in the manner of ASPECT's
     * SimulatorAccess): the modules that exist in this run (null where a
     * module is absent: no flow solver in a kinematic scene, no transport
     * without segregation, no free surface on a fixed mesh), the clock and
     * step counts, and where results go (the run's summary and its one
     * statistics table).
     */
    template <int dim>
    struct RunState
    {
      MPI_Comm                              communicator;
      dealii::ConditionalOStream           &pcout;
      const io::OutputParameters           &output;
      const TimeSteppingParameters         &time_stepping;
      const transport::TransportParameters &transport_parameters;
      const geometry::Scene<dim>           &scene;
      const rheology::Mixture              &mixture;
      const dealii::parallel::distributed::Triangulation<dim> &triangulation;
      const dealii::Timer                                     &wall_clock;
      RunSummary                                              &summary;
      io::StatisticsTable                                     &statistics;

      const flow::FlowSolver<dim>           *flow         = nullptr;
      const flow::FreeSurfaceMesh           *free_surface = nullptr;
      const transport::TransportSolver<dim> *transport    = nullptr;
      /// the flow that carries phi (relative to a moving mesh)
      const transport::FlowField<dim> *flow_field        = nullptr;
      const dealii::Mapping<dim>      *transport_mapping = nullptr;

      /// the time phi (or, without transport, the flow) has reached
      double       time            = 0.;
      unsigned int flow_steps      = 0;
      unsigned int transport_steps = 0;
    };



    /**
     * A diagnostic of the run, registered by name (Output/Postprocessors).
     * The time loop calls it at the events below; each postprocessor owns
     * its files and adds its scalars to the statistics table. One whose
     * quantities do not exist in a run (a free surface's on a fixed mesh)
     * says so in not_applicable() and is left out, named in the log.
     */
    template <int dim>
    class Postprocessor
    {
    public:
      virtual ~Postprocessor() = default;

      /// why there is nothing to compute in this run; empty if there is
      virtual std::string
      not_applicable(const RunState<dim> &state) const;
      /// at t = 0, the flow (if solved once) and phi set
      virtual void
      start(RunState<dim> &state);
      /// after each accepted transient flow step; text for its log line
      virtual std::string
      flow_step(RunState<dim> &state);
      /// after each transport step
      virtual void
      transport_step(RunState<dim> &state);
      /// phi is on the mesh of its time (after each transport step on a
      /// fixed mesh, at the end of each flow step on a moving one)
      virtual void
      concentration_updated(RunState<dim> &state);
      /// a steady state of mesh sequencing, before the mesh is refined
      virtual void
      mesh_stage(RunState<dim> &state);
      /// at the end of the run
      virtual void
      finish(RunState<dim> &state);
      /// the run ends on a numerical failure: write what shows how it came
      virtual void
      failure(RunState<dim> &state);
    };

    /// [min, max] of the coordinate `axis` over the mesh (collective)
    template <int dim>
    std::pair<double, double>
    coordinate_range(
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const unsigned int                                       axis);

    template <int dim>
    using PostprocessorRegistry = Registry<Postprocessor<dim>>;

    /// Every registered postprocessor, as the default of
    /// Output/Postprocessors.
    template <int dim>
    std::string
    all_postprocessors();

    /// Register a postprocessor without parameters of its own.
    template <int dim, typename Model>
    bool
    register_postprocessor(const std::string &name,
                           const std::string &description)
    {
      PostprocessorRegistry<dim>::add(
        name,
        description,
        [](dealii::ParameterHandler &)
        {
        },
        [](dealii::ParameterHandler &) -> std::unique_ptr<Postprocessor<dim>>
        {
          return std::make_unique<Model>();
        });
      return true;
    }
  } // namespace simulator
} // namespace grainflow

#endif
