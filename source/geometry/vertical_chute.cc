#include <deal.II/base/quadrature_lib.h>
#include <deal.II/grid/grid_tools.h>

#include <grainflow/geometry/chute_scenes.h>
#include <grainflow/geometry/mesh.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace grainflow
{
  namespace geometry
  {
    template <int dim>
    VerticalChuteSolution<dim>::VerticalChuteSolution(
      const rheology::FrictionLaw &law,
      const double                 width,
      const double                 confining_pressure,
      const double                 diameter,
      const double                 solids_fraction,
      const double                 density,
      const double                 gravity,
      const double                 wall_velocity)
        : dealii::Function<dim>(dim + 1)
        , law(law)
        , width(width)
        , confining_pressure(confining_pressure)
        , diameter(diameter)
        , density(density)
        , weight(solids_fraction * density * gravity)
        , wall_stress(0.)
    {
      if (wall_velocity == 0.)
        return; // symmetric: tau_0 = 0
      // u(W/2) grows with tau_0; |tau| must stay below the largest friction
      const double reach
        = law.friction(1e3) * confining_pressure - weight * width / 2.;
      if (!(reach > 0.))
        throw std::domain_error("no steady flow between the walls");
      double low = -reach * (1. - 1e-12), high = reach * (1. - 1e-12);
      auto   wall_speed = [&](const double tau_0)
      {
        wall_stress = tau_0;
        return integrate_shear_rate(-width / 2., width / 2.);
      };
      if (!(wall_speed(low) <= wall_velocity
            && wall_velocity <= wall_speed(high)))
        throw std::domain_error("the wall velocity admits no steady flow");
      for (unsigned int i = 0; i < 200 && high - low > 1e-15 * reach; ++i)
      {
        const double middle                               = 0.5 * (low + high);
        (wall_speed(middle) < wall_velocity ? low : high) = middle;
      }
      wall_stress = 0.5 * (low + high);
    }



    template <int dim>
    double
    VerticalChuteSolution<dim>::plug_half_width() const
    {
      return law.static_friction() * confining_pressure / weight;
    }



    template <int dim>
    double
    VerticalChuteSolution<dim>::shear_rate(const double y) const
    {
      const double tau = weight * y + wall_stress;
      const double mu  = std::abs(tau) / confining_pressure;
      if (mu <= law.static_friction())
        return 0.;
      const double I = rheology::inertial_number_for_friction(law, mu);
      // (R2) with p = p_w; the sign of du/dy is that of tau
      return (tau > 0. ? 1. : -1.) * I * std::sqrt(confining_pressure / density)
             / diameter;
    }



    template <int dim>
    double
    VerticalChuteSolution<dim>::integrate_shear_rate(const double a,
                                                     const double b) const
    {
      // break points: where tau = 0 or |tau| = mu_s p_w (kinks of du/dy)
      std::vector<double> points = {a, b};
      if (weight != 0.)
        for (const double level : {0.,
                                   law.static_friction() * confining_pressure,
                                   -law.static_friction() * confining_pressure})
        {
          const double y = (level - wall_stress) / weight;
          if (a < y && y < b)
            points.push_back(y);
        }
      std::sort(points.begin(), points.end());

      const unsigned int      n_panels = 16;
      const dealii::QGauss<1> gauss(6);
      double                  integral = 0.;
      for (unsigned int piece = 0; piece + 1 < points.size(); ++piece)
      {
        const double h = (points[piece + 1] - points[piece]) / n_panels;
        for (unsigned int k = 0; k < n_panels; ++k)
          for (unsigned int q = 0; q < gauss.size(); ++q)
            integral
              += gauss.weight(q) * h
                 * shear_rate(points[piece] + h * (k + gauss.point(q)[0]));
      }
      return integral;
    }



    template <int dim>
    double
    VerticalChuteSolution<dim>::value(const dealii::Point<dim> &p,
                                      const unsigned int        component) const
    {
      if (component == dim)
        return confining_pressure;
      if (component != 0)
        return 0.;
      return integrate_shear_rate(-width / 2., p[1]);
    }



    template <int dim>
    dealii::Tensor<1, dim>
    VerticalChuteSolution<dim>::gradient(const dealii::Point<dim> &p,
                                         const unsigned int component) const
    {
      dealii::Tensor<1, dim> grad;
      if (component == 0)
        grad[1] = shear_rate(p[1]);
      return grad;
    }



    namespace
    {
      template <int dim>
      class VerticalChute : public Scene<dim>
      {
      public:
        VerticalChute(dealii::ParameterHandler &prm,
                      const SceneContext       &context)
            : width(prm.get_double("Width"))
            , n_cells(prm.get_integer("Cells across width"))
            , cell_aspect_ratio(prm.get_double("Strip cell aspect ratio"))
            , mesh_file(prm.get("Mesh file"))
            , gravity_magnitude(context.gravity)
            , solids_fraction(context.mixture.solids_fraction)
            , diameter(context.mixture.initial_diameter())
            , density(context.mixture.initial_density())
            , wall_velocity(prm.get_double("Wall velocity"))
            , law(context.viscosity.friction_law())
        {
          require_input(width > 0.,
                        "Scene/Vertical chute/Width",
                        "the width must be positive");
          const double weight = solids_fraction * density * gravity_magnitude;
          confining_pressure  = prm.get_double("Confining pressure");
          if (confining_pressure == 0.)
          {
            require_input(law.static_friction() > 0. && weight > 0.,
                          "Scene/Vertical chute/Confining pressure",
                          "the default (plug half-width W/3) needs gravity "
                          "and a law with static friction; set the pressure");
            confining_pressure = weight * (width / 3.) / law.static_friction();
          }
          // steady flow needs the wall friction below the largest mu of the law
          const double wall_friction = weight * width / 2. / confining_pressure;
          bool         steady        = true;
          if (wall_velocity == 0.)
            try
            {
              rheology::inertial_number_for_friction(law, wall_friction);
            }
            catch (const std::domain_error &)
            {
              steady = false;
            }
          require_input(steady,
                        "Scene/Vertical chute/Confining pressure",
                        "rho_b g W/2 / p_w = " + std::to_string(wall_friction)
                          + " exceeds the friction the law can reach: no "
                            "steady flow (F2 needs rho_b g W/2 < mu_2 p_w)");
          try
          {
            solution
              = std::make_shared<VerticalChuteSolution<dim>>(law,
                                                             width,
                                                             confining_pressure,
                                                             diameter,
                                                             solids_fraction,
                                                             density,
                                                             gravity_magnitude,
                                                             wall_velocity);
          }
          catch (const std::domain_error &e)
          {
            throw InputError("Scene/Vertical chute/Wall velocity",
                             std::string(e.what()) + " for U = "
                               + std::to_string(wall_velocity) + " m/s");
          }
        }

        BoundaryNames
        create_mesh(
          dealii::parallel::distributed::Triangulation<dim> &triangulation,
          const unsigned int level) const override
        {
          auto names = create_periodic_strip_mesh<dim>(
            triangulation,
            width,
            n_cells,
            level,
            mesh_file,
            "Scene/Vertical chute/Mesh file",
            {"left", "right", "bottom", "top"},
            [this](const BoundaryNames &names)
            {
              return flow_boundary_conditions(names);
            },
            cell_aspect_ratio);
          dealii::Tensor<1, dim> shift;
          shift[1] = -width / 2.;
          dealii::GridTools::shift(shift, triangulation);
          return names;
        }

        FlowBoundaryConditions<dim>
        flow_boundary_conditions(const BoundaryNames &names) const override
        {
          // One wall fixed, the other confining: no slip along it, normal
          // stress p_w across it, which sets the pressure level and removes
          // the rigid motion across the channel.
          FlowBoundaryConditions<dim> conditions;
          conditions.velocity.push_back(no_slip<dim>(names.at("bottom")));
          // the confining wall moves along x with the wall velocity U
          conditions.velocity.push_back(
            {names.at("top"),
             std::make_shared<dealii::Functions::ConstantFunction<dim>>(
               std::vector<double>{wall_velocity, 0.}),
             {true, false}});
          const double p_w = confining_pressure;
          conditions.traction.push_back(
            {names.at("top"),
             [p_w](const dealii::Point<dim> &,
                   const dealii::Tensor<1, dim> &normal)
             {
               return -p_w * normal;
             }});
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
          g[0] = -gravity_magnitude;
          return g;
        }

        std::shared_ptr<const dealii::Function<dim>>
        exact_flow_solution() const override
        {
          return solution;
        }

        std::vector<LineProfile<dim>>
        profiles() const override
        {
          return {{"width", {0., -width / 2.}, {0., width / 2.}, 101}};
        }

        std::string
        description() const override
        {
          std::ostringstream s;
          s << "vertical chute (F2): W = " << width
            << " m, p_w = " << confining_pressure
            << " Pa, wall velocity U = " << wall_velocity << " m/s";
          if (wall_velocity == 0. && gravity_magnitude > 0.)
            s << ", plug half-width " << solution->plug_half_width() << " m";
          return s.str();
        }

      private:
        const double       width;
        const unsigned int n_cells;
        const double       cell_aspect_ratio;
        const std::string  mesh_file;
        const double gravity_magnitude, solids_fraction, diameter, density;
        const double wall_velocity;
        const rheology::FrictionLaw                      &law;
        double                                            confining_pressure;
        std::shared_ptr<const VerticalChuteSolution<dim>> solution;
      };



      void
      declare_vertical_chute_parameters(dealii::ParameterHandler &prm)
      {
        using namespace dealii;
        prm.declare_entry("Width",
                          "0.05",
                          Patterns::Double(0.),
                          "Distance W between the walls, in m (seed 001: 50 "
                          "mm).");
        prm.declare_entry("Confining pressure",
                          "0",
                          Patterns::Double(0.),
                          "Normal stress p_w the walls exert, in Pa; 0 "
                          "selects the p_w for which the plug half-width is "
                          "W/3 (VALIDATION.md F2).");
        prm.declare_entry("Wall velocity",
                          "0",
                          Patterns::Double(),
                          "Speed U along x of the confining wall at y = W/2, "
                          "in m/s (0: both walls at rest, VALIDATION F2; with "
                          "Gravity = 0: plane Couette flow).");
        prm.declare_entry("Strip cell aspect ratio",
                          "1",
                          Patterns::Double(1.),
                          "Length along the flow over height of the cells of "
                          "the built-in strip; the flow is uniform along it, "
                          "and long cells relax the explicit step of the "
                          "segregation transport, which the flow along the "
                          "strip sets.");
        prm.declare_entry("Cells across width",
                          "8",
                          Patterns::Integer(1),
                          "Cells across the width of the built-in strip at "
                          "refinement level 0 (doubled per level).");
        prm.declare_entry("Mesh file",
                          "",
                          Patterns::Anything(),
                          "A gmsh mesh of the strip [0, w] x [0, W] with "
                          "boundary physical names bottom, top, left, right; "
                          "empty for the built-in strip.");
      }

      const bool registered = []
      {
        SceneRegistry<2>::add(
          "vertical chute",
          "flow down a vertical channel under confining pressure (F2).",
          &declare_vertical_chute_parameters,
          [](dealii::ParameterHandler &prm,
             const SceneContext       &context) -> std::unique_ptr<Scene<2>>
          {
            return std::make_unique<VerticalChute<2>>(prm, context);
          });
        return true;
      }();
    } // namespace

    template class VerticalChuteSolution<2>;
  } // namespace geometry
} // namespace grainflow
