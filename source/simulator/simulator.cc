#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainflow/core/input_error.h>
#include <grainflow/io/atomic_file.h>
#include <grainflow/simulator/simulator.h>
#include <grainflow/transport/segregation_closure.h>
#include <grainflow/transport/transport_parameters.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <limits>

namespace grainflow
{
  namespace simulator
  {



    void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.declare_entry("Gravity",
                        "9.81",
                        Patterns::Double(0.),
                        "Magnitude of the gravitational acceleration, m/s^2; "
                        "its direction is set by the scene.");
      rheology::Mixture::declare_parameters(prm);
      prm.enter_subsection("Rheology");
      rheology::declare_friction_law_parameters(prm);
      rheology::Regularisation::declare_parameters(prm);
      prm.leave_subsection();
      geometry::declare_scene_parameters<2>(prm);
      flow::FlowSolverParameters::declare_parameters(prm);
      TimeSteppingParameters::declare_parameters(prm);
      io::OutputParameters::declare_parameters(prm);
      transport::TransportParameters::declare_parameters(prm);
      transport::SegregationModel<2>::declare_parameters(prm);
    }



    namespace
    {
      std::unique_ptr<rheology::MixtureViscosity>
      create_viscosity(dealii::ParameterHandler &prm)
      {
        prm.enter_subsection("Rheology");
        std::shared_ptr<const rheology::FrictionLaw> law
          = rheology::create_friction_law(prm);
        const auto regularisation
          = rheology::Regularisation::parse_parameters(prm);
        prm.leave_subsection();
        return std::make_unique<rheology::MixtureViscosity>(law,
                                                            regularisation);
      }

      unsigned int
      refinement_level_of(dealii::ParameterHandler &prm)
      {
        prm.enter_subsection("Scene");
        const unsigned int level = prm.get_integer("Refinement level");
        prm.leave_subsection();
        return level;
      }
    } // namespace



    template <int dim>
    Simulator<dim>::Simulator(dealii::ParameterHandler &prm,
                              MPI_Comm                  communicator,
                              const bool                verbose)
        : communicator(communicator)
        , pcout(std::cout,
                verbose
                  && dealii::Utilities::MPI::this_mpi_process(communicator)
                       == 0)
        , verbose(verbose)
        , mixture(rheology::Mixture::parse_parameters(prm))
        , viscosity(create_viscosity(prm))
        , flow_parameters(flow::FlowSolverParameters::parse_parameters(prm))
        , time_stepping(TimeSteppingParameters::parse_parameters(prm))
        , output_parameters(io::OutputParameters::parse_parameters(prm))
        , refinement_level(refinement_level_of(prm))
        , gravity(prm.get_double("Gravity"))
        , transport_parameters(
            transport::TransportParameters::parse_parameters(prm))
        // no automatic repartitioning: a free surface moves the vertices,
        // which p4est does not know, and a cell that changed rank in a
        // refinement would come back with the coarse mesh's unmoved ones
        // (the mesh is partitioned once it is built, below)
        , triangulation(communicator,
                        dealii::Triangulation<dim>::none,
                        dealii::parallel::distributed::Triangulation<
                          dim>::no_automatic_repartitioning)
        , transport_mapping(2)
    {
      the_scene      = geometry::create_scene<dim>(prm,
                                              geometry::SceneContext{mixture,
                                                                     *viscosity,
                                                                     gravity});
      boundary_names = the_scene->create_mesh(triangulation, refinement_level);
      triangulation.repartition();
      free_surface_geometry = the_scene->free_surface(boundary_names);
      if (const auto &surface = free_surface_geometry)
      {
        require_input(!time_stepping.steady,
                      "Time stepping/Steady",
                      "a free surface that moves with the grains needs a "
                      "transient run");
        require_input(flow_parameters.inertia,
                      "Flow solver/Inertia",
                      "the transient flow under a moving free surface needs "
                      "inertia");
        free_surface = std::make_unique<flow::FreeSurfaceMesh>(
          triangulation,
          surface->surface,
          surface->wall,
          surface->centre,
          surface->radius,
          flow_parameters.free_surface_upwinding);
      }
      transport_mapping.initialize(dealii::MappingQ<dim>(2), triangulation);
      composition
        = std::make_unique<rheology::UniformComposition<dim>>(mixture);

      prm.enter_subsection("Segregation");
      const bool transported = prm.get("Closure") != "none";
      prm.leave_subsection();
      require_input(transported || !the_scene->prescribed_flow(),
                    "Segregation/Closure",
                    "the scene prescribes the flow (kinematic mode), so "
                    "there is nothing to compute without segregation: "
                    "choose a closure");
      require_input(!transported || time_stepping.steady_state_refinements == 0,
                    "Time stepping/Steady-state refinements",
                    "mesh sequencing is for flow-only runs: phi is not "
                    "carried to the refined mesh (Segregation/Closure must "
                    "be none)");
      require_input(!the_scene->prescribed_flow()
                      || time_stepping.steady_state_refinements == 0,
                    "Time stepping/Steady-state refinements",
                    "the scene prescribes the flow (kinematic mode): there "
                    "is no flow to take to a steady state");
      // seed 001 (14) holds f fixed in time, and the transport's f phi is
      // the species' mass only where div(f u) = 0: flows along the lines
      // of constant f, as in the fully developed chutes; a prescribed
      // (kinematic) flow or one with a free surface crosses them
      // the ALE step keeps a uniform mixture uniform in the split scheme's
      // explicit stages (TransportSolver::mesh_moved); IMEX's implicit
      // stages would need the mass at each stage's time in their matrix
      require_input(
        !(transported && free_surface_geometry)
          || transport_parameters.time_integration
               == transport::TransportParameters::TimeIntegration::split,
        "Transport/Time integration",
        "a free surface moves the transport's mesh, which needs "
        "the split time integration");
      require_input(!(transported && mixture.dilatancy)
                      || !(the_scene->prescribed_flow()
                           || free_surface_geometry),
                    "Mixture/Solids fraction model",
                    "dilatancy (R6) needs a flow along the lines of constant "
                    "f(I) (the fully developed chutes); this scene's flow "
                    "crosses them (a prescribed flow or a free surface), "
                    "where the conserved f phi would not be the species' "
                    "mass");
      if (transported)
      {
        require_input(mixture.species.size() == 2,
                      "Mixture/Particle diameters",
                      "segregation transport needs a binary mixture (two "
                      "species)");
        segregation = std::make_unique<transport::SegregationModel<dim>>(
          transport::SegregationModel<dim>::parse_parameters(
            prm,
            transport::SegregationContext<dim>{mixture,
                                               *viscosity,
                                               the_scene->gravity()}));
        const std::string expression
          = transport_parameters.initial_concentration;
        if (expression.empty())
          initial_concentration
            = std::make_unique<dealii::Functions::ConstantFunction<dim>>(
              mixture.initial_concentrations[0]);
        else
        {
          auto parsed = std::make_unique<dealii::FunctionParser<dim>>(1);
          try
          {
            parsed->initialize("x,y", expression, {});
          }
          catch (const std::exception &)
          {
            throw InputError("Transport/Initial concentration",
                             "cannot parse '" + expression + "'");
          }
          initial_concentration = std::move(parsed);
        }
      }
    }



    template <int dim>
    bool
    Simulator<dim>::rheology_follows_concentration() const
    {
      const auto &s = mixture.species;
      return segregation && transport_parameters.two_way_coupling
             && (s[0].diameter != s[1].diameter
                 || s[0].density != s[1].density);
    }



    template <int dim>
    Simulator<dim>::~Simulator() = default;



    template <int dim>
    RunSummary
    Simulator<dim>::run()
    {
      using namespace dealii;
      const Timer wall_clock(communicator);
      RunSummary  summary;

      timer = std::make_unique<TimerOutput>(communicator,
                                            pcout,
                                            verbose ? TimerOutput::summary
                                                    : TimerOutput::never,
                                            TimerOutput::wall_times);

      // all input is checked: from here on the run may write
      if (Utilities::MPI::this_mpi_process(communicator) == 0)
        io::create_directories(output_parameters.directory);
      MPI_Barrier(communicator);

      time_control = std::make_unique<TimeControl>(time_stepping);
      // the transport first: with two-way coupling the flow reads d_mix and
      // rho_mix from it
      if (segregation)
      {
        transport = std::make_unique<transport::TransportSolver<dim>>(
          transport_parameters,
          triangulation,
          transport_mapping,
          mixture,
          *segregation,
          *timer);
        transport->setup();
        if (free_surface_geometry)
          transport->set_mixture_boundaries({free_surface_geometry->surface});
        transport->set_concentration(*initial_concentration);
        if (rheology_follows_concentration())
          composition
            = std::make_unique<transport::TransportedComposition<dim>>(
              mixture,
              *transport);
      }

      // a kinematic scene prescribes the flow: no flow solver at all
      summary.n_cells = triangulation.n_global_active_cells();
      pcout << "grainflow: " << the_scene->description() << '\n';
      if (the_scene->prescribed_flow())
        pcout << "  flow: prescribed by the scene (kinematic), not solved; "
              << summary.n_cells << " cells on "
              << Utilities::MPI::n_mpi_processes(communicator) << " rank(s)\n";
      else
      {
        const auto conditions
          = the_scene->flow_boundary_conditions(boundary_names);
        flow = std::make_unique<flow::FlowSolver<dim>>(flow_parameters,
                                                       triangulation,
                                                       *the_scene,
                                                       conditions,
                                                       *viscosity,
                                                       mixture,
                                                       *composition,
                                                       pcout,
                                                       *timer);
        flow->setup();
        if (const auto u0 = the_scene->initial_velocity())
          flow->set_initial_velocity(*u0);
        flow_stepper   = std::make_unique<FlowStepper<dim>>(*flow,
                                                          free_surface.get(),
                                                          *time_control,
                                                          time_stepping,
                                                          pcout);
        summary.n_dofs = flow->n_dofs();
        pcout << "  rheology: " << viscosity->description() << '\n'
              << "  flow: Taylor-Hood Q" << flow_parameters.pressure_degree + 1
              << "-Q" << flow_parameters.pressure_degree << ", "
              << summary.n_cells << " cells, " << summary.n_dofs << " DoFs on "
              << Utilities::MPI::n_mpi_processes(communicator) << " rank(s), "
              << (flow_parameters.inertia ? "with" : "without") << " inertia, "
              << (time_stepping.steady ? "steady" : "transient (BDF2)") << '\n';
      }
      if (!segregation)
        pcout << "  segregation: off (uniform mixture: d_mix = "
              << mixture.initial_diameter()
              << " m, rho_mix = " << mixture.initial_density()
              << " kg/m^3), so the flow is solved "
              << (time_stepping.steady ? "once" : "once per time step") << '\n';
      pcout << "  output: " << output_parameters.directory << std::endl;

      io::FlowOutput<dim> output(output_parameters, communicator);
      if (segregation)
        run_segregation(summary, output);
      else if (time_stepping.steady)
      {
        summary.solves.push_back(flow->solve_steady());
        summary.n_flow_solves = 1;
        output.write_fields(*flow, 0., 0);
        output.write_profiles(*flow, *the_scene, 0);
      }
      else
      {
        output.write_fields(*flow, 0., 0);
        if (free_surface)
        {
          sample_free_surface(summary, 0., wall_clock.wall_time());
          pcout << std::endl;
        }
        unsigned int step = 0;
        const double dt   = time_stepping.time_step;
        while (time_control->running())
        {
          LA::MPI::BlockVector previous(flow->solution());
          const double         this_dt = advance_flow(summary);
          const double         time    = time_control->time();
          ++step;

          // the change per time step of the requested size, whatever the
          // step taken
          previous.block(0) -= flow->solution().block(0);
          const double change
            = previous.block(0).linfty_norm()
              / std::max(flow->solution().block(0).linfty_norm(), 1e-300) * dt
              / this_dt;
          const double elapsed = wall_clock.wall_time();
          const double eta = elapsed / time * (time_stepping.end_time - time);
          pcout << "  step " << step << ", t = " << time << " s";
          if (this_dt < dt * (1. - 1e-12))
            pcout << " (dt = " << this_dt << " s)";
          pcout << ": change " << std::scientific << std::setprecision(2)
                << change << std::defaultfloat << ", ETA "
                << std::setprecision(3) << eta << " s, ";
          report_flow_step(summary, time, elapsed);
          if (step % output_parameters.interval == 0)
          {
            output.write_fields(*flow, time, step);
            if (free_surface)
              write_free_surface_output(summary, false);
          }
          if (change < time_stepping.steady_state_tolerance)
          {
            record_mesh_stage(summary, time, step, elapsed);
            if (summary.mesh_stages.size()
                > time_stepping.steady_state_refinements)
            {
              pcout << "  steady state reached" << std::endl;
              break;
            }
            refine_mesh_globally();
            summary.n_cells = triangulation.n_global_active_cells();
            summary.n_dofs  = flow->n_dofs();
            pcout << "  steady state reached; mesh refined to "
                  << summary.n_cells << " cells, " << summary.n_dofs << " DoFs"
                  << std::endl;
          }
        }
        const double time = time_control->time();
        if (summary.mesh_stages.empty()
            || summary.mesh_stages.back().time != time)
          record_mesh_stage(summary, time, step, wall_clock.wall_time());
        summary.n_time_steps = step;
        if (step % output_parameters.interval != 0)
          output.write_fields(*flow, time, step);
        if (free_surface)
          finish_free_surface(summary);
        output.write_profiles(*flow, *the_scene, step);
      }

      const auto exact = the_scene->exact_flow_solution();
      if (exact && flow)
      {
        summary.errors = flow->compute_errors(*exact);
        pcout << "  errors against the exact solution: ||u - u_h||_L2 = "
              << summary.errors->velocity_l2
              << ", |u - u_h|_H1 = " << summary.errors->velocity_h1_seminorm
              << ", ||p - p_h||_L2 = " << summary.errors->pressure_l2
              << std::endl;
      }
      unsigned int nonlinear = 0, linear = 0;
      for (const auto &s : summary.solves)
      {
        nonlinear += s.nonlinear_iterations();
        linear += s.total_linear_iterations();
      }
      summary.wall_time = wall_clock.wall_time();
      pcout << "  work: " << summary.n_flow_solves << " flow solve(s), "
            << nonlinear << " nonlinear and " << linear
            << " linear iterations, " << summary.wall_time << " s wall"
            << std::endl;
      return summary;
    }



    template <int dim>
    double
    Simulator<dim>::advance_flow(RunSummary &summary)
    {
      typename FlowStepper<dim>::Hooks hooks;
      const double                     start = time_control->time();
      if (transport && free_surface)
      {
        hooks.before_motion = [&]()
        {
          transport->prepare_for_mesh_motion();
        };
        // the transport's operator on the middle of the step
        // (FreeSurfaceMesh::mid_step_mapping), its masses linear between
        // the step's ends; finish_ale_transport() puts it on the new mesh
        hooks.after_step = [&]()
        {
          free_surface->mid_step_mapping(transport_mapping,
                                         dealii::MappingQ<dim>(2));
          transport->mesh_moved(dealii::MappingQ<dim>(2),
                                start,
                                time_control->time());
        };
      }
      // the run ends here: keep the surface's history up to the failure
      // (drum_flow.csv), which shows how it came about
      if (free_surface)
        hooks.on_give_up = [&]()
        {
          write_free_surface_output(summary, false);
        };
      const double dt
        = flow_stepper->advance(summary.solves, summary.rejected_steps, hooks);
      ++summary.n_flow_solves;
      return dt;
    }



    template <int dim>
    void
    Simulator<dim>::refine_mesh_globally()
    {
      flow->prepare_for_refinement();
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          cell->set_refine_flag();
      triangulation.execute_coarsening_and_refinement();
      if (free_surface)
        free_surface->mesh_refined();
      flow->mesh_refined();
      transport_mapping.initialize(dealii::MappingQ<dim>(2), triangulation);
    }



    template <int dim>
    void
    Simulator<dim>::record_mesh_stage(RunSummary        &summary,
                                      const double       time,
                                      const unsigned int step,
                                      const double       wall_time) const
    {
      RunSummary::MeshStage stage{summary.n_cells,
                                  summary.n_dofs,
                                  time,
                                  step,
                                  wall_time,
                                  std::nullopt};
      if (free_surface)
      {
        stage.free_surface = summary.free_surface.back();
        // each level's steady surface, for a mesh-convergence study
        if (time_stepping.steady_state_refinements > 0)
          write_surface_shape("surface_shape-stage"
                              + std::to_string(summary.mesh_stages.size())
                              + ".csv");
      }
      summary.mesh_stages.push_back(stage);
    }



    template <int dim>
    void
    Simulator<dim>::finish_ale_transport()
    {
      transport_mapping.initialize(dealii::MappingQ<dim>(2), triangulation);
      transport->mesh_motion_finished();
    }



    template <int dim>
    void
    Simulator<dim>::report_flow_step(RunSummary  &summary,
                                     const double time,
                                     const double wall_time) const
    {
      pcout << summary.solves.back().nonlinear_iterations() << " nonlinear, "
            << summary.solves.back().total_linear_iterations()
            << " linear iterations";
      if (free_surface)
        sample_free_surface(summary, time, wall_time);
      pcout << std::endl;
    }



    template <int dim>
    const flow::FlowSolver<dim> &
    Simulator<dim>::flow_solver() const
    {
      AssertThrow(flow != nullptr,
                  dealii::ExcMessage(
                    "no flow solver: the scene prescribes the flow"));
      return *flow;
    }



    template <int dim>
    const geometry::Scene<dim> &
    Simulator<dim>::scene() const
    {
      return *the_scene;
    }



    template class Simulator<2>;
  } // namespace simulator
} // namespace grainflow
