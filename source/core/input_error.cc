#include <grainflow/core/input_error.h>

#include <fstream>
#include <sstream>
#include <vector>

namespace grainflow
{
  InputError::InputError(const std::string &entry, const std::string &message)
      : std::runtime_error(message)
      , entry(entry)
  {
  }



  void
  require_input(const bool         condition,
                const std::string &entry,
                const std::string &message)
  {
    if (!condition)
      throw InputError(entry, message);
  }



  namespace
  {
    std::string
    trim(const std::string &s)
    {
      const auto first = s.find_first_not_of(" \t\r");
      if (first == std::string::npos)
        return "";
      const auto last = s.find_last_not_of(" \t\r");
      return s.substr(first, last - first + 1);
    }

    // Collapse runs of blanks so that "set  Friction   law" matches.
    std::string
    normalise(const std::string &s)
    {
      std::string result;
      bool        blank = false;
      for (const char c : trim(s))
      {
        if (c == ' ' || c == '\t')
          blank = true;
        else
        {
          if (blank && !result.empty())
            result += ' ';
          result += c;
          blank = false;
        }
      }
      return result;
    }
  } // namespace



  unsigned int
  line_of_entry(const std::string &parameter_file, const std::string &entry)
  {
    std::vector<std::string> path;
    {
      std::stringstream ss(entry);
      std::string       part;
      while (std::getline(ss, part, '/'))
        path.push_back(normalise(part));
    }
    if (path.empty())
      return 0;

    std::ifstream            in(parameter_file);
    std::vector<std::string> sections;
    std::string              line;
    unsigned int             line_number = 0;
    while (std::getline(in, line))
    {
      ++line_number;
      const auto        comment = line.find('#');
      const std::string text    = normalise(
        comment == std::string::npos ? line : line.substr(0, comment));
      if (text.rfind("subsection ", 0) == 0)
        sections.push_back(normalise(text.substr(11)));
      else if (text == "end")
      {
        if (!sections.empty())
          sections.pop_back();
      }
      else if (text.rfind("set ", 0) == 0)
      {
        const auto equal = text.find('=');
        if (equal == std::string::npos)
          continue;
        const std::string name = normalise(text.substr(4, equal - 4));
        if (sections.size() + 1 != path.size() || name != path.back())
          continue;
        bool same = true;
        for (unsigned int i = 0; i < sections.size(); ++i)
          same = same && (sections[i] == path[i]);
        if (same)
          return line_number;
      }
    }
    return 0;
  }



  std::string
  format_input_error(const std::string &parameter_file, const InputError &error)
  {
    std::ostringstream out;
    out << parameter_file;
    if (!error.entry.empty())
    {
      const unsigned int line = line_of_entry(parameter_file, error.entry);
      if (line > 0)
        out << ':' << line;
      out << ": entry '" << error.entry << "'";
      if (line == 0)
        out << " (default value)";
    }
    out << ": " << error.what();
    return out.str();
  }
} // namespace grainflow
