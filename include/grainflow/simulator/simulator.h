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
#include <grainflow/simulator/flow_stepper.h>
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

    /// What a run did, for the log, the tests and the benchmarks.
    struct RunSummary
    {
      dealii::types::global_dof_index n_dofs  = 0;
      unsigned int                    n_cells = 0;
      std::optional<flow::FlowErrors> errors;
      unsigned int                    n_flow_solves = 0;
      /// transient steps rejected (nonlinear failure) and retried halved
      unsigned int                                rejected_steps = 0;
      unsigned int                                n_time_steps   = 0;
      std::vector<flow::NonlinearSolveStatistics> solves;
      double                                      wall_time = 0.;

      /// segregation runs: the time series and the fits at the end
      struct SegregationSample
      {
        double time, segregation_index, degree_of_segregation, mass;
        /// mean phi in the slabs across the layer (bottom to top)
        std::vector<double> bins;
        /// mean squared distance from the rotation axis of species 0 and 1
        /// (NaN without an axis)
        std::pair<double, double> radial_moments;
      };
      std::vector<SegregationSample> segregation;
      transport::ExponentialFit      segregation_index_fit;
      transport::ExponentialFit      degree_of_segregation_fit;
      unsigned int                   n_transport_steps = 0;
      /// the flow's u_x profile along y at the start and the end
      std::vector<double> initial_velocity_profile, final_velocity_profile;
      /// centres of mass along y of species 0 and 1 at the end
      std::pair<double, double> final_centres;
      /// a free surface's state after each flow step (ALE runs)
      struct FreeSurfaceSample
      {
        double time;
        double area;  ///< of the granular region [m^2]
        double angle; ///< of the least-squares surface line [deg]
        /// the largest distance of a surface vertex from that line [m]
        double straightness;
        /// the flowing layer's depth at the middle of the surface [m]
        double layer_thickness;
        /// the largest downhill speed at the surface [m/s]
        double peak_surface_speed;
        /// the mean slip speed along a Coulomb wall [m/s] (0 if no slip)
        double wall_slip;
        /// wall time since the start of the run [s]
        double wall_time;
      };
      /// from t = 0 on
      std::vector<FreeSurfaceSample> free_surface;
      /// the surface's flow at the end
      flow::SurfaceFlowProfile final_surface_profile;
      /// transient flow-only runs: the state at the end of each mesh (Time
      /// stepping/Steady-state refinements: one per level, each at its
      /// steady state but perhaps the last, which the end time may stop)
      struct MeshStage
      {
        unsigned int                    n_cells;
        dealii::types::global_dof_index n_dofs;
        double                          time;
        /// time steps since the start of the run
        unsigned int n_time_steps;
        /// since the start of the run [s]
        double wall_time;
        /// a free surface's last sample on this mesh
        std::optional<FreeSurfaceSample> free_surface;
      };
      std::vector<MeshStage> mesh_stages;
    };

    /**
     * Owns the time loop. The constructor reads and checks every parameter
     * and builds the mesh, so bad input is reported (InputError) before
     * anything is written; run() solves and writes output.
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
      /// the time loop of a run with segregation transport
      void
      run_segregation(RunSummary &summary, io::FlowOutput<dim> &output);
      /**
       * One transient flow step (FlowStepper), phi following the moved
       * cells (TransportSolver::mesh_moved()); the solve's statistics go
       * into `summary`; returns the step taken.
       */
      double
      advance_flow(RunSummary &summary);
      /// mesh sequencing: refine every cell once and carry the flow (and a
      /// free surface's mesh) over
      void
      refine_mesh_globally();
      /// the state at the end of the current mesh into summary.mesh_stages
      void
      record_mesh_stage(RunSummary        &summary,
                        const double       time,
                        const unsigned int step,
                        const double       wall_time) const;
      /// after the transport's steps over a flow step on the mesh at its
      /// middle: phi (and the mapping) onto the step's new mesh
      void
      finish_ale_transport();
      /// the log line of a flow step's solve (and of the free surface)
      void
      report_flow_step(RunSummary  &summary,
                       const double time,
                       const double wall_time) const;
      /// surface_profile.csv, surface_shape.csv and drum_flow.csv at the
      /// end of a run
      void
      finish_free_surface(RunSummary &summary) const;
      /// the free surface now: a sample into `summary` and the log
      void
      sample_free_surface(RunSummary  &summary,
                          const double time,
                          const double wall_time) const;
      /// drum_flow.csv (the samples so far) and surface_profile.csv (the
      /// final profile, if `final`)
      void
      write_free_surface_output(const RunSummary &summary,
                                const bool        final) const;
      /// the surface's vertices now, in the drum's coordinates and about
      /// the fitted line, into `file_name` in the output directory
      void
      write_surface_shape(const std::string &file_name) const;
      /// true if phi changes the flow (two-way coupling and species that
      /// differ in d or rho_p)
      bool
      rheology_follows_concentration() const;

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
      std::unique_ptr<flow::FreeSurfaceMesh>            free_surface;
      std::optional<geometry::FreeSurfaceGeometry<dim>> free_surface_geometry;
      /// null when Segregation/Closure = none: no transport
      std::unique_ptr<transport::SegregationModel<dim>> segregation;
      std::unique_ptr<dealii::Function<dim>>            initial_concentration;
      /// the degree-2 mapping of the curved cells, its support points taken
      /// from the manifolds once (a MappingQ asks the manifold on every
      /// reinit, which dominated the transport step in the drum)
      dealii::MappingQCache<dim>                       transport_mapping;
      std::unique_ptr<transport::TransportSolver<dim>> transport;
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
