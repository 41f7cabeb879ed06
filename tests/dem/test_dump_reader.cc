// Reading another DEM code's dumps (LIGGGHTS `dump custom` of the grains,
// `dump local` of compute pair/gran/local pos id force): the stored dumps
// of tests/data/liggghts_pairs (made by its in.pairs) hold three pressed
// pairs of grains: along x, along x across the periodic boundary, along z.
#include <grainflow/core/input_error.h>
#include <grainflow/dem/dem_run.h>
#include <grainflow/dem/dump_reader.h>

#include "../common/dem_case.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

using namespace grainflow::dem;

TEST(DumpReader, ReadsLiggghtsGrainsAndContacts)
{
  const std::string dir
    = std::string(GRAINFLOW_SOURCE_DIR) + "/tests/data/liggghts_pairs/";
  DumpReader reader(dir + "dump.grains",
                    dir + "dump.contacts",
                    2,
                    {2500., 2500., 2500.},
                    "DEM/Dumps");
  DumpFrame  frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.timestep, 0);
  ASSERT_EQ(frame.grains.size(), 6u);
  EXPECT_EQ(frame.grains.species[0], 0u); // type 1: d = 2 mm
  EXPECT_EQ(frame.grains.species[1], 1u); // type 2: d = 3 mm
  EXPECT_DOUBLE_EQ(frame.grains.radius[1], 1.5e-3);
  EXPECT_FALSE(frame.grains.frozen[0]);
  ASSERT_EQ(frame.contacts.size(), 3u);
  // Hertz (PHYSICS.md, the DEM contact law): F = 4/3 E* sqrt(R*) delta^1.5
  // with E* = E / (2 (1 - nu^2)), R* = r_1 r_2 / (r_1 + r_2), the overlap
  // delta = 2.5 - 2.49 mm; the dump prints 6 digits
  const double E_star = 1e7 / (2. * (1. - 0.22 * 0.22)),
               R_star = 1e-3 * 1.5e-3 / 2.5e-3, delta = 1e-5;
  const double hertz
    = 4. / 3. * E_star * std::sqrt(R_star) * std::pow(delta, 1.5);
  // in LIGGGHTS's order: pair 1-2 along x (i the small grain at x = 0,
  // pushed to -x by the large one at +2.49 mm); pair 5-6 along z (the small
  // grain below); pair 4-3 across the periodic x boundary (i = grain 4 at x
  // = 8.51 mm, its partner's image at 11 mm)
  const unsigned int i_of[3] = {0, 4, 3}, j_of[3] = {1, 5, 2},
                     axis[3] = {0, 2, 0};
  for (unsigned int k = 0; k < 3; ++k)
  {
    const Contact &c = frame.contacts[k];
    EXPECT_EQ(c.i, i_of[k]);
    EXPECT_EQ(c.j, static_cast<int>(j_of[k]));
    for (unsigned int a = 0; a < 3; ++a)
    {
      EXPECT_NEAR(c.force[a], a == axis[k] ? -hertz : 0., 1e-5 * hertz);
      EXPECT_NEAR(c.branch[a], a == axis[k] ? -2.49e-3 : 0., 1e-12);
    }
    // compression: F on i along the branch towards i
    EXPECT_GT(c.force[axis[k]] * c.branch[axis[k]], 0.);
  }
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.timestep, 1);
  EXPECT_EQ(frame.contacts.size(), 3u);
  EXPECT_FALSE(reader.next(frame));
}

TEST(DumpReader, FrozenTypesAndBadInput)
{
  const std::string dir
    = std::string(GRAINFLOW_SOURCE_DIR) + "/tests/data/liggghts_pairs/";
  // one species: type 2 is then a frozen grain (the base), density the last
  DumpReader reader(dir + "dump.grains",
                    dir + "dump.contacts",
                    1,
                    {2500., 7800.},
                    "DEM/Dumps");
  DumpFrame  frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_TRUE(frame.grains.frozen[1]);
  EXPECT_NEAR(frame.grains.mass[1],
              7800. * 4. / 3. * 3.14159265358979323846 * std::pow(1.5e-3, 3),
              1e-12);
  // the contacts' dump given as the grains': a clear message naming the
  // entry, the file and the line
  DumpReader swapped(dir + "dump.contacts",
                     dir + "dump.grains",
                     2,
                     {1., 1., 1.},
                     "DEM/Dumps");
  try
  {
    swapped.next(frame);
    FAIL() << "read a contacts dump as grains";
  }
  catch (const grainflow::InputError &e)
  {
    EXPECT_EQ(e.entry, "DEM/Dumps");
    EXPECT_NE(std::string(e.what()).find("dump.contacts:3: expected ITEM: "
                                         "NUMBER OF ATOMS"),
              std::string::npos)
      << e.what();
  }
}


TEST(DumpReader, GrainflowDemSamplesTheDumps)
{
  // `grainflow dem` on the dumps instead of its scene: one slab holding
  // the pair pressed along z (its branch from z = 2 to 4.49 mm) and the
  // others (at z = 0 and 5 mm, along x), the chute's slabs from z = 0 to
  // 1.3 x 10 mm in one slab. Over the slab, sigma_zz V_slab is the pair's
  // F_z l_z = hertz 2.49 mm in both frames (the pairs along x carry no
  // zz), the grains at rest: the contact stress as the coarse graining of
  // seed 003 (3.4) makes it from another code's contacts.
  const std::string dir
    = std::string(GRAINFLOW_SOURCE_DIR) + "/tests/data/liggghts_pairs/";
  const std::string out = std::string(GRAINFLOW_TEST_OUTPUT) + "/dump_replay";
  auto              p   = grainflow::testing::dem_case(
    "dem_periodic_chute.prm",
    {{"Chute", "Length", "0.02"},
                    {"Chute", "Width", "0.02"},
                    {"Chute", "Depth", "0.01"},
                    {"Time stepping", "End time", "0.001"},
                    {"Time stepping", "Averaging start", "0"},
                    {"Output", "Slabs", "1"},
                    {"Output", "Window", "0"},
                    {"Dumps", "Grains", dir + "dump.grains"},
                    {"Dumps", "Contacts", dir + "dump.contacts"},
                    {"Dumps", "Time step", "1e-9"}},
    "dump_replay");
  const auto s = run_dem(p, false);
  ASSERT_EQ(s.profiles.height.size(), 1u);
  const double E_star = 1e7 / (2. * (1. - 0.22 * 0.22)),
               R_star = 1e-3 * 1.5e-3 / 2.5e-3, delta = 1e-5;
  const double hertz
    = 4. / 3. * E_star * std::sqrt(R_star) * std::pow(delta, 1.5);
  const double volume = 0.02 * 0.02 * 1.3 * 0.01;
  EXPECT_NEAR(s.profiles.contact_stress[0][8] * volume,
              hertz * 2.49e-3,
              1e-5 * hertz * 2.49e-3);
  EXPECT_EQ(s.n_steps, 2u);
}



namespace
{
  /// the frames of a LAMMPS-style dump: each frame's rows after its
  /// `ITEM: ATOMS` or `ITEM: ENTRIES` line, split into numbers
  std::vector<std::vector<std::vector<double>>>
  dump_frames(const std::string &path)
  {
    std::ifstream                                 in(path);
    std::string                                   line;
    std::vector<std::vector<std::vector<double>>> frames;
    unsigned int                                  n = 0;
    while (std::getline(in, line))
    {
      if (line.rfind("ITEM: NUMBER OF", 0) == 0)
      {
        std::getline(in, line);
        n = std::stoul(line);
      }
      else if (line.rfind("ITEM: ATOMS", 0) == 0
               || line.rfind("ITEM: ENTRIES", 0) == 0)
      {
        frames.emplace_back();
        for (unsigned int i = 0; i < n && std::getline(in, line); ++i)
        {
          std::istringstream  row(line);
          std::vector<double> values;
          double              v;
          while (row >> v)
            values.push_back(v);
          frames.back().push_back(values);
        }
      }
    }
    EXPECT_FALSE(frames.empty()) << path;
    return frames;
  }
} // namespace



TEST(DumpReader, ReplaysADevelopedLiggghtsChute)
{
  // 19 frames, 10 ms apart, of LIGGGHTS's developed periodic chute at 24
  // deg (tests/data/liggghts_chute_24deg, scripts/make_test_liggghts_chute.py)
  // sampled through grainflow's slabs and coarse graining, against what the
  // dump itself gives, summed here:
  // - the contact stress summed over the slabs, sum_k sigma_c,pq(k) V_slab,
  //   is the frames' mean of sum_c F_p l_q, the force on the first grain
  //   of each contact and its branch x_1 - x_2 at the minimum image (seed
  //   003 (3.4)): exact, whatever the slabs;
  // - the steady chute carries the weight of the grains above each height
  //   (momentum balance): sigma_zz = W cos theta and -sigma_xz = W sin
  //   theta in the lowest dense slab, W the weight per unit area of the
  //   mobile grains above it, each sphere by its cap. The tolerance is
  //   three standard errors of the frames' mean, the error taken from the
  //   frame-to-frame spread of the base's normal load in the same dump.
  const std::string dir
    = std::string(GRAINFLOW_SOURCE_DIR) + "/tests/data/liggghts_chute_24deg/";
  const double L = 0.02, W_box = 0.012, theta = 24. * M_PI / 180., g = 9.81,
               rho = 2500.;
  auto p           = grainflow::testing::dem_case(
    "dem_periodic_chute.prm",
    {{"Chute", "Length", "0.02"},
               {"Chute", "Width", "0.012"},
               {"Chute", "Depth", "0.02"},
               {"Chute", "Inclination angle", "24"},
               {"Time stepping", "End time", "6"},
               {"Time stepping", "Averaging start", "5.5"},
               {"Output", "Window", "0"},
               {"Dumps", "Grains", dir + "dump.grains"},
               {"Dumps", "Contacts", dir + "dump.contacts"},
               {"Dumps", "Time step", "7.65302e-06"}},
    "liggghts_chute_replay");
  const auto s      = run_dem(p, false);
  const auto grains = dump_frames(dir + "dump.grains");
  const auto pairs  = dump_frames(dir + "dump.contacts");
  const auto n      = grains.size();
  ASSERT_EQ(pairs.size(), n);
  EXPECT_EQ(s.profiles.n_samples, n);
  const auto  &z    = s.profiles.height;
  const double slab = z[1] - z[0], V_slab = L * W_box * slab;

  // the contact virial of the dump
  std::map<long, int> type;
  for (const auto &row : grains[0])
    type[std::lround(row[0])] = std::lround(row[1]);
  double              zz = 0., xz = 0., zx = 0.;
  std::vector<double> base_load(n, 0.);
  for (unsigned int f = 0; f < n; ++f)
    for (const auto &c : pairs[f])
    {
      // x1 y1 z1 x2 y2 z2 id1 id2 periodic fx fy fz
      double lx = c[0] - c[3];
      lx -= L * std::round(lx / L);
      const double lz = c[2] - c[5];
      zz += c[11] * lz / n;
      xz += c[9] * lz / n;
      zx += c[11] * lx / n;
      // the load the base's frozen grains (type 3) take from the bed
      if (type[std::lround(c[6])] == 3 && type[std::lround(c[7])] != 3)
        base_load[f] -= c[11];
      else if (type[std::lround(c[7])] == 3 && type[std::lround(c[6])] != 3)
        base_load[f] += c[11];
    }
  double zz_slabs = 0., xz_slabs = 0., zx_slabs = 0.;
  for (unsigned int k = 0; k < z.size(); ++k)
  {
    zz_slabs += s.profiles.contact_stress[k][8] * V_slab;
    xz_slabs += s.profiles.contact_stress[k][2] * V_slab;
    zx_slabs += s.profiles.contact_stress[k][6] * V_slab;
  }
  EXPECT_NEAR(zz_slabs, zz, 1e-9 * std::abs(zz));
  EXPECT_NEAR(xz_slabs, xz, 1e-9 * std::abs(zz));
  // across the periodic boundary only at the minimum image
  EXPECT_NEAR(zx_slabs, zx, 1e-9 * std::abs(zz));

  // the standard error of the frames' mean, relative, from the base load
  double mean = 0., var = 0.;
  for (const double b : base_load)
    mean += b / n;
  for (const double b : base_load)
    var += (b - mean) * (b - mean) / (n - 1);
  const double error = std::sqrt(var / n) / mean;
  EXPECT_LT(error, 0.15);

  // the lowest dense slab against the weight above it, W averaged across
  // the slab as the slab averages the stress
  unsigned int k = 0;
  while (k < z.size() && s.profiles.solids_fraction[k] < 0.45)
    ++k;
  ASSERT_LT(k, z.size());
  double    W     = 0.;
  const int n_sub = 8;
  for (const auto &frame : grains)
    for (const auto &row : frame)
    {
      if (row[1] > 2.5)
        continue;
      const double r = row[2], zc = row[5];
      for (int j = 0; j < n_sub; ++j)
      {
        const double h
          = std::clamp(zc + r - (z[k] - 0.5 * slab + (j + 0.5) * slab / n_sub),
                       0.,
                       2. * r);
        W += rho * M_PI * h * h * (3. * r - h) / 3. * g
             / (n * n_sub * L * W_box);
      }
    }
  EXPECT_NEAR(s.profiles.stress(k, 2, 2),
              W * std::cos(theta),
              3. * error * W * std::cos(theta));
  EXPECT_NEAR(-s.profiles.stress(k, 0, 2),
              W * std::sin(theta),
              3. * error * W * std::sin(theta));
}
