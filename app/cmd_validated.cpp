// icarus accept and icarus rerun: validated cases (fit/validated.hpp).
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include "app/commands.hpp"
#include "app/output.hpp"
#include "fit/validated.hpp"
#include "reports/rerun.hpp"

namespace fs = std::filesystem;

namespace icarus::app {

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct AcceptArgs {
  std::string fit_dir, out, criteria, by;
  bool force = false, quiet = false;
  bool replace = false;  // --replace: an accepted case in the folder is replaced (kept in its history/)
};

// Why a fit may not be accepted as it stands (empty: it may).
std::vector<std::string> refusals(const nlohmann::json& j) {
  std::vector<std::string> why;
  const auto& res = j.at("result");
  if (!res.value("usable", false)) why.push_back("the fit is not usable (" + res.value("termination", "") + ")");
  for (const auto& p : j.at("parameters")) {
    if (p.value("at_bound", false)) why.push_back(fmt::format("{} is at a bound", p.value("id", "")));
    if (!p["std_error"].is_number()) why.push_back(fmt::format("{} has no standard error (not identifiable)", p.value("id", "")));
  }
  const auto nulls = j.at("uncertainty").value("null_directions", nlohmann::json::array());
  for (const auto& n : nulls) why.push_back("unidentifiable direction " + n.get<std::string>());
  if (j.contains("adequacy")) {
    const auto& chi = j["adequacy"]["chi_square"];
    if (chi["p_upper"].is_number() && chi["p_upper"].get<double>() < 1e-3)
      why.push_back(fmt::format("s^2 = {:.4g} on {} degrees of freedom is far above 1 (P = {:.2g}): the model or the "
                                "sigmas do not describe the records",
                                chi.value("s2", 0.0), chi.value("dof", 0), chi["p_upper"].get<double>()));
  } else {
    why.push_back("fit.json holds no adequacy tests (a fit from an older icarus): run the fit again");
  }
  return why;
}

int run_accept(const AcceptArgs& a) {
  const fs::path fd(a.fit_dir);
  // an acceptance is a QA record: who accepted it is never a guess
  const char* user = std::getenv("USER");
  const std::string by = !a.by.empty() ? a.by : (user && *user ? user : "");
  if (by.empty()) {
    std::cerr << "icarus: accept: who accepts it? No --by and no $USER: give --by NAME (the acceptance record names "
                 "its reviewer)\n";
    return exit_bad_input;
  }
  // an accepted case in the folder is replaced only when told, and its record kept
  fit::FileList history;
  if (std::error_code ec; fs::is_regular_file(fs::path(a.out) / "validated.yaml", ec)) {
    std::string who = "someone", when = "an earlier time";
    try {
      const fit::ValidatedCase old = fit::load_validated(a.out);
      if (!old.accepted_by.empty()) who = old.accepted_by;
      if (!old.accepted_at.empty()) when = old.accepted_at;
    } catch (const std::exception&) {  // unreadable: still an acceptance nobody asked to replace
    }
    if (!a.replace) {
      std::cerr << fmt::format("icarus: accept: {} holds a validated case (accepted by {} at {}): an acceptance is a QA "
                               "record, not replaced unless asked; --replace replaces it and keeps the earlier one in "
                               "{}/history/\n",
                               a.out, who, when, a.out);
      return exit_bad_input;
    }
    // the earlier acceptance and its history, carried into the new folder's history/
    std::string stamp = when;
    for (char& ch : stamp)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-') ch = '-';
    std::set<std::string> names;
    if (fs::is_directory(fs::path(a.out) / "history", ec))
      for (const auto& e : fs::directory_iterator(fs::path(a.out) / "history", ec))
        if (e.is_regular_file()) {
          history.push_back({"history/" + e.path().filename().string(), slurp(e.path())});
          names.insert(history.back().first);
        }
    // (two acceptances in one second: the later one's files numbered)
    std::string prefix = "history/" + stamp;
    for (int n = 2; names.count(prefix + "-validated.yaml"); ++n) prefix = fmt::format("history/{}-{}", stamp, n);
    for (const char* f : {"validated.yaml", "spec.yaml"})
      if (fs::is_regular_file(fs::path(a.out) / f, ec)) history.push_back({prefix + "-" + f, slurp(fs::path(a.out) / f)});
    std::sort(history.begin(), history.end());
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(slurp(fd / "fit.json"));
    if (j.value("schema", "") != "icarus-fit-result/1") throw std::runtime_error("not an icarus-fit-result/1");
  } catch (const std::exception& e) {
    std::cerr << fmt::format("icarus: {}/fit.json: not the result of icarus fit ({})\n", a.fit_dir, e.what());
    return exit_bad_input;
  }
  if (!fs::is_regular_file(fd / "spec.yaml")) {
    std::cerr << fmt::format("icarus: {}/spec.yaml: missing (a fit folder from an older icarus): run the fit again\n",
                             a.fit_dir);
    return exit_bad_input;
  }
  fit::ValidatedCase v;
  try {
    if (!a.criteria.empty()) v.criteria = fit::load_criteria(a.criteria);
  } catch (const config::ConfigException& e) {
    std::cerr << e.errors().format() << fmt::format("icarus: {} error(s) in {}\n", e.errors().size(), a.criteria);
    return exit_bad_input;
  }
  std::vector<std::string> why;
  try {
    why = refusals(j);
  } catch (const nlohmann::json::exception& e) {
    std::cerr << fmt::format("icarus: {}/fit.json: {}\n", a.fit_dir, e.what());
    return exit_bad_input;
  }
  if (!why.empty() && !a.force) {
    std::cerr << fmt::format("icarus: {} is not accepted:\n", a.fit_dir);
    for (const auto& w : why) std::cerr << "  - " << w << "\n";
    std::cerr << "  (--force accepts it anyway and records why in the validated case)\n";
    return exit_check_failed;
  }
  // the spec as run, its records relative to the validated folder (resolved as the fit
  // resolved them: fit.json's record folders)
  const fs::path out_abs = fs::absolute(a.out).lexically_normal();
  YAML::Node spec;
  try {
    spec = YAML::Load(slurp(fd / "spec.yaml"));
    const auto& tests = j.at("tests");
    if (!spec["tests"].IsSequence() || spec["tests"].size() != tests.size())
      throw std::runtime_error("spec.yaml and fit.json disagree on the tests");
    for (std::size_t i = 0; i < tests.size(); ++i) {
      const fs::path rec = fs::absolute(tests[i].at("record").get<std::string>()).lexically_normal();
      if (!fs::is_directory(rec))
        throw std::runtime_error(fmt::format("record folder {} (test {}) is not there: run accept from the folder the "
                                             "fit was run in",
                                             rec.string(), tests[i].at("id").get<std::string>()));
      spec["tests"][i]["record"] = fs::relative(rec, out_abs).generic_string();
    }
  } catch (const std::exception& e) {
    std::cerr << fmt::format("icarus: {}: {}\n", a.fit_dir, e.what());
    return exit_bad_input;
  }
  v.name = out_abs.filename().string();
  v.accepted_by = by;
  {
    const std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    v.accepted_at = buf;
  }
  v.from_fit = fd.lexically_normal().generic_string();  // as named (a bundled case keeps no machine path)
  v.program = fmt::format("icarus {} ({}); fit by icarus {} ({})", io::version(), io::git_revision(),
                          j["program"].value("version", ""), j["program"].value("git_revision", ""));
  if (!why.empty()) {
    std::string w;
    for (const auto& s : why) w += (w.empty() ? "" : "; ") + s;
    v.forced = "--force over: " + w;
  }
  // fit.json as icarus fit writes it: a value of another JSON type, a number out of its
  // range, is a damaged or hand-edited file (bad input), never an abort
  try {
    fit::read_fit_result(j, v);
  } catch (const std::exception& e) {  // nlohmann::json::exception, or the checks above
    std::cerr << fmt::format("icarus: {}/fit.json: {}\n", a.fit_dir, e.what());
    return exit_bad_input;
  }
  YAML::Emitter ye;
  ye << spec;
  const std::string spec_text = "# The fit spec of this validated case, as run (from " + v.from_fit +
                                "); its record paths are relative to this folder.\n" + std::string(ye.c_str()) + "\n";
  std::optional<fit::OutputTarget> target = claim_output(a.out, "accept");
  if (!target) return exit_bad_input;
  try {
    fit::FileList files = {{"validated.yaml", fit::validated_yaml(v)}, {"spec.yaml", spec_text}};
    files.insert(files.end(), history.begin(), history.end());
    target->publish(files);
  } catch (const fit::OutputError& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (!a.quiet) {
    std::cout << fmt::format("accepted {} as {}: {} parameters{}\n", a.fit_dir, a.out, v.parameters.size(),
                             v.forced.empty() ? "" : " (FORCED: " + v.forced + ")");
    if (!history.empty())
      std::cout << fmt::format("  replaced the earlier acceptance: kept in {}/history/ ({} files)\n", a.out, history.size());
    // what the fit's adequacy tests flagged short of a refusal (correlated residuals: the
    // intervals' method says how they were widened)
    if (j.contains("adequacy"))
      for (const auto& w : j["adequacy"].value("warnings", nlohmann::json::array()))
        std::cout << "  warning: " << w.get<std::string>() << "\n";
    std::cout << fmt::format("re-check it with: icarus rerun {}\n", a.out);
  }
  return exit_ok;
}

struct RerunArgs {
  std::vector<std::string> cases;
  std::string out = "out/rerun";
  int threads = 0;
  bool quiet = false, progress = false;
  bool summary = false;  // --summary: a line per case (and its failing rows), not every row
};

int run_rerun(const RerunArgs& a) {
  std::vector<std::string> dirs;
  if (a.cases.empty()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("configs/validated", ec))
      if (fs::is_regular_file(e.path() / "validated.yaml")) dirs.push_back(e.path().string());
    std::sort(dirs.begin(), dirs.end());
    if (dirs.empty()) {
      std::cerr << "icarus: rerun: no validated case under configs/validated/ (name one, or run from the project folder)\n";
      return exit_bad_input;
    }
  } else {
    for (const auto& c : a.cases) {
      std::error_code ec;
      if (fs::is_directory(c, ec)) dirs.push_back(c);
      else if (fs::is_directory(fs::path("configs/validated") / c, ec)) dirs.push_back((fs::path("configs/validated") / c).string());
      else {
        std::cerr << fmt::format("icarus: rerun: '{}' is neither a folder nor a case under configs/validated/\n", c);
        return exit_bad_input;
      }
    }
  }
  std::vector<fit::ValidatedCase> cases;
  for (const auto& d : dirs) {
    try {
      cases.push_back(fit::load_validated(d));
    } catch (const config::ConfigException& e) {
      std::cerr << e.errors().format() << fmt::format("icarus: {}: {} error(s)\n", d, e.errors().size());
      return exit_bad_input;
    }
  }
  std::optional<fit::OutputTarget> target = claim_output(a.out, "rerun");
  if (!target) return exit_bad_input;
  const bool progress = !a.quiet && (a.progress || ::isatty(STDERR_FILENO));
  std::vector<fit::RerunResult> results(cases.size());
  std::vector<std::string> errors(cases.size());
  std::mutex mu;
  int done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  // cases in parallel, each on one thread: a case's tests are few, its cost one run each
  fit::parallel_for(static_cast<int>(cases.size()), fit::resolve_threads(a.threads), [&](int i) {
    try {
      results[static_cast<std::size_t>(i)] = fit::rerun(cases[static_cast<std::size_t>(i)]);
    } catch (const config::ConfigException& e) {
      errors[static_cast<std::size_t>(i)] = e.errors().format();
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(i)] = e.what();
    }
    if (progress) {
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      const auto& r = results[static_cast<std::size_t>(i)];
      std::cerr << fmt::format("  [{}/{}] {}: {} ({:.1f} s)\n", done, cases.size(), cases[static_cast<std::size_t>(i)].name,
                               !errors[static_cast<std::size_t>(i)].empty() ? "error" : r.pass() ? "pass" : "FAIL",
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  });
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (!errors[i].empty()) {
      std::cerr << fmt::format("icarus: {}: {}\n", dirs[i], errors[i]);
      return exit_bad_input;
    }
  nlohmann::json rj = {{"schema", "icarus-rerun/1"}, {"program", fmt::format("{} ({})", io::version(), io::git_revision())}};
  nlohmann::json cj = nlohmann::json::array();
  int passed = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& v = cases[i];
    const auto& r = results[i];
    nlohmann::json rows = nlohmann::json::array();
    int rows_passed = 0;
    for (const auto& row : r.rows) {
      rows.push_back({{"test", row.test}, {"item", row.item}, {"metric", row.metric}, {"limit", row.limit},
                      {"value", std::isfinite(row.value) ? nlohmann::json(row.value) : nlohmann::json(nullptr)},
                      {"pass", row.pass}, {"note", row.note}});
      rows_passed += row.pass;
    }
    nlohmann::json c = {{"name", v.name}, {"dir", dirs[i]}, {"pass", r.pass()}, {"rows_passed", rows_passed},
                        {"rows", rows}, {"accepted_by", v.accepted_by}, {"accepted_at", v.accepted_at},
                        {"from_fit", v.from_fit}, {"accepted_program", v.program}, {"forced", v.forced}};
    if (!r.simulated) c["error"] = "a simulation failed: " + r.error;
    passed += r.pass();
    cj.push_back(c);
  }
  rj["cases"] = cj;
  rj["cases_passed"] = passed;
  rj["pass"] = passed == static_cast<int>(cases.size());
  try {
    target->publish({{"rerun.json", rj.dump(2) + "\n"},
                     {"rerun.html", reports::rerun_html(rj)},
                     {"rerun.md", reports::rerun_markdown(rj)}});
  } catch (const fit::OutputError& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (!a.quiet && a.summary) {
    // a line per case: its checks passed, and each failing one under it
    std::size_t wc = 4;
    for (const auto& c : cj) wc = std::max(wc, c["name"].get<std::string>().size());
    for (const auto& c : cj) {
      const int n = static_cast<int>(c["rows"].size()), ok = c["rows_passed"].get<int>();
      std::cout << fmt::format("{:<{}}  {:>4}  {:>3} of {:>3} checks  accepted by {} at {}\n", c["name"].get<std::string>(),
                               wc, c["pass"].get<bool>() ? "pass" : "FAIL", ok, n, c["accepted_by"].get<std::string>(),
                               c["accepted_at"].get<std::string>());
      for (const auto& r : c["rows"])
        if (!r["pass"].get<bool>())
          std::cout << fmt::format("{:<{}}        NO: {} {} {} = {} (limit {:.4g})\n", "", wc, r["test"].get<std::string>(),
                                   r["item"].get<std::string>(), r["metric"].get<std::string>(),
                                   r["value"].is_number() ? fmt::format("{:.4g}", r["value"].get<double>()) : "-",
                                   r["limit"].get<double>())
                    << (r.value("note", "").empty() ? "" : fmt::format("{:<{}}            ({})\n", "", wc,
                                                                           r["note"].get<std::string>()));
    }
    std::cout << fmt::format("{} of {} cases pass; wrote {}/rerun.json, rerun.html, rerun.md\n", passed, cases.size(), a.out);
  } else if (!a.quiet) {
    std::size_t wc = 4, wt = 4, wi = 4, wm = 6;
    for (const auto& c : cj)
      for (const auto& r : c["rows"]) {
        wc = std::max(wc, c["name"].get<std::string>().size());
        wt = std::max(wt, r["test"].get<std::string>().size());
        wi = std::max(wi, r["item"].get<std::string>().size());
        wm = std::max(wm, r["metric"].get<std::string>().size());
      }
    std::cout << fmt::format("{:<{}}  {:<{}}  {:<{}}  {:<{}}  {:>8}  {:>10}  {}\n", "case", wc, "test", wt, "item", wi,
                             "metric", wm, "limit", "value", "pass");
    for (const bool want : {false, true})  // failing rows first
      for (const auto& c : cj)
        for (const auto& r : c["rows"])
          if (r["pass"].get<bool>() == want)
            std::cout << fmt::format("{:<{}}  {:<{}}  {:<{}}  {:<{}}  {:>8.4g}  {:>10}  {}\n", c["name"].get<std::string>(),
                                     wc, r["test"].get<std::string>(), wt, r["item"].get<std::string>(), wi,
                                     r["metric"].get<std::string>(), wm, r["limit"].get<double>(),
                                     r["value"].is_number() ? fmt::format("{:.4g}", r["value"].get<double>()) : "-",
                                     want ? "yes" : "NO")
                      << (r.value("note", "").empty() ? "" : "      (" + r["note"].get<std::string>() + ")\n");
    std::cout << fmt::format("{} of {} cases pass; wrote {}/rerun.json, rerun.html, rerun.md\n", passed, cases.size(), a.out);
  }
  return rj["pass"].get<bool>() ? exit_ok : exit_check_failed;
}

}  // namespace

Runner add_accept(CLI::App& app) {
  auto a = std::make_shared<AcceptArgs>();
  auto* c = app.add_subcommand("accept", "Accept a finished fit as a validated case (configs/validated/NAME)");
  c->add_option("FITDIR", a->fit_dir, "a folder written by icarus fit")->required()->check(CLI::ExistingDirectory);
  c->add_option("-o,--output", a->out, "the validated case's folder (configs/validated/NAME)")->required()->check(output_folder);
  c->add_option("--criteria", a->criteria, "acceptance criteria (YAML: rms_over_sigma, theil_u, theil_u_min_snr, "
                                           "event_dt_sigma, observation_z, channels.NAME)")
      ->check(CLI::ExistingFile);
  c->add_option("--by", a->by, "who accepts it (default: $USER; required when $USER is not set)");
  c->add_flag("--force", a->force, "accept a fit that is not usable as it stands; the reasons are recorded");
  c->add_flag("--replace", a->replace,
              "replace a validated case already in the folder (refused without it); the earlier acceptance is kept in "
              "its history/");
  c->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  c->footer("Example:\n  icarus accept out/fit-drop-campaign -o out/validated/drop-c9-campaign --by J.Smith\n"
            "  icarus accept out/fit-drop-campaign -o configs/validated/drop-c9-campaign --replace --by J.Smith\n"
            "Exit status: 0 accepted, 1 refused (a parameter at a bound or not identifiable, s^2 far above 1), "
            "2 bad input (and a folder that holds an accepted case, without --replace).");
  return [a]() { return run_accept(*a); };
}

Runner add_rerun(CLI::App& app) {
  auto a = std::make_shared<RerunArgs>();
  auto* c = app.add_subcommand("rerun", "Re-run validated cases against their records and score them");
  c->add_option("CASES", a->cases, "validated case folders or names under configs/validated/ (default: all of them)");
  c->add_option("-o,--output", a->out, "where rerun.json, rerun.html and rerun.md go (default: out/rerun)")->check(output_folder);
  c->add_option("--threads", a->threads, "cases run in parallel on this many threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  c->add_flag("--progress", a->progress, "print a line per finished case even when stderr is not a terminal");
  c->add_flag("--summary", a->summary, "print a line per case and its failing checks, not every check");
  c->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  c->footer("Example:\n  icarus rerun                       # every case under configs/validated/\n"
            "  icarus rerun --summary             # a line per case\n"
            "  icarus rerun drop-c9-campaign -o out/rerun-drop\n"
            "Exit status: 0 every check passes, 1 a check failed, 2 bad input.");
  return [a]() { return run_rerun(*a); };
}

}  // namespace icarus::app
