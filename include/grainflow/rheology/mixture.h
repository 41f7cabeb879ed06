#ifndef grainflow_rheology_mixture_h
#define grainflow_rheology_mixture_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/grid/tria.h>

#include <string>
#include <vector>

namespace grainflow
{
  namespace rheology
  {
    /// One grain species: diameter d_i and material density rho_p,i.
    struct Species
    {
      double diameter;
      double density;
    };

    /**
     * The species of the mixture, its solids fraction f and the initial
     * concentrations phi_i (kept a vector so that more than two species fit,
     * DESIGN.md "What comes later").
     */
    struct Mixture
    {
      std::vector<Species> species;
      std::vector<double>  initial_concentrations;
      /// f of the incompressible momentum equations (R8), constant
      double solids_fraction;
      /// dilatancy (R6): the closures and the conserved quantity f phi see
      /// f(I) = f_max - (f_max - f_min) I, clipped to [f_min, f_max]
      bool   dilatancy               = false;
      double maximum_solids_fraction = 0.;
      double minimum_solids_fraction = 0.;

      /// the local f at inertial number I: solids_fraction, or R6 with
      /// dilatancy (f_min where I is not finite, p <= 0)
      double
      local_solids_fraction(const double inertial_number) const;

      /// d_mix = sum_i phi_i d_i (R3).
      double
      diameter(const std::vector<double> &concentrations) const;
      /// rho_mix = sum_i phi_i rho_p,i (R4).
      double
      density(const std::vector<double> &concentrations) const;
      /// d_mix and rho_mix of the initial composition (the uniform mixture)
      double
      initial_diameter() const;
      double
      initial_density() const;

      /// rho_b = f rho_mix.
      double
      bulk_density(const std::vector<double> &concentrations) const;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      static Mixture
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * The mixture diameter and density (R3)-(R4) at the quadrature points of
     * a cell: what the flow solver asks of the concentration field. The
     * uniform field below serves while phi is not transported; the transport
     * solver provides the field that follows phi.
     */
    template <int dim>
    class CompositionField
    {
    public:
      virtual ~CompositionField() = default;

      virtual void
      mixture_properties(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim> &quadrature,
        std::vector<double>           &diameter,
        std::vector<double>           &density) const = 0;
      /// whether d_mix or rho_mix follow the concentration (the model's
      /// dependence, which decides whether the flow is re-solved as phi
      /// moves)
      virtual bool
      depends_on_concentration() const = 0;
    };

    template <int dim>
    class UniformComposition : public CompositionField<dim>
    {
    public:
      UniformComposition(const Mixture &mixture);

      void
      mixture_properties(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const dealii::Quadrature<dim> &quadrature,
        std::vector<double>           &diameter,
        std::vector<double>           &density) const override;
      /// false
      bool
      depends_on_concentration() const override;

    private:
      const double uniform_diameter;
      const double uniform_density;
    };
  } // namespace rheology
} // namespace grainflow

#endif
