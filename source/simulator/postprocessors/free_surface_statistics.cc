#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <grainflow/flow/surface_flow_profile.h>
#include <grainflow/io/atomic_file.h>
#include <grainflow/simulator/postprocessor.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace grainflow
{
  namespace simulator
  {
    namespace
    {
      /**
       * The D1 diagnostics of a free surface (VALIDATION.md) after each flow
       * step: the angle of its least-squares line, the flowing layer's depth
       * and the peak surface speed at its middle, the area of the granular
       * region, the wall slip; into drum_flow.csv (refreshed every
       * Output/Interval flow steps and at a failure), and at the end the
       * surface's flow profile (surface_profile.csv) and shape
       * (surface_shape.csv, and one per mesh of a mesh sequence).
       */
      template <int dim>
      class FreeSurfaceStatistics : public Postprocessor<dim>
      {
      public:
        std::string
        not_applicable(const RunState<dim> &state) const override
        {
          return state.free_surface ? "" : "the mesh has no free surface";
        }

        void
        start(RunState<dim> &state) override
        {
          state.pcout << "  t = 0" << sample(state) << std::endl;
        }

        std::string
        flow_step(RunState<dim> &state) override
        {
          const std::string line = sample(state);
          if (state.flow_steps % state.output.interval == 0)
            write_history(state);
          return line;
        }

        void
        mesh_stage(RunState<dim> &state) override
        {
          // each level's steady surface, for a mesh-convergence study
          if (state.time_stepping.steady_state_refinements > 0)
            write_shape(state,
                        "surface_shape-stage"
                          + std::to_string(state.summary.mesh_stages.size())
                          + ".csv");
        }

        void
        finish(RunState<dim> &state) override
        {
          const auto &surface = *state.free_surface;
          state.summary.final_surface_profile
            = flow::surface_flow_profile(*state.flow,
                                         surface.surface_line(),
                                         surface.wall_centre(),
                                         surface.wall_radius());
          write_history(state);
          write_final_profile(state);
          write_shape(state, "surface_shape.csv");
        }

        void
        failure(RunState<dim> &state) override
        {
          write_history(state);
        }

      private:
        /// a sample into the summary and the statistics; the log's text
        std::string
        sample(RunState<dim> &state) const
        {
          const flow::SurfaceLine line = state.free_surface->surface_line();
          const flow::SurfaceFlowProfile profile
            = flow::surface_flow_profile(*state.flow,
                                         line,
                                         state.free_surface->wall_centre(),
                                         state.free_surface->wall_radius(),
                                         9);
          auto &samples = state.summary.free_surface;
          samples.push_back({state.time,
                             state.free_surface->area(),
                             line.angle * 180. / dealii::numbers::PI,
                             line.straightness,
                             profile.middle_layer_thickness(),
                             profile.peak_surface_speed(),
                             state.flow->mean_wall_slip(),
                             state.wall_clock.wall_time()});
          const auto  &now   = samples.back();
          const double drift = now.area / samples.front().area - 1.;
          auto        &table = state.statistics;
          table.add_value(now.time, "surface angle [deg]", now.angle);
          table.add_value(now.time, "layer thickness [m]", now.layer_thickness);
          table.add_value(now.time,
                          "peak surface speed [m/s]",
                          now.peak_surface_speed);
          table.add_value(now.time, "area drift", drift);
          table.add_value(now.time, "wall slip [m/s]", now.wall_slip);

          std::ostringstream text;
          text << "; surface at " << now.angle << " deg, layer "
               << now.layer_thickness * 1e3 << " mm, surface speed "
               << now.peak_surface_speed << " m/s, area drift " << drift;
          if (now.wall_slip > 0.)
            text << ", wall slip " << now.wall_slip << " m/s";
          return text.str();
        }

        void
        write_history(const RunState<dim> &state) const
        {
          if (dealii::Utilities::MPI::this_mpi_process(state.communicator) != 0)
            return;
          const auto &samples = state.summary.free_surface;
          io::write_atomically(
            state.output.directory + "/drum_flow.csv",
            [&](std::ostream &out)
            {
              out << "# the free surface after each step: the angle of the "
                     "least-squares line [deg], its straightness [m], the "
                     "area of the granular region [m^2] and its drift from "
                     "t = 0, the flowing layer's depth at the middle [m] "
                     "(where u . t changes sign), the peak downhill surface "
                     "speed [m/s], the mean slip speed along a Coulomb wall "
                     "[m/s] (0 at no slip), wall time [s]\n"
                  << "t,angle,straightness,area,area_drift,layer_thickness,"
                     "peak_surface_speed,wall_slip,wall_time\n"
                  << std::setprecision(10);
              for (const auto &s : samples)
                out << s.time << ',' << s.angle << ',' << s.straightness << ','
                    << s.area << ',' << s.area / samples.front().area - 1.
                    << ',' << s.layer_thickness << ',' << s.peak_surface_speed
                    << ',' << s.wall_slip << ',' << s.wall_time << '\n';
            });
        }

        void
        write_final_profile(const RunState<dim> &state) const
        {
          if (dealii::Utilities::MPI::this_mpi_process(state.communicator) != 0)
            return;
          const auto &profile = state.summary.final_surface_profile;
          io::write_atomically(
            state.output.directory + "/surface_profile.csv",
            [&](std::ostream &out)
            {
              out << "# the flow under the free surface at the end: along the "
                     "fitted line from its middle (uphill positive) [m], the "
                     "downhill speed just under the surface [m/s], the depth "
                     "of the flowing layer [m]\n"
                  << "along,surface_speed,layer_thickness\n"
                  << std::setprecision(10);
              for (std::size_t k = 0; k < profile.along.size(); ++k)
                out << profile.along[k] << ',' << profile.surface_speed[k]
                    << ',' << profile.layer_thickness[k] << '\n';
            });
        }

        /// the surface's vertices now, in the drum's coordinates and about
        /// the fitted line
        void
        write_shape(const RunState<dim> &state,
                    const std::string   &file_name) const
        {
          const flow::SurfaceLine line = state.free_surface->surface_line();
          if (dealii::Utilities::MPI::this_mpi_process(state.communicator) != 0)
            return;
          const dealii::Tensor<1, 2> t(
            {std::cos(line.angle), std::sin(line.angle)});
          const dealii::Tensor<1, 2> n({-t[1], t[0]});
          io::write_atomically(
            state.output.directory + "/" + file_name,
            [&](std::ostream &out)
            {
              out << "# the free surface's vertices, from the downhill "
                     "contact point to the uphill one: x, y [m] in the "
                     "drum's frame; xi [m] along the least-squares line (of "
                     "y on x, the contact points at half weight) from its "
                     "centre (uphill positive) and eta [m] the height above "
                     "it; the line at "
                  << std::setprecision(10) << line.angle * 180. / M_PI
                  << " deg\n"
                  << "x,y,xi,eta\n";
              for (const auto &[xi, eta] : line.vertices)
              {
                const dealii::Point<2> x = line.centre + xi * t + eta * n;
                out << x[0] << ',' << x[1] << ',' << xi << ',' << eta << '\n';
              }
            });
        }
      };

      const bool registered
        = register_postprocessor<2, FreeSurfaceStatistics<2>>(
          "free surface statistics",
          "the free surface's angle, flowing layer, surface speed, area and "
          "wall slip after each flow step (drum_flow.csv), its final flow "
          "profile and shape (surface_profile.csv, surface_shape.csv).");
    } // namespace
  }   // namespace simulator
} // namespace grainflow
