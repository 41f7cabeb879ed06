#include <deal.II/base/numbers.h>

#include <grainflow/core/input_error.h>
#include <grainflow/transport/segregation_closure.h>

#include <cmath>
#include <sstream>

namespace grainflow
{
  namespace transport
  {
    namespace
    {
      using dealii::Tensor;
      using dealii::Patterns::Double;

      /// e: the unit vector along -grad p ("up" through the flowing layer),
      /// opposite to gravity where the pressure is flat.
      template <int dim>
      Tensor<1, dim>
      upward(const SegregationPoint<dim> &point, const Tensor<1, dim> &gravity)
      {
        const double norm = point.flow.pressure_gradient.norm();
        if (norm > 0.)
          return -point.flow.pressure_gradient / norm;
        return -gravity / gravity.norm();
      }

      /// The part of g along grad p, the direction in which the contact
      /// network carries the weight: g cos(theta) into a chute (seed 003
      /// (2.12b), seed 000 g_y); all of g where the pressure is flat.
      template <int dim>
      Tensor<1, dim>
      normal_gravity(const SegregationPoint<dim> &point,
                     const Tensor<1, dim>        &gravity)
      {
        const double norm = point.flow.pressure_gradient.norm();
        if (norm == 0.)
          return gravity;
        const Tensor<1, dim> n = point.flow.pressure_gradient / norm;
        return (gravity * n) * n;
      }

      template <typename T>
      std::string
      str(const T &value)
      {
        std::ostringstream s;
        s << value;
        return s.str();
      }

      double
      positive(dealii::ParameterHandler &prm,
               const std::string        &entry,
               const std::string        &closure)
      {
        const double value = prm.get_double(entry);
        require_input(value > 0.,
                      "Segregation/" + closure + "/" + entry,
                      "must be positive, got " + str(value));
        return value;
      }

      double
      non_negative(dealii::ParameterHandler &prm,
                   const std::string        &entry,
                   const std::string        &closure)
      {
        const double value = prm.get_double(entry);
        require_input(value >= 0.,
                      "Segregation/" + closure + "/" + entry,
                      "must not be negative, got " + str(value));
        return value;
      }



      /// No segregation: phi is a passive tracer of the flow.
      template <int dim>
      class NoSegregation : public SegregationClosure<dim>
      {
      public:
        Tensor<1, dim>
        velocity_scale(const SegregationPoint<dim> &) const override
        {
          return {};
        }
        std::string
        summary() const override
        {
          return "none (phi is advected only)";
        }
      };



      /**
       * S1 (Gray & Thornton 2005; Gray & Chugunov 2006; seed 003 (1.1)):
       * F = q phi (1 - phi) e with a constant q, or q = S_r gdot d_mix
       * (May et al. 2010; Marks et al. 2012).
       */
      template <int dim>
      class GravityPartition : public SegregationClosure<dim>
      {
      public:
        GravityPartition(dealii::ParameterHandler      &prm,
                         const SegregationContext<dim> &context)
            : q(non_negative(prm, "Segregation velocity", "Gravity partition"))
            , shear_rate_scaling(
                non_negative(prm, "Shear-rate scaling", "Gravity partition"))
            , gravity(context.gravity)
        {
        }

        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("Segregation velocity",
                            "0",
                            Double(),
                            "Constant q of S1, m/s (Gray & Thornton 2005); "
                            "used when the shear-rate scaling is 0.");
          prm.declare_entry("Shear-rate scaling",
                            "0",
                            Double(),
                            "S_r in q = S_r gdot d_mix (May et al. 2010, "
                            "Marks et al. 2012); 0 keeps q constant.");
        }

        Tensor<1, dim>
        velocity_scale(const SegregationPoint<dim> &point) const override
        {
          const double rate
            = shear_rate_scaling > 0.
                ? shear_rate_scaling * point.flow.shear_rate * point.diameter
                : q;
          return rate * upward(point, gravity);
        }

        std::string
        summary() const override
        {
          return "gravity partition S1 (Gray & Thornton 2005), "
                 + (shear_rate_scaling > 0.
                      ? "q = " + str(shear_rate_scaling) + " gdot d_mix"
                      : "q = " + str(q) + " m/s");
        }

      private:
        const double         q;
        const double         shear_rate_scaling;
        const Tensor<1, dim> gravity;
      };



      /**
       * S2 (Fry et al. 2018; seed 002 (10), (13)): w_p = A I' sqrt(g' d_mix)
       * (1 - phi), with I' = gdot d sqrt(rho_p / p) and g' = g (rho_p -
       * rho_f) / rho_p in an ambient fluid of density rho_f (dry: rho_f = 0).
       */
      template <int dim>
      class InertialNumberScaling : public SegregationClosure<dim>
      {
      public:
        InertialNumberScaling(dealii::ParameterHandler      &prm,
                              const SegregationContext<dim> &context)
            : A(non_negative(prm, "A", "Inertial number"))
            , fluid_density(
                non_negative(prm, "Fluid density", "Inertial number"))
            , regularisation(context.viscosity.regularisation)
            , gravity(context.gravity)
        {
          for (const auto &species : context.mixture.species)
            require_input(species.density > fluid_density,
                          "Segregation/Inertial number/Fluid density",
                          "the grains (" + str(species.density)
                            + " kg/m^3) must be denser than the fluid");
        }

        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("A",
                            "0.1",
                            Double(),
                            "Dimensionless constant of seed 002 (10).");
          prm.declare_entry("Fluid density",
                            "0",
                            Double(),
                            "rho_f of the ambient fluid, kg/m^3 (0: dry).");
        }

        Tensor<1, dim>
        velocity_scale(const SegregationPoint<dim> &point) const override
        {
          const double rho_p = point.particle_density;
          const double p
            = regularisation.floored_pressure(point.flow.pressure).first;
          const double I
            = point.flow.shear_rate * point.diameter * std::sqrt(rho_p / p);
          const double reduced_gravity
            = gravity.norm() * (rho_p - fluid_density) / rho_p;
          return A * I * std::sqrt(reduced_gravity * point.diameter)
                 * upward(point, gravity);
        }

        std::string
        summary() const override
        {
          return "inertial-number scaling S2 (Fry et al. 2018, seed 002), A = "
                 + str(A) + ", rho_f = " + str(fluid_density);
        }

      private:
        const double A;
        const double fluid_density;
        /// p as eta and I see it (R1)-(R2)
        const rheology::Regularisation regularisation;
        const Tensor<1, dim>           gravity;
      };



      /// Partition coefficient b of psi = phi + b phi (1 - phi) (seed 003
      /// (5.2)-(5.3)); |b| <= 1 keeps psi in [0, 1] for every phi.
      double
      partition_coefficient(dealii::ParameterHandler &prm,
                            const std::string        &entry)
      {
        const double b = prm.get_double(entry);
        require_input(std::abs(b) <= 1.,
                      "Segregation/Kinetic stress partition/" + entry,
                      "psi = phi + b phi (1 - phi) leaves [0, 1] for |b| > 1; "
                      "got b = "
                        + str(b));
        return b;
      }



      /**
       * S3 (seed 003 (2.11)-(2.12), (5.2)-(5.3)): for the large species
       *   F = (psi_c - psi_k)/(rho c_D) grad sigma_k + (phi - psi_c)/c_D g
       *       - (d/c_D) grad phi,
       * psi_c - psi_k = (b_c - b_k) phi phi_S, phi - psi_c = -b_c phi phi_S.
       */
      template <int dim>
      class KineticStressPartition : public SegregationClosure<dim>
      {
      public:
        KineticStressPartition(dealii::ParameterHandler      &prm,
                               const SegregationContext<dim> &context)
            : b_c(partition_coefficient(prm, "b_c"))
            , b_k(partition_coefficient(prm, "b_k"))
            , c_D(positive(prm, "c_D", "Kinetic stress partition"))
            , d(non_negative(prm, "d", "Kinetic stress partition"))
            , gravity(context.gravity)
        {
        }

        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("b_c",
                            "0",
                            Double(),
                            "Contact-stress partition, psi_c = phi + b_c phi "
                            "phi_S (seed 003 (5.3); 0 for 2/3 mm glass).");
          prm.declare_entry("b_k",
                            "-0.39",
                            Double(),
                            "Kinetic-stress partition, psi_k = phi + b_k phi "
                            "phi_S (seed 003 (5.2); -0.39 for 2/3 mm glass; "
                            "> 0 when the large grains are much denser).");
          prm.declare_entry("c_D",
                            "6.3",
                            Double(),
                            "Drag coefficient c_D, 1/s (seed 003 Table 4).");
          prm.declare_entry("d",
                            "1.26e-5",
                            Double(),
                            "Diffusion coefficient d, m^2/s^2; D = d/c_D "
                            "(seed 003 Table 4).");
        }

        Tensor<1, dim>
        velocity_scale(const SegregationPoint<dim> &point) const override
        {
          return (b_c - b_k) / (point.bulk_density * c_D)
                   * point.kinetic_stress_gradient
                 - b_c / c_D * normal_gravity(point, gravity);
        }
        bool
        carries_diffusion() const override
        {
          return true;
        }
        double
        diffusivity(const SegregationPoint<dim> &) const override
        {
          return d / c_D;
        }
        bool
        needs_kinetic_stress() const override
        {
          return true;
        }
        std::string
        summary() const override
        {
          return "kinetic-stress partition S3 (seed 003), b_c = " + str(b_c)
                 + ", b_k = " + str(b_k) + ", c_D = " + str(c_D)
                 + " 1/s, D = d/c_D = " + str(d / c_D) + " m^2/s";
        }

      private:
        const double         b_c, b_k, c_D, d;
        const Tensor<1, dim> gravity;
      };



      /**
       * S4 (seed 001 (12), (16)): the light species moves up the kinetic
       * stress gradient, F_l = B/(c_D rho_p,l f) phi_l (1 - phi_l) grad
       * sigma_k - (d/c_D) grad phi_l. The tracked species 0 is either.
       */
      template <int dim>
      class KineticStressDensity : public SegregationClosure<dim>
      {
      public:
        KineticStressDensity(dealii::ParameterHandler      &prm,
                             const SegregationContext<dim> &context)
            : B(positive(prm, "B", "Kinetic stress density"))
            , c_D(positive(prm, "c_D", "Kinetic stress density"))
            , d(non_negative(prm, "d", "Kinetic stress density"))
        {
          const auto &species = context.mixture.species;
          require_input(species[0].density != species[1].density,
                        "Mixture/Particle densities",
                        "the density closure S4 needs two different particle "
                        "densities");
          const bool tracked_is_light = species[0].density < species[1].density;
          const double light_density
            = std::min(species[0].density, species[1].density);
          coefficient
            = (tracked_is_light ? 1. : -1.) * B
              / (c_D * light_density * context.mixture.solids_fraction);
        }

        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("B",
                            "0.8",
                            Double(),
                            "R_c,l - R_k,l = B phi_d (seed 001 Fig. 8d).");
          prm.declare_entry("c_D",
                            "800",
                            Double(),
                            "Drag coefficient, 1/s; q = B/c_D (seed 001: "
                            "1e-3 s).");
          prm.declare_entry("d",
                            "1.6e-4",
                            Double(),
                            "Diffusion coefficient, m^2/s^2; D = d/c_D (seed "
                            "001: 0.2 mm^2/s).");
        }

        Tensor<1, dim>
        velocity_scale(const SegregationPoint<dim> &point) const override
        {
          return coefficient * point.kinetic_stress_gradient;
        }
        bool
        carries_diffusion() const override
        {
          return true;
        }
        double
        diffusivity(const SegregationPoint<dim> &) const override
        {
          return d / c_D;
        }
        bool
        needs_kinetic_stress() const override
        {
          return true;
        }
        std::string
        summary() const override
        {
          return "kinetic-stress density S4 (seed 001 (16)), q = B/c_D = "
                 + str(B / c_D) + " s, D = d/c_D = " + str(d / c_D) + " m^2/s";
        }

      private:
        const double B, c_D, d;
        double       coefficient;
      };



      /**
       * S5 (Tripathi & Khakhar 2011; seed 000): buoyancy against drag,
       *   v_H - v = (1 - phi_H)(m_H - m_L) g / (c pi eta d),
       *   D = T_E / (c pi eta d),
       * with eta = mu(I) p / gdot the local viscosity (R1) and T_E the
       * effective temperature. The zero-flux profile is logistic (T4).
       */
      template <int dim>
      class BuoyancyDrag : public SegregationClosure<dim>
      {
      public:
        BuoyancyDrag(dealii::ParameterHandler      &prm,
                     const SegregationContext<dim> &context)
            : c(positive(prm, "Drag coefficient", "Buoyancy drag"))
            , effective_temperature(
                positive(prm, "Effective temperature", "Buoyancy drag"))
            , viscosity(context.viscosity)
            , gravity(context.gravity)
            , mass_difference(
                dealii::numbers::PI / 6.
                * (context.mixture.species[0].density
                     * std::pow(context.mixture.species[0].diameter, 3)
                   - context.mixture.species[1].density
                       * std::pow(context.mixture.species[1].diameter, 3)))
        {
        }

        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("Drag coefficient",
                            "3",
                            Double(),
                            "c in the drag c pi eta v d (3: Stokes).");
          prm.declare_entry("Effective temperature",
                            "1e-9",
                            Double(),
                            "T_E of D = T_E / (c pi eta d), J (seed 000).");
        }

        Tensor<1, dim>
        velocity_scale(const SegregationPoint<dim> &point) const override
        {
          return mass_difference * normal_gravity(point, gravity) / drag(point);
        }
        bool
        carries_diffusion() const override
        {
          return true;
        }
        double
        diffusivity(const SegregationPoint<dim> &point) const override
        {
          return effective_temperature / drag(point);
        }
        bool
        diffusivity_varies() const override
        {
          return true;
        }
        std::string
        summary() const override
        {
          return "buoyancy-drag S5 (Tripathi & Khakhar 2011), m_0 - m_1 = "
                 + str(mass_difference)
                 + " kg, T_E = " + str(effective_temperature) + " J";
        }

      private:
        /// c pi eta d_mix, the drag per unit velocity
        double
        drag(const SegregationPoint<dim> &point) const
        {
          const double eta = viscosity
                               .evaluate(point.flow.shear_rate,
                                         point.flow.pressure,
                                         point.diameter,
                                         point.particle_density)
                               .viscosity;
          return c * dealii::numbers::PI * eta * point.diameter;
        }

        const double                      c;
        const double                      effective_temperature;
        const rheology::MixtureViscosity &viscosity;
        const Tensor<1, dim>              gravity;
        const double                      mass_difference;
      };



      template <int dim, typename Closure>
      void
      add_closure(const std::string &name, const std::string &description)
      {
        SegregationClosureRegistry<dim>::add(
          name,
          description,
          &Closure::declare,
          [](dealii::ParameterHandler &prm, const SegregationContext<dim> &c)
            -> std::unique_ptr<SegregationClosure<dim>>
          {
            return std::make_unique<Closure>(prm, c);
          });
      }

      const bool registered = []
      {
        SegregationClosureRegistry<2>::add(
          "none",
          "no segregation flux; phi is advected only.",
          [](dealii::ParameterHandler &)
          {
          },
          [](dealii::ParameterHandler &, const SegregationContext<2> &)
            -> std::unique_ptr<SegregationClosure<2>>
          {
            return std::make_unique<NoSegregation<2>>();
          });
        add_closure<2, GravityPartition<2>>(
          "gravity partition",
          "S1, F = q phi(1-phi) e, q constant or S_r gdot d_mix (Gray & "
          "Thornton 2005; May et al. 2010).");
        add_closure<2, InertialNumberScaling<2>>(
          "inertial number",
          "S2, F = A I' sqrt(g' d) phi(1-phi) e (Fry et al. 2018; seed 002 "
          "(10), (13)).");
        add_closure<2, KineticStressPartition<2>>(
          "kinetic stress partition",
          "S3, kinetic stress and gravity with partitions psi_c, psi_k (seed "
          "003 (2.11), (5.2)-(5.3)); needs a kinetic stress model.");
        add_closure<2, KineticStressDensity<2>>(
          "kinetic stress density",
          "S4, density segregation along grad sigma_k (seed 001 (16)); needs "
          "a kinetic stress model.");
        add_closure<2, BuoyancyDrag<2>>(
          "buoyancy drag",
          "S5, buoyancy against drag, density segregation (Tripathi & "
          "Khakhar 2011; seed 000).");
        return true;
      }();
    } // namespace
  }   // namespace transport
} // namespace grainflow
