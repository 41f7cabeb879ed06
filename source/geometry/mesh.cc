#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/manifold_lib.h>

#include <grainflow/core/input_error.h>
#include <grainflow/geometry/mesh.h>

#include <fstream>
#include <set>
#include <sstream>

namespace grainflow
{
  namespace geometry
  {
    void
    require_boundary_names(const BoundaryNames            &names,
                           const std::vector<std::string> &required,
                           const std::string              &mesh_description,
                           const std::string              &entry)
    {
      std::string missing;
      for (const auto &name : required)
        if (names.find(name) == names.end())
          missing += (missing.empty() ? "'" : ", '") + name + "'";
      if (missing.empty())
        return;
      std::string present;
      for (const auto &[name, id] : names)
        present += (present.empty() ? "'" : ", '") + name + "'";
      throw InputError(entry,
                       mesh_description + " lacks the boundary name(s) "
                         + missing + " the scene needs (it has "
                         + (present.empty() ? "none" : present)
                         + "); give them as gmsh physical names");
    }



    BoundaryNames
    read_gmsh_physical_names(const std::string &file_name,
                             const unsigned int boundary_dimension)
    {
      std::ifstream in(file_name);
      std::string   line;
      BoundaryNames names;
      while (std::getline(in, line))
        if (line.rfind("$PhysicalNames", 0) == 0)
        {
          unsigned int n = 0;
          in >> n;
          for (unsigned int i = 0; i < n; ++i)
          {
            unsigned int entity_dimension, tag;
            in >> entity_dimension >> tag;
            std::getline(in, line);
            const auto first = line.find('"');
            const auto last  = line.rfind('"');
            if (first == std::string::npos || last <= first)
              continue;
            if (entity_dimension == boundary_dimension)
              names[line.substr(first + 1, last - first - 1)]
                = static_cast<dealii::types::boundary_id>(tag);
          }
          break;
        }
      return names;
    }



    template <int dim>
    BoundaryNames
    read_gmsh_mesh(const std::string          &file_name,
                   const std::string          &entry,
                   dealii::Triangulation<dim> &triangulation)
    {
      std::ifstream in(file_name);
      require_input(static_cast<bool>(in),
                    entry,
                    "cannot open mesh file '" + file_name + "'");
      dealii::GridIn<dim> grid_in;
      grid_in.attach_triangulation(triangulation);
      try
      {
        grid_in.read_msh(in);
      }
      catch (const dealii::ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        throw InputError(entry,
                         "cannot read gmsh mesh '" + file_name
                           + "': " + info.str());
      }

      // Keep only names whose tag is actually carried by a boundary face.
      std::set<dealii::types::boundary_id> ids;
      for (const auto &face : triangulation.active_face_iterators())
        if (face->at_boundary())
          ids.insert(face->boundary_id());
      BoundaryNames names;
      for (const auto &[name, id] :
           read_gmsh_physical_names(file_name, dim - 1))
        if (ids.count(id))
          names[name] = id;
      return names;
    }



    template <int dim>
    BoundaryNames
    make_rectangle(const double                width,
                   const double                height,
                   const unsigned int          n_x,
                   const unsigned int          n_y,
                   dealii::Triangulation<dim> &triangulation)
    {
      static_assert(dim == 2, "rectangles are two-dimensional");
      dealii::GridGenerator::subdivided_hyper_rectangle(
        triangulation,
        {n_x, n_y},
        dealii::Point<dim>(0., 0.),
        dealii::Point<dim>(width, height),
        /*colorize=*/true);
      // colorize: x = 0 -> 0, x = width -> 1, y = 0 -> 2, y = height -> 3
      return {{"left", 0}, {"right", 1}, {"bottom", 2}, {"top", 3}};
    }



    template <int dim>
    BoundaryNames
    make_strip(const double                height,
               const unsigned int          n_y,
               dealii::Triangulation<dim> &triangulation,
               const double                aspect_ratio)
    {
      return make_rectangle(aspect_ratio * height / n_y,
                            height,
                            1,
                            n_y,
                            triangulation);
    }



    template <int dim>
    void
    attach_circular_boundary(dealii::Triangulation<dim>      &triangulation,
                             const dealii::types::boundary_id boundary,
                             const dealii::Point<dim>        &center)
    {
      const dealii::types::manifold_id wall_manifold = 1, cell_manifold = 2;
      triangulation.set_all_manifold_ids(cell_manifold);
      for (const auto &face : triangulation.active_face_iterators())
        if (face->at_boundary() && face->boundary_id() == boundary)
          face->set_manifold_id(wall_manifold);
      triangulation.set_manifold(wall_manifold,
                                 dealii::PolarManifold<dim>(center));
      dealii::TransfiniteInterpolationManifold<dim> interior;
      interior.initialize(triangulation);
      triangulation.set_manifold(cell_manifold, interior);
    }



    template void
    attach_circular_boundary<2>(dealii::Triangulation<2> &,
                                const dealii::types::boundary_id,
                                const dealii::Point<2> &);
    template BoundaryNames
    read_gmsh_mesh<2>(const std::string &,
                      const std::string &,
                      dealii::Triangulation<2> &);
    template BoundaryNames
    make_rectangle<2>(const double,
                      const double,
                      const unsigned int,
                      const unsigned int,
                      dealii::Triangulation<2> &);
    template BoundaryNames
    make_strip<2>(const double,
                  const unsigned int,
                  dealii::Triangulation<2> &,
                  const double);
  } // namespace geometry
} // namespace grainflow
