#include <deal.II/base/numbers.h>

#include <grainflow/geometry/mesh.h>
#include <grainflow/geometry/scene.h>

#include <cmath>
#include <sstream>

namespace grainflow
{
  namespace geometry
  {
    namespace
    {
      using dealii::numbers::PI;

      /**
       * F3 (VALIDATION.md): on [0, L]^2, u = U (sin X cos Y, -cos X sin Y)
       * with X = pi x/L, Y = pi y/L (divergence free) and
       * p = P0 (2 + sin X sin Y) > 0. Then D = c diag(1, -1) with
       * c = U (pi/L) cos X cos Y and gdot = 2|c|.
       */
      template <int dim>
      class ManufacturedFlowSolution : public dealii::Function<dim>
      {
      public:
        ManufacturedFlowSolution(const double L,
                                 const double U,
                                 const double P0)
            : dealii::Function<dim>(dim + 1)
            , k(PI / L)
            , U(U)
            , P0(P0)
        {
        }

        double
        value(const dealii::Point<dim> &x,
              const unsigned int        component) const override
        {
          const double X = k * x[0], Y = k * x[1];
          switch (component)
          {
            case 0:
              return U * std::sin(X) * std::cos(Y);
            case 1:
              return -U * std::cos(X) * std::sin(Y);
            default:
              return P0 * (2. + std::sin(X) * std::sin(Y));
          }
        }

        dealii::Tensor<1, dim>
        gradient(const dealii::Point<dim> &x,
                 const unsigned int        component) const override
        {
          const double X = k * x[0], Y = k * x[1];
          const double sX = std::sin(X), cX = std::cos(X), sY = std::sin(Y),
                       cY = std::cos(Y);
          dealii::Tensor<1, dim> g;
          switch (component)
          {
            case 0:
              g[0] = U * k * cX * cY;
              g[1] = -U * k * sX * sY;
              break;
            case 1:
              g[0] = U * k * sX * sY;
              g[1] = -U * k * cX * cY;
              break;
            default:
              g[0] = P0 * k * cX * sY;
              g[1] = P0 * k * sX * cY;
          }
          return g;
        }

        /// c = D_xx, and its gradient
        double
        strain(const dealii::Point<dim> &x) const
        {
          return U * k * std::cos(k * x[0]) * std::cos(k * x[1]);
        }
        dealii::Tensor<1, dim>
        strain_gradient(const dealii::Point<dim> &x) const
        {
          dealii::Tensor<1, dim> g;
          g[0] = -U * k * k * std::sin(k * x[0]) * std::cos(k * x[1]);
          g[1] = -U * k * k * std::cos(k * x[0]) * std::sin(k * x[1]);
          return g;
        }

      private:
        const double k, U, P0;
      };



      template <int dim>
      class ManufacturedFlow : public Scene<dim>
      {
      public:
        ManufacturedFlow(dealii::ParameterHandler &prm,
                         const SceneContext       &context)
            : size(prm.get_double("Size"))
            , n_cells(prm.get_integer("Cells per side"))
            , solution(std::make_shared<ManufacturedFlowSolution<dim>>(
                size,
                prm.get_double("Velocity amplitude"),
                prm.get_double("Pressure scale")))
            , viscosity(context.viscosity)
            , diameter(context.mixture.initial_diameter())
            , density(context.mixture.initial_density())
        {
          require_input(size > 0.,
                        "Scene/Manufactured flow/Size",
                        "the size must be positive");
          require_input(prm.get_double("Pressure scale")
                          > viscosity.regularisation.minimum_pressure,
                        "Scene/Manufactured flow/Pressure scale",
                        "the pressure must stay above the pressure floor");
        }

        BoundaryNames
        create_mesh(
          dealii::parallel::distributed::Triangulation<dim> &triangulation,
          const unsigned int level) const override
        {
          const unsigned int n = n_cells << level;
          return make_rectangle(size, size, n, n, triangulation);
        }

        FlowBoundaryConditions<dim>
        flow_boundary_conditions(const BoundaryNames &names) const override
        {
          // exact velocity on three sides, exact traction on the top, which
          // fixes the pressure level without a mean-value constraint
          FlowBoundaryConditions<dim> conditions;
          auto exact_velocity = std::make_shared<ExactVelocity>(solution);
          for (const std::string name : {"left", "right", "bottom"})
            conditions.velocity.push_back(
              {names.at(name), exact_velocity, std::vector<bool>(dim, true)});
          conditions.traction.push_back(
            {names.at("top"),
             [this](const dealii::Point<dim>     &x,
                    const dealii::Tensor<1, dim> &normal)
             {
               return exact_stress(x) * normal;
             }});
          return conditions;
        }

        dealii::Tensor<1, dim>
        gravity() const override
        {
          return dealii::Tensor<1, dim>();
        }

        /// f = grad p - div(2 eta D) with eta from the mixture viscosity.
        dealii::Tensor<1, dim>
        body_force(const dealii::Point<dim> &x, const double) const override
        {
          const double c      = solution->strain(x);
          const auto   grad_c = solution->strain_gradient(x);
          const double p      = solution->value(x, dim);
          const auto   grad_p = solution->gradient(x, dim);
          const auto   eval
            = viscosity.evaluate(2. * std::abs(c), p, diameter, density);
          // grad eta = (d eta/d gdot_reg / gdot_reg) grad(gdot^2)/2
          //            + d eta/dp grad p, with gdot^2 = 4 c^2
          const dealii::Tensor<1, dim> grad_eta
            = eval.viscosity_shear_rate_derivative_over_shear_rate * 4. * c
                * grad_c
              + eval.viscosity_pressure_derivative * grad_p;
          dealii::Tensor<1, dim> div_stress;
          div_stress[0]
            = 2. * eval.viscosity * grad_c[0] + 2. * c * grad_eta[0];
          div_stress[1]
            = -2. * eval.viscosity * grad_c[1] - 2. * c * grad_eta[1];
          return grad_p - div_stress;
        }

        std::shared_ptr<const dealii::Function<dim>>
        exact_flow_solution() const override
        {
          return solution;
        }

        std::string
        description() const override
        {
          std::ostringstream s;
          s << "manufactured flow (F3) on [0, " << size << "]^2";
          return s.str();
        }

      private:
        class ExactVelocity : public dealii::Function<dim>
        {
        public:
          ExactVelocity(std::shared_ptr<const ManufacturedFlowSolution<dim>> s)
              : dealii::Function<dim>(dim)
              , s(std::move(s))
          {
          }
          double
          value(const dealii::Point<dim> &x,
                const unsigned int        component) const override
          {
            return s->value(x, component);
          }

        private:
          std::shared_ptr<const ManufacturedFlowSolution<dim>> s;
        };

        dealii::Tensor<2, dim>
        exact_stress(const dealii::Point<dim> &x) const
        {
          const double c = solution->strain(x);
          const double p = solution->value(x, dim);
          const double eta
            = viscosity.evaluate(2. * std::abs(c), p, diameter, density)
                .viscosity;
          dealii::Tensor<2, dim> sigma;
          sigma[0][0] = -p + 2. * eta * c;
          sigma[1][1] = -p - 2. * eta * c;
          return sigma;
        }

        const double                                         size;
        const unsigned int                                   n_cells;
        std::shared_ptr<const ManufacturedFlowSolution<dim>> solution;
        const rheology::MixtureViscosity                    &viscosity;
        const double                                         diameter, density;
      };



      void
      declare_manufactured_flow_parameters(dealii::ParameterHandler &prm)
      {
        using namespace dealii;
        prm.declare_entry("Size",
                          "0.04",
                          Patterns::Double(0.),
                          "Side L of the square domain, in m.");
        prm.declare_entry("Cells per side",
                          "4",
                          Patterns::Integer(1),
                          "Cells per side at refinement level 0.");
        prm.declare_entry("Velocity amplitude",
                          "0.2",
                          Patterns::Double(0.),
                          "U of the manufactured velocity, in m/s.");
        prm.declare_entry("Pressure scale",
                          "200",
                          Patterns::Double(0.),
                          "P0 of the manufactured pressure P0 (2 + sin X sin "
                          "Y), in Pa.");
      }

      const bool registered = []
      {
        SceneRegistry<2>::add(
          "manufactured flow",
          "smooth manufactured mu(I) flow on a square with its body force "
          "(F3).",
          &declare_manufactured_flow_parameters,
          [](dealii::ParameterHandler &prm,
             const SceneContext       &context) -> std::unique_ptr<Scene<2>>
          {
            return std::make_unique<ManufacturedFlow<2>>(prm, context);
          });
        return true;
      }();
    } // namespace
  }   // namespace geometry
} // namespace grainflow
