// Every input the fuzzers (tests/fuzz, scripts/fuzz.sh) found a crash with, replayed
// through the same harness in the ordinary suite (and so under ASan + UBSan in CI),
// plus hand-made inputs of the classes they probe. A harness returns normally on bad
// input; a crash or a sanitizer report fails the run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "tests/fuzz/harnesses.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace fuzz_regressions_tests {

namespace fs = std::filesystem;

namespace {
using Harness = std::function<void(const std::uint8_t*, std::size_t)>;
const std::map<std::string, Harness>& harnesses() {
  static const std::map<std::string, Harness> h = {{"config", icarus::fuzz::config_file},
                                                   {"fit_spec", icarus::fuzz::fit_spec},
                                                   {"record", icarus::fuzz::record},
                                                   {"cli", icarus::fuzz::cli},
                                                   {"import_map", icarus::fuzz::import_map},
                                                   {"fit_folder", icarus::fuzz::fit_folder},
                                                   {"validated", icarus::fuzz::validated}};
  return h;
}
void feed(const std::string& harness, const std::string& s) {
  harnesses().at(harness)(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}
}  // namespace

TEST(FuzzRegressions, EveryStoredInputReplaysCleanly) {
  const fs::path root = fs::path(ICARUS_SOURCE_DIR) / "tests/fuzz/regressions";
  int replayed = 0;
  for (const auto& [name, h] : harnesses()) {
    const fs::path d = root / name;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      SCOPED_TRACE(e.path().string());
      feed(name, ss.str());
      ++replayed;
    }
  }
  RecordProperty("replayed", replayed);
}

TEST(FuzzRegressions, HandMadeInputsOfEachClass) {
  // YAML: empty, binary, deep nesting, anchors, tabs, a non-scalar key, a huge number
  for (const std::string& s : {std::string(), std::string("\0\xff\xfe", 3), std::string(5000, '['),
                              std::string("a: &x [*x]\n"), std::string("schema: icarus-case/1\n\tname: x\n"),
                              std::string("? {a: 1}\n: 2\n"), std::string("schema: icarus-system/1\nmass: 1e999999\n")}) {
    feed("config", s);
    feed("fit_spec", s);
  }
  // records: empty csv, header only, a NUL split with an empty yaml, CR-only lines
  for (const std::string& s : {std::string(), std::string("t[s]\n"), std::string("\0t[s]\n0\n", 9),
                              std::string("t[s],seat_ax[g]\r0,1\r1,2\r"), std::string("t[s],,,,\n,,,,\n")})
    feed("record", s);
  // the command line: unknown options, empty words, out-of-range numbers, paths
  for (const std::string& s : {std::string("sim"), std::string("sim\0\0-o\0", 8), std::string("fit\0--threads\0-5", 16),
                              std::string("jaccheck\0x\0--steps\0", 19), std::string("sim\0x\0-o\0a/b/c", 14),
                              std::string("params\0x\0--set\0n=1e999", 22)})
    feed("cli", s);
  // issue 33's loaders: a map, a fit.json and a validated.yaml of each class above, and
  // of the wrong JSON types
  for (const std::string& s : {std::string(), std::string("\0\xff\xfe", 3), std::string(5000, '['),
                              std::string("schema: icarus-import/1\nformat: {separator: ';'}\n"),
                              std::string("schema: icarus-validated/1\nparameters: 3\n"),
                              std::string("{\"schema\":\"icarus-fit-result/1\",\"parameters\":[{\"id\":1}]}"),
                              std::string("{\"schema\":\"icarus-fit-result/1\",\"parameters\":[],\"tests\":{},"
                                          "\"events\":[],\"result\":{},\"uncertainty\":[],\"correlation\":[],"
                                          "\"cost_history\":[]}")}) {
    feed("import_map", s);
    feed("fit_folder", s);
    feed("validated", s);
  }
}
}  // namespace fuzz_regressions_tests
