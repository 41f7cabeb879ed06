#ifndef grainflow_rheology_friction_law_h
#define grainflow_rheology_friction_law_h

#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <utility>

namespace grainflow
{
  namespace rheology
  {
    /**
     * A friction law mu(I): the ratio of shear to normal stress as a function
     * of the inertial number I (PHYSICS.md R5 and the partially regularised
     * variant). Plain functions of one variable, testable without a mesh.
     */
    class FrictionLaw
    {
    public:
      virtual ~FrictionLaw() = default;

      /// mu(I) for I >= 0.
      virtual double
      friction(const double inertial_number) const = 0;

      /// d mu / d I for I >= 0.
      virtual double
      friction_derivative(const double inertial_number) const = 0;

      /// The name the law is registered under.
      virtual std::string
      name() const = 0;

      /// Static friction mu(0).
      virtual double
      static_friction() const = 0;
    };

    /**
     * Jop, Forterre & Pouliquen (2006): mu(I) = mu_s + (mu_2 - mu_s)/(1 +
     * I_0/I). PHYSICS.md (R5), seed 000.
     */
    class JopFrictionLaw : public FrictionLaw
    {
    public:
      JopFrictionLaw(const double mu_s, const double mu_2, const double I_0);

      double
      friction(const double inertial_number) const override;
      double
      friction_derivative(const double inertial_number) const override;
      std::string
      name() const override;
      double
      static_friction() const override;

      const double mu_s;
      const double mu_2;
      const double I_0;
    };

    /**
     * Barker & Gray (JFM 828, 2017) partially regularised law. For I >= I_1
     * mu = (mu_s I_0 + mu_2 I + mu_inf I^2)/(I_0 + I) (which is (R5) for
     * mu_inf = 0); below the lower well-posed bound I_1 of that law
     * (criterion R7) mu = sqrt(alpha / ln(A/I)), with alpha and A chosen so
     * that mu and dmu/dI are continuous at I_1: matching nu = I mu'/mu gives
     * ln(A/I_1) = 1/(2 nu_1) and alpha = mu_1^2 / (2 nu_1).
     */
    class PartiallyRegularisedFrictionLaw : public FrictionLaw
    {
    public:
      PartiallyRegularisedFrictionLaw(const double mu_s,
                                      const double mu_2,
                                      const double I_0,
                                      const double mu_inf);

      double
      friction(const double inertial_number) const override;
      double
      friction_derivative(const double inertial_number) const override;
      std::string
      name() const override;
      double
      static_friction() const override;

      /// The lower well-posed bound I_1 where the two branches meet.
      double
      transition_inertial_number() const;

      const double mu_s;
      const double mu_2;
      const double I_0;
      const double mu_inf;

    private:
      double
      upper_branch(const double inertial_number) const;
      double
      upper_branch_derivative(const double inertial_number) const;

      double I_1;
      double alpha;
      double A;
    };

    /**
     * Well-posedness criterion of Barker et al. (JFM 779, 2015), PHYSICS.md
     * (R7): C(I) = 4 nu^2 - 4 nu + mu^2 (1 - nu/2)^2 with nu = I mu'(I)/mu(I).
     * The incompressible law is well posed where C(I) < 0.
     */
    double
    well_posedness_criterion(const FrictionLaw &law,
                             const double       inertial_number);

    /**
     * The interval (I_low, I_high) on which C(I) < 0, found by bisection on
     * both sides of the minimum of C on [I_min, I_max]. Returns (0, 0) when C
     * is nowhere negative. An end of the search interval is returned when C is
     * still negative there.
     */
    std::pair<double, double>
    well_posed_window(const FrictionLaw &law,
                      const double       I_min = 1e-8,
                      const double       I_max = 1e3);

    /**
     * The inertial number I at which mu(I) = `friction`, by bisection (mu is
     * increasing). Throws std::domain_error when no I in [0, I_max] has that
     * friction.
     */
    double
    inertial_number_for_friction(const FrictionLaw &law,
                                 const double       friction,
                                 const double       I_max = 1e3);

    /**
     * Declare the parameters of subsection "Rheology" that select and
     * parametrise the friction law.
     */
    void
    declare_friction_law_parameters(dealii::ParameterHandler &prm);

    /**
     * Build the friction law selected in subsection "Rheology" (the handler
     * must be inside that subsection). Throws InputError for mu_2 <= mu_s.
     */
    std::unique_ptr<FrictionLaw>
    create_friction_law(dealii::ParameterHandler &prm);
  } // namespace rheology
} // namespace grainflow

#endif
