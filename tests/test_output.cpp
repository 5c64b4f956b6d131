// trajectory.csv's writer (app/output.cpp): every cell is printf's "%.10g" (the format the
// bundled records and every reader of the file were made with), -0 is written 0, an
// absent sample (NaN) an empty cell, and the rows come in order however many threads
// formatted their blocks.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <unistd.h>

#include "app/fit_report.hpp"
#include "app/output.hpp"

#include <filesystem>
#include <fstream>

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

// Provenance hashes are SHA-256 (FIPS 180-2's test vectors: "abc" and the empty message;
// a 1 MB file read in 64 KiB blocks is the one-shot digest of its bytes).
TEST(FileHash, IsSha256OfTheBytes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("icarus-hash-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  };
  EXPECT_EQ(app::file_hash(write("abc", "abc")),
            "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(app::file_hash(write("empty", "")),
            "sha256:e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // one million 'a': the FIPS 180-2 long-message vector, across 16 reads
  EXPECT_EQ(app::file_hash(write("million", std::string(1000000, 'a'))),
            "sha256:cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(app::file_hash((dir / "absent").string()), "missing");
  fs::remove_all(dir);
}

// Provenance: the revision outputs name is the build's own, read at build time
// (cmake/git_revision.cmake): twelve hex digits of a commit of this source tree, with
// "-dirty" when its tracked files differed from it, or "unknown" outside a checkout.
// (Read once at configure, it named the commit before any made since.)
TEST(Provenance, TheRevisionIsACommitOfThisSourceTree) {
  const std::string rev = io::git_revision();
  if (rev == "unknown") GTEST_SKIP() << "not built from a git checkout";
  const std::string commit = rev.substr(0, 12);
  ASSERT_TRUE(rev.size() == 12 || rev.substr(12) == "-dirty") << rev;
  for (char c : commit) ASSERT_TRUE(std::isxdigit(static_cast<unsigned char>(c)) && !std::isupper(c)) << rev;
  const std::string cmd = std::string("git -C '") + ICARUS_SOURCE_DIR + "' cat-file -e " + commit + "^{commit} 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << commit << " is not a commit of " << ICARUS_SOURCE_DIR;
}
