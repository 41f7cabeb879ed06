#include <grainflow/dem/hdf5_output.h>
#include <grainflow/io/atomic_file.h>

#include <deal.II/base/hdf5.h>
#include <deal.II/lac/full_matrix.h>

namespace grainflow
{
  namespace dem
  {
    void
    write_profiles_hdf5(
      const std::string                                      &path,
      const io::NamedColumns                                 &profiles,
      const unsigned int                                      samples,
      const std::vector<std::pair<double, io::NamedColumns>> &windows,
      const std::vector<Hdf5Group>                           &groups)
    {
      {
        dealii::HDF5::File file(io::temporary_name(path),
                                dealii::HDF5::File::FileAccessMode::create);
        auto               averaged = file.create_group("profiles");
        averaged.set_attribute("samples", samples);
        for (const auto &[name, column] : profiles)
          averaged.write_dataset(name, column);
        auto                window_group = file.create_group("windows");
        std::vector<double> t;
        const std::size_t   rows
          = profiles.empty() ? 0 : profiles.front().second.size();
        std::vector<dealii::FullMatrix<double>> matrices(
          profiles.size(),
          dealii::FullMatrix<double>(windows.size(), rows));
        for (unsigned int w = 0; w < windows.size(); ++w)
        {
          t.push_back(windows[w].first);
          const auto &columns = windows[w].second;
          for (unsigned int c = 0; c < columns.size(); ++c)
            for (unsigned int k = 0; k < columns[c].second.size(); ++k)
              matrices[c](w, k) = columns[c].second[k];
        }
        window_group.write_dataset("t", t);
        if (!windows.empty())
          for (unsigned int c = 0; c < profiles.size(); ++c)
            window_group.write_dataset(profiles[c].first, matrices[c]);
        for (const Hdf5Group &g : groups)
        {
          auto group = file.create_group(g.name);
          for (const auto &[name, column] : g.columns)
            group.write_dataset(name, column);
        }
      }
      io::commit_temporary(path);
    }
  } // namespace dem
} // namespace grainflow
