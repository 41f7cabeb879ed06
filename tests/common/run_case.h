#ifndef grainflow_tests_run_case_h
#define grainflow_tests_run_case_h

#include <grainflow/simulator/simulator.h>

#include <memory>
#include <string>

namespace grainflow
{
  namespace testing
  {
    /**
     * A Simulator for `prm_file` (relative to the source tree) with the
     * parameter-file text `overrides` applied on top, writing no field
     * files; what it still writes goes to own_output_directory().
     */
    std::unique_ptr<simulator::Simulator<2>>
    make_case(const std::string &prm_file,
              const std::string &overrides,
              MPI_Comm           communicator = MPI_COMM_WORLD);

    /// The running test's own directory under the test output, apart per
    /// rank when `communicator` holds fewer ranks than MPI_COMM_WORLD
    std::string
    own_output_directory(MPI_Comm communicator);

    /// "subsection A\n subsection B\n set name = value\n end\n end\n"
    std::string
    set_entry(const std::string &path, const std::string &value);

    /// log2(coarse/fine): the observed order under halving of h
    double
    observed_order(const double coarse_error, const double fine_error);
  } // namespace testing
} // namespace grainflow

#endif
