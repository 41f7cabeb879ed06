#ifndef grainflow_simulator_simulator_h
#define grainflow_simulator_simulator_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>

#include <grainflow/flow/flow_solver.h>
#include <grainflow/flow/free_surface_mesh.h>
#include <grainflow/flow/surface_flow_profile.h>
#include <grainflow/geometry/scene.h>
#include <grainflow/io/flow_output.h>
#include <grainflow/rheology/mixture.h>
#include <grainflow/rheology/viscosity.h>
#include <grainflow/simulator/coupling_policy.h>
#include <grainflow/simulator/flow_stepper.h>
#include <grainflow/simulator/postprocessor.h>
#include <grainflow/simulator/run_summary.h>
#include <grainflow/simulator/time_control.h>
#include <grainflow/transport/segregation_measures.h>
#include <grainflow/transport/transport_solver.h>

#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q_cache.h>

#include <memory>
#include <optional>

namespace grainflow
{
  namespace simulator
  {
    /// Declare every section a grainflow parameter file may contain.
    void
    declare_parameters(dealii::ParameterHandler &prm);

    /**
     * Owns the one time loop of every scene. The constructor reads and checks
     * every parameter and builds the mesh, so bad input is reported
     * (InputError) before anything is written; run() solves and writes output.
     */
    template <int dim>
    class Simulator
    {
    public:
      Simulator(dealii::ParameterHandler &prm,
                MPI_Comm                  communicator,
                const bool                verbose = true);
      ~Simulator();

      RunSummary
      run();

      const flow::FlowSolver<dim> &
      flow_solver() const;
      const geometry::Scene<dim> &
      scene() const;

    private:
      /// the transport (with the composition that follows phi), the flow
      /// solver and the flow that carries phi, as the scene and the input
      /// ask
      void
      setup_modules(RunSummary &summary);
      /// whether `field` takes the same values wherever the mesh is moved
      /// along `direction` (collective)
      bool
      uniform_along(const dealii::Function<dim>  &field,
                    const dealii::Tensor<1, dim> &direction) const;
      /// what runs and why, for the log
      void
      log_segregation_setup(const CouplingPolicy &coupling) const;
      /// the requested postprocessors that apply to this run, the others
      /// named in the log
      void
      select_postprocessors(const RunState<dim> &state);
      /// the steady flow (again), phi at this solve kept for the coupling
      /// policy
      void
      solve_steady_flow(RunSummary &summary);
      /**
       * One transient flow step with its log line, statistics and
       * postprocessors, and the steady-state test of a flow-only run (mesh
       * sequencing); true when the run has reached its last steady state.
       */
      bool
      advance_flow(RunSummary &summary, RunState<dim> &state);
      /**
       * The step itself (FlowStepper), phi following the moved cells
       * (TransportSolver::mesh_moved()); the solve's statistics go into
       * `summary`; returns the step taken.
       */
      double
      take_flow_step(RunSummary &summary);
      /// the transport's steps from `start` to the time control's time, the
      /// flow re-solved when the coupling policy says so
      void
      advance_transport(RunSummary           &summary,
                        RunState<dim>        &state,
                        const CouplingPolicy &coupling,
                        const double          start);
      /// mesh sequencing: refine every cell once and carry the flow (and a
      /// free surface's mesh) over
      void
      refine_mesh_globally();
      /// the state at the end of the current mesh into summary.mesh_stages
      void
      record_mesh_stage(RunSummary &summary, RunState<dim> &state);
      /// after the transport's steps over a flow step on the mesh at its
      /// middle: phi (and the mapping) onto the step's new mesh
      void
      finish_ale_transport();
      /// statistics.csv in the output directory
      void
      write_statistics(const io::StatisticsTable &table) const;

      MPI_Comm                   communicator;
      dealii::ConditionalOStream pcout;
      const bool                 verbose;

      const rheology::Mixture                           mixture;
      const std::unique_ptr<rheology::MixtureViscosity> viscosity;
      const flow::FlowSolverParameters                  flow_parameters;
      const TimeSteppingParameters                      time_stepping;
      const io::OutputParameters                        output_parameters;
      const unsigned int                                refinement_level;
      const double                                      gravity;
      const transport::TransportParameters              transport_parameters;

      std::unique_ptr<geometry::Scene<dim>>             the_scene;
      dealii::parallel::distributed::Triangulation<dim> triangulation;
      geometry::BoundaryNames                           boundary_names;
      std::unique_ptr<rheology::CompositionField<dim>>  composition;
      std::unique_ptr<flow::FlowSolver<dim>>            flow;
      /// the moving mesh of a free surface (ALE), if the scene has one
      std::unique_ptr<flow::FreeSurfaceMesh> free_surface;
      /// null when Segregation/Closure = none: no transport
      std::unique_ptr<transport::SegregationModel<dim>> segregation;
      std::unique_ptr<dealii::Function<dim>>            initial_concentration;
      /// the degree-2 mapping of the curved cells, its support points taken
      /// from the manifolds once (a MappingQ asks the manifold on every
      /// reinit, which dominated the transport step in the drum)
      dealii::MappingQCache<dim>                       transport_mapping;
      std::unique_ptr<transport::TransportSolver<dim>> transport;
      /// the flow that carries phi, and the flow it is derived from (taken
      /// relative to a moving mesh, or without its part along a uniform
      /// direction)
      std::unique_ptr<transport::FlowField<dim>> flow_field, solved_field;
      /// phi at the last flow solve (CouplingPolicy::flow_outdated())
      LA::MPI::Vector phi_at_flow_solve;
      /// Output/Postprocessors by name, and those that apply to the run
      std::vector<std::pair<std::string, std::unique_ptr<Postprocessor<dim>>>>
                                                       requested_postprocessors;
      std::vector<std::unique_ptr<Postprocessor<dim>>> postprocessors;
      /// the flow's clock and step size, and its try-and-roll-back step
      std::unique_ptr<TimeControl>      time_control;
      std::unique_ptr<FlowStepper<dim>> flow_stepper;
      /// made once the input is known good: a timer destroyed while an
      /// InputError unwinds would print a warning over the message
      std::unique_ptr<dealii::TimerOutput> timer;
    };
  } // namespace simulator
} // namespace grainflow

#endif
