// Validated cases (fit/validated.cpp, icarus accept / rerun / sim --params): the bundled
// case re-runs clean; a tampered accepted set fails its checks and exits 1 with the
// failing rows first; a fit at a bound is refused unless forced, and the force is
// recorded; a case is run with the accepted set, --set on top.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <fmt/format.h>
#include <sstream>
#include <vector>

#include "fit/validated.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace validated_tests {

using namespace icarus;
namespace fs = std::filesystem;
using test::run_icarus;
using test::slurp;
using test::src;

namespace {
// A spec's record paths, written relative to its folder (../ to the project root and on),
// made absolute in the source tree so that a copy of the spec runs anywhere.
std::string records_from_source(std::string spec) {
  const std::string key = "record: ";
  for (std::size_t p = spec.find(key); p != std::string::npos; p = spec.find(key, p + 1)) {
    std::size_t q = p + key.size();
    while (spec.compare(q, 3, "../") == 0) q += 3;
    spec.replace(p + key.size(), q - p - key.size(), src(""));
  }
  return spec;
}
// The value column of `icarus params` for a parameter whose nominal is `nominal`.
double params_value(const std::string& out, const std::string& label, const std::string& nominal) {
  for (const auto& w : test::words_per_line(out))
    if (w.size() >= 3 && w[0] == label && w[1] == nominal) return std::stod(w[2]);
  return std::nan("");
}
struct Dir {
  fs::path p;
  explicit Dir(const std::string& name) : p(test::temp_dir("validated_" + name)) {}
  ~Dir() { fs::remove_all(p); }
};
}  // namespace

TEST(Validated, TheBundledCaseRerunsCleanAndATamperedSetFails) {
  Dir d("rerun");
  // every case under configs/validated/, from the project folder (under the sanitizers
  // the drop cases only: the system validation's whole records take minutes there)
#ifdef ICARUS_SANITIZED
  const std::string which = "drop-c9-campaign drop-test-c9 ";
  const std::size_t cases = 2;
#else
  const std::string which;
  const std::size_t cases = 8;
#endif
  const auto all = test::run_icarus_in(src(""), "rerun " + which + "-q -o " + (d.p / "all").string());
  EXPECT_EQ(all.status, 0) << all.out;
  const nlohmann::json rj = nlohmann::json::parse(slurp(d.p / "all" / "rerun.json"));
  ASSERT_EQ(rj["cases"].size(), cases);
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
  spec = records_from_source(spec);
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

// The system validation's stage 2 holds stage 1's accepted values (icarus fit --params:
// fit.json's `fixed`, kept by accept as `held`), so its rerun runs at them; and every
// shared parameter of the two stages holds the documented truth in its 95 % interval.
TEST(Validated, TheSystemValidationsStagesHoldEachOtherAndTheTruth) {
  const fit::ValidatedCase esc = fit::load_validated(src("configs/validated/seu3a-escape"));
  const fit::ValidatedCase rec = fit::load_validated(src("configs/validated/seu3a-recovery"));
  int held = 0;
  for (const auto& p : esc.parameters) {
    if (!p.test.empty()) continue;
    const auto h = std::find_if(rec.held.begin(), rec.held.end(), [&](const auto& x) { return x.first == p.label; });
    ASSERT_NE(h, rec.held.end()) << p.label << " not held by stage 2";
    EXPECT_EQ(h->second, p.value) << p.label;
    ++held;
  }
  EXPECT_EQ(held, 6);
  const std::vector<std::pair<std::string, double>> truth = {
      {"T_C_scale", 1.03}, {"T_R_scale", 0.96}, {"F_ADART", 560.0}, {"CF_S_scale", 1.05}, {"k_DC", 46.0},
      {"k_SDC", 850.0},    {"k_RC", 135.0},     {"n", 2.0},          {"k_SRC", 430.0}};
  int checked = 0;
  for (const fit::ValidatedCase* v : {&esc, &rec})
    for (const auto& p : v->parameters)
      for (const auto& [label, value] : truth)
        if (p.label == label) {
          // t(0.975) at these tens of thousands of dof is 1.96
          EXPECT_LE(std::abs(p.value - value), 1.96 * p.std_error) << label << " = " << p.value << " +- " << p.std_error;
          ++checked;
        }
  EXPECT_EQ(checked, 9);
}

TEST(Validated, AFitAtABoundIsRefusedUnlessForcedAndTheForceIsRecorded) {
  Dir d("accept");
  std::string spec = slurp(src("configs/fits/sled-300kt-catapult.yaml"));
  spec = records_from_source(spec);
  // T_C_scale may not reach its truth 1.03: the fit ends at the bound
  spec = test::replace_all(spec, "{id: T_C_scale, lower: 0.6, upper: 1.4", "{id: T_C_scale, lower: 0.6, upper: 1.01");
  spec = test::replace_all(spec, "max_iterations: 50", "max_iterations: 8");
  std::ofstream(d.p / "spec.yaml") << spec;
  ASSERT_EQ(run_icarus("fit " + (d.p / "spec.yaml").string() + " --no-report -q -o " + (d.p / "fit").string()).status, 0);
  const auto refused = run_icarus("accept " + (d.p / "fit").string() + " --by tester -o " + (d.p / "case").string());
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
  EXPECT_NEAR(params_value(p.out, "k_RC", "150"), k_rc, 1e-3 * k_rc) << p.out;
  EXPECT_EQ(params_value(p.out, "m_P_scale", "1"), 1.0) << "a per-drop mass belongs to its drop\n" << p.out;
  const auto s = run_icarus("params " + src("configs/cases/drop-test-c9.yaml") + " --params " +
                            src("configs/validated/drop-c9-campaign") + " --set k_RC=140");
  EXPECT_EQ(params_value(s.out, "k_RC", "150"), 140.0) << s.out;
  Dir d("sim");
  const auto sim = run_icarus("sim " + src("configs/cases/drop-test-c9.yaml") + " --params " +
                              src("configs/validated/drop-c9-campaign") + " -q -o " + (d.p / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.out;
  const nlohmann::json sj = nlohmann::json::parse(slurp(d.p / "sim" / "summary.json"));
  EXPECT_EQ(sj["parameters"]["k_RC"].get<double>(), k_rc);
}

namespace {
// A copy of the bundled drop-test-c9 case and its record, the spec pointing at the copy.
struct CaseCopy {
  Dir d;
  fs::path rec, cas;
  CaseCopy() : d("copy"), rec(d.p / "rec"), cas(d.p / "case") {
    fs::copy(src("testdata/records/drop-test-c9"), rec, fs::copy_options::recursive);
    fs::copy(src("configs/validated/drop-test-c9"), cas, fs::copy_options::recursive);
    std::string ry = slurp(rec / "record.yaml");  // its case, wherever the copy is
    ry = test::replace_rest_of_line(ry, "\ncase: ", src("configs/cases/drop-test-c9.yaml"));
    std::ofstream(rec / "record.yaml") << ry;
    std::string spec = slurp(cas / "spec.yaml");
    spec = test::replace_rest_of_line(spec, "record: ", rec.string());
    std::ofstream(cas / "spec.yaml") << spec;
  }
  test::CmdResult rerun(const std::string& flags = "") const {
    return run_icarus("rerun " + cas.string() + flags + " -o " + (d.p / "out").string());
  }
};
// The table row of a failed check: "case test item metric limit value NO" (item and
// metric may be several words)
bool failed_row(const std::string& out, const std::string& item, const std::string& metric) {
  std::vector<std::string> want{"drop-test-c9", "drop-test-c9-synth"};  // case, test
  for (const std::string& text : {item, metric})
    for (const auto& w : test::words_per_line(text)) want.insert(want.end(), w.begin(), w.end());
  for (const auto& w : test::words_per_line(out)) {
    if (w.size() != want.size() + 3 || w.back() != "NO") continue;
    if (std::equal(want.begin(), want.end(), w.begin())) return true;
  }
  return false;
}
}  // namespace

// Altered records fail their rerun (exit 1) and the table names the test, the channel
// or event and the metric: a channel scaled by 1.5, a marker moved by 40 ms (its sigma
// is 10 ms: 20 ms is 2 sigma, inside the 3-sigma criterion), the record's time shifted
// by 50 ms (the opening's load peaks then fall beside the model's).
TEST(Validated, AnAlteredRecordFailsItsRerunNamingTheCheck) {
  {
    CaseCopy c;
    const auto ok = c.rerun();
    ASSERT_EQ(ok.status, 0) << ok.out;
  }
  {
    CaseCopy c;
    std::string csv = slurp(c.rec / "telemetry.csv");
    std::istringstream in(csv);
    std::string line, out;
    std::getline(in, line);
    out = line + "\n";
    std::vector<std::string> head;
    {
      std::stringstream hs(line);
      std::string h;
      while (std::getline(hs, h, ',')) head.push_back(h);
    }
    const auto col = std::find(head.begin(), head.end(), "riser_right_load[lbf]") - head.begin();
    ASSERT_LT(static_cast<std::size_t>(col), head.size());
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      std::string x;
      while (std::getline(ls, x, ',')) f.push_back(x);
      if (line.back() == ',') f.push_back("");
      if (static_cast<std::size_t>(col) < f.size() && !f[static_cast<std::size_t>(col)].empty())
        f[static_cast<std::size_t>(col)] = fmt::format("{:.10g}", 1.5 * std::stod(f[static_cast<std::size_t>(col)]));
      for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
      out += "\n";
    }
    std::ofstream(c.rec / "telemetry.csv") << out;
    const auto r = c.rerun();
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_TRUE(failed_row(r.out, "riser_right_load", "rms/sigma")) << r.out;
    // --summary (issue 34): a line for the case and one for each failing check, no more
    const auto s = c.rerun(" --summary");
    EXPECT_EQ(s.status, 1) << s.out;
    EXPECT_NE(s.out.find("  FAIL  "), std::string::npos) << s.out;
    EXPECT_NE(s.out.find("NO: "), std::string::npos) << s.out;
    EXPECT_NE(s.out.find("riser_right_load rms/sigma"), std::string::npos) << s.out;
    EXPECT_EQ(s.out.find(" yes\n"), std::string::npos) << "a passing row in the summary:\n" << s.out;
    EXPECT_LT(std::count(s.out.begin(), s.out.end(), '\n'), std::count(r.out.begin(), r.out.end(), '\n') / 2) << s.out;
  }
  {
    CaseCopy c;
    std::string y = slurp(c.rec / "record.yaml");
    const std::string key = "canopy.full_inflation: {t_s: ";
    const double t = test::number_after(y, key);
    ASSERT_TRUE(std::isfinite(t)) << y;
    const std::size_t at = y.find(key) + key.size();
    y.replace(at, y.find_first_not_of("0123456789.", at) - at, fmt::format("{:.9g}", t + 0.040));
    std::ofstream(c.rec / "record.yaml") << y;
    const auto r = c.rerun();
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_TRUE(failed_row(r.out, "event canopy.full_inflation", "|dt|/sigma")) << r.out;
  }
  {
    CaseCopy c;
    std::string y = slurp(c.rec / "record.yaml");
    ASSERT_NE(y.find("time_zero_s: 0\n"), std::string::npos) << y;
    y = test::replace_all(y, "time_zero_s: 0\n", "time_zero_s: 0.05\n");
    std::ofstream(c.rec / "record.yaml") << y;
    const auto r = c.rerun();
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_TRUE(failed_row(r.out, "riser_right_load", "rms/sigma")) << r.out;
  }
}

// A case whose record is gone, or whose parameter the spec no longer fits: exit 2, the
// file and the key named.
TEST(Validated, AMissingRecordOrAnUnknownParameterIsBadInput) {
  {
    CaseCopy c;
    fs::remove_all(c.rec);
    const auto r = c.rerun();
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find((c.cas / "spec.yaml").string()), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("tests[0].record"), std::string::npos) << r.out;
  }
  {
    CaseCopy c;
    std::string y = slurp(c.cas / "validated.yaml");
    y = test::replace_all(y, "label: k_SRC", "label: k_XYZ");
    std::ofstream(c.cas / "validated.yaml") << y;
    const auto r = c.rerun();
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("validated.yaml"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("parameters[2].label: 'k_XYZ' is no parameter the spec"), std::string::npos) << r.out;
  }
  {
    // issue 33: a value outside its parameter's range is bad input (2), not a failed rerun (1)
    CaseCopy c;
    std::string y = slurp(c.cas / "validated.yaml");
    const std::size_t at = y.find("value: ", y.find("label: k_RC"));
    y.replace(at, y.find(',', at) - at, "value: -5");
    std::ofstream(c.cas / "validated.yaml") << y;
    const auto r = c.rerun();
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("validated.yaml:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(".value: k_RC = -5 is outside its range (0, 100000] ft"), std::string::npos) << r.out;
  }
  {
    // and `held:` of another YAML type is refused, not ignored
    CaseCopy c;
    std::ofstream(c.cas / "validated.yaml", std::ios::app) << "held: {id: n, value: 2}\n";
    const auto r = c.rerun();
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("held: expected a list of {id, value}"), std::string::npos) << r.out;
  }
}

// Accepting a fit and rerunning it gives the fit's own channel metrics (rms/sigma, Theil
// U): the accepted values are written to 17 digits, and the rerun scores the same rows.
TEST(Validated, AcceptThenRerunReproducesTheFitsOwnMetrics) {
  Dir d("reproduce");
  std::string spec = slurp(src("configs/fits/drop-test-c9.yaml"));
  spec = records_from_source(spec);
  std::ofstream(d.p / "spec.yaml") << spec;
  ASSERT_EQ(run_icarus("fit " + (d.p / "spec.yaml").string() + " --no-report -q -o " + (d.p / "fit").string()).status, 0);
  ASSERT_EQ(run_icarus("accept " + (d.p / "fit").string() + " -q --by tester -o " + (d.p / "case").string()).status, 0);
  ASSERT_EQ(run_icarus("rerun " + (d.p / "case").string() + " -q -o " + (d.p / "rerun").string()).status, 0);
  const nlohmann::json f = nlohmann::json::parse(slurp(d.p / "fit" / "fit.json"));
  const nlohmann::json r = nlohmann::json::parse(slurp(d.p / "rerun" / "rerun.json"));
  int compared = 0;
  for (const auto& c : f["tests"][0]["channels"]) {
    if (c["n"].get<int>() == 0) continue;
    for (const auto& row : r["cases"][0]["rows"]) {
      if (row["item"] != c["channel"]) continue;
      const std::string m = row["metric"];
      const double want = m == "rms/sigma" ? c["rms_over_sigma"].get<double>() : c["theil_u"].get<double>();
      EXPECT_NEAR(row["value"].get<double>(), want, 1e-9 * want) << c["channel"] << " " << m;
      ++compared;
    }
  }
  EXPECT_GT(compared, 10);
}
// Issue 33: a damaged fit.json is bad input, never an abort, and nothing is written: a
// value of another JSON type, an estimate outside its bounds, a negative standard error;
// and an empty -o names no folder.
TEST(Validated, ADamagedFitJsonOrAnEmptyOutputIsBadInputNotAnAbort) {
  Dir d("damaged");
  std::ofstream(d.p / "spec.yaml") << records_from_source(slurp(src("configs/fits/drop-test-c9.yaml")));
  ASSERT_EQ(run_icarus("fit " + (d.p / "spec.yaml").string() + " --no-report -q -o " + (d.p / "fit").string()).status, 0);
  const std::string good = slurp(d.p / "fit" / "fit.json");
  const auto empty_out = run_icarus("accept " + (d.p / "fit").string() + " -q --by tester -o ''");
  EXPECT_EQ(empty_out.status, 2) << empty_out.out;
  EXPECT_NE(empty_out.out.find("an empty folder name"), std::string::npos) << empty_out.out;
  const std::vector<std::pair<std::string, std::string>> damage = {
      {"a string for a number", "type must be number"},
      {"out of bounds", "outside its bounds"},
      {"negative se", "standard error >= 0"}};
  for (const auto& [what, message] : damage) {
    nlohmann::json j = nlohmann::json::parse(good);
    auto& p0 = j["parameters"][0];
    if (what == "a string for a number") p0["estimate"] = "135";
    if (what == "out of bounds") p0["estimate"] = p0["upper"].get<double>() * 2.0;
    if (what == "negative se") p0["std_error"] = -1.0;
    std::ofstream(d.p / "fit" / "fit.json") << j.dump(2);
    const auto r = run_icarus("accept " + (d.p / "fit").string() + " -q --force --by tester -o " + (d.p / "case").string());
    EXPECT_EQ(r.status, 2) << what << ": " << r.out;
    EXPECT_NE(r.out.find("fit.json: "), std::string::npos) << what << ": " << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << what << ": " << r.out;
    EXPECT_FALSE(fs::exists(d.p / "case")) << what;
  }
}

// An acceptance is a QA record (issue 34): accept names its reviewer or refuses (no --by
// and no $USER: exit 2, nothing written); a folder that holds an accepted case is not
// replaced unless --replace is given (exit 2, the case untouched, its reviewer named), and
// a replacement keeps every earlier acceptance under history/, the newest under its time.
TEST(Validated, AnAcceptedCaseIsReplacedOnlyWhenAskedAndKeptInItsHistory) {
  Dir d("replace");
  std::string spec = slurp(src("configs/fits/drop-test-c9.yaml"));
  spec = records_from_source(spec);
  std::ofstream(d.p / "spec.yaml") << spec;
  ASSERT_EQ(run_icarus("fit " + (d.p / "spec.yaml").string() + " --no-report -q -o " + (d.p / "fit").string()).status, 0);
  const std::string fit = (d.p / "fit").string(), out = (d.p / "case").string();
  const auto nobody = test::run_shell("env -u USER " + std::string(ICARUS_BINARY) + " accept " + fit + " -o " + out + " 2>&1");
  EXPECT_EQ(nobody.status, 2) << nobody.out;
  EXPECT_NE(nobody.out.find("give --by NAME"), std::string::npos) << nobody.out;
  EXPECT_FALSE(fs::exists(d.p / "case"));
  ASSERT_EQ(run_icarus("accept " + fit + " -q --by first -o " + out).status, 0);
  const std::string first = slurp(d.p / "case" / "validated.yaml");
  const auto again = run_icarus("accept " + fit + " --by second -o " + out);
  EXPECT_EQ(again.status, 2) << again.out;
  EXPECT_NE(again.out.find("accepted by first"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("--replace"), std::string::npos) << again.out;
  EXPECT_EQ(slurp(d.p / "case" / "validated.yaml"), first);
  ASSERT_EQ(run_icarus("accept " + fit + " -q --replace --by second -o " + out).status, 0);
  EXPECT_EQ(fit::load_validated(out).accepted_by, "second");
  ASSERT_EQ(run_icarus("accept " + fit + " -q --replace --by third -o " + out).status, 0);
  EXPECT_EQ(fit::load_validated(out).accepted_by, "third");
  // history/: the first and the second acceptance, each with its spec
  std::vector<std::string> kept;
  for (const auto& e : fs::directory_iterator(d.p / "case" / "history")) kept.push_back(slurp(e.path()));
  EXPECT_EQ(kept.size(), 4u);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), first), 1);
  int by_second = 0;
  for (const auto& k : kept) by_second += k.find("by: second") != std::string::npos ? 1 : 0;
  EXPECT_EQ(by_second, 1);
  // the case still reruns from its folder
  EXPECT_EQ(run_icarus("rerun " + out + " -q -o " + (d.p / "rerun").string()).status, 0);
}


// Issue 33: accept records the residuals each test's record gave the fit; a rerun whose
// record gives another count (a record replaced by a shorter one: most of its windows'
// samples gone, the checks that remain still passing) fails on it, and says why.
TEST(Validated, ARerunWhoseRecordLostItsSamplesFailsOnTheirCount) {
  Dir d("residual_count");
  fs::copy(src("testdata/records/drop-test-c9"), d.p / "rec", fs::copy_options::recursive);
  const std::string y = slurp(d.p / "rec" / "record.yaml");
  const std::string rel = "case: ../../../configs/cases/drop-test-c9.yaml";
  ASSERT_NE(y.find(rel), std::string::npos);
  std::ofstream(d.p / "rec" / "record.yaml") << std::string(y).replace(y.find(rel), rel.size(),
                                                                        "case: " + src("configs/cases/drop-test-c9.yaml"));
  std::ofstream(d.p / "spec.yaml") << "schema: icarus-fit/1\nname: count\ntests:\n  - record: " + (d.p / "rec").string() +
                                          "\nparameters:\n  - {id: k_RC, lower: 50, upper: 300}\n"
                                          "  - {id: n, lower: 1, upper: 4}\n  - {id: k_SRC, lower: 100, upper: 2000}\n";
  ASSERT_EQ(run_icarus("fit " + (d.p / "spec.yaml").string() + " -q --no-report -o " + (d.p / "fit").string()).status, 0);
  const auto acc = run_icarus("accept " + (d.p / "fit").string() + " --by tester -q -o " + (d.p / "val").string());
  ASSERT_EQ(acc.status, 0) << acc.out;
  const fit::ValidatedCase v = fit::load_validated((d.p / "val").string());
  ASSERT_EQ(v.residuals_per_test.size(), 1u);
  const long n = v.residuals_per_test[0].second;
  EXPECT_GT(n, 1000);
  const auto good = run_icarus("rerun " + (d.p / "val").string() + " --summary -o " + (d.p / "rr1").string());
  EXPECT_EQ(good.status, 0) << good.out;
  // a third of the telemetry's rows left
  std::istringstream in(slurp(d.p / "rec" / "telemetry.csv"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::ofstream out(d.p / "rec" / "telemetry.csv");
  for (std::size_t i = 0; i < lines.size() / 3; ++i) out << lines[i] << "\n";
  out.close();
  const auto bad = run_icarus("rerun " + (d.p / "val").string() + " -o " + (d.p / "rr2").string());
  EXPECT_EQ(bad.status, 1) << bad.out;
  EXPECT_NE(bad.out.find(fmt::format("the accepted fit had {} residuals in this test's windows", n)), std::string::npos)
      << bad.out;
}

}  // namespace validated_tests
