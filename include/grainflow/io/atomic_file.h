#ifndef grainflow_io_atomic_file_h
#define grainflow_io_atomic_file_h

#include <functional>
#include <ostream>
#include <string>

namespace grainflow
{
  namespace io
  {
    /**
     * Write `path` by calling `writer` on a stream to `path`.tmp and renaming
     * it when complete, so that a run stopped mid-write never leaves a
     * half-written file in place of a good one.
     */
    void
    write_atomically(const std::string                         &path,
                     const std::function<void(std::ostream &)> &writer);

    /// Rename `path`.tmp to `path` (for files written by collective calls).
    void
    commit_temporary(const std::string &path);

    /// `path`.tmp
    std::string
    temporary_name(const std::string &path);

    /// Create a directory and its parents (like mkdir -p).
    void
    create_directories(const std::string &path);

    /**
     * Throw InputError(`entry`, ...) unless create_directories(`path`)
     * could succeed: `path` is a writable directory, or its nearest
     * existing ancestor is. Checked with the input, before any work.
     */
    void
    require_writable_directory(const std::string &path,
                               const std::string &entry);
  } // namespace io
} // namespace grainflow

#endif
