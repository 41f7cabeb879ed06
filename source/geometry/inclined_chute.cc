#include <deal.II/base/numbers.h>

#include <grainflow/geometry/chute_scenes.h>
#include <grainflow/geometry/mesh.h>

#include <cmath>
#include <sstream>

namespace grainflow
{
  namespace geometry
  {
    using dealii::numbers::PI;

    template <int dim>
    InclinedChuteSolution<dim>::InclinedChuteSolution(
      const double angle,
      const double depth,
      const double inertial_number,
      const double diameter,
      const double solids_fraction,
      const double density,
      const double gravity)
        : dealii::Function<dim>(dim + 1)
        , angle(angle)
        , depth(depth)
        , inertial_number(inertial_number)
        , diameter(diameter)
        , solids_fraction(solids_fraction)
        , density(density)
        , gravity(gravity)
    {
    }



    template <int dim>
    double
    InclinedChuteSolution<dim>::value(const dealii::Point<dim> &p,
                                      const unsigned int        component) const
    {
      const double g_n   = solids_fraction * gravity * std::cos(angle);
      const double below = std::max(depth - p[1], 0.); // h - y
      if (component == 0)                              // F1 velocity
        return 2. / 3. * inertial_number / diameter * std::sqrt(g_n)
               * (std::pow(depth, 1.5) - std::pow(below, 1.5));
      if (component == dim) // lithostatic pressure
        return density * g_n * below;
      return 0.;
    }



    template <int dim>
    dealii::Tensor<1, dim>
    InclinedChuteSolution<dim>::gradient(const dealii::Point<dim> &p,
                                         const unsigned int component) const
    {
      const double           g_n = solids_fraction * gravity * std::cos(angle);
      const double           below = std::max(depth - p[1], 0.);
      dealii::Tensor<1, dim> grad;
      if (component == 0)
        grad[1] = inertial_number / diameter * std::sqrt(g_n * below);
      else if (component == dim)
        grad[1] = -density * g_n;
      return grad;
    }



    namespace
    {
      template <int dim>
      class InclinedChute : public Scene<dim>
      {
      public:
        InclinedChute(dealii::ParameterHandler &prm,
                      const SceneContext       &context)
            : angle(prm.get_double("Inclination angle") * PI / 180.)
            , depth(prm.get_double("Depth"))
            , n_cells(prm.get_integer("Cells across depth"))
            , cell_aspect_ratio(prm.get_double("Strip cell aspect ratio"))
            , mesh_file(prm.get("Mesh file"))
            , gravity_magnitude(context.gravity)
            , solids_fraction(context.mixture.solids_fraction)
            , diameter(context.mixture.initial_diameter())
            , density(context.mixture.initial_density())
        {
          require_input(depth > 0.,
                        "Scene/Inclined chute/Depth",
                        "the depth must be positive");
          const auto  &law       = context.viscosity.friction_law();
          const double tan_angle = std::tan(angle);
          try
          {
            inertial_number
              = rheology::inertial_number_for_friction(law, tan_angle);
          }
          catch (const std::domain_error &)
          {
            inertial_number = -1.;
          }
          require_input(inertial_number > 0.,
                        "Scene/Inclined chute/Inclination angle",
                        "tan(angle) = " + std::to_string(tan_angle)
                          + " admits no steady flow: it must lie strictly "
                            "between mu(0) and the largest friction of the '"
                          + law.name()
                          + "' law (F1 needs mu_s < tan(theta) < "
                            "mu_2)");
        }

        BoundaryNames
        create_mesh(
          dealii::parallel::distributed::Triangulation<dim> &triangulation,
          const unsigned int level) const override
        {
          return create_periodic_strip_mesh<dim>(
            triangulation,
            depth,
            n_cells,
            level,
            mesh_file,
            "Scene/Inclined chute/Mesh file",
            {"left", "right", "bottom", "top"},
            [this](const BoundaryNames &names)
            {
              return flow_boundary_conditions(names);
            },
            cell_aspect_ratio);
        }

        FlowBoundaryConditions<dim>
        flow_boundary_conditions(const BoundaryNames &names) const override
        {
          // rough base: no slip; top: traction free (no entry needed)
          FlowBoundaryConditions<dim> conditions;
          conditions.velocity.push_back(no_slip<dim>(names.at("bottom")));
          conditions.periodic.push_back(
            {names.at("left"), names.at("right"), 0});
          return conditions;
        }

        std::optional<dealii::Tensor<1, dim>>
        uniform_direction() const override
        {
          // the periodic strip: the flow is fully developed along x
          dealii::Tensor<1, dim> e;
          e[0] = 1.;
          return e;
        }

        dealii::Tensor<1, dim>
        gravity() const override
        {
          dealii::Tensor<1, dim> g;
          g[0] = gravity_magnitude * std::sin(angle);
          g[1] = -gravity_magnitude * std::cos(angle);
          return g;
        }

        std::shared_ptr<const dealii::Function<dim>>
        exact_flow_solution() const override
        {
          return std::make_shared<InclinedChuteSolution<dim>>(
            angle,
            depth,
            inertial_number,
            diameter,
            solids_fraction,
            density,
            gravity_magnitude);
        }

        std::vector<LineProfile<dim>>
        profiles() const override
        {
          // along x = 0, which lies in the strip at every refinement level
          return {{"depth", {0., 0.}, {0., depth}, 101}};
        }

        std::string
        description() const override
        {
          std::ostringstream s;
          s << "inclined chute (F1): theta = " << angle * 180. / PI
            << " deg, h = " << depth << " m, I_theta = " << inertial_number
            << ", exact Bagnold profile available";
          return s.str();
        }

      private:
        const double       angle, depth;
        const unsigned int n_cells;
        const double       cell_aspect_ratio;
        const std::string  mesh_file;
        const double gravity_magnitude, solids_fraction, diameter, density;
        double       inertial_number;
      };



      void
      declare_inclined_chute_parameters(dealii::ParameterHandler &prm)
      {
        using namespace dealii;
        prm.declare_entry("Inclination angle",
                          "25",
                          Patterns::Double(0., 90.),
                          "Slope angle theta in degrees; a steady flow needs "
                          "mu_s < tan(theta) < mu_2 (VALIDATION.md F1).");
        prm.declare_entry("Depth",
                          "0.04",
                          Patterns::Double(0.),
                          "Flow depth h normal to the slope, in m.");
        prm.declare_entry("Strip cell aspect ratio",
                          "1",
                          Patterns::Double(1.),
                          "Length along the flow over height of the cells of "
                          "the built-in strip; the flow is uniform along it, "
                          "and long cells relax the explicit step of the "
                          "segregation transport, which the flow along the "
                          "strip sets.");
        prm.declare_entry("Cells across depth",
                          "8",
                          Patterns::Integer(1),
                          "Cells across the depth of the built-in strip at "
                          "refinement level 0 (doubled per level).");
        prm.declare_entry("Mesh file",
                          "",
                          Patterns::Anything(),
                          "A gmsh mesh of the strip with boundary physical "
                          "names bottom, top, left, right; empty for the "
                          "built-in strip one cell wide.");
      }

      const bool registered = []
      {
        SceneRegistry<2>::add(
          "inclined chute",
          "steady flow down a rough incline, periodic strip (F1).",
          &declare_inclined_chute_parameters,
          [](dealii::ParameterHandler &prm,
             const SceneContext       &context) -> std::unique_ptr<Scene<2>>
          {
            return std::make_unique<InclinedChute<2>>(prm, context);
          });
        return true;
      }();
    } // namespace

    template class InclinedChuteSolution<2>;
  } // namespace geometry
} // namespace grainflow
