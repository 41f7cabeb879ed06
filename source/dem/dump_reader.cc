#include <grainflow/core/input_error.h>
#include <grainflow/dem/dump_reader.h>

#include <cmath>
#include <map>
#include <sstream>

namespace grainflow
{
  namespace dem
  {
    namespace
    {
      /// the next line of `in` into `line`, counting; false at the end
      bool
      read_line(std::ifstream &in, std::string &line, unsigned int &count)
      {
        if (!std::getline(in, line))
          return false;
        ++count;
        return true;
      }

      /// the words after the "ITEM: NAME" of an item line
      std::vector<std::string>
      item_words(const std::string &line, const std::string &item)
      {
        std::istringstream       words(line.substr(item.size()));
        std::vector<std::string> out;
        for (std::string w; words >> w;)
          out.push_back(w);
        return out;
      }

      bool
      starts_with(const std::string &line, const std::string &prefix)
      {
        return line.compare(0, prefix.size(), prefix) == 0;
      }
    } // namespace



    DumpReader::DumpReader(const std::string         &grains_file,
                           const std::string         &contacts_file,
                           const unsigned int         n_species,
                           const std::vector<double> &densities,
                           const std::string         &entry)
        : grains_path(grains_file)
        , contacts_path(contacts_file)
        , entry(entry)
        , grains_in(grains_file)
        , contacts_in(contacts_file)
        , n_species(n_species)
        , densities(densities)
    {
      if (!grains_in)
        fail(grains_path, 0, "cannot be read");
      if (!contacts_in)
        fail(contacts_path, 0, "cannot be read");
      if (densities.size() < n_species + 1)
        throw InputError(entry,
                         "the dumps need a density for each species and one "
                         "for the frozen grains");
    }



    void
    DumpReader::fail(const std::string &path,
                     const unsigned int line,
                     const std::string &what) const
    {
      throw InputError(entry,
                       path + (line > 0 ? ":" + std::to_string(line) : "")
                         + ": " + what);
    }



    bool
    DumpReader::next(DumpFrame &frame)
    {
      std::string line;
      // the grains: ITEM: TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS, ATOMS
      while (read_line(grains_in, line, grains_line)
             && !starts_with(line, "ITEM: TIMESTEP"))
        if (!line.empty())
          fail(grains_path, grains_line, "expected ITEM: TIMESTEP");
      if (!grains_in)
        return false;
      const auto number = [&](std::ifstream     &in,
                              unsigned int      &count,
                              const std::string &path) -> long
      {
        std::string text;
        if (!read_line(in, text, count))
          fail(path, count, "ends inside a frame");
        std::size_t used = 0;
        long        value;
        try
        {
          value = std::stol(text, &used);
        }
        catch (const std::exception &)
        {
          fail(path, count, "expected a whole number");
        }
        return value;
      };
      const auto expect = [&](std::ifstream     &in,
                              unsigned int      &count,
                              const std::string &path,
                              const std::string &item)
      {
        std::string text;
        if (!read_line(in, text, count) || !starts_with(text, item))
          fail(path, count, "expected " + item);
        return text;
      };
      frame.timestep = number(grains_in, grains_line, grains_path);
      expect(grains_in, grains_line, grains_path, "ITEM: NUMBER OF ATOMS");
      const long n_atoms = number(grains_in, grains_line, grains_path);
      if (n_atoms < 0)
        fail(grains_path, grains_line, "a negative number of atoms");
      expect(grains_in, grains_line, grains_path, "ITEM: BOX BOUNDS");
      for (auto &bounds : frame.box)
      {
        if (!read_line(grains_in, line, grains_line))
          fail(grains_path, grains_line, "ends inside the box bounds");
        std::istringstream values(line);
        if (!(values >> bounds[0] >> bounds[1]) || !(bounds[0] < bounds[1]))
          fail(grains_path, grains_line, "expected two bounds, lower first");
      }
      const auto names
        = item_words(expect(grains_in, grains_line, grains_path, "ITEM: ATOMS"),
                     "ITEM: ATOMS");
      std::map<std::string, unsigned int> column;
      for (unsigned int c = 0; c < names.size(); ++c)
        column[names[c]] = c;
      for (const std::string name :
           {"id", "type", "radius", "x", "y", "z", "vx", "vy", "vz"})
        if (!column.count(name))
          fail(grains_path, grains_line, "the atoms have no column " + name);

      frame.grains = Particles();
      index_of_id.clear();
      std::vector<double> row(names.size());
      for (long a = 0; a < n_atoms; ++a)
      {
        if (!read_line(grains_in, line, grains_line))
          fail(grains_path, grains_line, "ends inside the atoms");
        std::istringstream values(line);
        for (double &v : row)
          if (!(values >> v) || !std::isfinite(v))
            fail(grains_path,
                 grains_line,
                 "expected " + std::to_string(names.size())
                   + " finite numbers");
        const long id       = std::lround(row[column["id"]]),
                   type     = std::lround(row[column["type"]]);
        const double radius = row[column["radius"]];
        if (id < 1 || type < 1 || !(radius > 0.))
          fail(grains_path,
               grains_line,
               "ids and types count from 1 and radii are positive");
        const bool         frozen = static_cast<unsigned int>(type) > n_species;
        const unsigned int species = frozen ? n_species : type - 1;
        if (index_of_id.size() < static_cast<std::size_t>(id) + 1)
          index_of_id.resize(id + 1, -1);
        if (index_of_id[id] >= 0)
          fail(grains_path, grains_line, "a second atom with this id");
        index_of_id[id] = frame.grains.size();
        frame.grains.add(species,
                         radius,
                         densities[species],
                         {row[column["x"]], row[column["y"]], row[column["z"]]},
                         {row[column["vx"]],
                          row[column["vy"]],
                          row[column["vz"]]},
                         frozen);
      }

      // the contacts of the same timestep
      while (read_line(contacts_in, line, contacts_line)
             && !starts_with(line, "ITEM: TIMESTEP"))
        if (!line.empty())
          fail(contacts_path, contacts_line, "expected ITEM: TIMESTEP");
      if (!contacts_in)
        fail(contacts_path, contacts_line, "ends before the grains' dump");
      if (number(contacts_in, contacts_line, contacts_path) != frame.timestep)
        fail(contacts_path,
             contacts_line,
             "its timestep is not the grains' " + std::to_string(frame.timestep)
               + " (the two dumps must be "
                 "written at the same steps)");
      expect(contacts_in,
             contacts_line,
             contacts_path,
             "ITEM: NUMBER OF ENTRIES");
      const long n_entries = number(contacts_in, contacts_line, contacts_path);
      expect(contacts_in, contacts_line, contacts_path, "ITEM: BOX BOUNDS");
      for (unsigned int a = 0; a < 3; ++a)
        if (!read_line(contacts_in, line, contacts_line))
          fail(contacts_path, contacts_line, "ends inside the box bounds");
      const auto entries = item_words(
        expect(contacts_in, contacts_line, contacts_path, "ITEM: ENTRIES"),
        "ITEM: ENTRIES");
      if (entries.size() != 12)
        fail(contacts_path,
             contacts_line,
             "expected the 12 columns of pair/gran/local pos id force");
      frame.contacts.clear();
      double values[12];
      for (long e = 0; e < n_entries; ++e)
      {
        if (!read_line(contacts_in, line, contacts_line))
          fail(contacts_path, contacts_line, "ends inside the entries");
        std::istringstream in(line);
        for (double &v : values)
          if (!(in >> v) || !std::isfinite(v))
            fail(contacts_path, contacts_line, "expected 12 finite numbers");
        const long id1 = std::lround(values[6]), id2 = std::lround(values[7]);
        const auto place = [&](const long id)
        {
          if (id < 1 || static_cast<std::size_t>(id) >= index_of_id.size()
              || index_of_id[id] < 0)
            fail(contacts_path,
                 contacts_line,
                 "atom " + std::to_string(id) + " is not in the grains' frame");
          return static_cast<unsigned int>(index_of_id[id]);
        };
        Contact c;
        c.i     = place(id1);
        c.j     = static_cast<int>(place(id2));
        c.force = {values[9], values[10], values[11]};
        // x_i - x_j, the minimum image across the periodic directions
        Vector3 branch{values[0] - values[3],
                       values[1] - values[4],
                       values[2] - values[5]};
        for (unsigned int a = 0; a < 3; ++a)
        {
          const double L = frame.box[a][1] - frame.box[a][0];
          branch[a] -= L * std::round(branch[a] / L);
        }
        c.branch = branch;
        frame.contacts.push_back(c);
      }
      return true;
    }
  } // namespace dem
} // namespace grainflow
