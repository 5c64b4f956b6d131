// A seat without a WORD (docs/formulation.md P-8; issue 9: "a seat without a WORD is
// configuration, not code"): the bundled SEU-3/A seat file with its `word:` block taken
// out (and `word` out of its parts) and the drogue's bridle tied where the WORD's drogue
// line was. Its drogue, tied
// to the seat until the sequencer opens the recovery container, then extracts the
// recovery canopy on its bridle and is cut loose when the WORD's lanyard would be.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>

#include "fit/measurement.hpp"
#include "sim/components/assembly.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/word.hpp"
#include "sim/config/loader.hpp"
#include "sim/simulate.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace drogue_extraction_tests {

using namespace icarus;
namespace fs = std::filesystem;

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }

const std::string drogue_line = "drogue:                          # sec. III.D-E (lines-first stabilisation drogue)\n";
const std::string attach_line = "  bridle_attach_ccs_ft: [-0.35, 3.3, 0.0]   # where the WORD's drogue line was\n";

// The seat file without its `word:` block; `attach`: with the drogue's bridle point.
std::string seat_without_word(bool attach = true) {
  std::string s = test::slurp(src("configs/systems/seu3a.yaml"));
  const std::size_t a = s.find("\nword:"), b = s.find("\nsequencer:");
  EXPECT_NE(a, std::string::npos);
  EXPECT_NE(b, std::string::npos);
  s.erase(a, b - a);
  // (and out of the seat's parts, issue 31)
  const std::string parts = "parts: [sequencer, drogue, word, recovery_chute,";
  EXPECT_NE(s.find(parts), std::string::npos);
  s = test::replace_all(s, parts, "parts: [sequencer, drogue, recovery_chute,");
  EXPECT_NE(s.find(drogue_line), std::string::npos);
  if (attach) s = test::replace_all(s, drogue_line, drogue_line + attach_line);
  return s;
}

double event_time(const Trajectory& t, const std::string& name) {
  const auto e = t.event_time(name);
  EXPECT_TRUE(e) << "no " << name;
  return e.value_or(std::nan(""));
}
}  // namespace

// From handle pull at 250 KEAS / 10,000 ft and at 300 KEAS / 5,000 ft (the drogue has
// stretched and fills before the container opens): the container opens on the
// sequencer's delay, the drogue's taut bridle takes the pack out at that instant, the
// canopy is extracted, the man separates on his risers and the canopy fills; there is
// no WORD (no word.* channel, no word_ignition, no WORD parameter to fit). Between the
// pack's leaving and the cut the bridle carries the canopy: at the row of its largest
// tension in that interval, the pull the recovery chute is given (its extractor, in the
// same evaluation) is that tension along the bridle from the canopy to the drogue, to
// 1e-9 of it (Newton's third law across the two components; a pull given to the wrong
// body, or none, misses by the whole tension). After the cut the drogue has left the run.
TEST(DrogueExtraction, ASeatWithoutAWordIsConfigurationItsDrogueExtractsTheCanopy) {
  const fs::path dir = test::temp_dir("no_word");
  for (const char* file : {"configs/cases/flight-250kt-10000ft.yaml", "configs/cases/flight-300kt-5000ft.yaml"}) {
    const Model m = config::load_case(test::case_with_system(dir, file, seat_without_word()));
    EXPECT_FALSE(m.system.has_word);
    const std::vector<ParamId> bound = bound_parameters(m);
    EXPECT_EQ(std::count(bound.begin(), bound.end(), Param::dt_WRDI), 0) << file;
    EXPECT_EQ(std::count(bound.begin(), bound.end(), Param::k_SWRD), 0) << file;
    EXPECT_EQ(std::count(bound.begin(), bound.end(), Param::k_DC), 1) << file;
    const ParameterSet p = m.nominal();
    const Trajectory t = simulate(m, p);
    {  // the WORD's parameters, which no component of it declares, change nothing
      ParameterSet pw = p;
      pw[Param::dt_WRDI] = 0.5;
      pw[Param::k_SWRD] = 3.0 * p[Param::k_SWRD];
      const Trajectory tw = simulate(m, pw);
      ASSERT_EQ(tw.data.size(), t.data.size()) << file;
      EXPECT_EQ(std::memcmp(tw.data.data(), t.data.data(), t.data.size() * sizeof(double)), 0) << file;
    }
    EXPECT_EQ(t.column("word.x"), -1) << file;
    EXPECT_EQ(t.column("line.word_lanyard.tension"), -1) << file;
    EXPECT_FALSE(t.event_time("word_ignition")) << file;
    EXPECT_EQ(t.summary.word_mode, "") << file;
    EXPECT_FALSE(t.summary.has_word) << file;  // summary.json: no word_lanyard peak
    const double t_open = event_time(t, "recovery_container_open"), t_pack = event_time(t, "recovery_line_stretch");
    const double t_sep = event_time(t, "seat_man_separation"), t_fire = event_time(t, "spreader_gun_fire");
    EXPECT_LT(event_time(t, "drogue_line_stretch"), t_open) << file;
    EXPECT_EQ(t_pack, t_open) << file << ": the drogue's bridle was taut when the container opened";
    EXPECT_LT(t_pack, t_sep) << file;
    ASSERT_TRUE(t.summary.full_inflation) << file;
    EXPECT_GT(t.summary.full_inflation_t_s, t_sep) << file;
    EXPECT_TRUE(t.summary.canopy_carrying) << file;
    // the extraction: the row of the largest bridle tension between the pack's leaving
    // and the cut (a bagged canopy: line stretch, at separation)
    const double t_cut = std::min(t_sep, t_fire);
    const int tension = t.column("line.drogue_bridle.tension");
    ASSERT_GE(tension, 0);
    std::size_t r_max = 0;
    double T_max = 0.0;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const double tr = t.at(r, 0);
      if (tr > t_pack && tr < t_cut && t.at(r, tension) > T_max) {
        T_max = t.at(r, tension);
        r_max = r;
      }
    }
    ASSERT_GT(T_max, 50.0) << file << ": the drogue does not pull the canopy out";
    const double t_mid = t.at(r_max, 0);
    const Environment env{m.settings.atmosphere, m.settings.wind_efcs_ft_s, m.settings.terrain_elevation_ft,
                          &m.carrier, &m.settings};
    const std::unique_ptr<Assembly> mid = make_assembly(m, p, env);
    SimOptions o;
    o.end_time_s = t_mid;
    o.sample_times = {t_mid};
    o.at_end = [&mid](const Assembly& ran) { mid->take_stages_of(ran); };
    const Trajectory run = simulate(m, p, o);
    mid->evaluate(t_mid, run.state_at_end.data());
    const DrogueComponent* drogue = nullptr;
    const RecoveryChuteComponent* chute = nullptr;
    for (const auto& c : mid->components()) {
      EXPECT_EQ(dynamic_cast<const WordComponent*>(c.get()), nullptr) << file << ": a WORD component";
      if (auto* d = dynamic_cast<const DrogueComponent*>(c.get())) drogue = d;
      if (auto* rc = dynamic_cast<const RecoveryChuteComponent*>(c.get())) chute = rc;
    }
    ASSERT_TRUE(drogue && chute);
    const double* yd = drogue->state(run.state_at_end.data());
    const double* yc = chute->state(run.state_at_end.data());
    const Vec3 along = (Vec3(yd[0], yd[1], yd[2]) - Vec3(yc[0], yc[1], yc[2])).normalized();
    const double T = run.at(0, run.column("line.drogue_bridle.tension"));
    EXPECT_NEAR(T, T_max, 1e-6 * T_max) << file << ": the rerun to t_mid is not the run";
    const Vec3 F = mid->find_body("chute")->force_E;  // what the canopy integrates (its lines' sum)
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(F[i], T * along[i], 1e-9 * T) << file << " axis " << i;
    // after the cut: the drogue has left the run (its channels empty)
    const int dx = t.column("drogue.x");
    for (std::size_t r = 0; r < t.rows(); ++r)
      if (t.at(r, 0) > t_cut + 1e-9) {
        EXPECT_TRUE(std::isnan(t.at(r, dx))) << file << " at " << t.at(r, 0);
        break;
      }
  }
  fs::remove_all(dir);
}

// The bridle's point on the seat is the drogue block's when there is no WORD, and only
// then (one place for it): missing without a WORD, or given beside one, the loader names
// the key.
TEST(DrogueExtraction, TheBridlesPointIsRequiredWithoutAWordAndRefusedBesideOne) {
  const fs::path dir = test::temp_dir("no_word_keys");
  auto error_of = [&](const std::string& system_text) {
    try {
      config::load_case(test::case_with_system(dir, "configs/cases/sled-300kt.yaml", system_text));
    } catch (const config::ConfigException& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  const std::string missing = error_of(seat_without_word(false));
  EXPECT_NE(missing.find("drogue.bridle_attach_ccs_ft"), std::string::npos) << missing;
  EXPECT_NE(missing.find("sys.yaml"), std::string::npos) << missing;
  std::string both = test::slurp(src("configs/systems/seu3a.yaml"));
  both = test::replace_all(both, drogue_line, drogue_line + attach_line);
  const std::string twice = error_of(both);
  EXPECT_NE(twice.find("drogue.bridle_attach_ccs_ft"), std::string::npos) << twice;
  EXPECT_NE(twice.find("word.drogue_line_attach_ccs_ft"), std::string::npos) << twice;
  fs::remove_all(dir);
}

// What a record may name is what the model's components declare (fit/measurement.cpp:
// model_names): the bundled seat's bodies, lines and events are the fixed SEU-3/A names
// a record is checked against before its case is read (the same sets), and a seat
// without a WORD has no `word` body, no `word_lanyard` line and no `word_ignition`.
TEST(DrogueExtraction, ARecordOfASeatWithoutAWordCannotNameAWord) {
  using Set = std::set<std::string>;
  auto set = [](const std::vector<std::string>& v) { return Set(v.begin(), v.end()); };
  const fit::ModelNames fixed = fit::seat_system_names();
  const fit::ModelNames with = fit::model_names(config::load_case(src("configs/cases/sled-300kt.yaml")));
  EXPECT_EQ(set(with.rigid_bodies), set(fixed.rigid_bodies));
  EXPECT_EQ(set(with.particles), set(fixed.particles));
  EXPECT_EQ(set(with.lines), set(fixed.lines));
  EXPECT_EQ(set(with.events), set(fixed.events));
  const fs::path dir = test::temp_dir("no_word_names");
  const fit::ModelNames without =
      fit::model_names(config::load_case(test::case_with_system(dir, "configs/cases/sled-300kt.yaml", seat_without_word())));
  EXPECT_TRUE(without.is_rigid_body("seat") && without.is_rigid_body("man"));
  EXPECT_TRUE(without.is_particle("drogue") && without.is_particle("chute"));
  EXPECT_TRUE(without.is_line("drogue_bridle") && without.is_line("riser_left"));
  EXPECT_FALSE(without.is_particle("word"));
  EXPECT_FALSE(without.is_line("word_lanyard"));
  EXPECT_FALSE(without.has_event("word_ignition"));
  EXPECT_FALSE(without.has_event("drogue_not_deployed"));  // docs E-3: a WORD's mode
  EXPECT_TRUE(without.has_event("recovery_container_open"));
  fs::remove_all(dir);
}

// What a record may name is read from what each component declares (its bodies() and
// line_names(), no list of kinds): the seat alone, a rigid body whose channels a sensor
// reads, is one of the seat's bodies; an angular-rate sensor on it reads its own q
// column after separation (NaN before it flies), and its specific force its az.
TEST(DrogueExtraction, TheSeatAloneIsABodyARecordMayName) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const fit::ModelNames n = fit::model_names(m);
  EXPECT_TRUE(n.is_rigid_body("seat_alone"));
  EXPECT_TRUE(fit::seat_system_names().is_rigid_body("seat_alone"));
  SimOptions o;
  o.end_time_s = 3.0;
  const Trajectory t = simulate(m, m.nominal(), o);
  fit::SensorSpec gyro;
  gyro.quantity = fit::Quantity::angular_rate;
  gyro.body = "seat_alone";
  gyro.axis = 1;
  fit::SensorSpec acc = gyro;
  acc.quantity = fit::Quantity::specific_force;
  acc.axis = 2;
  const fit::SensorModel q(gyro, t.channels), az(acc, t.channels);
  const int cq = t.column("seat_alone.q"), caz = t.column("seat_alone.az");
  ASSERT_GE(cq, 0);
  ASSERT_GE(caz, 0);
  int flying = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (std::isnan(t.at(r, cq))) continue;
    ++flying;
    EXPECT_EQ(q.value(t, r), t.at(r, cq)) << "row " << r;
    EXPECT_EQ(az.value(t, r), t.at(r, caz)) << "row " << r;
  }
  EXPECT_GT(flying, 100);  // separation at about 1.4 s, rows at the case's rate to 3 s
}

}  // namespace drogue_extraction_tests
