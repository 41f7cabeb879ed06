#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <grainflow/core/data_files.h>
#include <grainflow/core/input_error.h>
#include <grainflow/core/resource_limits.h>
#include <grainflow/flow/free_surface_mesh.h>
#include <grainflow/geometry/mesh.h>
#include <grainflow/geometry/rotating_drum.h>
#include <grainflow/geometry/scene.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace grainflow
{
  namespace geometry
  {
    using dealii::numbers::PI;

    double
    drum_surface_offset(const double fill_fraction, const double radius)
    {
      // the filled fraction grows monotonically with c in (-R, R): bisect
      const auto fill = [](const double x) // x = c / R
      {
        return (PI - std::acos(x) + x * std::sqrt(1. - x * x)) / PI;
      };
      double lower = -1., upper = 1.;
      for (unsigned int k = 0; k < 60; ++k)
      {
        const double middle                            = 0.5 * (lower + upper);
        (fill(middle) < fill_fraction ? lower : upper) = middle;
      }
      return 0.5 * (lower + upper) * radius;
    }



    dealii::Tensor<1, 2>
    DrumGeometry::tangent() const
    {
      return dealii::Tensor<1, 2>({std::cos(angle), std::sin(angle)});
    }

    SlabWindow<2>
    central_layer_window(const DrumGeometry &geometry)
    {
      return drum_layer_window(geometry.radius,
                               geometry.surface_offset,
                               geometry.angle);
    }

    dealii::Tensor<1, 2>
    DrumGeometry::normal() const
    {
      return dealii::Tensor<1, 2>({-std::sin(angle), std::cos(angle)});
    }

    double
    DrumGeometry::half_length() const
    {
      return std::sqrt(radius * radius - surface_offset * surface_offset);
    }



    DrumLayerStreamFunction::DrumLayerStreamFunction(
      const DrumGeometry &geometry,
      const double        layer_thickness)
        : geometry(geometry)
        , layer_thickness(layer_thickness)
    {
    }



    double
    DrumLayerStreamFunction::value(const dealii::Point<2> &p,
                                   const unsigned int) const
    {
      const double R = geometry.radius, c = geometry.surface_offset,
                   Omega = geometry.rotation_rate, L = geometry.half_length();
      // solid-body rotation, zero on the wall
      const double solid_body = 0.5 * Omega * (R * R - p.square());
      const double xi         = p * geometry.tangent();
      const double eta        = p * geometry.normal() - c; // < 0 below
      if (std::abs(xi) >= L)
        return solid_body;
      // the layer is the same fraction of the bed depth c + sqrt(R^2 - xi^2)
      // everywhere along the surface, so it stays inside the drum
      const double delta
        = layer_thickness * (c + std::sqrt(R * R - xi * xi)) / (c + R);
      if (delta <= 0. || eta < -delta)
        return solid_body;
      // s = depth / delta in [0, 1]; the solid body at the base of the layer:
      // psi_base and u_base = d psi_b / d eta = Omega (delta - c)
      const double s = std::min(std::max(-eta / delta, 0.), 1.);
      const double psi_base
        = 0.5 * Omega * (R * R - xi * xi - (c - delta) * (c - delta));
      const double u_base = Omega * (delta - c);
      // u . t = u_surface (1 - s) + u_base s carries -psi_base across the
      // layer, so that psi = 0 on the surface
      const double u_surface = -2. * psi_base / delta - u_base;
      return psi_base
             + delta
                 * (0.5 * u_surface * (1. - s) * (1. - s)
                    + 0.5 * u_base * (1. - s * s));
    }



    double
    DrumLayerStreamFunction::surface_speed() const
    {
      const double R = geometry.radius, c = geometry.surface_offset,
                   Omega = geometry.rotation_rate, d = layer_thickness;
      return Omega * (R * R - (c - d) * (c - d)) / d + Omega * (d - c);
    }



    DrumLithostaticPressure::DrumLithostaticPressure(
      const DrumGeometry &geometry,
      const double        bulk_density,
      const double        gravity)
        : geometry(geometry)
        , weight(bulk_density * gravity * std::cos(geometry.angle))
    {
    }

    double
    DrumLithostaticPressure::value(const dealii::Point<2> &p,
                                   const unsigned int) const
    {
      return weight
             * std::max(geometry.surface_offset - p * geometry.normal(), 0.);
    }

    dealii::Tensor<1, 2>
    DrumLithostaticPressure::gradient(const dealii::Point<2> &p,
                                      const unsigned int) const
    {
      if (p * geometry.normal() >= geometry.surface_offset)
        return {};
      return -weight * geometry.normal();
    }



    namespace
    {
      /// rpm -> rad/s
      double
      angular_velocity(const double rpm)
      {
        return 2. * PI * rpm / 60.;
      }

      /**
       * 2D drum: the granular region below a flat surface (at the start, or
       * for good in the kinematic mode), from meshes/rotating_drum.geo by
       * gmsh, or a user .msh with boundary names "wall" and "surface".
       */
      class RotatingDrum : public Scene<2>
      {
      public:
        RotatingDrum(dealii::ParameterHandler &prm, const SceneContext &context)
            : fill_fraction(prm.get_double("Fill fraction"))
            , rotation_rpm(prm.get_double("Rotation rate"))
            , flow_model(prm.get("Flow model"))
            , layer_thickness(prm.get_double("Flowing layer thickness"))
            , wall_condition(prm.get("Wall condition"))
            , wall_friction(prm.get_double("Wall friction"))
            , slip_regularisation(prm.get_double("Slip speed regularisation"))
            , cells_along_radius(prm.get_integer("Cells along radius"))
            , mesh_file(prm.get("Mesh file"))
            , gravity_magnitude(context.gravity)
            , bulk_density(context.mixture.solids_fraction
                           * context.mixture.initial_density())
        {
          const std::string section = "Scene/Rotating drum/";
          geometry.radius           = prm.get_double("Radius");
          geometry.angle         = prm.get_double("Surface angle") * PI / 180.;
          geometry.rotation_rate = angular_velocity(rotation_rpm);
          require_input(geometry.radius > 0.,
                        section + "Radius",
                        "the radius must be positive");
          require_input(fill_fraction > 0. && fill_fraction < 1.,
                        section + "Fill fraction",
                        "the fill fraction must lie strictly between 0 and 1 "
                        "(got "
                          + std::to_string(fill_fraction) + ")");
          geometry.surface_offset
            = drum_surface_offset(fill_fraction, geometry.radius);
          // Rolling (continuous surface layer) regime by the Froude number
          // Fr = Omega^2 R / g: slumping below 1e-4, cataracting and
          // centrifuging from 0.1 on (Mellmann 2001, Powder Technol. 118).
          froude = geometry.rotation_rate * geometry.rotation_rate
                   * geometry.radius / gravity_magnitude;
          require_input(froude >= 1e-4 && froude <= 0.1,
                        section + "Rotation rate",
                        "Froude number Omega^2 R / g = "
                          + std::to_string(froude)
                          + " leaves the rolling/cascading regime "
                            "1e-4 <= Fr <= 0.1 that a continuous flowing "
                            "layer needs (below: slumping avalanches; above: "
                            "cataracting, centrifuging)");
          const double bed_depth = geometry.radius + geometry.surface_offset;
          require_input(flow_model != "kinematic"
                          || (layer_thickness > 0.
                              && layer_thickness < bed_depth),
                        section + "Flowing layer thickness",
                        "the kinematic layer must be thinner than the bed "
                        "under the middle of the surface, R + c = "
                          + std::to_string(bed_depth) + " m");
          require_input(wall_condition == "no slip" || flow_model == "full",
                        section + "Wall condition",
                        "a Coulomb wall needs the full flow model (the "
                        "kinematic flow is prescribed, its wall is no slip)");
          require_input(wall_condition == "no slip"
                          || (wall_friction > 0. && slip_regularisation > 0.),
                        section
                          + (wall_friction > 0. ? "Slip speed regularisation"
                                                : "Wall friction"),
                        "a Coulomb wall needs mu_w > 0 and a slip speed "
                        "scale s_0 > 0 (mu_w = 0 is a free-slip wall, on "
                        "which the bed would not turn)");
        }

        BoundaryNames
        create_mesh(
          dealii::parallel::distributed::Triangulation<2> &triangulation,
          const unsigned int                               level) const override
        {
          const std::string entry = "Scene/Rotating drum/Mesh file";
          const MPI_Comm    comm  = triangulation.get_communicator();
          std::string       file  = mesh_file;
          if (file.empty())
            file = generate_mesh(comm);
          dealii::Triangulation<2> serial;
          BoundaryNames            names;
          try
          {
            names = read_gmsh_mesh(file,
                                   mesh_file.empty() ? "Scene/Rotating drum"
                                                     : entry,
                                   serial);
          }
          catch (...)
          {
            remove_generated(file, comm);
            throw;
          }
          remove_generated(file, comm);
          require_boundary_names(names,
                                 {"wall", "surface"},
                                 "mesh '" + file + "'",
                                 entry);
          triangulation.copy_triangulation(serial);
          attach_circular_boundary(triangulation,
                                   names.at("wall"),
                                   dealii::Point<2>());
          require_mesh_fits_memory(triangulation.n_global_active_cells()
                                     * std::pow(4., level),
                                   "Scene/Refinement level");
          triangulation.refine_global(level);
          return names;
        }

        FlowBoundaryConditions<2>
        flow_boundary_conditions(const BoundaryNames &names) const override
        {
          // the wall moves with the drum, U_w = Omega e_z x x: the grains
          // stick to it (no slip) or slide along it under Coulomb friction
          // (PHYSICS.md R8); the surface is traction free (no entry), and in
          // the full mode it moves with the material
          FlowBoundaryConditions<2> conditions;
          if (flow_model == "full")
            conditions.free_surface.push_back(names.at("surface"));
          if (wall_condition == "Coulomb")
            conditions.friction_wall.push_back({names.at("wall"),
                                                solid_body_rotation(),
                                                wall_friction,
                                                slip_regularisation});
          else
            conditions.velocity.push_back(
              {names.at("wall"), solid_body_rotation(), {true, true}});
          return conditions;
        }

        std::shared_ptr<const dealii::Function<2>>
        initial_velocity() const override
        {
          // the full flow starts from the drum's solid-body rotation: only
          // the layer under the surface, not the whole bed, has to set off
          // (an impulsive start of the wall from rest is a Stokes problem
          // with a slip discontinuity that Newton's method does not survive)
          return flow_model == "full" ? solid_body_rotation() : nullptr;
        }

        dealii::Tensor<1, 2>
        gravity() const override
        {
          return dealii::Tensor<1, 2>({0., -gravity_magnitude});
        }

        std::optional<PrescribedFlow<2>>
        prescribed_flow() const override
        {
          if (flow_model != "kinematic")
            return std::nullopt;
          return PrescribedFlow<2>{
            std::make_shared<DrumLayerStreamFunction>(geometry,
                                                      layer_thickness),
            std::make_shared<DrumLithostaticPressure>(geometry,
                                                      bulk_density,
                                                      gravity_magnitude)};
        }

        std::optional<SlabWindow<2>>
        segregation_window() const override
        {
          // the initial surface's
          return central_layer_window(geometry);
        }

        std::optional<SlabWindow<2>>
        segregation_window(const dealii::Point<2> &surface_point,
                           const double            surface_angle) const override
        {
          // a moving surface's: the same window about its fitted line (the
          // drum's centre is the origin)
          DrumGeometry moved   = geometry;
          moved.angle          = surface_angle;
          moved.surface_offset = surface_point * moved.normal();
          moved.rotation_rate  = 0.;
          return central_layer_window(moved);
        }

        std::optional<dealii::Point<2>>
        rotation_centre() const override
        {
          return dealii::Point<2>();
        }

        std::unique_ptr<flow::FreeSurfaceMesh>
        create_mesh_motion(
          dealii::parallel::distributed::Triangulation<2> &triangulation,
          const BoundaryNames                             &names,
          const double upwinding) const override
        {
          // the full flow moves its surface with the grains; the kinematic
          // one holds it fixed
          if (flow_model != "full")
            return nullptr;
          return std::make_unique<flow::FreeSurfaceMesh>(triangulation,
                                                         names.at("surface"),
                                                         names.at("wall"),
                                                         dealii::Point<2>(),
                                                         geometry.radius,
                                                         upwinding);
        }

        /// u = Omega e_z x x
        std::shared_ptr<const dealii::Function<2>>
        solid_body_rotation() const
        {
          const double Omega = geometry.rotation_rate;
          return std::make_shared<dealii::FunctionFromFunctionObjects<2>>(
            std::vector<std::function<double(const dealii::Point<2> &)>>{
              [Omega](const dealii::Point<2> &p)
              {
                return -Omega * p[1];
              },
              [Omega](const dealii::Point<2> &p)
              {
                return Omega * p[0];
              }});
        }

        std::string
        description() const override
        {
          std::ostringstream s;
          s << "rotating drum: R = " << geometry.radius << " m, fill fraction "
            << fill_fraction << ", " << rotation_rpm << " rpm (Froude number "
            << froude << "), surface at " << geometry.angle * 180. / PI
            << " deg";
          if (flow_model == "kinematic")
            s << ", kinematic flow: layer " << layer_thickness
              << " m thick, surface speed "
              << DrumLayerStreamFunction(geometry, layer_thickness)
                   .surface_speed()
              << " m/s (no flow solve)";
          else
            s << ", full flow: mu(I) with inertia under a free surface that "
                 "moves with the grains (ALE)";
          if (wall_condition == "Coulomb")
            s << ", Coulomb wall: mu_w = " << wall_friction
              << ", slip regularised below " << slip_regularisation << " m/s";
          else
            s << ", no-slip wall";
          return s.str();
        }

      private:
        /// gmsh on rank 0 into a temporary file that every rank reads;
        /// the .geo from grainflow's data directories, gmsh from PATH
        std::string
        generate_mesh(const MPI_Comm comm) const
        {
          const std::string entry = "Scene/Rotating drum/Mesh file";
          const std::string geo
            = find_data_file("meshes/rotating_drum.geo", entry);
          const std::string gmsh = find_on_path("gmsh");
          require_input(!gmsh.empty(),
                        entry,
                        "the drum's mesh is made by gmsh from " + geo
                          + ", and gmsh is not on PATH (apt-get install "
                            "gmsh), or give a mesh file here");
          std::string file, output;
          int         status = 0;
          if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
          {
            char      name[] = "/tmp/grainflow-drum-XXXXXX";
            const int fd     = mkstemp(name);
            if (fd >= 0)
              close(fd);
            file                  = std::string(name) + ".msh";
            const std::string log = std::string(name) + ".log";
            std::remove(name);
            std::ostringstream command;
            command.precision(17);
            command << "'" << gmsh << "' -2 -v 0 -setnumber R "
                    << geometry.radius << " -setnumber c "
                    << geometry.surface_offset << " -setnumber theta "
                    << geometry.angle * 180. / PI << " -setnumber n "
                    << cells_along_radius << " '" << geo
                    << "' -format msh41 -o '" << file << "' > '" << log
                    << "' 2>&1";
            status = fd >= 0 ? std::system(command.str().c_str()) : -1;
            std::ifstream     in(log);
            std::stringstream text;
            text << in.rdbuf();
            output = text.str();
            std::remove(log.c_str());
            if (output.size() > 400)
              output = "..." + output.substr(output.size() - 400);
          }
          status = dealii::Utilities::MPI::max(status, comm);
          file   = dealii::Utilities::MPI::broadcast(comm, file, 0);
          output = dealii::Utilities::MPI::broadcast(comm, output, 0);
          require_input(status == 0,
                        entry,
                        gmsh + " failed to mesh " + geo + " ("
                          + (WIFEXITED(status)
                               ? "exit status "
                                   + std::to_string(WEXITSTATUS(status))
                               : "status " + std::to_string(status))
                          + ")" + (output.empty() ? "" : ": " + output));
          return file;
        }

        void
        remove_generated(const std::string &file, const MPI_Comm comm) const
        {
          if (!mesh_file.empty())
            return;
          MPI_Barrier(comm);
          if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
            std::remove(file.c_str());
        }

        DrumGeometry       geometry;
        const double       fill_fraction, rotation_rpm;
        const std::string  flow_model;
        const double       layer_thickness;
        const std::string  wall_condition;
        const double       wall_friction, slip_regularisation;
        const unsigned int cells_along_radius;
        const std::string  mesh_file;
        const double       gravity_magnitude, bulk_density;
        double             froude;
      };



      void
      declare_rotating_drum_parameters(dealii::ParameterHandler &prm)
      {
        using namespace dealii;
        prm.declare_entry("Radius",
                          "0.036",
                          Patterns::Double(),
                          "Drum radius R in m (seed 003: 36 mm).");
        prm.declare_entry("Fill fraction",
                          "0.5",
                          Patterns::Double(),
                          "Fraction of the drum cross-section filled with "
                          "grains, strictly between 0 and 1.");
        prm.declare_entry("Rotation rate",
                          "16",
                          Patterns::Double(0.),
                          "Anticlockwise rotation rate in rpm (seed 003: "
                          "16); the Froude number Omega^2 R/g must lie in "
                          "the rolling/cascading range [1e-4, 0.1].");
        prm.declare_entry("Surface angle",
                          "30",
                          Patterns::Double(0., 60.),
                          "Angle of the flat free surface to the horizontal "
                          "in degrees, rising towards +x (the side the wall "
                          "carries up); seed 003: about 30 at 16 rpm.");
        prm.declare_entry(
          "Flow model",
          "kinematic",
          Patterns::Selection("kinematic|full"),
          "kinematic: no flow solve; a prescribed flowing layer over "
          "solid-body rotation (Khakhar et al. 1997), for fast segregation "
          "pattern studies. full: the transient mu(I) flow with inertia "
          "(needs Flow solver/Inertia and a transient run), the free "
          "surface moving with the grains (ALE, FreeSurfaceMesh) from a "
          "flat surface at the surface angle in solid-body rotation; phi is "
          "carried with the moving cells. prm/drum_flow.prm has the "
          "settings it needs (direct linear solver, minimum pressure; "
          "doc/scenes/drum.md), prm/drum_*_full.prm add segregation.");
        prm.declare_entry("Flowing layer thickness",
                          "0.02",
                          Patterns::Double(0.),
                          "Kinematic model: thickness delta_0 of the flowing "
                          "layer at the middle of the surface, in m (seed "
                          "003 figure 1c: the velocity vanishes about 20 mm "
                          "below the surface); along the surface it is the "
                          "same fraction of the bed depth.");
        prm.declare_entry(
          "Wall condition",
          "no slip",
          Patterns::Selection("no slip|Coulomb"),
          "Full flow model: no slip (the grains turn with the wall) or "
          "Coulomb (no flow through the wall, the grains slide along it "
          "where the tangential stress would exceed mu_w p; PHYSICS.md R8).");
        prm.declare_entry("Wall friction",
                          "0.5",
                          Patterns::Double(0.),
                          "Coulomb wall: the wall friction coefficient mu_w "
                          "(the drum turns the bed only if mu_w exceeds "
                          "about tan of the surface angle; below, the bed "
                          "slips).");
        prm.declare_entry("Slip speed regularisation",
                          "1e-3",
                          Patterns::Double(0.),
                          "Coulomb wall: the slip speed s_0 [m/s] below "
                          "which the friction becomes a stiff viscous slip "
                          "mu_w p / s_0 (a sticking wall creeps at about s_0 "
                          "times the friction it needs over mu_w p).");
        prm.declare_entry("Cells along radius",
                          "6",
                          Patterns::Integer(2),
                          "Target number of cells along the radius of the "
                          "generated gmsh mesh at refinement level 0.");
        prm.declare_entry("Mesh file",
                          "",
                          Patterns::Anything(),
                          "A gmsh .msh of the granular region, centred on the "
                          "drum axis, with boundary physical names 'wall' "
                          "(circular, radius R) and 'surface'; empty: "
                          "generated by gmsh from meshes/rotating_drum.geo "
                          "with R, the fill fraction and the surface angle.");
      }

      const bool registered = []
      {
        SceneRegistry<2>::add(
          "rotating drum",
          "2D rotating drum, partly filled, with a flowing surface layer "
          "(D1-D3).",
          &declare_rotating_drum_parameters,
          [](dealii::ParameterHandler &prm,
             const SceneContext       &context) -> std::unique_ptr<Scene<2>>
          {
            return std::make_unique<RotatingDrum>(prm, context);
          });
        return true;
      }();
    } // namespace
  }   // namespace geometry
} // namespace grainflow
