// SI or imperial per key (issue "Real test articles and real telemetry"; docs
// configuration.md "Units"): a system or case file may give any dimensioned key in SI,
// the unit in the key's suffix deciding (`length_m` for `length_ft`, `mass_kg` for
// `weight_lbf`), converted on load with the same checks. The conversion factors are
// checked against their definitions; the SI form of a bundled system and case runs as
// the imperial one; errors name the key as the file spells it.
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim/config/loader.hpp"
#include "sim/config/yaml_reader.hpp"
#include "sim/simulate.hpp"
#include "tests/test_util.hpp"

namespace units_tests {

using namespace icarus;
using icarus::test::src;
namespace fs = std::filesystem;

namespace {

// A scalar as YAML flow text: a number as it is (or divided by f), anything else quoted.
std::string scalar_text(const std::string& v, double f) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  const bool number = !v.empty() && end == v.c_str() + v.size();
  if (number) return f == 1.0 ? v : fmt::format("{:.17g}", x / f);
  std::string q = "\"";
  for (char c : v) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

// The file in YAML flow style with every key that has an SI twin renamed to it and the
// numbers under it divided by its factor (building yaml-cpp nodes is too slow for the
// seat's tables). `renamed` counts the keys converted.
std::string to_si(const YAML::Node& n, double f, int& renamed) {
  if (n.IsScalar()) return scalar_text(n.Scalar(), f);
  std::string out;
  if (n.IsSequence()) {
    for (const auto& e : n) out += (out.empty() ? "" : ", ") + to_si(e, f, renamed);
    return "[" + out + "]";
  }
  if (n.IsMap()) {
    for (const auto& kv : n) {
      std::string k = kv.first.Scalar();
      double fk = f;
      if (auto tw = config::si_twin(k)) {
        k = tw->si_key;
        fk = f * tw->si_to_imperial;
        ++renamed;
      }
      out += (out.empty() ? "" : ", ") + k + ": " + to_si(kv.second, fk, renamed);
    }
    return "{" + out + "}";
  }
  return "null";
}

// The SI form of a bundled case and its system, in dir: returns the case's path.
std::string si_case(const fs::path& dir, const std::string& case_rel, int& renamed) {
  YAML::Node c = YAML::LoadFile(src(case_rel));
  const std::string sys_rel = c["system"].as<std::string>();
  const YAML::Node sys = YAML::LoadFile((fs::path(src(case_rel)).parent_path() / sys_rel).string());
  std::ofstream(dir / "sys.yaml") << to_si(sys, 1.0, renamed) << "\n";
  c["system"] = "sys.yaml";
  std::ofstream(dir / "case.yaml") << to_si(c, 1.0, renamed) << "\n";
  return (dir / "case.yaml").string();
}

void expect_same_run(const std::string& case_rel, int min_renamed, double end_time_s) {
  const fs::path dir = test::temp_dir("units_" + fs::path(case_rel).stem().string());
  int renamed = 0;
  const std::string si = si_case(dir, case_rel, renamed);
  EXPECT_GE(renamed, min_renamed) << "keys converted to SI";
  const Model a = config::load_case(src(case_rel));
  const Model b = config::load_case(si);
  // each value back in imperial units is the file's to an ulp or two (v / f * f)
  for (const auto& info : all_params())
    EXPECT_NEAR(b.nominal()[info.id], a.nominal()[info.id], 4e-16 * std::abs(a.nominal()[info.id])) << info.name;
  // At the default tolerance (1e-8) an ulp in an input can flip one step's accept or
  // reject and so move events by the integration error (up to 4e-7 s, docs/architecture.md);
  // at 1e-11 what is left is the ulp's own effect. Measured to 4 s at zero/zero: events
  // up to 1.8e-9 s apart (drogue full inflation, after the bridle's snatch), channels
  // 1e-6 of their range at most (the drogue bridle's tension in its snatch). Bounds:
  // 5x and 10x those. A missed or
  // wrong conversion moves things by whole percent.
  SimOptions opt;
  opt.end_time_s = end_time_s;
  opt.step = a.settings.step;
  opt.step->rtol = opt.step->atol = 1e-11;
  const Trajectory ta = simulate(a, a.nominal(), opt), tb = simulate(b, b.nominal(), opt);
  ASSERT_EQ(ta.events.size(), tb.events.size());
  for (std::size_t i = 0; i < ta.events.size(); ++i) {
    EXPECT_EQ(ta.events[i].name, tb.events[i].name);
    EXPECT_NEAR(ta.events[i].t_s, tb.events[i].t_s, 1e-8) << ta.events[i].name;
  }
  ASSERT_EQ(ta.channels.size(), tb.channels.size());
  ASSERT_EQ(ta.rows(), tb.rows());
  for (std::size_t c = 1; c < ta.channels.size(); ++c) {
    double range = 0.0;
    for (std::size_t r = 0; r < ta.rows(); ++r)
      if (std::isfinite(ta.at(r, c))) range = std::max(range, std::abs(ta.at(r, c)));
    for (std::size_t r = 0; r < ta.rows(); ++r) {
      const double x = ta.at(r, c);
      double y = tb.at(r, c);
      if (std::isnan(x)) {
        EXPECT_TRUE(std::isnan(y));
        continue;
      }
      if (ta.channels[c].unit == "deg" && std::abs(x - y) > 180.0) y += x > y ? 360.0 : -360.0;  // psi, phi wrap at 180
      ASSERT_NEAR(x, y, 1e-5 * (range + 1.0)) << ta.channels[c].name << " at " << ta.at(r, 0);
    }
  }
  fs::remove_all(dir);
}

}  // namespace

TEST(Units, TheFactorsAreTheirDefinitions) {
  auto f = [](const std::string& k) { return config::si_twin(k)->si_to_imperial; };
  EXPECT_EQ(config::si_twin("length_ft")->si_key, "length_m");
  EXPECT_DOUBLE_EQ(f("length_ft"), 1.0 / 0.3048);
  EXPECT_DOUBLE_EQ(f("launch_speed_ft_s"), 1.0 / 0.3048);
  EXPECT_DOUBLE_EQ(f("drag_area_ft2"), 10.763910416709722);  // ft^2 per m^2
  EXPECT_EQ(config::si_twin("weight_lbf")->si_key, "mass_kg");
  EXPECT_DOUBLE_EQ(f("weight_lbf"), 2.2046226218487757);     // lbf the standard weight of 1 kg
  EXPECT_EQ(config::si_twin("strip_force_lbf")->si_key, "strip_force_N");
  EXPECT_DOUBLE_EQ(f("strip_force_lbf"), 0.22480894309971047);  // lbf per N
  EXPECT_EQ(config::si_twin("stiffness_lbf_ft")->si_key, "stiffness_N_m");
  EXPECT_DOUBLE_EQ(f("stiffness_lbf_ft"), 0.068521765856791759);  // lbf/ft per N/m
  EXPECT_EQ(config::si_twin("damping_lbf_s_ft")->si_key, "damping_N_s_m");
  EXPECT_DOUBLE_EQ(f("damping_lbf_s_ft"), 0.068521765856791759);
  EXPECT_EQ(config::si_twin("harness_damping_ftlbf_s")->si_key, "harness_damping_Nm_s");
  EXPECT_DOUBLE_EQ(f("harness_damping_ftlbf_s"), 0.73756214927726541);  // ft lbf per N m
  EXPECT_EQ(config::si_twin("inertia_slug_ft2")->si_key, "inertia_kg_m2");
  EXPECT_DOUBLE_EQ(f("inertia_slug_ft2"), 0.73756214927726541);  // slug ft^2 per kg m^2
  EXPECT_EQ(config::si_twin("speed_ktas")->si_key, "speed_tas_m_s");
  EXPECT_DOUBLE_EQ(f("speed_ktas"), 1.9438444924406046);  // kt per m/s
  EXPECT_FALSE(config::si_twin("fill_exponent"));
  EXPECT_FALSE(config::si_twin("alpha_deg"));
}

TEST(Units, TheSiDropTestFromReleaseRunsAsTheImperialOne) {
  expect_same_run("configs/cases/drop-test-c9-release.yaml", 15, 20.0);
}

TEST(Units, TheSiSeatAtZeroZeroRunsAsTheImperialOne) {
  // to 4 s: catapult, rockets, drogue, WORD, the recovery chute's phases, separation
  expect_same_run("configs/cases/zero-zero.yaml", 60, 4.0);
}

TEST(Units, ErrorsNameTheKeyAsTheFileSpellsItWithItsUnit) {
  const fs::path dir = test::temp_dir("units_errors");
  int renamed = 0;
  const std::string si = si_case(dir, "configs/cases/drop-test-c9-release.yaml", renamed);
  std::string sys = test::slurp(dir / "sys.yaml");
  auto load_error = [&](const std::string& text) {
    std::ofstream(dir / "sys.yaml") << text;
    try {
      config::load_case(si);
    } catch (const config::ConfigException& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  // a negative length in m: the SI key, and the range in m
  std::string bad = test::replace_all(sys, "length_m: 8.2296", "length_m: -8.2296");
  ASSERT_NE(bad, sys);
  std::string msg = load_error(bad);
  EXPECT_NE(msg.find("sys.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("components[2].line.length_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("value -8.2296 is out of range: must be > 0"), std::string::npos) << msg;
  // both units of one quantity
  bad = test::replace_all(sys, "length_m: 8.2296", "length_m: 8.2296, length_ft: 27");
  msg = load_error(bad);
  EXPECT_NE(msg.find("'length_ft' and 'length_m' are the same quantity in two units: give one"), std::string::npos)
      << msg;
  // a missing key names both spellings
  bad = test::replace_all(sys, "nominal_diameter_m:", "diameter_m:");
  msg = load_error(bad);
  EXPECT_NE(msg.find("missing required key 'nominal_diameter_ft' (or 'nominal_diameter_m')"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'diameter_m'"), std::string::npos) << msg;
  fs::remove_all(dir);
}

}  // namespace units_tests
