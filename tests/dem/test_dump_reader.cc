// Reading another DEM code's dumps (LIGGGHTS `dump custom` of the grains,
// `dump local` of compute pair/gran/local pos id force): the stored dumps
// of tests/data/liggghts_pairs (made by its in.pairs) hold two pressed
// pairs of grains, one across the periodic x boundary.
#include <grainflow/core/input_error.h>
#include <grainflow/dem/dump_reader.h>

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
  ASSERT_EQ(frame.grains.size(), 4u);
  EXPECT_EQ(frame.grains.species[0], 0u); // type 1: d = 2 mm
  EXPECT_EQ(frame.grains.species[1], 1u); // type 2: d = 3 mm
  EXPECT_DOUBLE_EQ(frame.grains.radius[1], 1.5e-3);
  EXPECT_FALSE(frame.grains.frozen[0]);
  ASSERT_EQ(frame.contacts.size(), 2u);
  // Hertz (PHYSICS.md, the DEM contact law): F = 4/3 E* sqrt(R*) delta^1.5
  // with E* = E / (2 (1 - nu^2)), R* = r_1 r_2 / (r_1 + r_2), the overlap
  // delta = 2.5 - 2.49 mm; the dump prints 6 digits
  const double E_star = 1e7 / (2. * (1. - 0.22 * 0.22)),
               R_star = 1e-3 * 1.5e-3 / 2.5e-3, delta = 1e-5;
  const double hertz
    = 4. / 3. * E_star * std::sqrt(R_star) * std::pow(delta, 1.5);
  // pair 1-2: i the small grain at x = 0, pushed to -x by the large one at
  // +2.49 mm; pair 4-3 across the boundary: i = grain 4 at x = 8.51 mm,
  // its partner's image at 11 mm
  const unsigned int i_of[2] = {0, 3}, j_of[2] = {1, 2};
  for (unsigned int k = 0; k < 2; ++k)
  {
    const Contact &c = frame.contacts[k];
    EXPECT_EQ(c.i, i_of[k]);
    EXPECT_EQ(c.j, static_cast<int>(j_of[k]));
    EXPECT_NEAR(c.force.x, -hertz, 1e-5 * hertz);
    EXPECT_NEAR(c.branch.x, -2.49e-3, 1e-12);
    EXPECT_NEAR(c.branch.y, 0., 1e-15);
    // compression: F on i along the branch towards i
    EXPECT_GT(c.force.x * c.branch.x, 0.);
  }
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.timestep, 1);
  EXPECT_EQ(frame.contacts.size(), 2u);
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
