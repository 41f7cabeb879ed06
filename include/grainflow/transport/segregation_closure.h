#ifndef grainflow_transport_segregation_closure_h
#define grainflow_transport_segregation_closure_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <grainflow/core/registry.h>
#include <grainflow/rheology/mixture.h>
#include <grainflow/rheology/viscosity.h>
#include <grainflow/transport/flow_field.h>

#include <memory>
#include <string>

namespace grainflow
{
  namespace transport
  {
    /**
     * Everything a closure may read at one point. `concentration` is phi of
     * the tracked species (species 0 of the Mixture: the large, or the heavy,
     * grains); diameter and density are the mixture values (R3)-(R4) there.
     */
    template <int dim>
    struct SegregationPoint
    {
      double                 concentration = 0.;
      FlowPointState<dim>    flow;
      double                 diameter         = 0.;
      double                 particle_density = 0.;
      double                 bulk_density     = 0.;
      double                 kinetic_stress   = 0.;
      dealii::Tensor<1, dim> kinetic_stress_gradient;
    };

    /// What the closures are built with.
    template <int dim>
    struct SegregationContext
    {
      const rheology::Mixture          &mixture;
      const rheology::MixtureViscosity &viscosity;
      /// the gravity vector of the scene (points down)
      dealii::Tensor<1, dim> gravity;
    };

    /**
     * A segregation flux closure of PHYSICS.md section 2. Every closure of
     * the seeds has the form F_seg = phi (1 - phi) V: the segregation
     * velocity scale V may depend on the local flow and mixture (through
     * d_mix and rho_mix), and the phi (1 - phi) factor makes the flux vanish
     * in pure regions, which is what keeps 0 <= phi <= 1 (T1).
     */
    template <int dim>
    class SegregationClosure
    {
    public:
      virtual ~SegregationClosure() = default;

      virtual dealii::Tensor<1, dim>
      velocity_scale(const SegregationPoint<dim> &point) const = 0;

      /// S3-S5 carry their own diffusion (PHYSICS.md section 2: "do not add
      /// it twice"); the others return false and leave it to a
      /// DiffusionModel. A DiffusionModel chosen beside S3-S5 replaces
      /// theirs.
      virtual bool
      carries_diffusion() const
      {
        return false;
      }
      virtual double
      diffusivity(const SegregationPoint<dim> &) const
      {
        return 0.;
      }
      /// false if the carried D is one constant
      virtual bool
      diffusivity_varies() const
      {
        return false;
      }

      /// True if velocity_scale reads the kinetic stress (S3, S4).
      virtual bool
      needs_kinetic_stress() const
      {
        return false;
      }

      /// One line for the run log: the closure, its source, its values.
      virtual std::string
      summary() const = 0;
    };

    template <int dim>
    using SegregationClosureRegistry
      = Registry<SegregationClosure<dim>, const SegregationContext<dim> &>;

    /// Diffusivity D of (T1): for closures that do not carry their own, or
    /// in place of a closure's own.
    template <int dim>
    class DiffusionModel
    {
    public:
      virtual ~DiffusionModel() = default;
      virtual double
      diffusivity(const SegregationPoint<dim> &point) const = 0;
      /// false if D is the same everywhere and at all times
      virtual bool
      varies() const = 0;
      /// True if diffusivity reads the kinetic stress.
      virtual bool
      needs_kinetic_stress() const
      {
        return false;
      }
      virtual std::string
      summary() const = 0;
    };

    template <int dim>
    using DiffusionModelRegistry
      = Registry<DiffusionModel<dim>, const SegregationContext<dim> &>;

    /**
     * The kinetic stress sigma_k = rho_b <v'v'> (PHYSICS.md section 3), in one
     * of three forms the transport solver knows how to evaluate.
     */
    template <int dim>
    class KineticStressModel
    {
    public:
      enum class Kind
      {
        /// K1: <v'v'> a function of the local state; projected cellwise
        local,
        /// K2: n . grad <v'v'> = source along n = -grad p / |grad p|
        geometric,
        /// K3: sigma_k(x) given
        prescribed
      };

      virtual ~KineticStressModel() = default;

      virtual Kind
      kind() const = 0;

      /// K1: <v'v'> at the point; K2: the source (xi_v^2/2) d_mix gdot^2.
      virtual double
      fluctuation_term(const SegregationPoint<dim> &point) const
      {
        (void)point;
        return 0.;
      }

      /// K3: sigma_k and its gradient at x.
      virtual void
      prescribed_value(const dealii::Point<dim> &x,
                       double                   &value,
                       dealii::Tensor<1, dim>   &gradient) const
      {
        (void)x;
        value    = 0.;
        gradient = 0.;
      }

      /// K2: the unit "upward" direction n = -grad p / |grad p| along which
      /// the fluctuations accumulate (WeightDirection: opposite to gravity
      /// where the pressure is flat)
      virtual dealii::Tensor<1, dim>
      accumulation_direction(
        const dealii::Tensor<1, dim> &pressure_gradient) const
      {
        (void)pressure_gradient;
        return {};
      }

      virtual std::string
      summary() const = 0;
    };

    template <int dim>
    using KineticStressRegistry
      = Registry<KineticStressModel<dim>, const SegregationContext<dim> &>;

    /// The closure, its diffusion and its kinetic stress, as chosen in the
    /// parameter file (subsection "Segregation").
    template <int dim>
    struct SegregationModel
    {
      std::unique_ptr<SegregationClosure<dim>> closure;
      /// null: the closure's own D (or none)
      std::unique_ptr<DiffusionModel<dim>> diffusion;
      /// null when nothing active reads sigma_k
      std::unique_ptr<KineticStressModel<dim>> kinetic_stress;
      /// a kinetic stress model the file names that nothing reads (so it is
      /// not built); empty otherwise
      std::string unread_kinetic_stress;

      /// True if the closure or the diffusion model reads sigma_k.
      bool
      needs_kinetic_stress() const;
      /// One line for the run log: which D is active and why.
      std::string
      diffusion_summary() const;

      /// D at a point: the diffusion model's, else the closure's own.
      double
      diffusivity(const SegregationPoint<dim> &point) const;
      /// true if D can change in space or time
      bool
      diffusivity_varies() const;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      /// Reads "Segregation" and checks the combination: a closure that
      /// reads sigma_k needs a kinetic stress model; a diffusion model
      /// replaces the closure's own D, so diffusion is never added twice.
      static SegregationModel
      parse_parameters(dealii::ParameterHandler      &prm,
                       const SegregationContext<dim> &context);
    };
  } // namespace transport
} // namespace grainflow

#endif
