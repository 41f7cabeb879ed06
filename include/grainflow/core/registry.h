#ifndef grainflow_core_registry_h
#define grainflow_core_registry_h

#include <deal.II/base/parameter_handler.h>

#include <grainflow/core/input_error.h>

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace grainflow
{
  /**
   * Name -> (parameter declaration, factory) registry for pluggable models,
   * in the spirit of ASPECT's material-model plugins. Each model declares its
   * parameters in a subsection named after it; `create` enters that
   * subsection before calling the factory.
   */
  template <typename Base, typename... Args>
  class Registry
  {
  public:
    using BaseType = Base;
    using Declare  = std::function<void(dealii::ParameterHandler &)>;
    using Factory
      = std::function<std::unique_ptr<Base>(dealii::ParameterHandler &,
                                            Args...)>;

    struct Entry
    {
      std::string description;
      Declare     declare;
      Factory     factory;
    };

    static void
    add(const std::string &name,
        const std::string &description,
        const Declare     &declare,
        const Factory     &factory)
    {
      entries()[name] = Entry{description, declare, factory};
    }

    /// "a|b|c" for a Patterns::Selection.
    static std::string
    pattern()
    {
      std::string result;
      for (const auto &[name, entry] : entries())
        result += (result.empty() ? "" : "|") + name;
      return result;
    }

    /// One line per model, for documentation strings.
    static std::string
    descriptions()
    {
      std::string result;
      for (const auto &[name, entry] : entries())
        result += "'" + name + "': " + entry.description + " ";
      return result;
    }

    static void
    declare_all(dealii::ParameterHandler &prm)
    {
      for (const auto &[name, entry] : entries())
      {
        prm.enter_subsection(subsection_name(name));
        entry.declare(prm);
        prm.leave_subsection();
      }
    }

    /// `selector` is the full path of the entry that chose `name`.
    static std::unique_ptr<Base>
    create(const std::string        &name,
           const std::string        &selector,
           dealii::ParameterHandler &prm,
           Args... args)
    {
      const auto it = entries().find(name);
      require_input(it != entries().end(),
                    selector,
                    "unknown model '" + name + "'; known: " + pattern());
      prm.enter_subsection(subsection_name(name));
      auto model = it->second.factory(prm, args...);
      prm.leave_subsection();
      return model;
    }

    /// The subsection a model's parameters live in: its name, capitalised.
    static std::string
    subsection_name(const std::string &name)
    {
      std::string s = name;
      if (!s.empty())
        s[0] = static_cast<char>(std::toupper(s[0]));
      return s;
    }

  private:
    static std::map<std::string, Entry> &
    entries()
    {
      static std::map<std::string, Entry> the_entries;
      return the_entries;
    }
  };
} // namespace grainflow

#endif
