// Mesh input and curved boundaries: the gmsh drum cross-section with a polar
// manifold on its wall stays on the circle under refinement, and its area
// converges to pi R^2.
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <grainflow/geometry/mesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

TEST(Mesh, GmshDrumWallFollowsTheCircle)
{
  using namespace dealii;
  const double R              = 0.036;
  double       previous_error = 1e300;
  for (unsigned int level = 0; level < 4; ++level)
  {
    Triangulation<2> serial;
    const auto       names
      = grainflow::geometry::read_gmsh_mesh(std::string(GRAINFLOW_SOURCE_DIR)
                                              + "/meshes/drum_disk.msh",
                                            "Mesh file",
                                            serial);
    ASSERT_EQ(names.count("wall"), 1u);
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    tria.copy_triangulation(serial);
    grainflow::geometry::attach_circular_boundary(tria,
                                                  names.at("wall"),
                                                  Point<2>());
    tria.refine_global(level);

    double max_radius_error = 0.;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->at_boundary(f))
          for (const auto v : cell->face(f)->vertex_indices())
            max_radius_error
              = std::max(max_radius_error,
                         std::abs(cell->face(f)->vertex(v).norm() - R));
    EXPECT_LT(max_radius_error, 1e-12 * R) << "level " << level;

    // area with a quadratic mapping
    const MappingQ<2>   mapping(2);
    const QGauss<2>     quadrature(3);
    const FE_Nothing<2> fe;
    FEValues<2>         fe_values(mapping, fe, quadrature, update_JxW_values);
    double              area = 0.;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fe_values.reinit(cell);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          area += fe_values.JxW(q);
      }
    area               = Utilities::MPI::sum(area, MPI_COMM_WORLD);
    const double error = std::abs(area - M_PI * R * R) / (M_PI * R * R);
    std::cout << "drum disk level " << level << ": "
              << tria.n_global_active_cells() << " cells, relative area error "
              << error << std::endl;
    EXPECT_LT(error, previous_error / 8.) << "level " << level;
    previous_error = error;
  }
}
