#ifndef grainflow_io_statistics_table_h
#define grainflow_io_statistics_table_h

#include <ostream>
#include <string>
#include <vector>

namespace grainflow
{
  namespace io
  {
    /**
     * The run's one table of scalar statistics (in the manner of ASPECT's
     * statistics file): one row per time at which anything was recorded,
     * one column per quantity, in the order the quantities first appeared.
     * The time loop and every postprocessor add their values to the row of
     * the current time; a quantity not recorded at a row's time reads nan
     * there (the segregation samples are sparser than the flow steps).
     */
    class StatisticsTable
    {
    public:
      /// `value` of `column` at `time` (a new row unless `time` is the last
      /// row's)
      void
      add_value(const double       time,
                const std::string &column,
                const double       value);
      /// `column` of every row so far (nan where it was not recorded)
      std::vector<double>
      column(const std::string &name) const;
      std::size_t
      n_rows() const;
      /// as CSV: a comment line, the header "time,<columns>", the rows
      void
      write(std::ostream &out) const;

    private:
      std::vector<std::string>         names;
      std::vector<double>              times;
      std::vector<std::vector<double>> rows;
    };
  } // namespace io
} // namespace grainflow

#endif
