#ifndef grainflow_core_input_error_h
#define grainflow_core_input_error_h

#include <stdexcept>
#include <string>

namespace grainflow
{
  /**
   * Bad user input: a parameter value that is inconsistent, a missing or
   * unsuitable mesh file, ... . `entry` is the full path of the parameter the
   * problem is attached to ("Rheology/Jop/mu_2"), empty when it belongs to no
   * entry. The application turns it into a message naming the file, line and
   * entry and exits with status 2 before anything is written.
   */
  class InputError : public std::runtime_error
  {
  public:
    InputError(const std::string &entry, const std::string &message);

    const std::string entry;
  };

  /**
   * Throw an InputError for `entry` unless `condition` holds.
   */
  void
  require_input(const bool         condition,
                const std::string &entry,
                const std::string &message);

  /**
   * The 1-based line of `parameter_file` on which the entry with path
   * `entry` ("Section/Subsection/name") is set, or 0 when the file does not
   * set it (the default is in use).
   */
  unsigned int
  line_of_entry(const std::string &parameter_file, const std::string &entry);

  /**
   * "file:line: entry 'path': message" (without the line when the entry is not
   * set in the file).
   */
  std::string
  format_input_error(const std::string &parameter_file,
                     const InputError  &error);

  /// Numerical failure (no convergence, NaN): exit status 1.
  class NumericalFailure : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };
} // namespace grainflow

#endif
