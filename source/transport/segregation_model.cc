#include <deal.II/base/function_parser.h>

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
      checked(dealii::ParameterHandler &prm,
              const std::string        &entry,
              const std::string        &path,
              const bool                strictly_positive)
      {
        const double value = prm.get_double(entry);
        require_input(strictly_positive ? value > 0. : value >= 0.,
                      path + "/" + entry,
                      std::string(strictly_positive ? "must be positive"
                                                    : "must not be negative")
                        + ", got " + str(value));
        return value;
      }

      const std::string diffusion_path = "Segregation/Diffusion";
      const std::string kinetic_path   = "Segregation/Kinetic stress";

      /// A D that is one number: the constant and the d/c_D models differ
      /// only in how they read it.
      template <int dim>
      class UniformDiffusion : public DiffusionModel<dim>
      {
      public:
        UniformDiffusion(const double D, const std::string &formula)
            : D(D)
            , formula(formula)
        {
        }
        double
        diffusivity(const SegregationPoint<dim> &) const override
        {
          return D;
        }
        bool
        varies() const override
        {
          return false;
        }
        std::string
        summary() const override
        {
          return formula + " = " + str(D) + " m^2/s";
        }

      private:
        const double      D;
        const std::string formula;
      };

      /// D constant.
      template <int dim>
      class ConstantDiffusion : public UniformDiffusion<dim>
      {
      public:
        ConstantDiffusion(dealii::ParameterHandler &prm,
                          const SegregationContext<dim> &)
            : UniformDiffusion<dim>(
              checked(prm, "Diffusivity", diffusion_path + "/Constant", false),
              "constant D")
        {
        }
        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("Diffusivity", "0", Double(), "D, m^2/s.");
        }
      };

      /// D = d / c_D (seed 003 (2.12c)) for closures without their own.
      template <int dim>
      class RatioDiffusion : public UniformDiffusion<dim>
      {
      public:
        RatioDiffusion(dealii::ParameterHandler &prm,
                       const SegregationContext<dim> &)
            : UniformDiffusion<dim>(
              checked(prm, "d", diffusion_path + "/Ratio", false)
                / checked(prm, "c_D", diffusion_path + "/Ratio", true),
              "D = d/c_D")
        {
        }
        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("d", "1.26e-5", Double(), "d, m^2/s^2.");
          prm.declare_entry("c_D", "6.3", Double(), "c_D, 1/s.");
        }
      };

      /// D = C gdot d_mix^2 (Fan et al. 2014; C = 0.042).
      template <int dim>
      class ShearRateDiffusion : public DiffusionModel<dim>
      {
      public:
        ShearRateDiffusion(dealii::ParameterHandler &prm,
                           const SegregationContext<dim> &)
            : C(checked(prm,
                        "Coefficient",
                        diffusion_path + "/Shear rate",
                        false))
        {
        }
        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("Coefficient",
                            "0.042",
                            Double(),
                            "C of D = C gdot d_mix^2 (Fan et al. 2014).");
        }
        double
        diffusivity(const SegregationPoint<dim> &point) const override
        {
          return C * point.flow.shear_rate * point.diameter * point.diameter;
        }
        bool
        varies() const override
        {
          return true;
        }
        std::string
        summary() const override
        {
          return "D = " + str(C) + " gdot d_mix^2 (Fan et al. 2014)";
        }

      private:
        const double C;
      };



      /**
       * D = D_ref sigma_k / sigma_k,ref: seed 003's D = d/c_D (Table 4,
       * fitted in the flowing layer) carried in proportion to the local
       * kinetic stress, so that it vanishes where the grains are not
       * agitated (a bed turning as a solid body, PHYSICS.md section 2,
       * "Diffusion models"). d in seed 003 (2.11) is, like <v'v'>, a
       * squared velocity of the grains' random motion; this model takes it
       * proportional to the local sigma_k / rho_b at fixed rho_b.
       */
      template <int dim>
      class KineticStressDiffusion : public DiffusionModel<dim>
      {
      public:
        KineticStressDiffusion(dealii::ParameterHandler &prm,
                               const SegregationContext<dim> &)
            : reference_diffusivity(checked(prm,
                                            "Reference diffusivity",
                                            diffusion_path + "/Kinetic stress",
                                            false))
            , reference_kinetic_stress(
                checked(prm,
                        "Reference kinetic stress",
                        diffusion_path + "/Kinetic stress",
                        true))
        {
        }
        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("Reference diffusivity",
                            "2e-6",
                            Double(),
                            "D_ref, m^2/s: D where sigma_k = sigma_k,ref "
                            "(seed 003 Table 4: d/c_D = 1.26e-5/6.3).");
          prm.declare_entry("Reference kinetic stress",
                            "1",
                            Double(),
                            "sigma_k,ref, Pa: the kinetic stress at which D = "
                            "D_ref (where the seed's d was fitted).");
        }
        double
        diffusivity(const SegregationPoint<dim> &point) const override
        {
          return reference_diffusivity * std::max(point.kinetic_stress, 0.)
                 / reference_kinetic_stress;
        }
        bool
        varies() const override
        {
          return true;
        }
        bool
        needs_kinetic_stress() const override
        {
          return true;
        }
        std::string
        summary() const override
        {
          return "D = " + str(reference_diffusivity) + " m^2/s * sigma_k / "
                 + str(reference_kinetic_stress)
                 + " Pa (vanishes without agitation)";
        }

      private:
        const double reference_diffusivity, reference_kinetic_stress;
      };



      /// K1: <v'v'> = (p / rho_p) a_k I^n_k, I from (R2).
      template <int dim>
      class LocalKineticStress : public KineticStressModel<dim>
      {
      public:
        LocalKineticStress(dealii::ParameterHandler      &prm,
                           const SegregationContext<dim> &context)
            : a_k(checked(prm, "a_k", kinetic_path + "/Local", false))
            , n_k(checked(prm, "n_k", kinetic_path + "/Local", false))
            , regularisation(context.viscosity.regularisation)
        {
        }
        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("a_k", "1", Double(), "a_k of K1.");
          prm.declare_entry("n_k",
                            "2",
                            Double(),
                            "n_k of K1 (2: <v'v'> = (a d gdot)^2 up to a).");
        }
        typename KineticStressModel<dim>::Kind
        kind() const override
        {
          return KineticStressModel<dim>::Kind::local;
        }
        double
        fluctuation_term(const SegregationPoint<dim> &point) const override
        {
          const double p
            = regularisation.floored_pressure(point.flow.pressure).first;
          const double I = point.flow.shear_rate * point.diameter
                           * std::sqrt(point.particle_density / p);
          return p / point.particle_density * a_k * std::pow(I, n_k);
        }
        std::string
        summary() const override
        {
          return "local K1, <v'v'> = (p/rho_p) " + str(a_k) + " I^" + str(n_k);
        }

      private:
        const double a_k, n_k;
        /// p as eta and I see it (R1)-(R2)
        const rheology::Regularisation regularisation;
      };

      /// K2 (seed 004): n . grad <v'v'> = (xi_v^2 / 2) d_mix gdot^2.
      template <int dim>
      class GeometricKineticStress : public KineticStressModel<dim>
      {
      public:
        GeometricKineticStress(dealii::ParameterHandler      &prm,
                               const SegregationContext<dim> &context)
            : xi_v(checked(prm, "xi_v", kinetic_path + "/Geometric", false))
            , weight(context.mixture, context.gravity)
        {
        }
        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("xi_v",
                            "0.9",
                            Double(),
                            "xi_v of K2 (seed 004 Fig. 5: 1.0 for 2 mm, 0.8 "
                            "for 3 mm).");
        }
        typename KineticStressModel<dim>::Kind
        kind() const override
        {
          return KineticStressModel<dim>::Kind::geometric;
        }
        double
        fluctuation_term(const SegregationPoint<dim> &point) const override
        {
          return 0.5 * xi_v * xi_v * point.diameter * point.flow.shear_rate
                 * point.flow.shear_rate;
        }
        Tensor<1, dim>
        accumulation_direction(const Tensor<1, dim> &grad_p) const override
        {
          return weight.upward(grad_p);
        }
        std::string
        summary() const override
        {
          return "geometric K2 (seed 004), xi_v = " + str(xi_v);
        }

      private:
        const double               xi_v;
        const WeightDirection<dim> weight;
      };

      /// K3: sigma_k(x, y) given as a function expression.
      template <int dim>
      class PrescribedKineticStress : public KineticStressModel<dim>
      {
      public:
        PrescribedKineticStress(dealii::ParameterHandler &prm,
                                const SegregationContext<dim> &)
            : expression(prm.get("Function expression"))
            , function(1, 0., 1e-7)
        {
          try
          {
            function.initialize("x,y", expression, {});
          }
          catch (const std::exception &)
          {
            throw InputError(kinetic_path + "/Prescribed/Function expression",
                             "cannot parse '" + expression + "'");
          }
        }
        static void
        declare(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("Function expression",
                            "3.6e-2*exp(250*abs(y))",
                            dealii::Patterns::Anything(),
                            "sigma_k(x, y) in Pa (default: seed 001 Fig. 7 "
                            "fit with y from the chute centre).");
        }
        typename KineticStressModel<dim>::Kind
        kind() const override
        {
          return KineticStressModel<dim>::Kind::prescribed;
        }
        void
        prescribed_value(const dealii::Point<dim> &x,
                         double                   &value,
                         Tensor<1, dim>           &gradient) const override
        {
          value    = function.value(x);
          gradient = function.gradient(x);
        }
        std::string
        summary() const override
        {
          return "prescribed K3, sigma_k = " + expression;
        }

      private:
        const std::string           expression;
        dealii::FunctionParser<dim> function;
      };



      template <typename Registry, typename Model>
      void
      add_model(const std::string &name, const std::string &description)
      {
        Registry::add(name,
                      description,
                      &Model::declare,
                      [](dealii::ParameterHandler &prm, const auto &context)
                      {
                        return std::unique_ptr<typename Registry::BaseType>(
                          std::make_unique<Model>(prm, context));
                      });
      }
    } // namespace



    template <int dim>
    double
    SegregationModel<dim>::diffusivity(const SegregationPoint<dim> &point) const
    {
      if (diffusion)
        return diffusion->diffusivity(point);
      return closure->carries_diffusion() ? closure->diffusivity(point) : 0.;
    }



    template <int dim>
    bool
    SegregationModel<dim>::diffusivity_varies() const
    {
      if (diffusion)
        return diffusion->varies();
      return closure->carries_diffusion() && closure->diffusivity_varies();
    }



    template <int dim>
    bool
    SegregationModel<dim>::needs_kinetic_stress() const
    {
      return closure->needs_kinetic_stress()
             || (diffusion && diffusion->needs_kinetic_stress());
    }



    template <int dim>
    std::string
    SegregationModel<dim>::diffusion_summary() const
    {
      if (diffusion)
        return diffusion->summary()
               + (closure->carries_diffusion()
                    ? " (in place of the closure's own)"
                    : "");
      return closure->carries_diffusion() ? "the closure's own" : "none";
    }



    template <int dim>
    void
    SegregationModel<dim>::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Segregation");
      prm.declare_entry("Closure",
                        "none",
                        Patterns::Selection(
                          SegregationClosureRegistry<dim>::pattern()),
                        "Segregation flux of species 0 (PHYSICS.md section "
                        "2). "
                          + SegregationClosureRegistry<dim>::descriptions());
      SegregationClosureRegistry<dim>::declare_all(prm);
      prm.enter_subsection("Diffusion");
      prm.declare_entry("Model",
                        "closure",
                        Patterns::Selection(
                          "closure|" + DiffusionModelRegistry<dim>::pattern()),
                        "'closure': the closure's own D (S3-S5), none for S1 "
                        "and S2; any other model replaces the closure's own "
                        "D. "
                          + DiffusionModelRegistry<dim>::descriptions());
      DiffusionModelRegistry<dim>::declare_all(prm);
      prm.leave_subsection();
      prm.enter_subsection("Kinetic stress");
      prm.declare_entry("Model",
                        "none",
                        Patterns::Selection(
                          "none|" + KineticStressRegistry<dim>::pattern()),
                        "sigma_k = rho_b <v'v'> for S3 and S4 (PHYSICS.md "
                        "section 3). "
                          + KineticStressRegistry<dim>::descriptions());
      KineticStressRegistry<dim>::declare_all(prm);
      prm.leave_subsection();
      prm.leave_subsection();
    }



    template <int dim>
    SegregationModel<dim>
    SegregationModel<dim>::parse_parameters(
      dealii::ParameterHandler      &prm,
      const SegregationContext<dim> &context)
    {
      SegregationModel<dim> model;
      prm.enter_subsection("Segregation");
      const std::string closure = prm.get("Closure");
      model.closure
        = SegregationClosureRegistry<dim>::create(closure,
                                                  "Segregation/Closure",
                                                  prm,
                                                  context);

      prm.enter_subsection("Diffusion");
      const std::string diffusion = prm.get("Model");
      if (diffusion != "closure")
        model.diffusion
          = DiffusionModelRegistry<dim>::create(diffusion,
                                                diffusion_path + "/Model",
                                                prm,
                                                context);
      prm.leave_subsection();

      // sigma_k is built only if something active reads it
      prm.enter_subsection("Kinetic stress");
      const std::string kinetic = prm.get("Model");
      if (kinetic != "none" && model.needs_kinetic_stress())
        model.kinetic_stress
          = KineticStressRegistry<dim>::create(kinetic,
                                               kinetic_path + "/Model",
                                               prm,
                                               context);
      else if (kinetic != "none")
        model.unread_kinetic_stress = kinetic;
      prm.leave_subsection();
      require_input(!(model.needs_kinetic_stress() && !model.kinetic_stress),
                    kinetic_path + "/Model",
                    (model.closure->needs_kinetic_stress()
                       ? "the closure '" + closure
                       : "the diffusion model '" + diffusion)
                      + "' reads the kinetic stress sigma_k; choose local, "
                        "geometric or prescribed");
      prm.leave_subsection();
      return model;
    }



    namespace
    {
      const bool registered = []
      {
        using Diffusion = DiffusionModelRegistry<2>;
        add_model<Diffusion, ConstantDiffusion<2>>("constant", "D constant.");
        add_model<Diffusion, RatioDiffusion<2>>(
          "ratio",
          "D = d/c_D (seed 003 (2.12c)).");
        add_model<Diffusion, ShearRateDiffusion<2>>(
          "shear rate",
          "D = C gdot d_mix^2 (Fan et al. 2014).");
        add_model<Diffusion, KineticStressDiffusion<2>>(
          "kinetic stress",
          "D = D_ref sigma_k / sigma_k,ref (seed 003's d/c_D scaled by the "
          "local kinetic stress); needs a kinetic stress model.");
        using Kinetic = KineticStressRegistry<2>;
        add_model<Kinetic, LocalKineticStress<2>>(
          "local",
          "K1, <v'v'> = (p/rho_p) a_k I^n_k.");
        add_model<Kinetic, GeometricKineticStress<2>>(
          "geometric",
          "K2 (seed 004), n.grad <v'v'> = (xi_v^2/2) d gdot^2 along -grad p.");
        add_model<Kinetic, PrescribedKineticStress<2>>(
          "prescribed",
          "K3, sigma_k(x, y) given.");
        return true;
      }();
    } // namespace

    template struct SegregationModel<2>;
  } // namespace transport
} // namespace grainflow
