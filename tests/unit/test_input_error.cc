// Locating an entry in a parameter file for error messages.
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
