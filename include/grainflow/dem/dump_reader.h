#ifndef grainflow_dem_dump_reader_h
#define grainflow_dem_dump_reader_h

#include <grainflow/dem/dem_system.h>
#include <grainflow/dem/particles.h>

#include <array>
#include <fstream>
#include <string>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /// One sampled state of another DEM code (LIGGGHTS, LAMMPS): the grains
    /// and their contacts as grainflow's own sampling sees them
    struct DumpFrame
    {
      long                                 timestep = 0;
      std::array<std::array<double, 2>, 3> box{};
      Particles                            grains;
      /// i and j index `grains`; force on i, branch x_i - x_j (the
      /// minimum image across the periodic box)
      std::vector<Contact> contacts;
    };

    /**
     * Reads a LAMMPS-style `dump custom` of the grains (columns id type
     * radius x y z vx vy vz, any order, `ITEM: ATOMS` naming them) and a
     * `dump local` of their contacts from LIGGGHTS's `compute
     * pair/gran/local pos id force` (x1 y1 z1 x2 y2 z2 id1 id2 periodic fx
     * fy fz, the force on atom id1), frame by frame, the two files in step.
     * A grain of type t is species t - 1 when t - 1 < n_species, and a
     * frozen grain (the base, a wall) otherwise; `densities` gives each
     * species' (and the frozen grains') material density for the masses.
     * Throws InputError naming `entry`, the file and the line on any
     * defect.
     */
    class DumpReader
    {
    public:
      DumpReader(const std::string         &grains_file,
                 const std::string         &contacts_file,
                 const unsigned int         n_species,
                 const std::vector<double> &densities,
                 const std::string         &entry);

      /// the next frame into `frame`; false at the end of the dumps
      bool
      next(DumpFrame &frame);

    private:
      std::string         grains_path, contacts_path, entry;
      std::ifstream       grains_in, contacts_in;
      unsigned int        grains_line = 0, contacts_line = 0;
      unsigned int        n_species;
      std::vector<double> densities;
      /// the grain's place in the frame by its id
      std::vector<int> index_of_id;

      [[noreturn]] void
      fail(const std::string &path,
           const unsigned int line,
           const std::string &what) const;
    };
  } // namespace dem
} // namespace grainflow

#endif
