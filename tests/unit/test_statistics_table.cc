#include <grainflow/io/statistics_table.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

// The run's one table: values recorded at the same time share a row, a
// quantity first seen late reads nan in the earlier rows, and the CSV has
// the header "time,<columns in order of appearance>".
TEST(StatisticsTable, SparseRowsAndColumnOrder)
{
  grainflow::io::StatisticsTable table;
  table.add_value(0., "angle", 30.);
  table.add_value(0.01, "angle", 31.);
  table.add_value(0.01, "dt", 0.01);
  table.add_value(0.02, "dt", 0.01);
  table.add_value(0.02, "S", 0.1);

  EXPECT_EQ(table.n_rows(), 3u);
  const auto angle = table.column("angle");
  EXPECT_EQ(angle[0], 30.);
  EXPECT_EQ(angle[1], 31.);
  EXPECT_TRUE(std::isnan(angle[2]));
  const auto S = table.column("S");
  EXPECT_TRUE(std::isnan(S[0]) && std::isnan(S[1]));
  EXPECT_EQ(S[2], 0.1);
  EXPECT_TRUE(std::isnan(table.column("absent")[0]));

  std::ostringstream out;
  table.write(out);
  std::istringstream in(out.str());
  std::string        comment, header, row0, row1, row2;
  std::getline(in, comment);
  std::getline(in, header);
  std::getline(in, row0);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_EQ(comment[0], '#');
  EXPECT_EQ(header, "time,angle,dt,S");
  EXPECT_EQ(row0, "0,30,nan,nan");
  EXPECT_EQ(row1, "0.01,31,0.01,nan");
  EXPECT_EQ(row2, "0.02,nan,0.01,0.1");
}
