#ifndef grainflow_geometry_mesh_h
#define grainflow_geometry_mesh_h

#include <deal.II/grid/tria.h>

#include <grainflow/geometry/boundary_conditions.h>

#include <string>

namespace grainflow
{
  namespace geometry
  {
    /**
     * Read a gmsh .msh file (format 2.2 or 4.1, ASCII) with deal.II's GridIn
     * and return its physical names of boundary entities mapped to the
     * boundary ids GridIn gave the faces. `entry` is the parameter that named
     * the file, for error messages.
     */
    template <int dim>
    BoundaryNames
    read_gmsh_mesh(const std::string          &file_name,
                   const std::string          &entry,
                   dealii::Triangulation<dim> &triangulation);

    /**
     * A rectangle [0, width] x [0, height] of n_x by n_y cells with the
     * boundaries named "left", "right", "bottom" (y = 0) and "top" (y =
     * height).
     */
    template <int dim>
    BoundaryNames
    make_rectangle(const double                width,
                   const double                height,
                   const unsigned int          n_x,
                   const unsigned int          n_y,
                   dealii::Triangulation<dim> &triangulation);

    /**
     * A strip one cell wide: [0, a height/n_y] x [0, height] of n_y cells
     * with aspect ratio a (1: square), for flows that are uniform along x
     * and periodic in it, so that the cost scales with the resolution across
     * the flow only. Long cells (a > 1) relax the explicit transport step,
     * which the flow along the strip sets.
     */
    template <int dim>
    BoundaryNames
    make_strip(const double                height,
               const unsigned int          n_y,
               dealii::Triangulation<dim> &triangulation,
               const double                aspect_ratio = 1.);

    /**
     * Make the faces on `boundary` follow the circle (sphere) around `center`
     * under refinement: a PolarManifold on those faces and a
     * TransfiniteInterpolationManifold on all cells, so that cells next to
     * the wall stay well shaped (as in deal.II step-65). Call it on the
     * coarse mesh, before refinement.
     */
    template <int dim>
    void
    attach_circular_boundary(dealii::Triangulation<dim>      &triangulation,
                             const dealii::types::boundary_id boundary,
                             const dealii::Point<dim>        &center);

    /**
     * The gmsh physical names of dimension `dim`-1 (boundary curves in 2D)
     * declared in a .msh file, with their tags.
     */
    BoundaryNames
    read_gmsh_physical_names(const std::string &file_name,
                             const unsigned int boundary_dimension);
  } // namespace geometry
} // namespace grainflow

#endif
