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
#include <sstream>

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
      rheology::NonlocalFluidityParameters::declare_parameters(prm);
      prm.leave_subsection();
      geometry::declare_scene_parameters<2>(prm);
      flow::FlowSolverParameters::declare_parameters(prm);
      TimeSteppingParameters::declare_parameters(prm);
      io::OutputParameters::declare_parameters(prm);
      prm.enter_subsection("Output");
      prm.declare_entry(
        "Postprocessors",
        all_postprocessors<2>(),
        Patterns::MultipleSelection(PostprocessorRegistry<2>::pattern()),
        "The diagnostics to compute, by name: "
          + PostprocessorRegistry<2>::descriptions()
          + "One whose quantities do not exist in a run (a free surface's on "
            "a fixed mesh) is left out and named so in the log.");
      PostprocessorRegistry<2>::declare_all(prm);
      prm.leave_subsection();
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
        const auto nonlocal
          = rheology::NonlocalFluidityParameters::parse_parameters(prm);
        prm.leave_subsection();
        return std::make_unique<rheology::MixtureViscosity>(law,
                                                            regularisation,
                                                            nonlocal);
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
      free_surface
        = the_scene->create_mesh_motion(triangulation,
                                        boundary_names,
                                        flow_parameters.free_surface_upwinding);
      // K4 as a fixed point of the steady flow only: in the drum's
      // transient flow neither g lagged by a step nor g iterated within it
      // converged (doc/calibration_c2.md)
      require_input(!viscosity->is_nonlocal() || time_stepping.steady,
                    "Rheology/Nonlocal fluidity/Enabled",
                    "the nonlocal fluidity is built for steady flows "
                    "(Time stepping/Steady = true); its transient form "
                    "(Henann & Kamrin's dynamic fluidity) is not");
      if (free_surface)
      {
        require_input(!time_stepping.steady,
                      "Time stepping/Steady",
                      "a free surface that moves with the grains needs a "
                      "transient run");
        require_input(flow_parameters.inertia,
                      "Flow solver/Inertia",
                      "the transient flow under a moving free surface needs "
                      "inertia");
      }
      transport_mapping.initialize(dealii::MappingQ<dim>(2), triangulation);
      composition
        = std::make_unique<rheology::UniformComposition<dim>>(mixture);

      prm.enter_subsection("Output");
      for (const auto &name :
           dealii::Utilities::split_string_list(prm.get("Postprocessors")))
        requested_postprocessors.emplace_back(
          name,
          PostprocessorRegistry<dim>::create(name,
                                             "Output/Postprocessors",
                                             prm));
      prm.leave_subsection();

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
      // explicit stages and in the implicit advection's stages, which take
      // the mass at each stage's time (TransportSolver::mesh_moved);
      // ARS(2,3,2)'s implicit stages use one mass matrix
      require_input(
        !(transported && free_surface)
          || transport_parameters.time_integration
               != transport::TransportParameters::TimeIntegration::imex,
        "Transport/Time integration",
        "a free surface moves the transport's mesh, which needs "
        "the split or the implicit advection time integration");
      require_input(!(transported && mixture.dilatancy)
                      || !(the_scene->prescribed_flow() || free_surface),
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
      setup_modules(summary);
      const CouplingPolicy coupling(
        flow != nullptr,
        flow && !time_stepping.steady,
        composition->depends_on_concentration(),
        transport_parameters.reflow_tolerance,
        transport_parameters.two_way_coupling
          ? "none needed: both species have the same d and rho_p"
          : "one-way (Transport/Two-way coupling = false)");
      if (segregation)
        log_segregation_setup(coupling);
      else
        pcout << "  segregation: off (uniform mixture: d_mix = "
              << mixture.initial_diameter()
              << " m, rho_mix = " << mixture.initial_density()
              << " kg/m^3), so the flow is solved "
              << (time_stepping.steady ? "once" : "once per time step") << '\n';
      pcout << "  output: " << output_parameters.directory << std::endl;

      io::StatisticsTable statistics;
      RunState<dim>       state{communicator,
                          pcout,
                          output_parameters,
                          time_stepping,
                          transport_parameters,
                          *the_scene,
                          mixture,
                          triangulation,
                          wall_clock,
                          summary,
                          statistics};
      state.flow              = flow.get();
      state.free_surface      = free_surface.get();
      state.transport         = transport.get();
      state.flow_field        = flow_field.get();
      state.transport_mapping = &transport_mapping;
      select_postprocessors(state);

      // t = 0: a steady flow solved, phi given the flow that carries it
      if (coupling.flow_solve() == CouplingPolicy::FlowSolve::once
          || coupling.flow_solve()
               == CouplingPolicy::FlowSolve::when_concentration_moved)
        solve_steady_flow(summary);
      if (transport)
        transport->set_flow(*flow_field);
      for (const auto &p : postprocessors)
        p->start(state);

      // The one time loop. A transient flow takes a step (its size from
      // the time control) and the transport sub-steps over it; a steady or
      // prescribed flow leaves the step to the transport's stability limit
      // and is re-solved as the coupling policy says. A steady flow without
      // transport has nothing to step.
      try
      {
        while ((coupling.transient() || transport) && time_control->running())
        {
          const double start = time_control->time();
          if (coupling.transient())
          {
            if (advance_flow(summary, state))
              break;
          }
          else
            time_control->accept(
              std::min(transport->step_limit(), time_control->remaining()));
          if (transport)
            advance_transport(summary, state, coupling, start);
        }
      }
      catch (const NumericalFailure &failure)
      {
        // keep the history up to the failure, which shows how it came
        // about, and the last good fields: the flow and the mesh are back
        // at the start of the step that failed
        for (const auto &p : postprocessors)
          p->failure(state);
        write_statistics(statistics);
        std::ostringstream where;
        where << failure.what() << "; the step from t = " << state.time
              << " s failed after " << state.flow_steps << " flow and "
              << state.transport_steps
              << " transport steps; the fields at that time and the "
                 "statistics so far are in "
              << output_parameters.directory;
        // the timer summarises over MPI as it goes; here, with the failure
        // caught, rather than while it unwinds the stack
        timer.reset();
        throw NumericalFailure(where.str());
      }

      if (coupling.transient() && !transport)
      {
        if (summary.mesh_stages.empty()
            || summary.mesh_stages.back().time != state.time)
          record_mesh_stage(summary, state);
        summary.n_time_steps = state.flow_steps;
      }
      // the fields at the end need the flow's cache on the final mesh
      if (transport && free_surface)
        transport->set_flow(*flow_field);
      summary.n_transport_steps = state.transport_steps;
      for (const auto &p : postprocessors)
        p->finish(state);
      write_statistics(statistics);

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
    void
    Simulator<dim>::setup_modules(RunSummary &summary)
    {
      using namespace dealii;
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
        if (free_surface)
          transport->set_mixture_boundaries({free_surface->surface_boundary()});
        transport->set_concentration(*initial_concentration);
        auto transported
          = std::make_unique<transport::TransportedComposition<dim>>(
            mixture,
            *transport);
        if (transport_parameters.two_way_coupling
            && transported->depends_on_concentration())
          composition = std::move(transported);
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
                                                          pcout,
                                                          *timer);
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
        return;

      // the flow that carries phi: prescribed, solved, or solved on a mesh
      // that moves with a free surface (relative to the mesh)
      const auto prescribed = the_scene->prescribed_flow();
      if (prescribed)
        flow_field = std::make_unique<transport::StreamFunctionFlowField<dim>>(
          triangulation,
          transport_mapping,
          *prescribed->stream_function,
          prescribed->pressure);
      else
        flow_field = std::make_unique<transport::SolvedFlowField<dim>>(*flow);
      if (const auto e = the_scene->uniform_direction();
          e && uniform_along(*initial_concentration, *e))
      {
        solved_field = std::move(flow_field);
        flow_field
          = std::make_unique<transport::TransverseFlowField<dim>>(*solved_field,
                                                                  *e);
        pcout << "  transport: the scene and phi at t = 0 are uniform along ("
              << *e
              << "), so the flow along it moves no phi and is left out of "
                 "the transport's step\n";
      }
      if (free_surface)
      {
        solved_field = std::move(flow_field);
        flow_field   = std::make_unique<transport::MeshRelativeFlowField<dim>>(
          *solved_field,
          free_surface->dof_handler(),
          free_surface->mesh_velocity(),
          flow->mapping(),
          transport_mapping);
      }
    }



    template <int dim>
    bool
    Simulator<dim>::uniform_along(const dealii::Function<dim>  &field,
                                  const dealii::Tensor<1, dim> &direction) const
    {
      // the field at each vertex against the field there shifted along
      // `direction` by two unrelated fractions of the mesh's extent
      double extent = 0.;
      for (unsigned int d = 0; d < dim; ++d)
      {
        const auto range = coordinate_range(triangulation, d);
        extent           = std::max(extent, range.second - range.first);
      }
      bool uniform = true;
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int v : cell->vertex_indices())
            for (const double shift : {0.37, 0.71})
            {
              const dealii::Point<dim> x = cell->vertex(v);
              uniform                    = uniform
                        && std::abs(field.value(x + shift * extent * direction)
                                    - field.value(x))
                             <= 1e-12;
            }
      return dealii::Utilities::MPI::min(uniform ? 1 : 0, communicator) == 1;
    }



    template <int dim>
    void
    Simulator<dim>::select_postprocessors(const RunState<dim> &state)
    {
      std::string active, left_out;
      for (auto &[name, p] : requested_postprocessors)
      {
        const std::string why = p->not_applicable(state);
        if (why.empty())
        {
          active += (active.empty() ? "" : ", ") + name;
          postprocessors.push_back(std::move(p));
        }
        else
          left_out += (left_out.empty() ? "" : "; ") + name + " (" + why + ")";
      }
      pcout << "  postprocessors: " << (active.empty() ? "none" : active);
      if (!left_out.empty())
        pcout << "; left out: " << left_out;
      pcout << std::endl;
    }



    template <int dim>
    void
    Simulator<dim>::solve_steady_flow(RunSummary &summary)
    {
      summary.solves.push_back(flow->solve_steady());
      ++summary.n_flow_solves;
      if (transport)
        phi_at_flow_solve = transport->solution();
    }



    template <int dim>
    bool
    Simulator<dim>::advance_flow(RunSummary &summary, RunState<dim> &state)
    {
      const double         requested = time_stepping.time_step;
      LA::MPI::BlockVector previous(flow->solution());
      const double         dt = take_flow_step(summary);
      ++state.flow_steps;
      state.time = time_control->time();

      // the change per time step of the requested size, whatever the step
      // taken (the steady-state test)
      previous.block(0) -= flow->solution().block(0);
      const double change
        = previous.block(0).linfty_norm()
          / std::max(flow->solution().block(0).linfty_norm(), 1e-300)
          * requested / dt;
      const double elapsed = state.wall_clock.wall_time();
      const double eta
        = elapsed / state.time * (time_stepping.end_time - state.time);
      const auto &solve = summary.solves.back();
      auto       &table = state.statistics;
      table.add_value(state.time, "flow step", state.flow_steps);
      table.add_value(state.time, "dt [s]", dt);
      table.add_value(state.time,
                      "nonlinear iterations",
                      solve.nonlinear_iterations());
      table.add_value(state.time,
                      "linear iterations",
                      solve.total_linear_iterations());
      table.add_value(state.time, "rejected steps", summary.rejected_steps);
      table.add_value(state.time, "wall time [s]", elapsed);

      pcout << "  flow step " << state.flow_steps << ", t = " << state.time
            << " s";
      if (dt < requested * (1. - 1e-12) || time_control->adaptive())
        pcout << " (dt = " << dt << " s)";
      pcout << ": change " << std::scientific << std::setprecision(2) << change
            << std::defaultfloat << ", ETA " << std::setprecision(3) << eta
            << " s, " << solve.nonlinear_iterations() << " nonlinear, "
            << solve.total_linear_iterations() << " linear iterations";
      for (const auto &p : postprocessors)
      {
        dealii::TimerOutput::Scope t(*timer, "postprocessing");
        pcout << p->flow_step(state);
      }
      pcout << std::endl;
      if (state.flow_steps % output_parameters.interval == 0)
        write_statistics(table);

      // mesh sequencing (flow-only runs): at each steady state the mesh is
      // refined, until the last level's steady state ends the run
      if (transport || !time_control->steady_state(change))
        return false;
      record_mesh_stage(summary, state);
      if (summary.mesh_stages.size() > time_stepping.steady_state_refinements)
      {
        pcout << "  steady state reached" << std::endl;
        return true;
      }
      refine_mesh_globally();
      summary.n_cells = triangulation.n_global_active_cells();
      summary.n_dofs  = flow->n_dofs();
      pcout << "  steady state reached; mesh refined to " << summary.n_cells
            << " cells, " << summary.n_dofs << " DoFs" << std::endl;
      return false;
    }



    template <int dim>
    void
    Simulator<dim>::advance_transport(RunSummary           &summary,
                                      RunState<dim>        &state,
                                      const CouplingPolicy &coupling,
                                      const double          start)
    {
      const double end  = time_control->time();
      double       time = start;
      if (coupling.transient())
        transport->set_flow(*flow_field);
      do
      {
        // under a steady flow the time control's step was the transport's
        // stable step already: one step to its end
        const double dt = coupling.transient()
                            ? std::min(transport->step_limit(), end - time)
                            : end - time;
        transport->advance(time, dt);
        time += dt;
        ++state.transport_steps;
        state.time = time;
        {
          dealii::TimerOutput::Scope t(*timer, "postprocessing");
          for (const auto &p : postprocessors)
            p->transport_step(state);
        }
        // on a moving mesh phi's coefficients wait for the step's end mesh
        // (finish_ale_transport())
        if (!free_surface)
        {
          dealii::TimerOutput::Scope t(*timer, "postprocessing");
          for (const auto &p : postprocessors)
            p->concentration_updated(state);
        }
        if (state.transport_steps % output_parameters.interval == 0)
        {
          pcout << "  transport step " << state.transport_steps
                << ", t = " << time << " s, dt = " << dt << " s";
          if (!summary.segregation.empty())
            pcout << ", S = " << summary.segregation.back().segregation_index;
          pcout << ", flow solves " << summary.n_flow_solves << std::endl;
        }
        if (coupling.flow_outdated(transport->solution(), phi_at_flow_solve))
        {
          solve_steady_flow(summary);
          transport->set_flow(*flow_field);
        }
      } while (time < end * (1. - 1e-12));
      if (free_surface)
      {
        finish_ale_transport();
        dealii::TimerOutput::Scope t(*timer, "postprocessing");
        for (const auto &p : postprocessors)
          p->concentration_updated(state);
      }
    }



    template <int dim>
    void
    Simulator<dim>::write_statistics(const io::StatisticsTable &table) const
    {
      if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
        io::write_atomically(output_parameters.directory + "/statistics.csv",
                             [&](std::ostream &out)
                             {
                               table.write(out);
                             });
    }



    template <int dim>
    double
    Simulator<dim>::take_flow_step(RunSummary &summary)
    {
      typename FlowStepper<dim>::Hooks hooks;
      const double                     start = time_control->time();
      if (transport && free_surface)
      {
        hooks.before_motion = [&]()
        {
          dealii::TimerOutput::Scope t(*timer, "transport: mesh motion");
          transport->prepare_for_mesh_motion();
        };
        // the transport's operator on the middle of the step
        // (FreeSurfaceMesh::mid_step_mapping), its masses linear between
        // the step's ends; finish_ale_transport() puts it on the new mesh
        hooks.after_step = [&]()
        {
          dealii::TimerOutput::Scope t(*timer, "transport: mesh motion");
          free_surface->mid_step_mapping(transport_mapping,
                                         dealii::MappingQ<dim>(2));
          transport->mesh_moved(dealii::MappingQ<dim>(2),
                                start,
                                time_control->time());
        };
      }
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
    Simulator<dim>::record_mesh_stage(RunSummary &summary, RunState<dim> &state)
    {
      for (const auto &p : postprocessors)
        p->mesh_stage(state);
      RunSummary::MeshStage stage{summary.n_cells,
                                  summary.n_dofs,
                                  state.time,
                                  state.flow_steps,
                                  state.wall_clock.wall_time(),
                                  std::nullopt};
      if (!summary.free_surface.empty())
        stage.free_surface = summary.free_surface.back();
      summary.mesh_stages.push_back(stage);
    }



    template <int dim>
    void
    Simulator<dim>::finish_ale_transport()
    {
      dealii::TimerOutput::Scope t(*timer, "transport: mesh motion");
      transport_mapping.initialize(dealii::MappingQ<dim>(2), triangulation);
      transport->mesh_motion_finished();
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
