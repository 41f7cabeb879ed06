#ifndef grainflow_io_csv_table_h
#define grainflow_io_csv_table_h

#include <string>
#include <vector>

namespace grainflow
{
  namespace io
  {
    /**
     * A numeric CSV table as grainflow writes them: '#' comment lines, one
     * header line of column names, then rows of numbers.
     */
    class CsvTable
    {
    public:
      /// read `path`; throws InputError naming `entry` (the parameter that
      /// pointed to the file), the file and the line on any defect
      CsvTable(const std::string &path, const std::string &entry);

      std::size_t
      n_rows() const
      {
        return rows.size();
      }
      /// the column called `name`; throws InputError when there is none
      const std::vector<double> &
      column(const std::string &name) const;
      bool
      has_column(const std::string &name) const;

    private:
      std::string                      path, entry;
      std::vector<std::string>         names;
      std::vector<std::vector<double>> columns;
      std::vector<std::vector<double>> rows;
    };
  } // namespace io
} // namespace grainflow

#endif
