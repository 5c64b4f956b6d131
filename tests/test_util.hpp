#pragma once
// Helpers shared by the test files.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "sim/carriers/carrier.hpp"
#include "sim/config/loader.hpp"
#include "sim/params.hpp"
#include "sim/trajectory.hpp"

namespace icarus::test {

inline std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }

// The icarus command run through the shell (args as typed), stdout and stderr together.
struct CmdResult {
  int status = -1;  // exit status; -1 when a signal ended it
  std::string out;
};
inline CmdResult run_shell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

inline CmdResult run_icarus(const std::string& args) {
  return run_shell(std::string(ICARUS_BINARY) + " " + args + " 2>&1");
}
// The same, run from folder dir (a command that looks for configs/ where it runs).
inline CmdResult run_icarus_in(const std::string& dir, const std::string& args) {
  return run_shell("cd '" + dir + "' && " + std::string(ICARUS_BINARY) + " " + args + " 2>&1");
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Plain text edits and searches for the tests (std::regex costs minutes of compile time
// under the sanitizers and says no more here).
// Every occurrence of `from` replaced by `to`.
inline std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}
// After every occurrence of `prefix`, the rest of its line replaced by `rest`.
inline std::string replace_rest_of_line(std::string s, const std::string& prefix, const std::string& rest) {
  for (std::size_t p = s.find(prefix); p != std::string::npos; p = s.find(prefix, p + prefix.size() + rest.size())) {
    const std::size_t from = p + prefix.size();
    const std::size_t eol = s.find('\n', from);
    s.replace(from, (eol == std::string::npos ? s.size() : eol) - from, rest);
  }
  return s;
}
// The whitespace-separated words of each line of `text`.
inline std::vector<std::vector<std::string>> words_per_line(const std::string& text) {
  std::vector<std::vector<std::string>> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::vector<std::string> w;
    for (std::string word; ls >> word;) w.push_back(word);
    lines.push_back(std::move(w));
  }
  return lines;
}
// The number written right after the first `key` in `text`; NaN when there is none.
inline double number_after(const std::string& text, const std::string& key) {
  const std::size_t p = text.find(key);
  if (p == std::string::npos) return std::nan("");
  const char* begin = text.c_str() + p + key.size();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  return end == begin ? std::nan("") : v;
}

// The report's printed model from a parameter set of the bundled seat: the terms beyond
// it that parameters switch (docs/formulation.md P-1 riser hysteresis, P-2 slider-block
// dashpots, P-3 rate damping, P-6 the harness damper) off.
inline ParameterSet printed_terms_off(ParameterSet p) {
  p[Param::eta_RC] = 0.0;
  p[Param::c_SB] = 0.0;
  p[Param::c_H] = 0.0;
  p[Param::damp_M_scale] = 0.0;
  p[Param::damp_SA_scale] = 0.0;
  p[Param::damp_S_scale] = 0.0;
  p[Param::eta_SDC] = 0.0;
  p[Param::eta_WRD] = 0.0;
  return p;
}
// The bundled seat file with the Inertia-WORD firing as F-1 prints it (P-5 is a key,
// word.inertia_thrust_axis_ccs, not a parameter): the key's line removed.
inline std::string seat_file_with_printed_word_axis() {
  std::string s = slurp(src("configs/systems/seu3a.yaml"));
  const std::size_t at = s.find("\n  inertia_thrust_axis_ccs:");
  if (at != std::string::npos) s.erase(at, s.find('\n', at + 1) - at);
  return s;
}

// The bundled seat file with its keys of the printed model's geometry that are not
// parameters taken out: the Inertia-WORD firing as F-1 prints it (P-5) and the drogue's
// bridle of one leg (P-12: drogue.lower_bridle_attach_ccs_ft removed).
inline std::string seat_file_with_printed_geometry() {
  std::string s = seat_file_with_printed_word_axis();
  const std::size_t at = s.find("\n  lower_bridle_attach_ccs_ft:");
  if (at != std::string::npos) s.erase(at, s.find('\n', at + 1) - at);
  return s;
}

// The bundled drop-test system with `canopy_keys` (YAML lines at its canopy block's
// indentation) before its canopy's fill_exponent, as dir/sys.yaml, and the bundled case
// `case_name` (drop-test-c9, drop-test-c9-release) on it as dir/case.yaml; returns the
// case's path.
inline std::string drop_test_with_canopy_keys(const std::filesystem::path& dir, const std::string& canopy_keys,
                                              const std::string& case_name) {
  const std::string at = "      fill_exponent: 2.0";
  const std::string sys = slurp(src("configs/systems/drop-test-c9.yaml"));
  if (sys.find(at) == std::string::npos) throw std::logic_error("drop-test-c9.yaml: no '" + at + "' line");
  std::ofstream(dir / "sys.yaml") << replace_all(sys, at, canopy_keys + at);
  std::ofstream(dir / "case.yaml") << replace_all(slurp(src("configs/cases/" + case_name + ".yaml")),
                                                  "system: ../systems/drop-test-c9.yaml", "system: sys.yaml");
  return (dir / "case.yaml").string();
}

// The integral of a channel (an airspeed: the distance flown through the air, docs P-11)
// from t0 to t1 by the trapezoid rule over the rows, the partial end intervals
// interpolated; NaN cells (a body not yet in the run) count as 0.
inline double integral_of(const Trajectory& t, const std::string& channel, double t0, double t1) {
  const int c = t.column(channel);
  if (c < 0) return std::nan("");
  auto v = [&](std::size_t r) { return std::isfinite(t.at(r, c)) ? t.at(r, c) : 0.0; };
  double sum = 0.0;
  for (std::size_t r = 1; r < t.rows(); ++r) {
    const double ta = t.at(r - 1, 0), tb = t.at(r, 0);
    if (tb <= t0 || ta >= t1 || tb <= ta) continue;
    const double a = std::max(ta, t0), b = std::min(tb, t1);
    auto at = [&](double x) { return v(r - 1) + (v(r) - v(r - 1)) * (x - ta) / (tb - ta); };
    sum += 0.5 * (at(a) + at(b)) * (b - a);
  }
  return sum;
}

// A fresh folder under the temp directory, unique to this process.
inline std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("icarus_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// A bundled case run on another system: writes dir/sys.yaml (system_text) and
// dir/case.yaml (the bundled case with its `system:` line pointing there); returns the
// case's path.
inline std::string case_with_system(const std::filesystem::path& dir, const std::string& case_rel,
                                    const std::string& system_text) {
  std::ofstream(dir / "sys.yaml") << system_text;
  std::string c = slurp(src(case_rel));
  const auto at = c.find("\nsystem:");
  c.replace(at + 1, c.find('\n', at + 1) - at - 1, "system: sys.yaml");
  std::ofstream(dir / "case.yaml") << c;
  return (dir / "case.yaml").string();
}

// The loader's message for a bundled case on another system (case_with_system), or
// empty when it loads.
inline std::string case_refusal(const std::filesystem::path& dir, const std::string& case_rel,
                                const std::string& system_text) {
  try {
    config::load_case(case_with_system(dir, case_rel, system_text));
    return "";
  } catch (const config::ConfigException& e) {
    return e.what();
  }
}

// The bundled seat file's deployment bag line (docs P-15, P-17: the progressive strip,
// F_CH 5 lbf), and the same file with P-7's timed strip in its place (t_BS s), for the
// tests of the timed strip.
inline const std::string bundled_bag_hold_line = "    canopy_hold_force_lbf: 5.0";
inline std::string seat_file_with_timed_strip(double t_bs_s = 0.04) {
  const std::string sys = slurp(src("configs/systems/seu3a.yaml"));
  if (sys.find(bundled_bag_hold_line) == std::string::npos) return sys;  // (the test's own check fails)
  return replace_all(sys, bundled_bag_hold_line, "    strip_time_s: " + std::to_string(t_bs_s));
}
// The same in memory: a loaded seat model's bag with the timed strip t_BS.
inline void use_timed_strip(Model& m, double t_bs_s = 0.04) {
  m.system.recovery_chute.progressive_strip = false;
  m.system.recovery_chute.F_CH_lbf = 0.0;
  m.system.recovery_chute.t_BS_s = t_bs_s;
}

// Level coordinated flight at true airspeed V (ft/s), bank mu, angle of attack alpha.
inline AircraftSetup level_flight(double V, double mu, double alpha, double altitude_ft = 10000.0) {
  AircraftSetup a;
  a.true_airspeed_ft_s = V;
  a.altitude_ft = altitude_ft;
  a.flight_path_rad = 0;
  a.heading_rad = 0;
  a.bank_rad = mu;
  a.n_x = Schedule::constant(0.0, "n_x");
  a.n_y = Schedule::constant(1.0 / std::cos(mu), "n_y");
  a.n_z = Schedule::constant(0.0, "n_z");
  a.roll_rate_rad_s = Schedule::constant(0.0, "p");
  a.alpha_rad = Schedule::constant(alpha, "alpha");
  return a;
}

}  // namespace icarus::test
