// CSV tables (io/csv_table.hpp), parsed back here with the C library's strtod.
#include "io/csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::read_whole_file;
using testing::TemporaryFolder;

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    lines.push_back(line);
  }
  return lines;
}

std::vector<double> parse_numbers(const std::string& line) {
  std::vector<double> values;
  std::istringstream stream(line);
  for (std::string cell; std::getline(stream, cell, ',');) {
    char* end = nullptr;
    values.push_back(std::strtod(cell.c_str(), &end));
    EXPECT_EQ(*end, '\0') << "not a number: " << cell;
  }
  return values;
}

TEST(CsvTable, RoundTripsTheNumbersExactly) {
  TemporaryFolder folder;
  const auto file = folder / "timeseries.csv";
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<double>> rows{{0.0, 1.0 / 3.0, -2.5e6},
                                              {0.05006400071699686, 1e-12, 123456789.0123},
                                              {std::nan(""), inf, -inf}};
  write_csv_atomically(file, {"time_s", "front_m", "kinetic_J_m"}, rows);
  const auto lines = split_lines(read_whole_file(file));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "time_s,front_m,kinetic_J_m");
  for (std::size_t i = 0; i < 2; ++i) {
    const auto values = parse_numbers(lines[i + 1]);
    ASSERT_EQ(values.size(), 3u);
    // strtod of the shortest round-trip form gives the double back bit for bit.
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(values[j], rows[i][j]) << "row " << i << " column " << j;
  }
  // The shortest spelling, no trailing zeros; a frame time as run.pvd writes it (to_chars).
  EXPECT_EQ(lines[1], "0,0.3333333333333333,-2500000");
  EXPECT_EQ(lines[2], "0.05006400071699686,1e-12,123456789.0123");
  EXPECT_EQ(lines[3], "nan,inf,-inf");
  const auto special = parse_numbers(lines[3]);
  EXPECT_TRUE(std::isnan(special[0]));
  EXPECT_EQ(special[1], inf);
  EXPECT_EQ(special[2], -inf);
}

TEST(CsvTable, NamesWithCommasOrQuotesAreQuoted) {
  TemporaryFolder folder;
  const auto file = folder / "t.csv";
  write_csv_atomically(file, {"x_m", "area, m2", "say \"hi\""}, {});
  EXPECT_EQ(read_whole_file(file), "x_m,\"area, m2\",\"say \"\"hi\"\"\"\n");
}

TEST(CsvTable, ARowOfTheWrongLengthIsRefused) {
  TemporaryFolder folder;
  EXPECT_THROW(write_csv_atomically(folder / "t.csv", {"a", "b"}, {{1.0, 2.0}, {3.0}}), OutputError);
  EXPECT_THROW(write_csv_atomically(folder / "t.csv", {}, {}), OutputError);
  EXPECT_TRUE(folder.entries().empty());
}

}  // namespace
}  // namespace runout::io
