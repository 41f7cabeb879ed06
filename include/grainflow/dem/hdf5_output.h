#ifndef grainflow_dem_hdf5_output_h
#define grainflow_dem_hdf5_output_h

#include <grainflow/io/csv_table.h>

#include <string>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// A group of equally long datasets
    struct Hdf5Group
    {
      std::string      name;
      io::NamedColumns columns;
    };

    /**
     * dem_profiles.h5 of `grainflow dem`: group "profiles" (the averaged
     * columns, attribute "samples"), group "windows" ("t", and each column
     * as a windows x rows matrix), then each of `groups`; written to a
     * temporary file and renamed when complete, so a reader never sees a
     * part of it.
     */
    void
    write_profiles_hdf5(
      const std::string                                      &path,
      const io::NamedColumns                                 &profiles,
      const unsigned int                                      samples,
      const std::vector<std::pair<double, io::NamedColumns>> &windows,
      const std::vector<Hdf5Group>                           &groups);
  } // namespace dem
} // namespace grainflow

#endif
