// Locating an entry in a parameter file for error messages.
#include <grainflow/core/input_check.h>
#include <grainflow/core/input_error.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

TEST(InputError, LineOfEntryFollowsSubsections)
{
  const std::string file = "test_line_of_entry.prm";
  {
    std::ofstream out(file);
    out << "# comment\n"
           "set Gravity = 9.81\n"
           "subsection Rheology\n"
           "  set mu_s = 0.5   # set mu_2 = 0.1 in a comment\n"
           "  subsection   Regularisation\n"
           "    set   Minimum shear rate =  1\n"
           "  end\n"
           "  set mu_2 = 0.4\n"
           "end\n"
           "set mu_2 = 3\n";
  }
  EXPECT_EQ(grainflow::line_of_entry(file, "Gravity"), 2u);
  EXPECT_EQ(grainflow::line_of_entry(file, "Rheology/mu_2"), 8u);
  EXPECT_EQ(grainflow::line_of_entry(file, "mu_2"), 10u);
  EXPECT_EQ(
    grainflow::line_of_entry(file,
                             "Rheology/Regularisation/Minimum shear rate"),
    6u);
  EXPECT_EQ(grainflow::line_of_entry(file, "Rheology/I_0"), 0u);
  const grainflow::InputError error("Rheology/mu_2", "too small");
  EXPECT_EQ(grainflow::format_input_error(file, error),
            file + ":8: entry 'Rheology/mu_2': too small");
  std::remove(file.c_str());
}



TEST(InputError, CheckedNumberHoldsDoublePrecision)
{
  // IEEE 754 double: normal magnitudes from DBL_MIN = 2.2250738585072014e-308
  // to DBL_MAX = 1.7976931348623157e308; below DBL_MIN strtod gives a
  // denormal (or 0) with ERANGE, above DBL_MAX infinity with ERANGE
  using grainflow::checked_number;
  EXPECT_EQ(checked_number(" 2.5e-3 ", "A/b"), 2.5e-3);
  EXPECT_EQ(checked_number("0", "A/b"), 0.);
  EXPECT_EQ(checked_number("-0", "A/b"), 0.);
  EXPECT_EQ(checked_number("2.2250738585072014e-308", "A/b"),
            2.2250738585072014e-308);
  EXPECT_EQ(checked_number("1.7976931348623157e308", "A/b"),
            1.7976931348623157e308);
  for (const std::string bad : {"1e-320",
                                "4.9e-324",
                                "1e-400",
                                "1e309",
                                "-1e400",
                                "nan",
                                "inf",
                                "-inf",
                                "abc",
                                "1.5x",
                                "",
                                "  "})
    EXPECT_THROW(checked_number(bad, "A/b"), grainflow::InputError) << bad;
  EXPECT_EQ(checked_number("2147483647", "A/n", true), 2147483647.);
  EXPECT_THROW(checked_number("2147483648", "A/n", true),
               grainflow::InputError);
  EXPECT_THROW(checked_number("2.5", "A/n", true), grainflow::InputError);
  try
  {
    checked_number("1e-320", "Time stepping/End time");
  }
  catch (const grainflow::InputError &e)
  {
    EXPECT_EQ(e.entry, "Time stepping/End time");
  }
}
