#include <grainflow/io/statistics_table.h>

#include <algorithm>
#include <iomanip>
#include <limits>

namespace grainflow
{
  namespace io
  {
    void
    StatisticsTable::add_value(const double       time,
                               const std::string &column,
                               const double       value)
    {
      const auto   found = std::find(names.begin(), names.end(), column);
      const size_t index = found - names.begin();
      if (found == names.end())
      {
        names.push_back(column);
        for (auto &row : rows)
          row.push_back(std::numeric_limits<double>::quiet_NaN());
      }
      if (times.empty() || times.back() != time)
      {
        times.push_back(time);
        rows.emplace_back(names.size(),
                          std::numeric_limits<double>::quiet_NaN());
      }
      rows.back()[index] = value;
    }



    std::vector<double>
    StatisticsTable::column(const std::string &name) const
    {
      const auto          found = std::find(names.begin(), names.end(), name);
      std::vector<double> values(rows.size(),
                                 std::numeric_limits<double>::quiet_NaN());
      if (found != names.end())
        for (std::size_t k = 0; k < rows.size(); ++k)
          values[k] = rows[k][found - names.begin()];
      return values;
    }



    std::size_t
    StatisticsTable::n_rows() const
    {
      return rows.size();
    }



    void
    StatisticsTable::write(std::ostream &out) const
    {
      out << "# the run's statistics: one row per time at which any was "
             "recorded (nan: not recorded at that time)\n"
          << "time";
      for (const auto &name : names)
        out << ',' << name;
      out << '\n' << std::setprecision(10);
      for (std::size_t k = 0; k < rows.size(); ++k)
      {
        out << times[k];
        for (const double v : rows[k])
          out << ',' << v;
        out << '\n';
      }
    }
  } // namespace io
} // namespace grainflow
