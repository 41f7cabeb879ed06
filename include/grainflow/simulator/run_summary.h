#ifndef grainflow_simulator_run_summary_h
#define grainflow_simulator_run_summary_h

#include <grainflow/flow/flow_solver.h>
#include <grainflow/flow/surface_flow_profile.h>
#include <grainflow/transport/segregation_measures.h>

#include <optional>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace simulator
  {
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

  } // namespace simulator
} // namespace grainflow

#endif
