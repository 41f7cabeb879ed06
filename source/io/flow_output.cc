#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <grainflow/io/atomic_file.h>
#include <grainflow/io/flow_output.h>

#include <cmath>
#include <fstream>
#include <iomanip>

namespace grainflow
{
  namespace io
  {
    void
    OutputParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Output");
      prm.declare_entry("Directory",
                        "output",
                        Patterns::DirectoryName(),
                        "Where the run writes its files (created if needed).");
      prm.declare_entry("VTU",
                        "true",
                        Patterns::Bool(),
                        "Write PVTU/VTU fields with a PVD time series.");
      prm.declare_entry("HDF5",
                        "true",
                        Patterns::Bool(),
                        "Write HDF5 fields with an XDMF index.");
      prm.declare_entry("Profiles",
                        "true",
                        Patterns::Bool(),
                        "Write CSV line profiles of the scene.");
      prm.declare_entry("Interval",
                        "1",
                        Patterns::Integer(1),
                        "Write fields every this many time steps.");
      prm.declare_entry(
        "Sampling interval",
        "0",
        Patterns::Double(0.),
        "Time [s] between the samples of the segregation time series "
        "(S(t), alpha(t), mass, bins): 0 samples after every transport "
        "step. Each sample integrates over the mesh, which costs as much as "
        "a transport step; a drum run of thousands of steps needs far "
        "fewer samples.");
      prm.leave_subsection();
    }



    OutputParameters
    OutputParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Output");
      OutputParameters p;
      p.directory = prm.get("Directory");
      require_writable_directory(p.directory, "Output/Directory");
      p.write_vtu         = prm.get_bool("VTU");
      p.write_hdf5        = prm.get_bool("HDF5");
      p.write_profiles    = prm.get_bool("Profiles");
      p.interval          = prm.get_integer("Interval");
      p.sampling_interval = prm.get_double("Sampling interval");
      prm.leave_subsection();
      return p;
    }



    namespace
    {
      /**
       * The unit points of a cell's DataOut evaluation points: DataOut
       * evaluates on the trapezoidal grid of its subdivisions, in
       * lexicographic order. Inverting the mapping at the real points would
       * fail on a strongly deformed ALE cell; the forward map checks that
       * the grid is the one DataOut used.
       */
      template <int dim>
      std::vector<dealii::Point<dim>>
      patch_unit_points(
        const dealii::Mapping<dim>                               &mapping,
        const typename dealii::Triangulation<dim>::cell_iterator &cell,
        const std::vector<dealii::Point<dim>>                    &points)
      {
        const auto n_1d = static_cast<unsigned int>(
          std::lround(std::pow(points.size(), 1. / dim)));
        AssertThrow(n_1d >= 2, dealii::ExcInternalError());
        const dealii::QIterated<dim> grid(dealii::QTrapezoid<1>(), n_1d - 1);
        AssertThrow(grid.size() == points.size(), dealii::ExcInternalError());
        for (unsigned int q = 0; q < grid.size(); ++q)
          AssertThrow(mapping.transform_unit_to_real_cell(cell, grid.point(q))
                          .distance(points[q])
                        <= 1e-8 * cell->diameter(),
                      dealii::ExcMessage("DataOut's evaluation points are not "
                                         "the trapezoidal grid of the patch"));
        return grid.get_points();
      }



      /// Shear rate, inertial number, viscosity and mu from (u, p) (R1)-(R5).
      template <int dim>
      class RheologyPostprocessor : public dealii::DataPostprocessor<dim>
      {
      public:
        explicit RheologyPostprocessor(const flow::FlowSolver<dim> &solver)
            : solver(solver)
        {
        }

        void
        evaluate_vector_field(
          const dealii::DataPostprocessorInputs::Vector<dim> &inputs,
          std::vector<dealii::Vector<double>> &computed) const override
        {
          const auto cell = inputs.template get_cell<dim>();
          const auto unit = patch_unit_points(solver.mapping(),
                                              cell,
                                              inputs.evaluation_points);
          for (unsigned int q = 0; q < inputs.evaluation_points.size(); ++q)
          {
            dealii::Tensor<2, dim> grad_u;
            for (unsigned int d = 0; d < dim; ++d)
              grad_u[d] = inputs.solution_gradients[q][d];
            const auto eval
              = solver.evaluate_viscosity(cell,
                                          unit[q],
                                          grad_u,
                                          inputs.solution_values[q][dim]);
            const auto D   = dealii::symmetrize(grad_u);
            computed[q](0) = std::sqrt(2. * D * D);
            computed[q](1) = eval.inertial_number;
            computed[q](2) = eval.viscosity;
            computed[q](3) = eval.friction;
          }
        }

        std::vector<std::string>
        get_names() const override
        {
          return {"shear_rate", "inertial_number", "viscosity", "mu"};
        }

        dealii::UpdateFlags
        get_needed_update_flags() const override
        {
          return dealii::update_values | dealii::update_gradients
                 | dealii::update_quadrature_points;
        }

      private:
        const flow::FlowSolver<dim> &solver;
      };



      /// Velocity, shear rate and pressure of a prescribed flow, evaluated
      /// at the output points of each cell.
      template <int dim>
      class PrescribedFlowPostprocessor : public dealii::DataPostprocessor<dim>
      {
      public:
        PrescribedFlowPostprocessor(const transport::FlowField<dim> &flow,
                                    const dealii::Mapping<dim>      &mapping)
            : flow(flow)
            , mapping(mapping)
        {
        }

        void
        evaluate_scalar_field(
          const dealii::DataPostprocessorInputs::Scalar<dim> &inputs,
          std::vector<dealii::Vector<double>> &computed) const override
        {
          const auto cell = inputs.template get_cell<dim>();
          std::vector<transport::FlowPointState<dim>> states;
          flow.evaluate(
            cell,
            dealii::Quadrature<dim>(
              patch_unit_points(mapping, cell, inputs.evaluation_points)),
            inputs.evaluation_points,
            states);
          for (unsigned int q = 0; q < states.size(); ++q)
          {
            for (unsigned int d = 0; d < dim; ++d)
              computed[q](d) = states[q].velocity[d];
            computed[q](dim)     = states[q].pressure;
            computed[q](dim + 1) = states[q].shear_rate;
          }
        }

        std::vector<std::string>
        get_names() const override
        {
          std::vector<std::string> names(dim, "velocity");
          names.emplace_back("pressure");
          names.emplace_back("shear_rate");
          return names;
        }

        std::vector<
          dealii::DataComponentInterpretation::DataComponentInterpretation>
        get_data_component_interpretation() const override
        {
          using namespace dealii::DataComponentInterpretation;
          std::vector<DataComponentInterpretation> kinds(
            dim,
            component_is_part_of_vector);
          kinds.push_back(component_is_scalar);
          kinds.push_back(component_is_scalar);
          return kinds;
        }

        dealii::UpdateFlags
        get_needed_update_flags() const override
        {
          return dealii::update_quadrature_points;
        }

      private:
        const transport::FlowField<dim> &flow;
        const dealii::Mapping<dim>      &mapping;
      };
    } // namespace



    template <int dim>
    FlowOutput<dim>::FlowOutput(const OutputParameters &parameters,
                                MPI_Comm                communicator)
        : parameters(parameters)
        , communicator(communicator)
    {
    }



    template <int dim>
    void
    FlowOutput<dim>::add_transport_fields(
      dealii::DataOut<dim>                  &data_out,
      const transport::TransportSolver<dim> &transport,
      LA::MPI::Vector                       &flux) const
    {
      using namespace dealii;
      flux = transport.segregation_flux();
      data_out.add_data_vector(
        transport.flux_dof_handler(),
        flux,
        std::vector<std::string>(dim, "segregation_flux"),
        std::vector<DataComponentInterpretation::DataComponentInterpretation>(
          dim,
          DataComponentInterpretation::component_is_part_of_vector));
      data_out.add_data_vector(transport.dof_handler(),
                               transport.solution(),
                               "phi");
      data_out.add_data_vector(transport.dof_handler(),
                               transport.kinetic_stress(),
                               "kinetic_stress");
    }



    template <int dim>
    void
    FlowOutput<dim>::write_fields(
      const flow::FlowSolver<dim>           &solver,
      const double                           time,
      const unsigned int                     index,
      const transport::TransportSolver<dim> *transport)
    {
      using namespace dealii;
      if (!parameters.write_vtu && !parameters.write_hdf5)
        return;

      std::vector<std::string> names(dim, "velocity");
      names.emplace_back("pressure");
      std::vector<DataComponentInterpretation::DataComponentInterpretation>
        interpretation(
          dim,
          DataComponentInterpretation::component_is_part_of_vector);
      interpretation.push_back(
        DataComponentInterpretation::component_is_scalar);

      const RheologyPostprocessor<dim> rheology(solver);
      DataOut<dim>                     data_out;
      data_out.attach_dof_handler(solver.dof_handler());
      data_out.add_data_vector(solver.solution(),
                               names,
                               DataOut<dim>::type_dof_data,
                               interpretation);
      data_out.add_data_vector(solver.solution(), rheology);
      // kept alive until the patches are built
      LA::MPI::Vector flux;
      if (transport != nullptr)
        add_transport_fields(data_out, *transport, flux);
      write(data_out,
            solver.dof_handler().get_triangulation(),
            solver.mapping(),
            solver.finite_element().degree,
            time,
            index);
    }



    template <int dim>
    void
    FlowOutput<dim>::write_fields(
      const transport::FlowField<dim>       &flow,
      const transport::TransportSolver<dim> &transport,
      const double                           time,
      const unsigned int                     index)
    {
      using namespace dealii;
      if (!parameters.write_vtu && !parameters.write_hdf5)
        return;
      const PrescribedFlowPostprocessor<dim> flow_fields(
        flow,
        transport.get_mapping());
      DataOut<dim> data_out;
      data_out.attach_dof_handler(transport.dof_handler());
      LA::MPI::Vector flux;
      add_transport_fields(data_out, transport, flux);
      data_out.add_data_vector(transport.solution(), flow_fields);
      write(data_out,
            transport.dof_handler().get_triangulation(),
            transport.get_mapping(),
            std::max(2u, transport.dof_handler().get_fe().degree),
            time,
            index);
    }



    template <int dim>
    void
    FlowOutput<dim>::write(dealii::DataOut<dim>             &data_out,
                           const dealii::Triangulation<dim> &tria,
                           const dealii::Mapping<dim>       &mapping,
                           const unsigned int                degree,
                           const double                      time,
                           const unsigned int                index)
    {
      using namespace dealii;
      Vector<float> subdomain(tria.n_active_cells());
      for (unsigned int i = 0; i < subdomain.size(); ++i)
        subdomain(i) = tria.locally_owned_subdomain();
      data_out.add_data_vector(subdomain, "subdomain");
      data_out.build_patches(mapping, degree, DataOut<dim>::curved_inner_cells);

      const unsigned int rank = Utilities::MPI::this_mpi_process(communicator);
      const unsigned int n_ranks
        = Utilities::MPI::n_mpi_processes(communicator);
      const std::string stem = "flow-" + Utilities::int_to_string(index, 5);
      const std::string dir  = parameters.directory + "/";

      if (parameters.write_vtu)
      {
        const std::string piece
          = stem + "." + Utilities::int_to_string(rank, 4) + ".vtu";
        write_atomically(dir + piece,
                         [&](std::ostream &out)
                         {
                           data_out.write_vtu(out);
                         });
        if (rank == 0)
        {
          std::vector<std::string> pieces;
          for (unsigned int r = 0; r < n_ranks; ++r)
            pieces.push_back(stem + "." + Utilities::int_to_string(r, 4)
                             + ".vtu");
          write_atomically(dir + stem + ".pvtu",
                           [&](std::ostream &out)
                           {
                             data_out.write_pvtu_record(out, pieces);
                           });
          pvd_records.emplace_back(time, stem + ".pvtu");
          write_atomically(dir + "flow.pvd",
                           [&](std::ostream &out)
                           {
                             DataOutBase::write_pvd_record(out, pvd_records);
                           });
        }
      }

      if (parameters.write_hdf5)
      {
        DataOutBase::DataOutFilter filter(
          DataOutBase::DataOutFilterFlags(true, true));
        data_out.write_filtered_data(filter);
        const std::string h5 = stem + ".h5";
        data_out.write_hdf5_parallel(filter,
                                     temporary_name(dir + h5),
                                     communicator);
        xdmf_entries.push_back(
          data_out.create_xdmf_entry(filter, h5, time, communicator));
        data_out.write_xdmf_file(xdmf_entries,
                                 temporary_name(dir + "flow.xdmf"),
                                 communicator);
        if (rank == 0)
        {
          commit_temporary(dir + h5);
          commit_temporary(dir + "flow.xdmf");
        }
      }
    }



    template <int dim>
    void
    FlowOutput<dim>::write_profiles(const flow::FlowSolver<dim> &solver,
                                    const geometry::Scene<dim>  &scene,
                                    const unsigned int           index) const
    {
      using namespace dealii;
      if (!parameters.write_profiles)
        return;
      const auto exact = scene.exact_flow_solution();
      for (const auto &profile : scene.profiles())
      {
        std::vector<Point<dim>> points;
        for (unsigned int k = 0; k < profile.n_points; ++k)
          points.push_back(profile.start
                           + (profile.end - profile.start)
                               * (double(k) / (profile.n_points - 1)));
        const auto values = solver.point_values(points);
        if (Utilities::MPI::this_mpi_process(communicator) != 0)
          continue;
        const std::string file = parameters.directory + "/profile-"
                                 + profile.name + "-"
                                 + Utilities::int_to_string(index, 5) + ".csv";
        write_atomically(file,
                         [&](std::ostream &out)
                         {
                           out << "distance";
                           for (unsigned int d = 0; d < dim; ++d)
                             out << ",x" << d;
                           for (unsigned int d = 0; d < dim; ++d)
                             out << ",u" << d;
                           out << ",p,shear_rate,inertial_number,viscosity,mu";
                           if (exact)
                           {
                             for (unsigned int d = 0; d < dim; ++d)
                               out << ",u" << d << "_exact";
                             out << ",p_exact";
                           }
                           out << "\n" << std::setprecision(10);
                           for (unsigned int k = 0; k < points.size(); ++k)
                           {
                             out << points[k].distance(profile.start);
                             for (unsigned int d = 0; d < dim; ++d)
                               out << ',' << points[k][d];
                             for (unsigned int d = 0; d < dim; ++d)
                               out << ',' << values[k].velocity[d];
                             out << ',' << values[k].pressure << ','
                                 << values[k].shear_rate << ','
                                 << values[k].inertial_number << ','
                                 << values[k].viscosity << ','
                                 << values[k].friction;
                             if (exact)
                               for (unsigned int c = 0; c <= dim; ++c)
                                 out << ',' << exact->value(points[k], c);
                             out << '\n';
                           }
                         });
      }
    }



    template class FlowOutput<2>;
  } // namespace io
} // namespace grainflow
