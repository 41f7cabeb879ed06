// F5: the same case on 2 MPI ranks and on 1 rank (each rank solving it alone
// on MPI_COMM_SELF) gives the same numbers to solver tolerance.
#include <deal.II/base/mpi.h>

#include "common/run_case.h"

#include <gtest/gtest.h>

#include <iostream>
#include <utility>

using grainflow::testing::make_case;
using grainflow::testing::set_entry;

namespace
{
  /// `prm` with `overrides` on the 2 ranks together, then on each rank
  /// alone (MPI_COMM_SELF), each serial run writing its own files
  std::pair<grainflow::simulator::RunSummary, grainflow::simulator::RunSummary>
  run_on_two_ranks_and_alone(const std::string &prm,
                             const std::string &overrides)
  {
    auto parallel = make_case(prm, overrides, MPI_COMM_WORLD)->run();
    const std::string own_output
      = std::string(GRAINFLOW_TEST_OUTPUT) + "/serial_"
        + std::to_string(
          dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD));
    auto serial
      = make_case(prm,
                  overrides + set_entry("Output/Directory", own_output),
                  MPI_COMM_SELF)
          ->run();
    return {std::move(parallel), std::move(serial)};
  }



  void
  compare_ranks(const std::string &prm,
                const std::string &overrides,
                const double       x_extent)
  {
    ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u)
      << "run this test with mpirun -np 2";
    auto       parallel = make_case(prm, overrides, MPI_COMM_WORLD);
    auto       serial   = make_case(prm, overrides, MPI_COMM_SELF);
    const auto p        = parallel->run();
    const auto s        = serial->run();

    std::vector<dealii::Point<2>> points;
    for (unsigned int i = 0; i <= 50; ++i)
      points.emplace_back(x_extent * ((17 * i) % 51) / 50., 0.0008 * i);
    const auto pv    = parallel->flow_solver().point_values(points);
    const auto sv    = serial->flow_solver().point_values(points);
    double     max_u = 0., max_du = 0., max_p = 0., max_dp = 0.;
    for (unsigned int i = 0; i < points.size(); ++i)
    {
      max_u  = std::max(max_u, pv[i].velocity.norm());
      max_du = std::max(max_du, (pv[i].velocity - sv[i].velocity).norm());
      max_p  = std::max(max_p, std::abs(pv[i].pressure));
      max_dp = std::max(max_dp, std::abs(pv[i].pressure - sv[i].pressure));
    }
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::cout << "F5: " << prm
                << ": max |u_2 - u_1| / max|u| = " << max_du / max_u
                << ", max |p_2 - p_1| / max|p| = " << max_dp / max_p
                << ", errors (2 ranks / 1 rank) u L2 " << p.errors->velocity_l2
                << " / " << s.errors->velocity_l2 << std::endl;
    EXPECT_LT(max_du / max_u, 1e-6);
    EXPECT_LT(max_dp / max_p, 1e-6);
    EXPECT_NEAR(p.errors->velocity_l2,
                s.errors->velocity_l2,
                1e-6 * s.errors->velocity_l2);
    EXPECT_EQ(p.n_dofs, s.n_dofs);
  }
} // namespace

TEST(F5, InclinedChuteOneAndTwoRanks)
{
  compare_ranks("prm/inclined_chute.prm",
                set_entry("Scene/Refinement level", "3"),
                0.);
}

TEST(F5, ManufacturedFlowOneAndTwoRanks)
{
  compare_ranks("prm/manufactured_flow.prm",
                set_entry("Scene/Refinement level", "2"),
                0.04);
}



TEST(TransportParallel, SegregatingChuteOnTwoRanksEqualsOneRank)
{
  // S3 + K2 on the coupled chute: the face fluxes between ranks, the K2
  // upwind solve, the diffusion solves and the flow re-solves
  ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u)
    << "run this test with mpirun -np 2";
  const std::string prm = "prm/size_segregation_chute.prm";
  // sigma_k refreshed between flow solves too (its K2 solve on 2 ranks
  // needs the true residual in GMRES's stopping test: doc/transport.md)
  const std::string overrides = set_entry("Time stepping/End time", "0.5");
  const auto        p = make_case(prm, overrides, MPI_COMM_WORLD)->run();
  const auto        s = make_case(prm, overrides, MPI_COMM_SELF)->run();
  EXPECT_EQ(p.n_transport_steps, s.n_transport_steps);
  EXPECT_EQ(p.n_flow_solves, s.n_flow_solves);
  const auto &a = p.segregation.back(), &b = s.segregation.back();
  std::cout << "transport on 2 ranks / 1 rank: S " << a.segregation_index
            << " / " << b.segregation_index << ", mass " << a.mass << " / "
            << b.mass << ", large-grain centre " << p.final_centres.first
            << " / " << s.final_centres.first << std::endl;
  EXPECT_NEAR(a.segregation_index, b.segregation_index, 1e-8);
  EXPECT_NEAR(a.mass, b.mass, 1e-12 * b.mass);
  EXPECT_NEAR(p.final_centres.first, s.final_centres.first, 1e-9);
}



TEST(TransportParallel, KinematicDrumOnTwoRanksEqualsOneRank)
{
  // D2 in the kinematic mode: the gmsh mesh made on rank 0 and read by all,
  // the curved-wall mapping, the oblique window and the radial moments
  ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u)
    << "run this test with mpirun -np 2";
  const std::string prm       = "prm/drum_size_segregation.prm";
  const std::string overrides = set_entry("Time stepping/End time", "1")
                                + set_entry("Scene/Refinement level", "0");
  const auto [p, s] = run_on_two_ranks_and_alone(prm, overrides);
  const auto &a = p.segregation.back(), &b = s.segregation.back();
  std::cout << "drum on 2 ranks / 1 rank: steps " << p.n_transport_steps
            << " / " << s.n_transport_steps << ", S " << a.segregation_index
            << " / " << b.segregation_index << ", mean r^2 of species 0 "
            << a.radial_moments.first << " / " << b.radial_moments.first
            << std::endl;
  EXPECT_EQ(p.n_transport_steps, s.n_transport_steps);
  EXPECT_EQ(p.segregation.size(), s.segregation.size());
  EXPECT_NEAR(a.segregation_index, b.segregation_index, 1e-8);
  EXPECT_NEAR(a.mass, b.mass, 1e-12 * b.mass);
  EXPECT_NEAR(a.radial_moments.first, b.radial_moments.first, 1e-12);
  EXPECT_NEAR(a.radial_moments.second, b.radial_moments.second, 1e-12);
}



namespace
{
  /// D1 in the full mode with `overrides` on 2 ranks and on 1: both runs'
  /// summaries and max |u_2 - u_1| / max |u| at points across the bed
  struct FullDrums
  {
    grainflow::simulator::RunSummary parallel, serial;
    double                           velocity_difference;
  };
  FullDrums
  run_full_drums(const std::string &overrides)
  {
    const std::string prm      = "prm/drum_flow.prm";
    auto              parallel = make_case(prm, overrides, MPI_COMM_WORLD);
    auto              serial   = make_case(
      prm,
      overrides
        + set_entry("Output/Directory",
                    std::string(GRAINFLOW_TEST_OUTPUT) + "/serial_drum_"
                      + std::to_string(dealii::Utilities::MPI::this_mpi_process(
                        MPI_COMM_WORLD))),
      MPI_COMM_SELF);
    FullDrums                     drums{parallel->run(), serial->run(), 0.};
    std::vector<dealii::Point<2>> points;
    for (unsigned int i = 0; i < 20; ++i)
      points.emplace_back(-0.015 + 0.0015 * i, -0.025 + 0.001 * i);
    const auto pv    = parallel->flow_solver().point_values(points);
    const auto sv    = serial->flow_solver().point_values(points);
    double     max_u = 0., max_du = 0.;
    for (unsigned int i = 0; i < points.size(); ++i)
    {
      max_u  = std::max(max_u, sv[i].velocity.norm());
      max_du = std::max(max_du, (pv[i].velocity - sv[i].velocity).norm());
    }
    drums.velocity_difference = max_du / max_u;
    const auto &a             = drums.parallel.free_surface.back(),
               &b             = drums.serial.free_surface.back();
    std::cout << "full drum on 2 ranks / 1 rank: " << drums.parallel.n_cells
              << " / " << drums.serial.n_cells << " cells, steps "
              << drums.parallel.n_time_steps << " / "
              << drums.serial.n_time_steps << ", angle " << a.angle << " / "
              << b.angle << " deg, area " << a.area << " / " << b.area
              << " m^2, wall slip " << a.wall_slip << " / " << b.wall_slip
              << " m/s, max |u_2 - u_1| / max |u| = "
              << drums.velocity_difference << std::endl;
    return drums;
  }

  /// the two runs' last free-surface samples agree
  void
  expect_same_surface(const FullDrums &drums)
  {
    const auto &a = drums.parallel.free_surface.back(),
               &b = drums.serial.free_surface.back();
    EXPECT_EQ(drums.parallel.n_time_steps, drums.serial.n_time_steps);
    EXPECT_NEAR(a.angle, b.angle, 1e-6);
    EXPECT_NEAR(a.area, b.area, 1e-10 * b.area);
    EXPECT_NEAR(a.peak_surface_speed, b.peak_surface_speed, 1e-6);
    EXPECT_LT(drums.velocity_difference, 1e-5);
  }
} // namespace



TEST(DrumFlowParallel, FullDrumOnTwoRanksEqualsOneRank)
{
  // D1 in the full mode: the distributed direct solver, the free surface
  // moved from the velocity of both ranks' cells, the contact points and
  // the harmonic extension across the partition; with a Coulomb wall (the
  // no-slip wall is in the test below): the normal-flux constraints on the
  // partition's wall and the sparsity rebuilt on every rank as they change
  ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u)
    << "run this test with mpirun -np 2";
  const auto drums = run_full_drums(
    set_entry("Scene/Rotating drum/Cells along radius", "3")
    + set_entry("Scene/Rotating drum/Wall condition", "Coulomb")
    + set_entry("Scene/Rotating drum/Wall friction", "0.3")
    + set_entry("Time stepping/End time", "0.2"));
  expect_same_surface(drums);
  EXPECT_GT(drums.serial.free_surface.back().wall_slip, 0.);
  EXPECT_NEAR(drums.parallel.free_surface.back().wall_slip,
              drums.serial.free_surface.back().wall_slip,
              1e-8);
}



TEST(DrumFlowParallel, MeshSequencingOnTwoRanksEqualsOneRank)
{
  // Time stepping/Steady-state refinements with the no-slip wall: the
  // tolerance is met at the second step on purpose (the start-up's change
  // is 0.07-0.19 per step), the mesh refined there, and the run goes on on
  // 864 cells: the flow's solution transfer and the moved mesh's refinement
  // across the partition. With the viscosity cap at 1e3 Pa s: the first
  // step's change is 0.083, the second's 0.074 (at the shipped 1e5 the
  // first is already 0.070, and the changes grow after it)
  ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u)
    << "run this test with mpirun -np 2";
  const auto drums = run_full_drums(
    set_entry("Scene/Rotating drum/Cells along radius", "3")
    + set_entry("Rheology/Regularisation/Maximum viscosity", "1e3")
    + set_entry("Time stepping/Steady-state tolerance", "0.08")
    + set_entry("Time stepping/Steady-state refinements", "1")
    + set_entry("Time stepping/End time", "0.06"));
  for (const auto *s : {&drums.parallel, &drums.serial})
  {
    ASSERT_EQ(s->mesh_stages.size(), 2u);
    EXPECT_EQ(s->mesh_stages[0].n_cells, 216u);
    EXPECT_EQ(s->mesh_stages[0].n_time_steps, 2u);
    EXPECT_EQ(s->mesh_stages[1].n_cells, 864u);
    EXPECT_EQ(s->n_cells, 864u);
    EXPECT_NEAR(s->mesh_stages[1].time, 0.06, 1e-12);
  }
  expect_same_surface(drums);
}



TEST(DrumFlowParallel, FullDrumSegregationOnTwoRanksEqualsOneRank)
{
  // D2 on the moving mesh: the moments and the mid-step mapping of the
  // ALE transport, the surface's recirculation and the phi div u_h balance
  // (global sums) across the partition
  ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u)
    << "run this test with mpirun -np 2";
  const std::string prm = "prm/drum_size_segregation_full.prm";
  const std::string overrides
    = set_entry("Scene/Rotating drum/Cells along radius", "3")
      + set_entry("Time stepping/End time", "0.2")
      + set_entry("Output/Sampling interval", "0.05");
  const auto [p, s] = run_on_two_ranks_and_alone(prm, overrides);
  const auto &a = p.segregation.back(), &b = s.segregation.back();
  std::cout << "full drum segregation on 2 ranks / 1 rank: transport steps "
            << p.n_transport_steps << " / " << s.n_transport_steps << ", S "
            << a.segregation_index << " / " << b.segregation_index
            << ", mean r^2 of species 0 " << a.radial_moments.first << " / "
            << b.radial_moments.first << ", mass " << a.mass << " / " << b.mass
            << std::endl;
  EXPECT_EQ(p.n_transport_steps, s.n_transport_steps);
  EXPECT_NEAR(a.mass, b.mass, 1e-12 * b.mass);
  EXPECT_NEAR(a.segregation_index, b.segregation_index, 1e-8);
  EXPECT_NEAR(a.radial_moments.first,
              b.radial_moments.first,
              1e-10 * b.radial_moments.first);
  EXPECT_NEAR(a.radial_moments.second,
              b.radial_moments.second,
              1e-10 * b.radial_moments.second);
}
