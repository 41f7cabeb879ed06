// The ALE mesh of the drum's free surface (FreeSurfaceMesh): the
// kinematic condition moves the surface with the material, the contact
// points slide along the wall, the interior follows by harmonic extension,
// and the granular area is conserved; phi transported on that mesh
// (TransportSolver::mesh_moved, MeshRelativeFlowField) keeps its mass and
// its shape.
#include <grainflow/flow/free_surface_mesh.h>
#include <grainflow/geometry/mesh.h>
#include <grainflow/transport/flow_field.h>

#include "common/prescribed_flow_cases.h"
#include "common/transport_case.h"

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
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
    tria.repartition();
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
    // no automatic repartitioning, as the Simulator's: the moved mesh can
    // be refined (FreeSurfaceMesh::mesh_refined)
    FreeSurfaceMesh()
        : tria(MPI_COMM_WORLD,
               dealii::Triangulation<2>::none,
               dealii::parallel::distributed::Triangulation<
                 2>::no_automatic_repartitioning)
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



TEST_F(FreeSurfaceMesh, RefinedMeshIsTheMovedMesh)
{
  // the bed turned rigidly by 30 degrees, then every cell refined (mesh
  // sequencing): the new surface vertices lie on the old straight faces,
  // the new wall vertices on the circle, on every rank's cells (owned and
  // ghost: no cell may come back unmoved from the coarse mesh), the area
  // is the moved mesh's, and the refined mesh moves on
  const Velocity rotation(1., dealii::Tensor<1, 2>());
  const double   turn = 30. * M_PI / 180.;
  for (unsigned int k = 0; k < 50; ++k)
    mesh->advance(rotation, turn / 50.);
  const auto         before      = mesh->surface_line();
  const double       area_before = mesh->area();
  const unsigned int cells       = tria.n_global_active_cells();

  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
      cell->set_refine_flag();
  tria.execute_coarsening_and_refinement();
  mesh->mesh_refined();

  const auto                 after = mesh->surface_line();
  const dealii::Tensor<1, 2> t(
    {std::cos(before.angle), std::sin(before.angle)});
  const dealii::Tensor<1, 2> n({-t[1], t[0]});
  double                     off_surface = 0., off_wall = 0.;
  for (const auto &cell : tria.active_cell_iterators())
    if (!cell->is_artificial())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          for (const unsigned int v : cell->face(f)->vertex_indices())
          {
            const dealii::Point<2> &x = cell->face(f)->vertex(v);
            if (cell->face(f)->boundary_id() == names.at("wall"))
              off_wall = std::max(off_wall, std::abs(x.norm() - R));
            else
              off_surface
                = std::max(off_surface,
                           std::abs(before.height((x - before.centre) * t)
                                    - (x - before.centre) * n));
          }
  off_surface = dealii::Utilities::MPI::max(off_surface, MPI_COMM_WORLD);
  off_wall    = dealii::Utilities::MPI::max(off_wall, MPI_COMM_WORLD);
  const double area_after = mesh->area();
  std::cout << "refined moved mesh: " << cells << " -> "
            << tria.n_global_active_cells() << " cells, surface vertices "
            << before.vertices.size() << " -> " << after.vertices.size()
            << ", off the old surface " << off_surface / R
            << " R, off the circle " << off_wall / R << " R, area change "
            << area_after / area_before - 1. << std::endl;
  EXPECT_EQ(tria.n_global_active_cells(), 4 * cells);
  EXPECT_EQ(after.vertices.size(), 2 * before.vertices.size() - 1);
  EXPECT_LT(off_surface, 1e-12 * R);
  EXPECT_LT(off_wall, 1e-12 * R);
  EXPECT_NEAR(after.angle, before.angle, 1e-6);
  // the Q2 mapping of the coarse wall cells against the finer ones
  EXPECT_LT(std::abs(area_after / area_before - 1.), 1e-5);

  // and on: another 10 degrees of rigid rotation on the refined mesh
  for (unsigned int k = 0; k < 20; ++k)
    mesh->advance(rotation, 10. * M_PI / 180. / 20.);
  EXPECT_NEAR(mesh->surface_line().angle, 40. * M_PI / 180., 1e-3);
  EXPECT_LT(std::abs(mesh->area() / area_after - 1.), 1e-5);
}



TEST_F(FreeSurfaceMesh, SurfaceLineKnowsTheSurfaceBetweenItsVertices)
{
  // the level surface bowed up by A cos(pi x / 2R) and tilted by 0.1: the
  // line's height h(xi) must give every surface vertex's height above it
  // (each vertex once, on every rank) and the straight face between two
  // neighbours at their middle
  const double      A = 0.05 * R;
  std::vector<bool> moved(tria.n_vertices(), false);
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary()
          && cell->face(f)->boundary_id() == names.at("surface"))
        for (const unsigned int v : cell->face(f)->vertex_indices())
          if (!moved[cell->face(f)->vertex_index(v)])
          {
            moved[cell->face(f)->vertex_index(v)] = true;
            dealii::Point<2> &x                   = cell->face(f)->vertex(v);
            x[1] += A * std::cos(0.5 * M_PI * x[0] / R) + 0.1 * x[0];
          }
  const auto                 line = mesh->surface_line();
  const dealii::Tensor<1, 2> t({std::cos(line.angle), std::sin(line.angle)});
  const dealii::Tensor<1, 2> n({-t[1], t[0]});
  const auto                 height_at = [&](const dealii::Point<2> &x)
  {
    return std::make_pair((x - line.centre) * t, (x - line.centre) * n);
  };

  std::cout << "bowed surface: " << line.vertices.size() << " vertices, angle "
            << line.angle << " rad, straight to " << line.straightness / A
            << " A" << std::endl;
  // an open polyline: one vertex more than it has faces
  unsigned int faces = 0;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const unsigned int f : cell->face_indices())
        faces += cell->face(f)->at_boundary()
                 && cell->face(f)->boundary_id() == names.at("surface");
  EXPECT_EQ(line.vertices.size(),
            dealii::Utilities::MPI::sum(faces, MPI_COMM_WORLD) + 1);
  // the bow of A about a line of slope about 0.1 (the fit takes part of
  // the bow into the line's offset)
  EXPECT_NEAR(std::tan(line.angle), 0.1, 0.01);
  EXPECT_GT(line.straightness, 0.4 * A);
  EXPECT_LT(line.straightness, A);
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary()
            && cell->face(f)->boundary_id() == names.at("surface"))
        {
          const auto a = height_at(cell->face(f)->vertex(0)),
                     b = height_at(cell->face(f)->vertex(1));
          EXPECT_NEAR(line.height(a.first), a.second, 1e-12 * R);
          EXPECT_NEAR(line.height(b.first), b.second, 1e-12 * R);
          EXPECT_NEAR(line.height(0.5 * (a.first + b.first)),
                      0.5 * (a.second + b.second),
                      1e-12 * R);
        }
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



TEST_F(FreeSurfaceMesh, SurfaceAdvectionRateIsSpeedOverTheShortestFace)
{
  // |u . t| / L: a uniform 0.1 m/s along the level surface gives 0.1 over
  // the shortest surface face; a rigid rotation is normal to the level
  // surface (u . t = -Omega y = 0 there); a flow across it counts only its
  // part along the surface
  double shortest = std::numeric_limits<double>::max();
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary()
            && cell->face(f)->boundary_id() == names.at("surface"))
          shortest = std::min(shortest, cell->face(f)->measure());
  shortest          = dealii::Utilities::MPI::min(shortest, MPI_COMM_WORLD);
  const double rate = mesh->surface_advection_rate(
    Velocity(0., dealii::Tensor<1, 2>({0.1, 0.})));
  std::cout << "surface advection rate " << rate << " 1/s, shortest face "
            << shortest / R << " R" << std::endl;
  EXPECT_NEAR(rate, 0.1 / shortest, 1e-12 * rate);
  EXPECT_LT(mesh->surface_advection_rate(Velocity(2., dealii::Tensor<1, 2>())),
            1e-12 * rate);
  EXPECT_NEAR(mesh->surface_advection_rate(
                Velocity(0., dealii::Tensor<1, 2>({0.1, 0.3}))),
              rate,
              1e-12 * rate);
}



namespace
{
  /// phi_0 + a Gaussian bump of amplitude a about `centre`, turned by
  /// `angle` about the origin
  class TurnedBump : public dealii::Function<2>
  {
  public:
    TurnedBump(const double phi_0, const double a, const double angle)
        : phi_0(phi_0)
        , a(a)
        , angle(angle)
    {
    }
    double
    value(const dealii::Point<2> &p, const unsigned int = 0) const override
    {
      // back to where the point was before the turn
      const dealii::Point<2> q(std::cos(angle) * p[0] + std::sin(angle) * p[1],
                               -std::sin(angle) * p[0]
                                 + std::cos(angle) * p[1]);
      const dealii::Point<2> centre(0.012, -0.012);
      return phi_0 + a * std::exp(-q.distance_square(centre) / (0.006 * 0.006));
    }

  private:
    const double phi_0, a, angle;
  };

  struct AleResult
  {
    double mass_change, l2_error, lower, upper;
  };

  /// phi_0 (TurnedBump(phi_0, a, 0)) carried by the bed's rigid rotation
  /// through 30 degrees in `steps` steps of the moving mesh: the surface
  /// vertices move by u . n only and the interior by the harmonic
  /// extension, so the cells do not turn with the grains and u - w is not
  /// zero
  AleResult
  turn_on_moving_mesh(const double a, const unsigned int steps)
  {
    geometry::BoundaryNames           names;
    grainflow::testing::TransportCase c(
      grainflow::testing::gravity_partition_parameters(0., 0., 1),
      [&](auto &tria)
      {
        make_drum(tria, names);
      },
      dealii::Tensor<1, 2>({0., -1.}));
    flow::FreeSurfaceMesh mesh(c.triangulation,
                               names.at("surface"),
                               names.at("wall"),
                               dealii::Point<2>(),
                               R);
    const double          omega = 1., turn = 30. * M_PI / 180.,
                 dt = turn / omega / steps;
    const auto rotation
      = std::make_shared<Velocity>(omega, dealii::Tensor<1, 2>());
    const transport::PrescribedFlowField<2>   flow(rotation, nullptr, nullptr);
    const transport::MeshRelativeFlowField<2> relative(flow,
                                                       mesh.dof_handler(),
                                                       mesh.mesh_velocity());
    c.solver->set_concentration(TurnedBump(0.5, a, 0.));
    const double mass_0 = c.solver->total_mass();
    for (unsigned int k = 0; k < steps; ++k)
    {
      c.solver->prepare_for_mesh_motion();
      mesh.advance(*rotation, dt);
      // the operator on the mesh at the step's middle, the masses linear
      // between its ends, then the geometry of the new mesh
      mesh.mid_step_mapping(c.mapping, dealii::MappingQ<2>(1));
      c.solver->mesh_moved(dealii::MappingQ<2>(1), k * dt, (k + 1) * dt);
      c.solver->set_flow(relative);
      c.run_to((k + 1) * dt);
      c.mapping.initialize(dealii::MappingQ<2>(1), c.triangulation);
      c.solver->mesh_motion_finished();
    }
    const auto bounds = c.solver->bounds();
    return {(c.solver->total_mass() - mass_0) / mass_0,
            c.solver->l2_error(TurnedBump(0.5, a, turn)),
            bounds.first,
            bounds.second};
  }
} // namespace



TEST(AleTransport, UniformPhiStaysUniformAndMassIsKept)
{
  // the ALE form of T1 for a uniform phi: each cell's mass follows its
  // volume change (mesh_moved) and the div w of u - w undoes it
  const AleResult r = turn_on_moving_mesh(0., 50);
  std::cout << "ALE transport, uniform phi over 30 degrees: mass change "
            << r.mass_change << ", phi in [" << r.lower << ", " << r.upper
            << "]" << std::endl;
  EXPECT_LT(std::abs(r.mass_change), 1e-13);
  // measured 8.3e-4 (what the wall's w . n leaks at the middle of the step);
  // taken on the new mesh instead of the middle one: 0.25
  EXPECT_NEAR(r.lower, 0.5, 1e-3);
  EXPECT_NEAR(r.upper, 0.5, 1e-3);
}



TEST(AleTransport, BumpTurnsWithTheBed)
{
  const AleResult coarse = turn_on_moving_mesh(0.4, 50);
  std::cout << "ALE transport, bump over 30 degrees: mass change "
            << coarse.mass_change << ", L2 error " << coarse.l2_error
            << std::endl;
  EXPECT_LT(std::abs(coarse.mass_change), 1e-13);
  EXPECT_GE(coarse.lower, 0.);
  EXPECT_LE(coarse.upper, 1.);
  // the bump's L2 norm is a s sqrt(pi/2) = 3.0e-3; its error after the turn
  // was 1.0e-5 (0.3 %) when measured, 8.9e-4 with the step on the new mesh
  const double norm = 0.4 * 0.006 * std::sqrt(M_PI / 2.);
  EXPECT_LT(coarse.l2_error, 0.01 * norm);
}
