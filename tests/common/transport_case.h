#ifndef grainflow_tests_transport_case_h
#define grainflow_tests_transport_case_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q_cache.h>

#include <grainflow/rheology/mixture.h>
#include <grainflow/rheology/viscosity.h>
#include <grainflow/transport/segregation_closure.h>
#include <grainflow/transport/transport_solver.h>

#include <functional>
#include <memory>
#include <string>

namespace grainflow
{
  namespace testing
  {
    /**
     * The Mixture, Rheology and Segregation sections of parameter-file text,
     * parsed the way the Simulator parses them.
     */
    struct SegregationSetup
    {
      SegregationSetup(const std::string          &parameters,
                       const dealii::Tensor<1, 2> &gravity);

      dealii::ParameterHandler                    prm;
      std::unique_ptr<rheology::Mixture>          mixture;
      std::unique_ptr<rheology::MixtureViscosity> viscosity;
      transport::SegregationModel<2>              model;
    };

    /**
     * A transport problem on a given mesh with a prescribed flow, built from
     * parameter-file text (the Mixture, Rheology, Transport and Segregation
     * sections of a grainflow .prm), for the T-cases of VALIDATION.md.
     */
    struct TransportCase
    {
      /// `make_mesh` fills the (empty) triangulation.
      TransportCase(
        const std::string &parameters,
        const std::function<
          void(dealii::parallel::distributed::Triangulation<2> &)> &make_mesh,
        const dealii::Tensor<1, 2>                                 &gravity,
        MPI_Comm communicator = MPI_COMM_WORLD);

      /// Advance to `end_time` with the stable step (the last one shortened);
      /// returns the number of steps.
      unsigned int
      run_to(const double end_time);

      /// Step until max|phi_new - phi_old| / dt < `tolerance` (or
      /// `max_time`); returns the number of steps.
      unsigned int
      run_to_steady(const double tolerance, const double max_time);

      SegregationSetup                                setup;
      dealii::parallel::distributed::Triangulation<2> triangulation;
      /// Q1, its points cached (a moving-mesh test may move them)
      dealii::MappingQCache<2>                       mapping;
      dealii::TimerOutput                            timer;
      std::unique_ptr<transport::TransportSolver<2>> solver;
      double                                         time = 0.;
    };

    /**
     * The zero-flux profile of a phi (1 - phi) flux against constant
     * diffusion on [0, h] with mean phi_0 (T1, and T4 with Pe < 0):
     * phi(z) = e^{Pe z/h} / (C + e^{Pe z/h}).
     */
    class LogisticProfile : public dealii::Function<2>
    {
    public:
      LogisticProfile(const double Pe, const double phi_0, const double h);
      double
      value(const dealii::Point<2> &p, const unsigned int = 0) const override;

    private:
      const double Pe, h, C;
    };

    /// A scalar function given by its value and (optionally; zero if not)
    /// its gradient, for prescribed pressures, whose gradient the
    /// closures read.
    class FunctionWithGradient : public dealii::Function<2>
    {
    public:
      using Value = std::function<double(const dealii::Point<2> &)>;
      using Gradient
        = std::function<dealii::Tensor<1, 2>(const dealii::Point<2> &)>;
      FunctionWithGradient(Value value, Gradient gradient = nullptr);
      double
      value(const dealii::Point<2> &p, const unsigned int = 0) const override;
      dealii::Tensor<1, 2>
      gradient(const dealii::Point<2> &p,
               const unsigned int = 0) const override;

    private:
      Value    value_function;
      Gradient gradient_function;
    };

    /// The strip [0, height/n] x [y0, y0 + height] of n cells, periodic in x.
    void
    make_periodic_strip(dealii::parallel::distributed::Triangulation<2> &tria,
                        const double                                     height,
                        const unsigned int                               n,
                        const double y0 = 0.);
  } // namespace testing
} // namespace grainflow

#endif
