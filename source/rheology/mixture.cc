#include <grainflow/core/input_error.h>
#include <grainflow/rheology/mixture.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace grainflow
{
  namespace rheology
  {
    double
    Mixture::diameter(const std::vector<double> &phi) const
    {
      double d = 0.;
      for (unsigned int i = 0; i < species.size(); ++i)
        d += phi[i] * species[i].diameter;
      return d;
    }



    double
    Mixture::density(const std::vector<double> &phi) const
    {
      double rho = 0.;
      for (unsigned int i = 0; i < species.size(); ++i)
        rho += phi[i] * species[i].density;
      return rho;
    }



    double
    Mixture::initial_diameter() const
    {
      return diameter(initial_concentrations);
    }



    double
    Mixture::initial_density() const
    {
      return density(initial_concentrations);
    }



    double
    Mixture::bulk_density(const std::vector<double> &phi) const
    {
      return solids_fraction * density(phi);
    }



    double
    Mixture::local_solids_fraction(const double inertial_number) const
    {
      if (!dilatancy)
        return solids_fraction;
      if (!(inertial_number >= 0.) || !std::isfinite(inertial_number))
        return minimum_solids_fraction;
      return std::clamp(maximum_solids_fraction
                          - (maximum_solids_fraction - minimum_solids_fraction)
                              * inertial_number,
                        minimum_solids_fraction,
                        maximum_solids_fraction);
    }



    void
    Mixture::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Mixture");
      prm.declare_entry("Solids fraction",
                        "0.6",
                        Patterns::Double(0., 1.),
                        "Solids fraction f of the mixture (volume of grains "
                        "per volume), constant in the incompressible momentum "
                        "equations (R8).");
      prm.declare_entry("Solids fraction model",
                        "constant",
                        Patterns::Selection("constant|dilatancy"),
                        "constant: the closures see the Solids fraction. "
                        "dilatancy: they see f(I) = f_max - (f_max - f_min) I "
                        "(R6, Pouliquen 2004; Da Cruz et al. 2005), and the "
                        "transport conserves f phi (seed 001 (14)); the flow "
                        "stays incompressible with the constant f.");
      prm.declare_entry("Maximum solids fraction",
                        "0.6093",
                        Patterns::Double(0., 1.),
                        "f_max of R6 (default: the C2 calibration of the "
                        "glass beads, doc/calibration.md).");
      prm.declare_entry("Minimum solids fraction",
                        "0.446",
                        Patterns::Double(0., 1.),
                        "f_min of R6, reached at I = 1 (default: as above).");
      prm.declare_entry("Particle diameters",
                        "2e-3",
                        Patterns::List(Patterns::Double()),
                        "Diameter d_i of each species in m, one per species "
                        "(seed 000: 2 mm glass beads).");
      prm.declare_entry("Particle densities",
                        "2500",
                        Patterns::List(Patterns::Double()),
                        "Material density rho_p,i of each species in kg/m^3.");
      prm.declare_entry("Initial concentrations",
                        "1",
                        Patterns::List(Patterns::Double(0., 1.)),
                        "Concentration phi_i of each species at t = 0; they "
                        "must sum to 1.");
      prm.leave_subsection();
    }



    Mixture
    Mixture::parse_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Mixture");
      Mixture mixture;
      mixture.solids_fraction = prm.get_double("Solids fraction");
      mixture.dilatancy       = prm.get("Solids fraction model") == "dilatancy";
      mixture.maximum_solids_fraction
        = prm.get_double("Maximum solids fraction");
      mixture.minimum_solids_fraction
        = prm.get_double("Minimum solids fraction");
      const auto d = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("Particle diameters")));
      const auto rho = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("Particle densities")));
      mixture.initial_concentrations = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("Initial concentrations")));
      prm.leave_subsection();

      require_input(mixture.solids_fraction > 0.,
                    "Mixture/Solids fraction",
                    "the solids fraction must be positive");
      if (mixture.dilatancy)
        require_input(mixture.minimum_solids_fraction > 0.
                        && mixture.minimum_solids_fraction
                             < mixture.maximum_solids_fraction,
                      "Mixture/Minimum solids fraction",
                      "f(I) (R6) needs 0 < f_min < f_max, got f_min = "
                        + std::to_string(mixture.minimum_solids_fraction)
                        + ", f_max = "
                        + std::to_string(mixture.maximum_solids_fraction));
      require_input(!d.empty(),
                    "Mixture/Particle diameters",
                    "at least one species is needed");
      require_input(rho.size() == d.size(),
                    "Mixture/Particle densities",
                    "give one density per species (" + std::to_string(d.size())
                      + " diameters, " + std::to_string(rho.size())
                      + " densities)");
      require_input(mixture.initial_concentrations.size() == d.size(),
                    "Mixture/Initial concentrations",
                    "give one concentration per species");
      for (unsigned int i = 0; i < d.size(); ++i)
      {
        require_input(d[i] > 0. && std::isfinite(d[i]),
                      "Mixture/Particle diameters",
                      "particle diameters must be positive, got "
                        + std::to_string(d[i]));
        require_input(rho[i] > 0. && std::isfinite(rho[i]),
                      "Mixture/Particle densities",
                      "particle densities must be positive, got "
                        + std::to_string(rho[i]));
        mixture.species.push_back(Species{d[i], rho[i]});
      }
      const double sum = std::accumulate(mixture.initial_concentrations.begin(),
                                         mixture.initial_concentrations.end(),
                                         0.);
      require_input(std::abs(sum - 1.) < 1e-12,
                    "Mixture/Initial concentrations",
                    "the concentrations must sum to 1, they sum to "
                      + std::to_string(sum));
      return mixture;
    }



    template <int dim>
    UniformComposition<dim>::UniformComposition(const Mixture &mixture)
        : uniform_diameter(mixture.initial_diameter())
        , uniform_density(mixture.initial_density())
    {
    }



    template <int dim>
    bool
    UniformComposition<dim>::depends_on_concentration() const
    {
      return false;
    }



    template <int dim>
    void
    UniformComposition<dim>::mixture_properties(
      const typename dealii::Triangulation<dim>::active_cell_iterator &,
      const dealii::Quadrature<dim> &quadrature,
      std::vector<double>           &diameter,
      std::vector<double>           &density) const
    {
      diameter.assign(quadrature.size(), uniform_diameter);
      density.assign(quadrature.size(), uniform_density);
    }



    template class UniformComposition<2>;
  } // namespace rheology
} // namespace grainflow
