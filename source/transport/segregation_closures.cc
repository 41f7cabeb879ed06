#include <deal.II/base/numbers.h>

#include <grainflow/core/input_error.h>
#include <grainflow/transport/segregation_closure.h>
#include <grainflow/transport/weight_direction.h>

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
            , weight(context.mixture, context.gravity)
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
          return rate * weight.upward(point.flow.pressure_gradient);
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
        const double               q;
        const double               shear_rate_scaling;
        const WeightDirection<dim> weight;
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
            , weight(context.mixture, context.gravity)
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
            = weight.gravity_vector().norm() * (rho_p - fluid_density) / rho_p;
          return A * I * std::sqrt(reduced_gravity * point.diameter)
                 * weight.upward(point.flow.pressure_gradient);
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
        const WeightDirection<dim>     weight;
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
       * The species momentum balance of seed 003 (2.8)-(2.10) with the
       * species' own densities (PHYSICS.md S3, "Unequal densities"): for
       * species 0 (phi = phi_0, phi_1 = 1 - phi, rho_i = rho_p,i,
       * rho_mix = phi rho_0 + phi_1 rho_1, f the solids fraction),
       *
       *   f rho_0 phi (v_0 - v) = (psi_c - psi_k) dsigma_k/dn / c_D
       *                          + (f rho_0 phi - psi_c f rho_mix) g_n / c_D
       *                          - f rho_mix d dphi/dn / c_D,
       *
       * psi_{c,k} = phi + b_{c,k} phi phi_1 (seed 003 (5.2)-(5.3)). The
       * gravity term splits into the contact-partition part
       * -b_c f rho_mix phi phi_1 g_n (seed 003's, over its c_D) and the
       * buoyancy part f (rho_0 - rho_1) phi phi_1 g_n, over a drag c_B of
       * its own (a modelling choice; c_B = c_D is the single-drag result):
       * seed 003's c_D was fitted to kinetic-stress fluxes of
       * equal-density grains and moves 3.1x denser grains some 100 times
       * faster than the DEM does (PHYSICS.md S3, "Drag").
       *
       * v is the mass-averaged velocity (the balance sums to
       * sum_i rho^i (v^i - v) = 0); grainflow transports phi with the
       * divergence-free, volume-averaged u, relative to which the flux is
       * F = phi phi_1 (v_0 - v_1) = (rho_mix / rho_1) phi (v_0 - v). So
       *
       *   F = phi phi_1 V - D grad phi,
       *   V = rho_mix/(rho_0 rho_1) [ (b_c - b_k) grad sigma_k / (f c_D)
       *        + ((rho_0 - rho_1)/c_B - b_c rho_mix / c_D) g_n ],
       *   D = rho_mix^2/(rho_0 rho_1) d / c_D.
       *
       * The diffusion is seed 003's -rho d dphi/dn, which keeps the two
       * species' fluxes opposite; seed 001's -d d(rho_i)/dn differs from it
       * by rho_mix/rho_p,i and does not. Limits: equal densities give seed
       * 003 (2.11)-(2.12) exactly; equal sizes with g_n = 0 give seed 001
       * (12) with (R_c - R_k) phi = psi_c - psi_k, times the frame factor
       * rho_mix/rho_1 (and its diffusion times rho_mix/rho_0).
       */
      template <int dim>
      class SpeciesMomentumBalance : public SegregationClosure<dim>
      {
      public:
        struct Coefficients
        {
          double b_c, b_k, c_D, d;
          /// 1/c_B; 0: no buoyancy term (S4, seed 001's balance)
          double buoyancy_mobility;
        };

        SpeciesMomentumBalance(const Coefficients            &coefficients,
                               const SegregationContext<dim> &context,
                               const std::string             &name)
            : k(coefficients)
            , rho_0(context.mixture.species[0].density)
            , rho_1(context.mixture.species[1].density)
            , weight(context.mixture, context.gravity)
            , name(name)
        {
        }

        Tensor<1, dim>
        velocity_scale(const SegregationPoint<dim> &point) const override
        {
          const double rho_mix = point.particle_density;
          const double f       = point.bulk_density / rho_mix;
          return rho_mix / (rho_0 * rho_1)
                 * ((k.b_c - k.b_k) / (f * k.c_D)
                      * point.kinetic_stress_gradient
                    + ((rho_0 - rho_1) * k.buoyancy_mobility
                       - k.b_c * rho_mix / k.c_D)
                        * weight.normal_gravity(point.flow.pressure_gradient));
        }
        bool
        carries_diffusion() const override
        {
          return true;
        }
        double
        diffusivity(const SegregationPoint<dim> &point) const override
        {
          const double rho_mix = point.particle_density;
          return rho_mix * rho_mix / (rho_0 * rho_1) * k.d / k.c_D;
        }
        bool
        diffusivity_varies() const override
        {
          return rho_0 != rho_1;
        }
        bool
        needs_kinetic_stress() const override
        {
          return true;
        }
        std::string
        summary() const override
        {
          std::string s = name + ", b_c = " + str(k.b_c)
                          + ", b_k = " + str(k.b_k) + ", c_D = " + str(k.c_D)
                          + " 1/s, d = " + str(k.d) + " m^2/s^2";
          if (rho_0 == rho_1)
            return s + ", equal densities: D = d/c_D = " + str(k.d / k.c_D)
                   + " m^2/s";
          s += "; densities " + str(rho_0) + ", " + str(rho_1) + " kg/m^3: ";
          s += k.buoyancy_mobility > 0.
                 ? "buoyancy over c_B = " + str(1. / k.buoyancy_mobility)
                     + " 1/s"
                 : std::string("no buoyancy term");
          return s
                 + ", flux in the volume-averaged frame (factor "
                   "rho_mix/rho_1), "
                   "D = rho_mix^2/(rho_0 rho_1) d/c_D";
        }

      private:
        const Coefficients         k;
        const double               rho_0, rho_1;
        const WeightDirection<dim> weight;
        const std::string          name;
      };



      /**
       * S3 (seed 003 (2.11)-(2.12), (5.2)-(5.3)) for species of any sizes
       * and densities: the species momentum balance with its parameters as
       * seed 003 gives them, and the density drag c_B of the buoyancy term
       * (needed when the densities differ).
       */
      template <int dim>
      class KineticStressPartition : public SpeciesMomentumBalance<dim>
      {
      public:
        KineticStressPartition(dealii::ParameterHandler      &prm,
                               const SegregationContext<dim> &context)
            : SpeciesMomentumBalance<dim>(read(prm, context),
                                          context,
                                          "kinetic-stress partition S3 "
                                          "(seed 003)")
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
          prm.declare_entry("Density drag",
                            "0",
                            Double(),
                            "c_B, 1/s: the drag of the buoyancy term (rho_0 - "
                            "rho_1) phi phi_1 g_n / c_B (PHYSICS.md S3, "
                            "\"Unequal densities\"); needed, and positive, "
                            "when the densities differ; 0 otherwise.");
        }

      private:
        static typename SpeciesMomentumBalance<dim>::Coefficients
        read(dealii::ParameterHandler &prm, const SegregationContext<dim> &c)
        {
          const std::string section = "Kinetic stress partition";
          typename SpeciesMomentumBalance<dim>::Coefficients k;
          k.b_c = partition_coefficient(prm, "b_c");
          k.b_k = partition_coefficient(prm, "b_k");
          k.c_D = positive(prm, "c_D", section);
          k.d   = non_negative(prm, "d", section);
          const double density_drag
            = non_negative(prm, "Density drag", section);
          const auto &species = c.mixture.species;
          if (species[0].density != species[1].density)
            require_input(density_drag > 0.,
                          "Segregation/" + section + "/Density drag",
                          "the particle densities differ ("
                            + str(species[0].density) + ", "
                            + str(species[1].density)
                            + " kg/m^3): the buoyancy term needs its drag c_B "
                              "> 0 (measured in the DEM, doc/transport.md)");
          k.buoyancy_mobility = density_drag > 0. ? 1. / density_drag : 0.;
          return k;
        }
      };



      /**
       * S4 (seed 001 (12), (16)): the species momentum balance for a density
       * difference along the kinetic stress gradient, R_c,l - R_k,l = B
       * phi_d for the light species (b_c - b_k = B when species 0 is the
       * light one, -B when it is the heavy one) and no buoyancy term, as in
       * seed 001's vertical chute where gravity has no component across the
       * flow. Against seed 001 (16), the flux carries the frame factor and
       * seed 003's diffusion form (SpeciesMomentumBalance).
       */
      template <int dim>
      class KineticStressDensity : public SpeciesMomentumBalance<dim>
      {
      public:
        KineticStressDensity(dealii::ParameterHandler      &prm,
                             const SegregationContext<dim> &context)
            : SpeciesMomentumBalance<dim>(read(prm, context),
                                          context,
                                          "kinetic-stress density S4 (seed "
                                          "001 (12))")
        {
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

      private:
        static typename SpeciesMomentumBalance<dim>::Coefficients
        read(dealii::ParameterHandler &prm, const SegregationContext<dim> &c)
        {
          const std::string section = "Kinetic stress density";
          const auto       &species = c.mixture.species;
          require_input(species[0].density != species[1].density,
                        "Mixture/Particle densities",
                        "the density closure S4 needs two different particle "
                        "densities");
          const double B = positive(prm, "B", section);
          require_input(B <= 1.,
                        "Segregation/" + section + "/B",
                        "psi = phi + B phi (1 - phi) leaves [0, 1] for B > 1; "
                        "got B = "
                          + str(B));
          const bool tracked_is_light = species[0].density < species[1].density;
          typename SpeciesMomentumBalance<dim>::Coefficients k;
          k.b_c               = 0.;
          k.b_k               = tracked_is_light ? -B : B;
          k.c_D               = positive(prm, "c_D", section);
          k.d                 = non_negative(prm, "d", section);
          k.buoyancy_mobility = 0.;
          return k;
        }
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
            , weight(context.mixture, context.gravity)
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
          return mass_difference
                 * weight.normal_gravity(point.flow.pressure_gradient)
                 / drag(point);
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
        const WeightDirection<dim>        weight;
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
