// Reading another DEM code's dumps (LIGGGHTS `dump custom` of the grains,
// `dump local` of compute pair/gran/local pos id force): the stored dumps
// of tests/data/liggghts_pairs (made by its in.pairs) hold three pressed
// pairs of grains: along x, along x across the periodic boundary, along z.
#include <grainflow/core/input_error.h>
#include <grainflow/dem/dem_run.h>
#include <grainflow/dem/dump_reader.h>

#include "../common/dem_case.h"

#include <gtest/gtest.h>

#include <cmath>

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
