#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <grainflow/io/atomic_file.h>
#include <grainflow/simulator/simulator.h>

#include <cmath>
#include <iomanip>

namespace grainflow
{
  namespace simulator
  {
    template <int dim>
    void
    Simulator<dim>::sample_free_surface(RunSummary  &summary,
                                        const double time,
                                        const double wall_time) const
    {
      // the D1 diagnostics (VALIDATION.md): angle, layer depth and surface
      // speed from the fitted line, the area of the granular region
      const flow::SurfaceLine        line = free_surface->surface_line();
      const flow::SurfaceFlowProfile profile
        = flow::surface_flow_profile(*flow,
                                     line,
                                     free_surface_geometry->centre,
                                     free_surface_geometry->radius,
                                     9);
      summary.free_surface.push_back({time,
                                      free_surface->area(),
                                      line.angle * 180. / dealii::numbers::PI,
                                      line.straightness,
                                      profile.middle_layer_thickness(),
                                      profile.peak_surface_speed(),
                                      flow->mean_wall_slip(),
                                      wall_time});
      const auto &now = summary.free_surface.back();
      pcout << "; surface at " << now.angle << " deg, layer "
            << now.layer_thickness * 1e3 << " mm, surface speed "
            << now.peak_surface_speed << " m/s, area drift "
            << now.area / summary.free_surface.front().area - 1.;
      if (now.wall_slip > 0.)
        pcout << ", wall slip " << now.wall_slip << " m/s";
    }



    template <int dim>
    void
    Simulator<dim>::write_free_surface_output(const RunSummary &summary,
                                              const bool        final) const
    {
      if (dealii::Utilities::MPI::this_mpi_process(communicator) != 0)
        return;
      const auto &samples = summary.free_surface;
      io::write_atomically(
        output_parameters.directory + "/drum_flow.csv",
        [&](std::ostream &out)
        {
          out << "# the free surface after each step: the angle of the "
                 "least-squares line [deg], its straightness [m], the area "
                 "of the granular region [m^2] and its drift from t = 0, the "
                 "flowing layer's depth at the middle [m] (where u . t "
                 "changes sign), the peak downhill surface speed [m/s], the "
                 "mean slip speed along a Coulomb wall [m/s] (0 at no "
                 "slip), wall time [s]\n"
              << "t,angle,straightness,area,area_drift,layer_thickness,"
                 "peak_surface_speed,wall_slip,wall_time\n"
              << std::setprecision(10);
          for (const auto &s : samples)
            out << s.time << ',' << s.angle << ',' << s.straightness << ','
                << s.area << ',' << s.area / samples.front().area - 1. << ','
                << s.layer_thickness << ',' << s.peak_surface_speed << ','
                << s.wall_slip << ',' << s.wall_time << '\n';
        });
      if (!final)
        return;
      const auto &profile = summary.final_surface_profile;
      io::write_atomically(
        output_parameters.directory + "/surface_profile.csv",
        [&](std::ostream &out)
        {
          out << "# the flow under the free surface at the end: along the "
                 "fitted line from its middle (uphill positive) [m], the "
                 "downhill speed just under the surface [m/s], the depth of "
                 "the flowing layer [m]\n"
              << "along,surface_speed,layer_thickness\n"
              << std::setprecision(10);
          for (std::size_t k = 0; k < profile.along.size(); ++k)
            out << profile.along[k] << ',' << profile.surface_speed[k] << ','
                << profile.layer_thickness[k] << '\n';
        });
    }



    template <int dim>
    void
    Simulator<dim>::finish_free_surface(RunSummary &summary) const
    {
      summary.final_surface_profile
        = flow::surface_flow_profile(*flow,
                                     free_surface->surface_line(),
                                     free_surface_geometry->centre,
                                     free_surface_geometry->radius);
      write_free_surface_output(summary, true);
      write_surface_shape("surface_shape.csv");
    }



    template <int dim>
    void
    Simulator<dim>::write_surface_shape(const std::string &file_name) const
    {
      const flow::SurfaceLine line = free_surface->surface_line();
      if (dealii::Utilities::MPI::this_mpi_process(communicator) != 0)
        return;
      const dealii::Tensor<1, 2> t(
        {std::cos(line.angle), std::sin(line.angle)});
      const dealii::Tensor<1, 2> n({-t[1], t[0]});
      io::write_atomically(
        output_parameters.directory + "/" + file_name,
        [&](std::ostream &out)
        {
          out << "# the free surface's vertices, from the downhill contact "
                 "point to the uphill one: x, y [m] in the drum's frame; xi "
                 "[m] along the least-squares line (of y on x, the contact "
                 "points at half weight) from its centre (uphill positive) "
                 "and eta [m] the height above it; the line at "
              << std::setprecision(10) << line.angle * 180. / M_PI << " deg\n"
              << "x,y,xi,eta\n";
          for (const auto &[xi, eta] : line.vertices)
          {
            const dealii::Point<2> x = line.centre + xi * t + eta * n;
            out << x[0] << ',' << x[1] << ',' << xi << ',' << eta << '\n';
          }
        });
    }



    template void
    Simulator<2>::finish_free_surface(RunSummary &) const;
    template void
    Simulator<2>::write_surface_shape(const std::string &) const;
    template void
    Simulator<2>::sample_free_surface(RunSummary &,
                                      const double,
                                      const double) const;
    template void
    Simulator<2>::write_free_surface_output(const RunSummary &,
                                            const bool) const;
  } // namespace simulator
} // namespace grainflow
