#include <grainflow/core/input_error.h>
#include <grainflow/io/atomic_file.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace grainflow
{
  namespace io
  {
    std::string
    temporary_name(const std::string &path)
    {
      return path + ".tmp";
    }



    void
    commit_temporary(const std::string &path)
    {
      if (std::rename(temporary_name(path).c_str(), path.c_str()) != 0)
        throw std::runtime_error("cannot rename '" + temporary_name(path)
                                 + "' to '" + path + "'");
    }



    void
    write_atomically(const std::string                         &path,
                     const std::function<void(std::ostream &)> &writer)
    {
      {
        std::ofstream out(temporary_name(path));
        if (!out)
          throw std::runtime_error("cannot write '" + temporary_name(path)
                                   + "'");
        writer(out);
        out.flush();
        if (!out)
          throw std::runtime_error("writing '" + temporary_name(path)
                                   + "' failed");
      }
      commit_temporary(path);
    }



    void
    create_directories(const std::string &path)
    {
      std::filesystem::create_directories(path);
    }



    void
    require_writable_directory(const std::string &path,
                               const std::string &entry)
    {
      namespace fs = std::filesystem;
      require_input(!path.empty(), entry, "the directory is not named");
      std::error_code ec;
      fs::path        at = fs::absolute(path, ec);
      require_input(!ec, entry, "'" + path + "' is not a usable path");
      // the nearest part of the path that exists
      while (!fs::exists(at, ec) && at.has_parent_path()
             && at.parent_path() != at)
        at = at.parent_path();
      require_input(fs::is_directory(at, ec),
                    entry,
                    "cannot create '" + path + "': '" + at.string()
                      + "' is not a directory");
      // a probe made and removed at once: permissions alone do not tell
      // (root passes access() on /proc, where nothing can be made)
      const fs::path probe
        = at / (".grainflow-probe-" + std::to_string(::getpid()));
      const bool        made = fs::create_directory(probe, ec) && !ec;
      const std::string why  = ec.message();
      if (made)
        fs::remove(probe, ec);
      require_input(made,
                    entry,
                    "cannot create or write '" + path + "' (in '" + at.string()
                      + "': " + why + ")");
    }
  } // namespace io
} // namespace grainflow
