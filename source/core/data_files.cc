#include <grainflow/core/data_files.h>
#include <grainflow/core/input_error.h>

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace grainflow
{
  namespace
  {
    namespace fs = std::filesystem;

    std::string &
    parameter_file()
    {
      static std::string file;
      return file;
    }

    /// the directory of the shared library this function is in
    fs::path
    library_directory()
    {
      Dl_info info;
      if (dladdr(reinterpret_cast<void *>(&library_directory), &info) == 0
          || info.dli_fname == nullptr)
        return {};
      std::error_code ec;
      const fs::path  library = fs::canonical(info.dli_fname, ec);
      return ec ? fs::path() : library.parent_path();
    }
  } // namespace



  void
  set_parameter_file(const std::string &path)
  {
    parameter_file() = path;
  }



  std::vector<std::string>
  data_directories()
  {
    std::vector<std::string> out;
    if (const char *given = std::getenv("GRAINFLOW_DATA_DIR"))
      if (*given != '\0')
        out.emplace_back(given);
    const fs::path library = library_directory();
    if (!library.empty())
    {
      out.push_back((library / "share" / "grainflow").string());
      out.push_back(
        (library.parent_path() / "share" / "grainflow").lexically_normal());
    }
    if (!parameter_file().empty())
    {
      std::error_code ec;
      const fs::path  beside = fs::absolute(parameter_file(), ec).parent_path();
      if (!ec)
        out.push_back(beside.string());
    }
    return out;
  }



  std::string
  find_data_file(const std::string &relative, const std::string &entry)
  {
    std::ostringstream looked;
    for (const auto &directory : data_directories())
    {
      const fs::path  candidate = fs::path(directory) / relative;
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec))
        return candidate.string();
      // beside the parameter file, the file itself without its folder
      const fs::path flat = fs::path(directory) / fs::path(relative).filename();
      if (fs::is_regular_file(flat, ec))
        return flat.string();
      looked << (looked.tellp() > 0 ? ", " : "") << directory;
    }
    throw InputError(entry,
                     "cannot find grainflow's data file '" + relative
                       + "' (looked in: " + looked.str()
                       + "); set GRAINFLOW_DATA_DIR to the directory that "
                         "holds it, or install grainflow (cmake --install)");
  }



  std::string
  find_on_path(const std::string &name)
  {
    const char *path = std::getenv("PATH");
    if (path == nullptr)
      return "";
    std::stringstream directories(path);
    std::string       directory;
    while (std::getline(directories, directory, ':'))
    {
      if (directory.empty())
        directory = ".";
      const fs::path candidate = fs::path(directory) / name;
      if (::access(candidate.c_str(), X_OK) == 0
          && !fs::is_directory(candidate))
        return candidate.string();
    }
    return "";
  }
} // namespace grainflow
