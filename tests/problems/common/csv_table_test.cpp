// The result CSV read back for the report (problems/common/csv_table.hpp).
#include "problems/common/csv_table.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {
using ascentopt::problems::parse_csv;
using ascentopt::problems::ReportInputError;

TEST(CsvTable, ReadsNumbersQuotedFieldsAndEmptyFields) {
  const auto t = parse_csv("time_s,phase,effectiveness\n0,\"S-IC, burn\",0.5\n1.5,\"coast\",\n", "x.csv");
  ASSERT_EQ(t.header.size(), 3u);
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.number("time_s"), 1);
  EXPECT_EQ(t.number("effectiveness"), 3);  // the comma inside the quotes is no separator
  EXPECT_DOUBLE_EQ(t.column("time_s")[1], 1.5);
  EXPECT_TRUE(std::isnan(t.column("phase")[0]));
  EXPECT_TRUE(std::isnan(t.column("effectiveness")[1]));
  EXPECT_DOUBLE_EQ(t.max_abs("effectiveness"), 0.5);  // NaN skipped
  EXPECT_TRUE(t.has("phase"));
  EXPECT_FALSE(t.has("mach"));
}

TEST(CsvTable, MaxAbsSeesNegativeValues) {
  const auto t = parse_csv("a\n-3e12\n2e12\n", "x.csv");
  EXPECT_DOUBLE_EQ(t.max_abs("a"), 3e12);
}

TEST(CsvTable, ErrorsNameTheFileAndLine) {
  try {
    (void)parse_csv("a,b\n1,2\n3\n", "run/trajectory.csv");
    FAIL() << "a short row was accepted";
  } catch (const ReportInputError& e) {
    EXPECT_NE(std::string(e.what()).find("run/trajectory.csv:3: 1 fields, the header has 2"), std::string::npos) << e.what();
  }
  const auto t = parse_csv("a,b\n1,2\n", "run/trajectory.csv");
  try {
    (void)t.number("mach");
    FAIL();
  } catch (const ReportInputError& e) {
    EXPECT_NE(std::string(e.what()).find("run/trajectory.csv: no column 'mach'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_csv("", "empty.csv"), ReportInputError);
  EXPECT_THROW((void)ascentopt::problems::read_csv("/nonexistent/trajectory.csv"), ReportInputError);
}

}  // namespace
