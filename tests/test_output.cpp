// trajectory.csv's writer (app/output.cpp): every cell is printf's "%.10g" (the format the
// bundled records and every reader of the file were made with), -0 is written 0, an
// absent sample (NaN) an empty cell, and the rows come in order however many threads
// formatted their blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "app/output.hpp"

using namespace icarus;

namespace {
std::string printf_g10(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

TEST(TrajectoryCsv, EveryCellIsPrintfsTenDigitGeneralFormatInRowOrder) {
  // The cases where %g changes layout or rounds across a power of ten, then random
  // doubles over 40 decades; 3 columns x 30,000 rows: several threaded blocks of 4,096.
  const std::vector<double> edges = {0.0, -0.0, 1.0, -1.0, 0.1, 0.1 + 0.2, 1e-4, 9.99999999949e-5,
                                     9.99999999951e-5, 1e10, 9999999999.4, 9999999999.5, 1e-300,
                                     4.9e-324, std::numeric_limits<double>::max(), -123456.78901234,
                                     0.5, 2.5e-7, 1234567890.5, 12345678905.0, 0.000123456789049};
  Trajectory t;
  t.channels = {{"t", "s"}, {"a", "ft"}, {"b", "g"}};
  const std::size_t rows = 30000;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(-1.0, 1.0), dec(-20.0, 20.0);
  for (std::size_t r = 0; r < rows; ++r) {
    t.data.push_back(static_cast<double>(r) * 0.001);  // the time grid
    t.data.push_back(r < edges.size() ? edges[r] : mant(rng) * std::pow(10.0, dec(rng)));
    t.data.push_back(r % 7 == 3 ? std::nan("") : mant(rng) * 1e3);
  }
  const std::string csv = io::trajectory_csv(t);
  std::istringstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "t[s],a[ft],b[g]");
  for (std::size_t r = 0; r < rows; ++r) {
    ASSERT_TRUE(std::getline(in, line)) << "row " << r;
    std::string want;
    for (std::size_t c = 0; c < 3; ++c) {
      if (c) want += ',';
      const double v = t.data[r * 3 + c];
      if (!std::isnan(v)) want += printf_g10(v == 0.0 ? 0.0 : v);
    }
    ASSERT_EQ(line, want) << "row " << r;
  }
  EXPECT_FALSE(std::getline(in, line));
  EXPECT_EQ(csv.find("-0,"), std::string::npos);  // -0 as 0
}
