#ifndef grainflow_io_flow_output_h
#define grainflow_io_flow_output_h

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>

#include <grainflow/flow/flow_solver.h>
#include <grainflow/geometry/scene.h>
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
      /// `index`), and phi and sigma_k when `transport` is given.
      void
      write_fields(const flow::FlowSolver<dim>           &solver,
                   const double                           time,
                   const unsigned int                     index,
                   const transport::TransportSolver<dim> *transport = nullptr);

      /// The scene's line profiles, with the exact solution where known.
      void
      write_profiles(const flow::FlowSolver<dim> &solver,
                     const geometry::Scene<dim>  &scene,
                     const unsigned int           index) const;

    private:
      const OutputParameters                      parameters;
      MPI_Comm                                    communicator;
      std::vector<std::pair<double, std::string>> pvd_records;
      std::vector<dealii::XDMFEntry>              xdmf_entries;
    };
  } // namespace io
} // namespace grainflow

#endif
