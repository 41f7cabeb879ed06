#ifndef grainflow_core_data_files_h
#define grainflow_core_data_files_h

#include <string>
#include <vector>

namespace grainflow
{
  /**
   * The places grainflow's own data files (the meshes' .geo) are looked
   * for, in order: $GRAINFLOW_DATA_DIR; share/grainflow beside the
   * grainflow library (a build tree); ../share/grainflow from it (an
   * installed prefix, the library in PREFIX/lib); the directory of the
   * parameter file being read. Never a path compiled into the binary.
   */
  std::vector<std::string>
  data_directories();

  /**
   * The path of `relative` ("meshes/rotating_drum.geo") in the first of
   * data_directories() that holds it; throws InputError(`entry`, ...)
   * naming the places looked in when none does.
   */
  std::string
  find_data_file(const std::string &relative, const std::string &entry);

  /// The parameter file being read, for data_directories() (the app sets
  /// it before the modules parse).
  void
  set_parameter_file(const std::string &path);

  /**
   * The full path of an executable named `name` on $PATH, or "" when none
   * is there.
   */
  std::string
  find_on_path(const std::string &name);
} // namespace grainflow

#endif
