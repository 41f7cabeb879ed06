#ifndef grainflow_io_flow_output_h
#define grainflow_io_flow_output_h

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/numerics/data_out.h>

#include <grainflow/flow/flow_solver.h>
#include <grainflow/geometry/scene.h>
#include <grainflow/transport/flow_field.h>
#include <grainflow/transport/transport_solver.h>

#include <string>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace io
  {
    /// Subsection "Output".
    struct OutputParameters
    {
      std::string  directory;
      bool         write_vtu;
      bool         write_hdf5;
      bool         write_profiles;
      unsigned int interval;
      /// time between segregation samples; 0: after every step
      double sampling_interval;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      static OutputParameters
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * Writes the flow fields (velocity, pressure, shear rate, inertial number,
     * viscosity, mu) as a PVTU/PVD time series and as HDF5 with an XDMF index,
     * and CSV line profiles. Every file is written under a temporary name and
     * renamed when complete.
     */
    template <int dim>
    class FlowOutput
    {
    public:
      FlowOutput(const OutputParameters &parameters, MPI_Comm communicator);

      /// Fields of the current flow solution at `time` (output number
      /// `index`), and phi, sigma_k and the segregation flux when
      /// `transport` is given.
      void
      write_fields(const flow::FlowSolver<dim>           &solver,
                   const double                           time,
                   const unsigned int                     index,
                   const transport::TransportSolver<dim> *transport = nullptr);

      /// The transport fields with a prescribed flow (kinematic modes: no
      /// flow solver): phi, sigma_k, the segregation flux, and the flow's
      /// velocity, shear rate and pressure.
      void
      write_fields(const transport::FlowField<dim>       &flow,
                   const transport::TransportSolver<dim> &transport,
                   const double                           time,
                   const unsigned int                     index);

      /// The scene's line profiles, with the exact solution where known.
      void
      write_profiles(const flow::FlowSolver<dim> &solver,
                     const geometry::Scene<dim>  &scene,
                     const unsigned int           index) const;

    private:
      /// add the transport fields to `data_out`; `flux` holds the flux
      /// vector until the patches are built
      void
      add_transport_fields(dealii::DataOut<dim>                  &data_out,
                           const transport::TransportSolver<dim> &transport,
                           LA::MPI::Vector                       &flux) const;
      /// add the subdomain, build the patches and write them as output
      /// number `index`
      void
      write(dealii::DataOut<dim>             &data_out,
            const dealii::Triangulation<dim> &triangulation,
            const dealii::Mapping<dim>       &mapping,
            const unsigned int                degree,
            const double                      time,
            const unsigned int                index);

      const OutputParameters                      parameters;
      MPI_Comm                                    communicator;
      std::vector<std::pair<double, std::string>> pvd_records;
      std::vector<dealii::XDMFEntry>              xdmf_entries;
    };
  } // namespace io
} // namespace grainflow

#endif
