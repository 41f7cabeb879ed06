#include <grainflow/core/input_error.h>
#include <grainflow/io/csv_table.h>

#include <iomanip>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <fstream>

namespace grainflow
{
  namespace io
  {
    CsvTable::CsvTable(const std::string &path, const std::string &entry)
        : path(path)
        , entry(entry)
    {
      std::ifstream in(path);
      require_input(static_cast<bool>(in), entry, "cannot read " + path);
      std::string  line;
      unsigned int number = 0;
      while (std::getline(in, line))
      {
        ++number;
        if (line.empty() || line[0] == '#')
          continue;
        const auto fields = dealii::Utilities::split_string_list(line, ',');
        if (names.empty())
        {
          names = fields;
          columns.assign(names.size(), {});
          continue;
        }
        const std::string where = path + ":" + std::to_string(number) + ": ";
        require_input(fields.size() == names.size(),
                      entry,
                      where + std::to_string(fields.size())
                        + " fields where the header names "
                        + std::to_string(names.size()));
        std::vector<double> row;
        for (const std::string &f : fields)
        {
          try
          {
            row.push_back(dealii::Utilities::string_to_double(f));
          }
          catch (...)
          {
            throw InputError(entry, where + "'" + f + "' is not a number");
          }
        }
        for (unsigned int c = 0; c < row.size(); ++c)
          columns[c].push_back(row[c]);
        rows.push_back(row);
      }
      require_input(!names.empty(), entry, path + ": no header line");
    }



    bool
    CsvTable::has_column(const std::string &name) const
    {
      return std::find(names.begin(), names.end(), name) != names.end();
    }



    const std::vector<double> &
    CsvTable::column(const std::string &name) const
    {
      const auto it = std::find(names.begin(), names.end(), name);
      require_input(it != names.end(),
                    entry,
                    path + ": no column '" + name + "'");
      return columns[it - names.begin()];
    }



    std::string
    ColumnTable::csv_header() const
    {
      return io::csv_header(columns());
    }



    void
    ColumnTable::write_csv_rows(std::ostream      &out,
                                const std::string &prefix) const
    {
      io::write_csv_rows(out, columns(), prefix);
    }



    NamedColumns
    pair_columns(const std::vector<std::pair<double, double>> &pairs,
                 const std::string                            &first,
                 const std::string                            &second)
    {
      NamedColumns columns{{first, {}}, {second, {}}};
      for (const auto &[a, b] : pairs)
      {
        columns[0].second.push_back(a);
        columns[1].second.push_back(b);
      }
      return columns;
    }



    std::string
    csv_header(const NamedColumns &columns)
    {
      std::string header;
      for (const auto &column : columns)
        header += (header.empty() ? "" : ",") + column.first;
      return header;
    }



    void
    write_csv_rows(std::ostream       &out,
                   const NamedColumns &columns,
                   const std::string  &prefix)
    {
      out << std::setprecision(8);
      const std::size_t n = columns.empty() ? 0 : columns.front().second.size();
      for (std::size_t k = 0; k < n; ++k)
      {
        out << prefix;
        for (unsigned int c = 0; c < columns.size(); ++c)
          out << (c ? "," : "") << columns[c].second[k];
        out << '\n';
      }
    }
  } // namespace io
} // namespace grainflow
