#include <deal.II/base/utilities.h>

#include <grainflow/core/input_check.h>
#include <grainflow/core/input_error.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace grainflow
{
  double
  checked_number(const std::string &text,
                 const std::string &entry,
                 const bool         integer)
  {
    const std::string value = dealii::Utilities::trim(text);
    const char       *begin = value.c_str();
    char             *end   = nullptr;
    errno                   = 0;
    const double x          = std::strtod(begin, &end);
    require_input(end != begin && *end == '\0',
                  entry,
                  "'" + value + "' is not a number");
    require_input(std::isfinite(x),
                  entry,
                  "'" + value + "' is not a finite number");
    // ERANGE: overflow, or underflow to a denormal or to zero
    require_input(errno != ERANGE
                    && (x == 0. || std::fpclassify(x) == FP_NORMAL),
                  entry,
                  "'" + value
                    + "' is outside the range of double precision "
                      "(magnitudes from 2.2e-308 to 1.8e308, or 0)");
    if (integer)
      require_input(x == std::floor(x) && x >= INT_MIN && x <= INT_MAX,
                    entry,
                    "'" + value + "' is not an integer that fits an int");
    return x;
  }



  namespace
  {
    void
    check_tree(const boost::property_tree::ptree &tree, const std::string &path)
    {
      // deal.II writes the JSON tree with the names as declared
      for (const auto &[name, node] : tree)
      {
        const std::string entry = path.empty() ? name : path + "/" + name;
        const auto        value = node.get_optional<std::string>("value");
        const auto        pattern
          = node.get_optional<std::string>("pattern_description");
        if (!value || !pattern)
        {
          check_tree(node, entry);
          continue;
        }
        const bool is_double  = pattern->rfind("[Double", 0) == 0;
        const bool is_integer = pattern->rfind("[Integer", 0) == 0;
        const bool is_list    = pattern->rfind("[List of <[Double", 0) == 0
                             || pattern->rfind("[List of <[Integer", 0) == 0;
        if (is_double || is_integer)
          checked_number(*value, entry, is_integer);
        else if (is_list && !dealii::Utilities::trim(*value).empty())
          for (const auto &item : dealii::Utilities::split_string_list(*value))
            checked_number(item,
                           entry,
                           pattern->rfind("[List of <[Integer", 0) == 0);
      }
    }
  } // namespace



  void
  check_numeric_entries(const dealii::ParameterHandler &prm)
  {
    std::stringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::JSON);
    // a text entry may hold any bytes, which the JSON reader refuses as
    // UTF-8; only the numeric entries are read here, and those are ASCII
    std::string text = json.str();
    for (char &c : text)
      if (static_cast<unsigned char>(c) >= 0x80)
        c = '?';
    std::istringstream          in(text);
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(in, tree);
    check_tree(tree, "");
  }
} // namespace grainflow
