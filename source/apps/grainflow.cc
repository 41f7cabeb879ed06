// grainflow: the command-line front end. All the work is in the library.
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <grainflow/calibration/calibration.h>
#include <grainflow/core/data_files.h>
#include <grainflow/core/input_check.h>
#include <grainflow/core/input_error.h>
#include <grainflow/core/version.h>
#include <grainflow/dem/dem_run.h>
#include <grainflow/io/atomic_file.h>
#include <grainflow/simulator/simulator.h>

#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>

namespace
{
  constexpr int exit_bad_input         = 2;
  constexpr int exit_numerical_failure = 1;

  void
  print_usage(std::ostream &out)
  {
    out << "grainflow " << GRAINFLOW_VERSION
        << ": dense granular mixtures, mu(I) flow and segregation\n\n"
           "Usage:\n"
           "  grainflow run FILE.prm        run the scene FILE.prm describes\n"
           "  grainflow dem FILE.prm        run the DEM scene of FILE.prm's\n"
           "                                DEM section (inclined chute,\n"
           "                                vertical chute, rotating drum)\n"
           "  grainflow calibrate FILE.prm  fit the continuum closures to the\n"
           "                                DEM runs FILE.prm names; writes\n"
           "                                a closures .prm for `run`\n"
           "  grainflow check [run|dem|calibrate] FILE.prm\n"
           "                                check FILE.prm as that command\n"
           "                                reads it (for run: the scene and\n"
           "                                its mesh built too); solves and\n"
           "                                writes nothing\n"
           "  grainflow print-parameters    every entry with its default,\n"
           "                                range and documentation\n"
           "  grainflow print-parameters --prm   the same as a parameter file\n"
           "  grainflow print-parameters dem|calibrate [--prm]   the same\n"
           "                                for `dem` or `calibrate`\n"
           "  grainflow --help | --version\n\n"
           "Exit status: 0 success, 2 bad input (the message names file, line\n"
           "and entry; nothing is written), 1 numerical failure.\n";
  }

  /**
   * deal.II's message on a line it cannot parse, as "FILE:LINE: ...": a
   * line that is no statement is named, not echoed (it may come from a
   * file that is no parameter file at all, an `include` gone wrong).
   */
  std::string
  parse_error_message(const std::string &info)
  {
    const auto line_at = info.find("Line <"), file_at = info.find("of file <");
    if (line_at == std::string::npos || file_at == std::string::npos)
      return info;
    const auto line_end = info.find('>', line_at);
    const auto file_end = info.find('>', file_at);
    const auto colon    = info.find(':', file_end);
    if (line_end == std::string::npos || file_end == std::string::npos
        || colon == std::string::npos)
      return info;
    const std::string where
      = info.substr(file_at + 9, file_end - file_at - 9) + ":"
        + info.substr(line_at + 6, line_end - line_at - 6) + ": ";
    if (info.find("could not be parsed") != std::string::npos)
      return where
             + "not a parameter file statement ('set', 'include', "
               "'subsection' or 'end' expected); is it a parameter file?";
    // deal.II's own words, on one line
    std::string rest;
    bool        blank = false;
    for (const char c : info.substr(colon + 1))
    {
      const bool space = c == ' ' || c == '\n' || c == '\t';
      if (space && !rest.empty())
        blank = true;
      else if (!space)
      {
        if (blank)
          rest += ' ';
        rest += c;
        blank = false;
      }
    }
    return where + rest;
  }

  bool
  is_root(MPI_Comm comm)
  {
    return dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  }

  /**
   * Read FILE.prm with the entries `declare` declares, then call `body`:
   * every bad input (unreadable file, unknown entry, value out of range,
   * InputError) gives file:line: entry and exit status 2 before anything
   * is written; a NumericalFailure exit status 1.
   */
  int
  run_parameter_file(
    const std::string                                     &file,
    MPI_Comm                                               comm,
    const std::function<void(dealii::ParameterHandler &)> &declare,
    const std::function<void(dealii::ParameterHandler &)> &body)
  {
    auto error = [&](const std::string &message)
    {
      if (is_root(comm))
        std::cerr << "grainflow: error: " << message << std::endl;
    };

    if (!std::ifstream(file))
    {
      error(file + ": cannot open the parameter file");
      return exit_bad_input;
    }

    // grainflow's data files may also sit beside the parameter file
    grainflow::set_parameter_file(file);
    dealii::ParameterHandler prm;
    declare(prm);
    try
    {
      prm.parse_input(file);
    }
    catch (const dealii::ExceptionBase &e)
    {
      // deal.II names the line, the file and the entry
      std::ostringstream info;
      e.print_info(info);
      error(parse_error_message(info.str()));
      return exit_bad_input;
    }

    try
    {
      // deal.II's patterns pass numbers (1e-320, 1e400) its get_double
      // refuses: every numeric entry is checked once, before any is read
      grainflow::check_numeric_entries(prm);
      body(prm);
    }
    catch (const grainflow::InputError &e)
    {
      error(grainflow::format_input_error(file, e));
      return exit_bad_input;
    }
    catch (const grainflow::NumericalFailure &e)
    {
      error(std::string("numerical failure: ") + e.what());
      return exit_numerical_failure;
    }
    return 0;
  }
} // namespace



int
main(int argc, char **argv)
{
  try
  {
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    MPI_Comm                                 comm = MPI_COMM_WORLD;
    const std::string command = argc > 1 ? argv[1] : "--help";

    if (command == "--help" || command == "-h" || command == "help")
    {
      if (is_root(comm))
        print_usage(std::cout);
      return argc > 1 ? 0 : exit_bad_input;
    }
    if (command == "--version")
    {
      if (is_root(comm))
        std::cout << "grainflow " << GRAINFLOW_VERSION << " (deal.II "
                  << DEAL_II_PACKAGE_VERSION << ")" << std::endl;
      return 0;
    }
    if (command == "print-parameters")
    {
      // `print-parameters [dem|calibrate] [--prm]`: the entries of `run`,
      // `dem` or `calibrate`
      bool dem = false, calibrate = false, as_prm = false;
      for (int a = 2; a < argc; ++a)
      {
        const std::string option = argv[a];
        dem |= option == "dem";
        calibrate |= option == "calibrate";
        as_prm |= option == "--prm";
        if (option != "dem" && option != "calibrate" && option != "--prm")
        {
          if (is_root(comm))
            std::cerr << "grainflow: error: unknown option '" << option
                      << "' of print-parameters" << std::endl;
          return exit_bad_input;
        }
      }
      dealii::ParameterHandler prm;
      if (dem)
        grainflow::dem::DemParameters::declare_parameters(prm);
      else if (calibrate)
        grainflow::calibration::CalibrationParameters::declare_parameters(prm);
      else
        grainflow::simulator::declare_parameters(prm);
      if (is_root(comm))
        prm.print_parameters(
          std::cout,
          as_prm ? dealii::ParameterHandler::PRM
                 : dealii::ParameterHandler::OutputStyle(
                   dealii::ParameterHandler::Description
                   | dealii::ParameterHandler::KeepDeclarationOrder));
      return 0;
    }
    const bool check = command == "check";
    if (command == "run" || command == "dem" || command == "calibrate" || check)
    {
      // `check [run|dem|calibrate] FILE.prm`: the input as that command
      // reads it, without the work
      const std::string what
        = check ? (argc == 4 ? std::string(argv[2]) : "run") : command;
      const int n_arguments = check ? (argc == 4 ? 4 : 3) : 3;
      if (argc != n_arguments
          || (what != "run" && what != "dem" && what != "calibrate"))
      {
        if (is_root(comm))
          std::cerr << "grainflow: error: usage: grainflow "
                    << (check ? "check [run|dem|calibrate]" : command)
                    << " FILE.prm" << std::endl;
        return exit_bad_input;
      }
      const std::string file  = argv[argc - 1];
      const auto        valid = [&](const std::string &what_was_built)
      {
        if (is_root(comm))
          std::cout << "grainflow check: " << file << ": valid input for `"
                    << what << "`" << what_was_built << "; nothing written"
                    << std::endl;
      };
      if (what == "run")
        return run_parameter_file(
          file,
          comm,
          grainflow::simulator::declare_parameters,
          [&](dealii::ParameterHandler &prm)
          {
            grainflow::simulator::Simulator<2> simulator(prm, comm, !check);
            if (check)
              valid(" (the scene and its mesh built)");
            else
              simulator.run();
          });
      if (what == "calibrate")
        return run_parameter_file(
          file,
          comm,
          grainflow::calibration::CalibrationParameters::declare_parameters,
          [&](dealii::ParameterHandler &prm)
          {
            const auto parameters
              = grainflow::calibration::CalibrationParameters::parse_parameters(
                prm);
            if (check)
              valid("");
            else if (is_root(comm))
              grainflow::calibration::calibrate(parameters, true);
          });
      // the DEM module runs on one process (threads later)
      return run_parameter_file(
        file,
        comm,
        grainflow::dem::DemParameters::declare_parameters,
        [&](dealii::ParameterHandler &prm)
        {
          const auto parameters
            = grainflow::dem::DemParameters::parse_parameters(prm);
          if (check)
          {
            grainflow::io::require_writable_directory(parameters.directory,
                                                      "DEM/Output/Directory");
            if (parameters.grains_dump.empty())
              grainflow::dem::require_scene_fits_memory(parameters);
            valid("");
          }
          else if (is_root(comm))
            grainflow::dem::run_dem(parameters, true);
        });
    }
    if (is_root(comm))
    {
      std::cerr << "grainflow: error: unknown command '" << command << "'\n\n";
      print_usage(std::cerr);
    }
    return exit_bad_input;
  }
  catch (const std::exception &e)
  {
    std::cerr << "grainflow: internal error: " << e.what() << std::endl;
    return exit_numerical_failure;
  }
}
