#include <grainflow/core/input_error.h>
#include <grainflow/core/registry.h>
#include <grainflow/rheology/friction_law.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace grainflow
{
  namespace rheology
  {
    using FrictionLawRegistry = Registry<FrictionLaw, double, double, double>;

    JopFrictionLaw::JopFrictionLaw(const double mu_s,
                                   const double mu_2,
                                   const double I_0)
        : mu_s(mu_s)
        , mu_2(mu_2)
        , I_0(I_0)
    {
    }



    double
    JopFrictionLaw::friction(const double I) const
    {
      // (R5), written as mu_s + (mu_2 - mu_s) I/(I_0 + I) to be finite at I=0
      return mu_s + (mu_2 - mu_s) * I / (I_0 + I);
    }



    double
    JopFrictionLaw::friction_derivative(const double I) const
    {
      return (mu_2 - mu_s) * I_0 / ((I_0 + I) * (I_0 + I));
    }



    std::string
    JopFrictionLaw::name() const
    {
      return "Jop";
    }



    double
    JopFrictionLaw::static_friction() const
    {
      return mu_s;
    }



    PartiallyRegularisedFrictionLaw::PartiallyRegularisedFrictionLaw(
      const double mu_s,
      const double mu_2,
      const double I_0,
      const double mu_inf)
        : mu_s(mu_s)
        , mu_2(mu_2)
        , I_0(I_0)
        , mu_inf(mu_inf)
    {
      // I_1 is the lower well-posed bound (R7) of the I >= I_1 branch alone.
      class UpperBranch : public FrictionLaw
      {
      public:
        explicit UpperBranch(const PartiallyRegularisedFrictionLaw &law)
            : law(law)
        {
        }
        double
        friction(const double I) const override
        {
          return law.upper_branch(I);
        }
        double
        friction_derivative(const double I) const override
        {
          return law.upper_branch_derivative(I);
        }
        std::string
        name() const override
        {
          return "upper branch";
        }
        double
        static_friction() const override
        {
          return law.mu_s;
        }

      private:
        const PartiallyRegularisedFrictionLaw &law;
      };

      const auto window = well_posed_window(UpperBranch(*this));
      require_input(window.second > window.first,
                    "Rheology/Friction law",
                    "the partially regularised law has no well-posed range "
                    "of I for these mu_s, mu_2, I_0, mu_inf");
      I_1                = window.first;
      const double mu_1  = upper_branch(I_1);
      const double nu_1  = I_1 * upper_branch_derivative(I_1) / mu_1;
      const double log_A = 1. / (2. * nu_1); // ln(A/I_1)
      A                  = I_1 * std::exp(log_A);
      alpha              = mu_1 * mu_1 * log_A;
    }



    double
    PartiallyRegularisedFrictionLaw::upper_branch(const double I) const
    {
      return (mu_s * I_0 + mu_2 * I + mu_inf * I * I) / (I_0 + I);
    }



    double
    PartiallyRegularisedFrictionLaw::upper_branch_derivative(
      const double I) const
    {
      const double numerator = mu_s * I_0 + mu_2 * I + mu_inf * I * I;
      return ((mu_2 + 2. * mu_inf * I) * (I_0 + I) - numerator)
             / ((I_0 + I) * (I_0 + I));
    }



    double
    PartiallyRegularisedFrictionLaw::friction(const double I) const
    {
      if (I >= I_1)
        return upper_branch(I);
      if (I <= 0.)
        return 0.;
      return std::sqrt(alpha / std::log(A / I));
    }



    double
    PartiallyRegularisedFrictionLaw::friction_derivative(const double I) const
    {
      if (I >= I_1)
        return upper_branch_derivative(I);
      if (I <= 0.)
        return 0.;
      // d/dI sqrt(alpha/L), L = ln(A/I): mu / (2 I L)
      const double L = std::log(A / I);
      return std::sqrt(alpha / L) / (2. * I * L);
    }



    std::string
    PartiallyRegularisedFrictionLaw::name() const
    {
      return "partially regularised";
    }



    double
    PartiallyRegularisedFrictionLaw::static_friction() const
    {
      return 0.;
    }



    double
    PartiallyRegularisedFrictionLaw::transition_inertial_number() const
    {
      return I_1;
    }



    double
    well_posedness_criterion(const FrictionLaw &law, const double I)
    {
      const double mu = law.friction(I);
      const double nu = I * law.friction_derivative(I) / mu;
      return 4. * nu * nu - 4. * nu + mu * mu * (1. - nu / 2.) * (1. - nu / 2.);
    }



    namespace
    {
      // Root of C on [a, b] where C(a) and C(b) differ in sign, by bisection
      // in log I (the window spans decades).
      double
      bisect(const FrictionLaw &law, double a, double b)
      {
        const bool positive_at_a = well_posedness_criterion(law, a) > 0.;
        for (unsigned int i = 0; i < 200 && b / a - 1. > 1e-14; ++i)
        {
          const double m = std::sqrt(a * b);
          if ((well_posedness_criterion(law, m) > 0.) == positive_at_a)
            a = m;
          else
            b = m;
        }
        return std::sqrt(a * b);
      }
    } // namespace



    std::pair<double, double>
    well_posed_window(const FrictionLaw &law,
                      const double       I_min,
                      const double       I_max)
    {
      const unsigned int  n = 4000;
      std::vector<double> I(n + 1), C(n + 1);
      unsigned int        argmin = 0;
      for (unsigned int i = 0; i <= n; ++i)
      {
        I[i] = I_min * std::pow(I_max / I_min, double(i) / n);
        C[i] = well_posedness_criterion(law, I[i]);
        if (C[i] < C[argmin])
          argmin = i;
      }
      if (C[argmin] >= 0.)
        return {0., 0.};

      unsigned int low = argmin;
      while (low > 0 && C[low - 1] < 0.)
        --low;
      unsigned int high = argmin;
      while (high < n && C[high + 1] < 0.)
        ++high;

      const double I_low = (low == 0) ? I[0] : bisect(law, I[low - 1], I[low]);
      const double I_high
        = (high == n) ? I[n] : bisect(law, I[high], I[high + 1]);
      return {I_low, I_high};
    }



    double
    inertial_number_for_friction(const FrictionLaw &law,
                                 const double       friction,
                                 const double       I_max)
    {
      double a = 0., b = I_max;
      if (!(law.friction(a) <= friction && friction <= law.friction(b)))
        throw std::domain_error("no inertial number gives friction "
                                + std::to_string(friction) + " under the "
                                + law.name() + " law");
      for (unsigned int i = 0; i < 200 && b - a > 1e-16 * (1. + b); ++i)
      {
        const double m = 0.5 * (a + b);
        if (law.friction(m) < friction)
          a = m;
        else
          b = m;
      }
      return 0.5 * (a + b);
    }



    void
    declare_friction_law_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Double;
      prm.declare_entry("Friction law",
                        "Jop",
                        dealii::Patterns::Selection(
                          FrictionLawRegistry::pattern()),
                        "Which mu(I) law closes the stress. "
                          + FrictionLawRegistry::descriptions());
      prm.declare_entry("mu_s",
                        "0.3819",
                        Double(0., 10.),
                        "Static friction coefficient mu_s of (R5); glass "
                        "beads: tan 20.9 deg (Jop et al. 2006, seed 000).");
      prm.declare_entry("mu_2",
                        "0.6435",
                        Double(0., 10.),
                        "Limiting friction coefficient mu_2 of (R5), must "
                        "exceed mu_s; glass beads: tan 32.76 deg.");
      prm.declare_entry("I_0",
                        "0.279",
                        Double(1e-12, 100.),
                        "Inertial-number scale I_0 of (R5); glass beads "
                        "0.279.");
      FrictionLawRegistry::declare_all(prm);
    }



    std::unique_ptr<FrictionLaw>
    create_friction_law(dealii::ParameterHandler &prm)
    {
      const double mu_s = prm.get_double("mu_s");
      const double mu_2 = prm.get_double("mu_2");
      const double I_0  = prm.get_double("I_0");
      require_input(mu_2 > mu_s,
                    "Rheology/mu_2",
                    "mu_2 = " + std::to_string(mu_2)
                      + " must be larger than mu_s = " + std::to_string(mu_s)
                      + " for the friction law (R5) to increase with I");
      return FrictionLawRegistry::create(prm.get("Friction law"),
                                         "Rheology/Friction law",
                                         prm,
                                         mu_s,
                                         mu_2,
                                         I_0);
    }



    namespace
    {
      const bool jop_registered = []
      {
        FrictionLawRegistry::add(
          "Jop",
          "mu(I) of Jop, Forterre & Pouliquen (2006), (R5); ill posed "
          "outside the window of (R7).",
          [](dealii::ParameterHandler &)
          {
          },
          [](dealii::ParameterHandler &, double mu_s, double mu_2, double I_0)
            -> std::unique_ptr<FrictionLaw>
          {
            return std::make_unique<JopFrictionLaw>(mu_s, mu_2, I_0);
          });
        return true;
      }();

      const bool partially_regularised_registered = []
      {
        FrictionLawRegistry::add(
          "partially regularised",
          "Barker & Gray (2017): (R5) with mu_inf above I_1, "
          "sqrt(alpha/ln(A/I)) below the lower well-posed bound I_1 of (R7).",
          [](dealii::ParameterHandler &prm)
          {
            prm.declare_entry(
              "mu_inf",
              "0",
              dealii::Patterns::Double(0., 10.),
              "Coefficient of the I^2 term of the Barker & Gray (JFM 828, "
              "2017) law, which makes the law well posed at large I; 0 "
              "keeps (R5) above I_1.");
          },
          [](dealii::ParameterHandler &prm,
             double                    mu_s,
             double                    mu_2,
             double                    I_0) -> std::unique_ptr<FrictionLaw>
          {
            return std::make_unique<PartiallyRegularisedFrictionLaw>(
              mu_s,
              mu_2,
              I_0,
              prm.get_double("mu_inf"));
          });
        return true;
      }();
    } // namespace
  }   // namespace rheology
} // namespace grainflow
