// The DEM periodic chute end to end (VALIDATION.md M5, M6): the
// bed has a dense solids fraction, it flows downslope faster at the top, the
// large grains rise, and the steady flow carries tan theta at every depth.
#include <grainflow/dem/dem_run.h>
#include <grainflow/dem/scenes.h>

#include "../common/dem_case.h"

#include <deal.II/base/hdf5.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/lac/full_matrix.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace grainflow::dem;

using grainflow::testing::small_dem_chute;



TEST(M6, LargeGrainsRiseInAPeriodicChute)
{
  // 1 s: about ten seconds
  const DemRunSummary s
    = run_dem(small_dem_chute("1", "0.5", "dem_chute"), false);

  const auto  &first = s.series.front(), &last = s.series.back();
  const double rise_first = first[1] - first[2], rise_last = last[1] - last[2];
  std::cout << "M6: " << s.n_grains << " grains, " << s.n_steps
            << " steps; mean height large - small: " << rise_first
            << " m at t = " << first[0] << " s, " << rise_last
            << " m at t = " << last[0] << " s" << std::endl;
  // the large grains rise relative to the small ones, by more than a
  // tenth of a small grain
  EXPECT_GT(rise_last - rise_first, 2e-4);
  // S(t) grows (VALIDATION.md M6): the last windows against the first
  // ones of the landed bed, by 30 % over the random-mixture level (about
  // 0.09 on these slabs)
  ASSERT_GE(s.segregation.size(), 6u);
  for (const auto &[t, S] : s.segregation)
    std::cout << "M6: S(" << t << " s) = " << S << std::endl;
  const double S_early
    = 0.5 * (s.segregation[1].second + s.segregation[2].second);
  const double S_late
    = 0.5
      * (s.segregation.rbegin()[0].second + s.segregation.rbegin()[1].second);
  EXPECT_GT(S_late, 1.3 * S_early);

  const auto &p             = s.profiles;
  double      bulk_fraction = 0., n_bulk = 0.;
  for (unsigned int k = 0; k < p.height.size(); ++k)
  {
    std::cout << "M6: z = " << p.height[k] << " m: f = " << p.solids_fraction[k]
              << ", u = " << p.velocity[k].x << " m/s, -sigma_xz/sigma_zz = "
              << (p.stress(k, 2, 2) > 0.
                    ? -p.stress(k, 0, 2) / p.stress(k, 2, 2)
                    : 0.)
              << std::endl;
    if (p.height[k] > 0.004 && p.height[k] < 0.014)
    {
      bulk_fraction += p.solids_fraction[k];
      n_bulk += 1.;
    }
  }
  // a dense flowing bed (seed 003: f about 0.6 below the surface)
  EXPECT_GT(bulk_fraction / n_bulk, 0.5);
  EXPECT_LT(bulk_fraction / n_bulk, 0.66);
  // sheared: faster at the top of the bulk than at its base
  EXPECT_GT(p.velocity[7].x, p.velocity[2].x);

  // the HDF5 file holds the same profiles and every window
  dealii::HDF5::File file(std::string(GRAINFLOW_TEST_OUTPUT)
                            + "/dem_chute/dem_profiles.h5",
                          dealii::HDF5::File::FileAccessMode::open);
  const auto         f
    = file.open_group("profiles").open_dataset("f").read<std::vector<double>>();
  ASSERT_EQ(f.size(), p.height.size());
  for (unsigned int k = 0; k < f.size(); ++k)
    EXPECT_EQ(f[k], p.solids_fraction[k]);
  const auto phi = file.open_group("windows")
                     .open_dataset("phi_0")
                     .read<dealii::FullMatrix<double>>();
  ASSERT_EQ(phi.m(), s.windows.size());
  ASSERT_EQ(phi.n(), p.height.size());
  EXPECT_EQ(phi(3, 5), s.windows[3].second.species[0].concentration[5]);
}



TEST(M6, LayeredStartDegreeOfSegregationGrows)
{
  // the large grains inserted below the small ones (seed 002's segregated
  // start): alpha(t) of seed 002 (11), relative to the landed bed at
  // 0.3 s, grows as they rise through the small ones (1 s: ten seconds)
  DemParameters p = small_dem_chute("1", "0.5", "dem_chute_layered");
  ASSERT_FALSE(p.layered);
  dealii::ParameterHandler prm;
  DemParameters::declare_parameters(prm);
  prm.parse_input_from_string(p.echo);
  prm.enter_subsection("DEM");
  prm.enter_subsection("Chute");
  prm.set("Initial arrangement", "layered");
  prm.leave_subsection();
  prm.leave_subsection();
  p                 = DemParameters::parse_parameters(prm);
  const auto  s     = run_dem(p, false);
  const auto &alpha = s.alpha;
  ASSERT_GT(alpha.size(), 600u);
  // the mean of the first and of the last 0.1 s
  const auto mean = [&](const std::size_t begin)
  {
    double sum = 0.;
    for (std::size_t k = begin; k < begin + 100; ++k)
      sum += alpha[k].second;
    return sum / 100.;
  };
  const double early = mean(0), late = mean(alpha.size() - 100);
  std::cout << "M6 layered: alpha " << early << " over " << alpha.front().first
            << "-" << alpha[99].first << " s, " << late << " over the last "
            << "0.1 s; fit alpha_f = " << s.alpha_fit.final_value
            << ", tau_s = " << s.alpha_fit.time_scale << " s" << std::endl;
  EXPECT_EQ(alpha.front().second, 0.);
  EXPECT_GT(late, early + 0.01);
}



TEST(M5, SteadyChuteCarriesTanThetaAtEveryDepth)
{
  // steady uniform chute flow: the momentum balance along the slope gives
  // -sigma_xz / sigma_zz = tan theta at every depth, for the stress of
  // contacts plus fluctuations (VALIDATION.md M5, 2 %); averaged over
  // 7-10 s, when the flow has settled (two minutes: label slow)
  const DemParameters p        = small_dem_chute("10", "7", "dem_chute_steady");
  const DemRunSummary s        = run_dem(p, false);
  const auto         &profiles = s.profiles;
  unsigned int        checked  = 0;
  for (unsigned int k = 0; k < profiles.height.size(); ++k)
  {
    const double f = profiles.solids_fraction[k];
    // the bulk: dense, above the first layer on the base
    if (f < 0.4 || profiles.height[k] < 0.0015)
      continue;
    const double ratio = -profiles.stress(k, 0, 2) / profiles.stress(k, 2, 2);
    std::cout << "M5: z = " << profiles.height[k] << " m, f = " << f
              << ", -sigma_xz/sigma_zz = " << ratio << " (tan theta "
              << std::tan(p.angle) << ")" << std::endl;
    EXPECT_NEAR(ratio, std::tan(p.angle), 0.02 * std::tan(p.angle));
    ++checked;
  }
  EXPECT_GE(checked, 10u);
}



namespace
{
  /// the small chute landed on its base (30000 steps of a tenth of the
  /// Rayleigh time, 0.23 s)
  DemSystem
  landed_chute(const std::string &name, double &dt)
  {
    DemSystem system = build_scene(small_dem_chute("1", "0.5", name));
    dt               = 0.1 * system.rayleigh_time();
    for (unsigned int k = 0; k < 30000; ++k)
      system.step(dt);
    return system;
  }

  /// both systems stepped on by `steps` steps of dt
  void
  step_both(DemSystem &a, DemSystem &b, const double dt, const unsigned steps)
  {
    for (unsigned int k = 0; k < steps; ++k)
    {
      a.step(dt);
      b.step(dt);
    }
  }

  /// the slot of each grain id in b (a scene's system stores its grains in
  /// the order of the list's cells, which moves them at every build)
  std::vector<unsigned int>
  slots_by_id(const DemSystem &b)
  {
    std::vector<unsigned int> slot(b.particles().size());
    for (unsigned int i = 0; i < slot.size(); ++i)
      slot[b.particles().id[i]] = i;
    return slot;
  }

  /// the largest distance between a grain of a and the same grain of b, as
  /// periodic images (a grain comes back into the box only when its system
  /// rebuilds the neighbour list)
  double
  largest_position_difference(const DemSystem &a, const DemSystem &b)
  {
    const std::vector<unsigned int> slot    = slots_by_id(b);
    double                          largest = 0.;
    for (unsigned int i = 0; i < a.particles().size(); ++i)
      largest
        = std::max(largest,
                   norm(a.periodic_box().nearest_image(
                     a.particles().position[i]
                     - b.particles().position[slot[a.particles().id[i]]])));
    return largest;
  }
} // namespace



TEST(Threads, TwoThreadsFollowOneThread)
{
  // the landed chute copied, and both copies stepped 200 more on one and
  // on two threads: the same system to the rounding of the force sums
  // (over longer times the chaos of the packing amplifies any rounding to
  // the size of a grain, so trajectories are compared over a short time)
  double    dt  = 0.;
  DemSystem one = landed_chute("dem_threads", dt);
  DemSystem two = one;
  two.set_threads(2);
  step_both(one, two, dt, 200);
  const double largest       = largest_position_difference(one, two);
  double       largest_force = 0., force_scale = 0.;
  const std::vector<unsigned int> slot = slots_by_id(two);
  for (unsigned int i = 0; i < one.particles().size(); ++i)
  {
    largest_force
      = std::max(largest_force,
                 norm(one.particles().force[i]
                      - two.particles().force[slot[one.particles().id[i]]]));
    force_scale = std::max(force_scale, norm(one.particles().force[i]));
  }
  std::cout << "Threads: " << one.contacts().size()
            << " contacts; largest differences: position " << largest
            << " m, force " << largest_force << " N of " << force_scale << " N"
            << std::endl;
  EXPECT_GT(one.contacts().size(), 300u);
  EXPECT_EQ(one.contacts().size(), two.contacts().size());
  EXPECT_LT(largest, 1e-12);
  EXPECT_LT(largest_force, 1e-9 * force_scale);
}



TEST(NeighbourSkin, AWiderSkinKeepsTheContacts)
{
  // the landed chute stepped 200 more with the skin at a tenth and at half
  // the smallest diameter: a wider skin only lists more pairs that are not
  // touching and rebuilds the list less often, so the two runs have the
  // same contacts and differ in the order of the force sums alone
  // (compared over a short time, as above)
  double    dt   = 0.;
  DemSystem one  = landed_chute("dem_skin", dt);
  DemSystem wide = one;
  wide.set_skin(0.5);
  step_both(one, wide, dt, 200);
  // the lists are rebuilt at other steps: positions compared as images
  const double largest = largest_position_difference(one, wide);
  std::cout << "NeighbourSkin: " << one.contacts().size() << " and "
            << wide.contacts().size()
            << " contacts; largest position difference " << largest << " m"
            << std::endl;
  EXPECT_GT(one.contacts().size(), 300u);
  EXPECT_EQ(one.contacts().size(), wide.contacts().size());
  EXPECT_LT(largest, 1e-12);
}



TEST(SpatialSort, GrainsSortedInSpaceFollowTheUnsortedOnes)
{
  // the landed chute stepped 200 more with and without its grains stored
  // in the list's cell order at each build (about ten builds): the same
  // grains, springs and contacts, so the same system to the rounding of
  // the force sums, which the order changes (compared by grain id, over a
  // short time, as above)
  double    dt     = 0.;
  DemSystem one    = landed_chute("dem_sort", dt);
  DemSystem sorted = one;
  sorted.set_spatial_sort(true);
  step_both(one, sorted, dt, 200);
  const double largest = largest_position_difference(one, sorted);
  unsigned int moved   = 0;
  for (unsigned int i = 0; i < sorted.particles().size(); ++i)
    moved += sorted.particles().id[i] != i;
  std::cout << "SpatialSort: " << one.contacts().size() << " and "
            << sorted.contacts().size() << " contacts, " << moved
            << " grains stored in another slot; largest position difference "
            << largest << " m" << std::endl;
  EXPECT_GT(moved, 100u);
  EXPECT_GT(one.contacts().size(), 300u);
  EXPECT_EQ(one.contacts().size(), sorted.contacts().size());
  EXPECT_LT(largest, 1e-12);
}
