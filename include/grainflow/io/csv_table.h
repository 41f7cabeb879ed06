#ifndef grainflow_io_csv_table_h
#define grainflow_io_csv_table_h

#include <ostream>
#include <string>
#include <utility>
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

    /// Named columns of equal length, as the coarse-grained profiles give
    using NamedColumns
      = std::vector<std::pair<std::string, std::vector<double>>>;

    /// (a, b) pairs as the two columns `first` and `second`
    NamedColumns
    pair_columns(const std::vector<std::pair<double, double>> &pairs,
                 const std::string                            &first,
                 const std::string                            &second);

    /// A table that names its columns (the coarse-grained profiles),
    /// written as CSV
    class ColumnTable
    {
    public:
      virtual ~ColumnTable() = default;
      virtual NamedColumns
      columns() const = 0;
      /// the column names, comma-separated
      std::string
      csv_header() const;
      /// one CSV line per row, each started by `prefix` (e.g. "t,")
      void
      write_csv_rows(std::ostream &out, const std::string &prefix = "") const;
    };

    /// the column names, comma-separated
    std::string
    csv_header(const NamedColumns &columns);
    /// one CSV line per row of the columns, each started by `prefix`
    void
    write_csv_rows(std::ostream       &out,
                   const NamedColumns &columns,
                   const std::string  &prefix = "");
  } // namespace io
} // namespace grainflow

#endif
