// Validated cases (fit/validated.cpp, icarus accept / rerun / sim --params): the bundled
// case re-runs clean; a tampered accepted set fails its checks and exits 1 with the
// failing rows first; a fit at a bound is refused unless forced, and the force is
// recorded; a case is run with the accepted set, --set on top.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "fit/validated.hpp"
#include "tests/test_util.hpp"

using namespace icarus;
namespace fs = std::filesystem;
using test::run_icarus;
using test::slurp;
using test::src;

namespace {
struct Dir {
  fs::path p;
  explicit Dir(const std::string& name) : p(test::temp_dir("validated_" + name)) {}
  ~Dir() { fs::remove_all(p); }
};
}  // namespace

TEST(Validated, TheBundledCaseRerunsCleanAndATamperedSetFails) {
  Dir d("rerun");
  // every case under configs/validated/, from the project folder
  const auto all = test::run_icarus_in(src(""), "rerun -q -o " + (d.p / "all").string());
  EXPECT_EQ(all.status, 0) << all.out;
  const nlohmann::json rj = nlohmann::json::parse(slurp(d.p / "all" / "rerun.json"));
  ASSERT_GE(rj["cases"].size(), 1u);
  EXPECT_TRUE(rj["pass"].get<bool>());
  for (const auto& c : rj["cases"]) EXPECT_GT(c["rows"].size(), 10u) << c["name"];
  // the same case with its filling distance 20 % off: the opening and its peak move
  const fs::path tam = d.p / "tampered";
  fs::create_directories(tam);
  const fit::ValidatedCase v = fit::load_validated(src("configs/validated/drop-c9-campaign"));
  fit::ValidatedCase w = v;
  for (auto& p : w.parameters)
    if (p.label == "k_RC") p.value *= 1.2;
  std::ofstream(tam / "validated.yaml") << fit::validated_yaml(w);
  std::string spec = slurp(src("configs/validated/drop-c9-campaign/spec.yaml"));
  spec = std::regex_replace(spec, std::regex("record: (\\.\\./)+testdata"), "record: " + src("testdata"));
  std::ofstream(tam / "spec.yaml") << spec;
  const auto bad = run_icarus("rerun " + tam.string() + " -o " + (d.p / "bad").string());
  EXPECT_EQ(bad.status, 1) << bad.out;
  const auto first_row = bad.out.find('\n') + 1;
  EXPECT_NE(bad.out.find("NO", first_row), std::string::npos);
  EXPECT_LT(bad.out.find("NO", first_row), bad.out.find("yes", first_row)) << "failing rows first:\n" << bad.out;
  const nlohmann::json bj = nlohmann::json::parse(slurp(d.p / "bad" / "rerun.json"));
  EXPECT_FALSE(bj["pass"].get<bool>());
  bool peak_failed = false;
  for (const auto& r : bj["cases"][0]["rows"])
    peak_failed |= r["item"] == "observation opening_peak" && !r["pass"].get<bool>();
  EXPECT_TRUE(peak_failed) << "a filling distance 20 % long lowers the opening peak beyond 3 sigma";
  EXPECT_NE(slurp(d.p / "bad" / "rerun.html").find("FAIL"), std::string::npos);
}

TEST(Validated, AFitAtABoundIsRefusedUnlessForcedAndTheForceIsRecorded) {
  Dir d("accept");
  std::string spec = slurp(src("configs/fits/sled-300kt-catapult.yaml"));
  spec = std::regex_replace(spec, std::regex("record: \\.\\./\\.\\./"), "record: " + src(""));
  // T_C_scale may not reach its truth 1.03: the fit ends at the bound
  spec = std::regex_replace(spec, std::regex("\\{id: T_C_scale, lower: 0.6, upper: 1.4"), "{id: T_C_scale, lower: 0.6, upper: 1.01");
  spec = std::regex_replace(spec, std::regex("max_iterations: 50"), "max_iterations: 8");
  std::ofstream(d.p / "spec.yaml") << spec;
  ASSERT_EQ(run_icarus("fit " + (d.p / "spec.yaml").string() + " --no-report -q -o " + (d.p / "fit").string()).status, 0);
  const auto refused = run_icarus("accept " + (d.p / "fit").string() + " -o " + (d.p / "case").string());
  EXPECT_EQ(refused.status, 1) << refused.out;
  EXPECT_NE(refused.out.find("T_C_scale is at a bound"), std::string::npos) << refused.out;
  EXPECT_FALSE(fs::exists(d.p / "case"));
  const auto forced = run_icarus("accept " + (d.p / "fit").string() + " --force --by tester -o " + (d.p / "case").string());
  ASSERT_EQ(forced.status, 0) << forced.out;
  const fit::ValidatedCase v = fit::load_validated((d.p / "case").string());
  EXPECT_NE(v.forced.find("T_C_scale is at a bound"), std::string::npos) << v.forced;
  EXPECT_EQ(v.accepted_by, "tester");
  ASSERT_EQ(v.covariance.size(), v.parameters.size());
  for (std::size_t i = 0; i < v.parameters.size(); ++i)  // the diagonal is the squared standard error
    EXPECT_NEAR(v.covariance[i][i], v.parameters[i].std_error * v.parameters[i].std_error,
                1e-12 * (1.0 + v.covariance[i][i]));
  // the accepted set re-runs from its own folder (record paths relative to it)
  const auto r = run_icarus("rerun " + (d.p / "case").string() + " -q -o " + (d.p / "rerun").string());
  EXPECT_NE(r.status, 2) << r.out;
}

TEST(Validated, ACaseRunsWithTheAcceptedSetAndSetOnTop) {
  const fit::ValidatedCase v = fit::load_validated(src("configs/validated/drop-c9-campaign"));
  double k_rc = 0;
  for (const auto& p : v.parameters)
    if (p.label == "k_RC") k_rc = p.value;
  ASSERT_GT(k_rc, 0);
  const auto p = run_icarus("params " + src("configs/cases/drop-test-c9.yaml") + " --params " +
                            src("configs/validated/drop-c9-campaign"));
  ASSERT_EQ(p.status, 0) << p.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(p.out, m, std::regex("\\nk_RC +150 +([0-9.]+) ")));
  EXPECT_NEAR(std::stod(m[1]), k_rc, 1e-3 * k_rc);
  ASSERT_TRUE(std::regex_search(p.out, m, std::regex("\\nm_P_scale +1 +([0-9.]+) ")));
  EXPECT_EQ(std::stod(m[1]), 1.0) << "a per-drop mass belongs to its drop";
  const auto s = run_icarus("params " + src("configs/cases/drop-test-c9.yaml") + " --params " +
                            src("configs/validated/drop-c9-campaign") + " --set k_RC=140");
  ASSERT_TRUE(std::regex_search(s.out, m, std::regex("\\nk_RC +150 +([0-9.]+) ")));
  EXPECT_EQ(std::stod(m[1]), 140.0);
  Dir d("sim");
  const auto sim = run_icarus("sim " + src("configs/cases/drop-test-c9.yaml") + " --params " +
                              src("configs/validated/drop-c9-campaign") + " -q -o " + (d.p / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.out;
  const nlohmann::json sj = nlohmann::json::parse(slurp(d.p / "sim" / "summary.json"));
  EXPECT_EQ(sj["parameters"]["k_RC"].get<double>(), k_rc);
}
