#include <deal.II/grid/grid_tools.h>

#include <grainflow/geometry/mesh.h>
#include <grainflow/rheology/friction_law.h>
#include <grainflow/simulator/simulator.h>

#include "common/transport_case.h"

#include <sstream>

namespace grainflow
{
  namespace testing
  {
    SegregationSetup::SegregationSetup(const std::string          &parameters,
                                       const dealii::Tensor<1, 2> &gravity)
    {
      simulator::declare_parameters(prm);
      prm.parse_input_from_string(parameters);
      mixture = std::make_unique<rheology::Mixture>(
        rheology::Mixture::parse_parameters(prm));
      prm.enter_subsection("Rheology");
      std::shared_ptr<const rheology::FrictionLaw> law
        = rheology::create_friction_law(prm);
      const auto regularisation
        = rheology::Regularisation::parse_parameters(prm);
      prm.leave_subsection();
      viscosity
        = std::make_unique<rheology::MixtureViscosity>(law, regularisation);
      model = transport::SegregationModel<2>::parse_parameters(
        prm,
        transport::SegregationContext<2>{*mixture, *viscosity, gravity});
    }



    TransportCase::TransportCase(
      const std::string &parameters,
      const std::function<
        void(dealii::parallel::distributed::Triangulation<2> &)> &make_mesh,
      const dealii::Tensor<1, 2>                                 &gravity,
      MPI_Comm                                                    communicator)
        : setup(parameters, gravity)
        , triangulation(communicator)
        , mapping(1)
        , timer(communicator,
                std::cout,
                dealii::TimerOutput::never,
                dealii::TimerOutput::wall_times)
    {
      make_mesh(triangulation);
      mapping.initialize(dealii::MappingQ<2>(1), triangulation);
      solver = std::make_unique<transport::TransportSolver<2>>(
        transport::TransportParameters::parse_parameters(setup.prm),
        triangulation,
        mapping,
        *setup.mixture,
        setup.model,
        timer);
      solver->setup();
    }



    unsigned int
    TransportCase::run_to(const double end_time)
    {
      unsigned int steps = 0;
      while (time < end_time * (1. - 1e-14))
      {
        const double dt = std::min(solver->step_limit(), end_time - time);
        solver->advance(time, dt);
        time += dt;
        ++steps;
      }
      return steps;
    }



    unsigned int
    TransportCase::run_to_steady(const double tolerance, const double max_time)
    {
      unsigned int    steps = 0;
      LA::MPI::Vector previous;
      while (time < max_time)
      {
        previous        = solver->solution();
        const double dt = solver->step_limit();
        solver->advance(time, dt);
        time += dt;
        ++steps;
        previous -= solver->solution();
        if (previous.linfty_norm() / dt < tolerance)
          break;
      }
      return steps;
    }



    LogisticProfile::LogisticProfile(const double Pe,
                                     const double phi_0,
                                     const double h)
        : Pe(Pe)
        , h(h)
        , C((std::exp(Pe) - std::exp(Pe * phi_0)) / (std::exp(Pe * phi_0) - 1.))
    {
    }

    double
    LogisticProfile::value(const dealii::Point<2> &p, const unsigned int) const
    {
      const double e = std::exp(Pe * p[1] / h);
      return e / (C + e);
    }



    FunctionWithGradient::FunctionWithGradient(Value value, Gradient gradient)
        : value_function(std::move(value))
        , gradient_function(std::move(gradient))
    {
    }

    double
    FunctionWithGradient::value(const dealii::Point<2> &p,
                                const unsigned int) const
    {
      return value_function(p);
    }

    dealii::Tensor<1, 2>
    FunctionWithGradient::gradient(const dealii::Point<2> &p,
                                   const unsigned int) const
    {
      return gradient_function ? gradient_function(p) : dealii::Tensor<1, 2>();
    }



    void
    make_periodic_strip(dealii::parallel::distributed::Triangulation<2> &tria,
                        const double                                     height,
                        const unsigned int                               n,
                        const double                                     y0)
    {
      geometry::make_strip(height, n, tria);
      if (y0 != 0.)
        dealii::GridTools::shift(dealii::Point<2>(0., y0), tria);
      std::vector<dealii::GridTools::PeriodicFacePair<
        typename dealii::parallel::distributed::Triangulation<
          2>::cell_iterator>>
        faces;
      dealii::GridTools::collect_periodic_faces(tria, 0, 1, 0, faces);
      tria.add_periodicity(faces);
    }
  } // namespace testing
} // namespace grainflow
