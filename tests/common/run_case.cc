#include <deal.II/base/parameter_handler.h>

#include "common/run_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace grainflow
{
  namespace testing
  {
    std::string
    own_output_directory(MPI_Comm communicator)
    {
      // Tests run side by side (ctest -j) and the ranks of an MPI test may
      // each run a case alone: a shared directory would have two processes
      // renaming the same temporary file, and the loser throws, which on
      // one rank of an MPI test leaves the other waiting in a collective.
      std::string directory = GRAINFLOW_TEST_OUTPUT;
      if (const auto *info
          = ::testing::UnitTest::GetInstance()->current_test_info())
        directory
          += std::string("/") + info->test_suite_name() + "." + info->name();
      if (dealii::Utilities::MPI::n_mpi_processes(communicator)
          < dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD))
        directory += "_rank"
                     + std::to_string(dealii::Utilities::MPI::this_mpi_process(
                       MPI_COMM_WORLD));
      return directory;
    }



    std::unique_ptr<simulator::Simulator<2>>
    make_case(const std::string &prm_file,
              const std::string &overrides,
              MPI_Comm           communicator)
    {
      // the simulator reads everything it needs while it is constructed
      dealii::ParameterHandler prm;
      simulator::declare_parameters(prm);
      prm.parse_input(std::string(GRAINFLOW_SOURCE_DIR) + "/" + prm_file);
      prm.parse_input_from_string(
        set_entry("Output/VTU", "false") + set_entry("Output/HDF5", "false")
        + set_entry("Output/Profiles", "false")
        + set_entry("Output/Directory", own_output_directory(communicator))
        + overrides);
      return std::make_unique<simulator::Simulator<2>>(prm,
                                                       communicator,
                                                       false);
    }



    std::string
    set_entry(const std::string &path, const std::string &value)
    {
      std::stringstream        ss(path);
      std::string              part, text;
      std::vector<std::string> parts;
      while (std::getline(ss, part, '/'))
        parts.push_back(part);
      for (unsigned int i = 0; i + 1 < parts.size(); ++i)
        text += "subsection " + parts[i] + "\n";
      text += "set " + parts.back() + " = " + value + "\n";
      for (unsigned int i = 0; i + 1 < parts.size(); ++i)
        text += "end\n";
      return text;
    }



    double
    observed_order(const double coarse_error, const double fine_error)
    {
      return std::log2(coarse_error / fine_error);
    }
  } // namespace testing
} // namespace grainflow
