#include <grainflow/io/atomic_file.h>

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
  } // namespace io
} // namespace grainflow
