#ifndef grainflow_core_input_check_h
#define grainflow_core_input_check_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace grainflow
{
  /**
   * A number as a parameter file gives it, checked: the whole of `text`
   * converts, the result is finite and representable (strtod without
   * underflow to a denormal or zero, nor overflow), and an integer fits an
   * int. Throws InputError(`entry`, ...) otherwise.
   */
  double
  checked_number(const std::string &text,
                 const std::string &entry,
                 bool               integer = false);

  /**
   * Every entry of `prm` whose pattern is a Double, an Integer or a List of
   * them passed through checked_number: deal.II's patterns accept values
   * (1e-320, 1e400) that its get_double then refuses with an internal
   * error. Called once after parsing, before any entry is read.
   */
  void
  check_numeric_entries(const dealii::ParameterHandler &prm);
} // namespace grainflow

#endif
