// The ALE mesh of the drum's free surface (issue 4, FreeSurfaceMesh): the
// kinematic condition moves the surface with the material, the contact
// points slide along the wall, the interior follows by harmonic extension,
// and the granular area is conserved.
#include <grainflow/flow/free_surface_mesh.h>
#include <grainflow/geometry/mesh.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>

using namespace grainflow;

namespace
{
  constexpr double R = 0.036;

  /// the half-full drum of meshes/rotating_drum.geo with a level surface,
  /// refined once (about 300 cells)
  void
  make_drum(dealii::parallel::distributed::Triangulation<2> &tria,
            geometry::BoundaryNames                         &names)
  {
    // one file per run size: the 1- and 2-rank tests may run at once
    const std::string file
      = std::string(GRAINFLOW_TEST_OUTPUT) + "/free_surface_drum_"
        + std::to_string(
          dealii::Utilities::MPI::n_mpi_processes(tria.get_communicator()))
        + ".msh";
    if (dealii::Utilities::MPI::this_mpi_process(tria.get_communicator()) == 0)
    {
      std::ostringstream command;
      command << "gmsh -2 -v 0 -setnumber R " << R
              << " -setnumber c 0 -setnumber theta 0 -setnumber n 6 '"
              << GRAINFLOW_SOURCE_DIR
              << "/meshes/rotating_drum.geo' -format msh41 -o '" << file
              << "' > /dev/null 2>&1";
      ASSERT_EQ(std::system(command.str().c_str()), 0);
    }
    MPI_Barrier(tria.get_communicator());
    dealii::Triangulation<2> serial;
    names = geometry::read_gmsh_mesh(file, "test", serial);
    tria.copy_triangulation(serial);
    geometry::attach_circular_boundary(tria,
                                       names.at("wall"),
                                       dealii::Point<2>());
    tria.refine_global(1);
  }

  /// u = Omega e_z x x, or a uniform velocity
  class Velocity : public dealii::Function<2>
  {
  public:
    Velocity(const double omega, const dealii::Tensor<1, 2> &uniform)
        : dealii::Function<2>(2)
        , omega(omega)
        , uniform(uniform)
    {
    }
    void
    vector_value(const dealii::Point<2> &p,
                 dealii::Vector<double> &u) const override
    {
      u[0] = -omega * p[1] + uniform[0];
      u[1] = omega * p[0] + uniform[1];
    }

  private:
    const double               omega;
    const dealii::Tensor<1, 2> uniform;
  };

  double
  smallest_cell(const dealii::parallel::distributed::Triangulation<2> &tria)
  {
    double smallest = std::numeric_limits<double>::max();
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        smallest = std::min(smallest, cell->measure());
    return dealii::Utilities::MPI::min(smallest, tria.get_communicator());
  }
  /// the drum's mesh and its free-surface motion
  class FreeSurfaceMesh : public ::testing::Test
  {
  protected:
    FreeSurfaceMesh()
        : tria(MPI_COMM_WORLD)
    {
      make_drum(tria, names);
      mesh = std::make_unique<flow::FreeSurfaceMesh>(tria,
                                                     names.at("surface"),
                                                     names.at("wall"),
                                                     dealii::Point<2>(),
                                                     R);
    }
    dealii::parallel::distributed::Triangulation<2> tria;
    geometry::BoundaryNames                         names;
    std::unique_ptr<flow::FreeSurfaceMesh>          mesh;
  };
} // namespace



TEST_F(FreeSurfaceMesh, SolidBodyRotationTiltsTheSurfaceAndKeepsTheArea)
{
  // the bed turned rigidly by 30 degrees (the drum's dynamic angle) in 50
  // steps: the surface must turn by as much and stay straight, the area
  // stay pi R^2 / 2
  const double       area0 = mesh->area(), cell0 = smallest_cell(tria);
  const double       omega = 1., turn = 30. * M_PI / 180.;
  const unsigned int steps = 50;
  const Velocity     rotation(omega, dealii::Tensor<1, 2>());
  for (unsigned int k = 0; k < steps; ++k)
    mesh->advance(rotation, turn / omega / steps);
  const auto   line  = mesh->surface_line();
  const double angle = line.angle, worst = line.straightness;
  const double area = mesh->area();
  std::cout << "free surface: " << tria.n_global_active_cells()
            << " cells; after 30 deg of rigid rotation the surface at "
            << angle * 180. / M_PI << " deg, straight to " << worst / R
            << " R; area " << area << " m^2 (drift " << (area - area0) / area0
            << ", half disc " << 0.5 * M_PI * R * R << "); smallest cell "
            << smallest_cell(tria) / cell0 << " of its start" << std::endl;
  EXPECT_NEAR(angle, turn, 1e-3);
  EXPECT_LT(worst, 1e-4 * R);
  EXPECT_LT(std::abs(area - area0), 1e-4 * area0);
  EXPECT_NEAR(area0, 0.5 * M_PI * R * R, 1e-4 * area0);
  EXPECT_GT(smallest_cell(tria), 0.3 * cell0);
}



TEST_F(FreeSurfaceMesh, FlowAlongTheSurfaceMovesNothing)
{
  // a uniform flow along the level surface: u . n = 0 there and at the
  // contact points, so no vertex moves
  const Velocity along(0., dealii::Tensor<1, 2>({0.1, 0.}));
  double         largest = 0.;
  for (unsigned int k = 0; k < 5; ++k)
    largest = std::max(largest, mesh->advance(along, 0.01));
  EXPECT_LT(largest, 1e-14 * R);
}
