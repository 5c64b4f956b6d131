// A seat file lists its parts (issue 31: "the seat is a configured assembly of them (the
// bundled SEU-3/A system file lists its parts)"): `parts:` names the components the
// seat is built from beside its seat/man, each with the lines it owns, in the order its
// passes run them (docs/configuration.md "A seat's parts"). The bundled seat builds the
// parts it lists and nothing else; a seat without a drogue is configuration (its WORD
// extracts the canopy, always as the Inertia-WORD, sec. III.F); every way a list can be
// wrong is refused at its element, with file:line:col.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/components/assembly.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/config/loader.hpp"
#include "sim/simulate.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace seat_parts_tests {

using namespace icarus;
namespace fs = std::filesystem;

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }

const std::string bundled_parts = "parts: [sequencer, drogue, word, recovery_chute, harness, man_alone, seat_alone]";

std::string bundled_seat() { return test::slurp(src("configs/systems/seu3a.yaml")); }

// The bundled seat file with its parts line replaced, and its drogue block taken out
// when `drop_drogue_block`.
std::string seat_with_parts(const std::string& parts_line, bool drop_drogue_block = false) {
  std::string s = bundled_seat();
  EXPECT_NE(s.find(bundled_parts), std::string::npos);
  s = test::replace_all(s, bundled_parts, parts_line);
  if (drop_drogue_block) {
    const std::size_t a = s.find("\ndrogue:"), b = s.find("\nword:");
    EXPECT_NE(a, std::string::npos);
    EXPECT_NE(b, std::string::npos);
    s.erase(a, b - a);
  }
  return s;
}

std::string seat_without_drogue() {
  return seat_with_parts("parts: [sequencer, word, recovery_chute, harness, man_alone, seat_alone]", true);
}

// The roles of an assembly's components, in order.
std::vector<std::string> roles(const Model& m) {
  const auto a = make_assembly(m, m.nominal(), Environment{});
  std::vector<std::string> out;
  for (const auto& c : a->components()) out.push_back(c->role());
  return out;
}
}  // namespace

// The bundled seat builds what it lists, in that order, each part followed by the lines
// it owns (the drogue's two bridle legs, the WORD's lanyard, the chute's two risers);
// the same file without its `parts:` line builds the SEU-3/A's parts too, and runs bit
// for bit as the bundled one (the list is the build, not a second description of it).
TEST(SeatParts, TheBundledSeatIsBuiltFromThePartsItLists) {
  const Model m = config::load_case(src("configs/cases/flight-250kt-10000ft.yaml"));
  const std::vector<std::string> listed = {"sequencer", "drogue", "word", "recovery_chute", "harness", "man_alone",
                                           "seat_alone"};
  EXPECT_EQ(m.system.parts, listed);
  std::vector<std::string> table;  // (a seat system built in code has every kind, the table's)
  for (const SeatPartKind& k : seat_part_kinds()) table.push_back(k.name);
  EXPECT_EQ(SeatSystem{}.parts, table);
  EXPECT_TRUE(m.system.has_drogue);
  EXPECT_TRUE(m.system.has_word);
  const std::vector<std::string> expected = {"carrier", "ejection_seat", "sequencer", "drogue", "line", "line",
                                             "word", "line", "recovery_chute", "line", "line",
                                             "harness", "man_alone", "seat_alone"};
  EXPECT_EQ(roles(m), expected);

  const fs::path dir = test::temp_dir("seat_parts_default");
  const Model d = config::load_case(
      test::case_with_system(dir, "configs/cases/flight-250kt-10000ft.yaml", test::replace_all(bundled_seat(), bundled_parts, "")));
  EXPECT_EQ(d.system.parts, listed);
  SimOptions o;
  o.end_time_s = 2.5;  // through the drogue, the WORD and separation
  const Trajectory a = simulate(m, m.nominal(), o), b = simulate(d, d.nominal(), o);
  ASSERT_EQ(a.data.size(), b.data.size());
  EXPECT_TRUE(std::equal(a.data.begin(), a.data.end(), b.data.begin(),
                         [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); }));
}

// A seat without a drogue, as configuration: `parts:` without it and no drogue block.
// Nothing of the drogue is built (no drogue.* channel, no bridle, no drogue event, none of
// its six parameters bound); the WORD fires dt_WRDI after the sequencer releases it, as
// the Inertia-WORD (there is no drogue line to aim along), extracts the canopy, and the
// man comes down under it at the rate he does with the drogue (the same canopy: 1 %).
// Until the drogue's projection (t_DP 0.40 s) the drogue is packed and acts on nothing,
// so the seat/man's rows before it are those of the seat with a drogue, bit for bit:
// taking the part out takes out its physics and nothing else.
TEST(SeatParts, ASeatWithoutADrogueIsConfigurationItsWordExtractsTheCanopy) {
  const fs::path dir = test::temp_dir("seat_parts_no_drogue");
  const std::string case_file = "configs/cases/flight-250kt-10000ft.yaml";
  const Model m = config::load_case(test::case_with_system(dir, case_file, seat_without_drogue()));
  EXPECT_FALSE(m.system.has_drogue);
  const std::vector<std::string> expected = {"carrier", "ejection_seat", "sequencer", "word", "line", "recovery_chute",
                                             "line", "line", "harness", "man_alone", "seat_alone"};
  EXPECT_EQ(roles(m), expected);
  const std::vector<ParamId> bound = bound_parameters(m);
  for (Param p : {Param::t_DP, Param::k_DC, Param::k_SDC, Param::eta_SDC, Param::CDS_DC_scale, Param::m_DC_scale})
    EXPECT_EQ(std::count(bound.begin(), bound.end(), ParamId(p)), 0) << param_name(p);
  EXPECT_EQ(std::count(bound.begin(), bound.end(), ParamId(Param::dt_WRDI)), 1);

  const Trajectory t = simulate(m, m.nominal());
  for (const auto& ch : t.channels) EXPECT_EQ(ch.name.find("drogue"), std::string::npos) << ch.name;
  for (const auto& e : t.events) EXPECT_EQ(e.name.find("drogue"), std::string::npos) << e.name;
  EXPECT_FALSE(t.summary.has_drogue);  // summary.json: no drogue_bridle peak
  EXPECT_EQ(t.summary.word_mode, "inertia-word");
  const auto release = t.event_time("word_release"), ignition = t.event_time("word_ignition");
  ASSERT_TRUE(release && ignition);
  EXPECT_NEAR(*ignition - *release, m.nominal()[Param::dt_WRDI], 1e-9);
  ASSERT_TRUE(t.event_time("recovery_line_stretch"));
  ASSERT_TRUE(t.event_time("seat_man_separation"));
  ASSERT_TRUE(t.summary.full_inflation);
  EXPECT_TRUE(t.summary.canopy_carrying);

  // at the run's end (both at the case's end time, 60 s): the same canopy
  const Model with = config::load_case(src(case_file));
  const Trajectory w = simulate(with, with.nominal());
  ASSERT_EQ(t.summary.t_end_s, w.summary.t_end_s);
  EXPECT_NEAR(t.summary.final_descent_rate_ft_s, w.summary.final_descent_rate_ft_s,
              0.01 * w.summary.final_descent_rate_ft_s);

  const double t_dp = with.nominal()[Param::t_DP];
  int compared = 0;
  for (const auto& ch : w.channels) {
    if (ch.name.rfind("seat.", 0) != 0) continue;
    const int cw = w.column(ch.name), ct = t.column(ch.name);
    ASSERT_GE(ct, 0) << ch.name;
    for (std::size_t r = 0; r < w.rows() && w.at(r, 0) < t_dp - 0.05; ++r) {
      ASSERT_EQ(t.at(r, 0), w.at(r, 0));
      const double a = t.at(r, ct), b = w.at(r, cw);
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << ch.name << " at " << w.at(r, 0) << " s";
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

// Every way a parts list can be wrong is refused at its element (file:line:col of the
// list or of the block), and so is a drogue test of a seat that has no drogue.
TEST(SeatParts, AWrongPartsListIsRefusedAtItsElement) {
  const fs::path dir = test::temp_dir("seat_parts_refused");
  const std::string case_file = "configs/cases/flight-250kt-10000ft.yaml";
  auto refusal = [&](const std::string& system_text) { return test::case_refusal(dir, case_file, system_text); };
  struct Case {
    std::string system, message;
  };
  const std::vector<Case> cases = {
      {seat_with_parts("parts: [sequencer, drogue, word, recovery_chute, harness, man_alone, seat_alone, tractor]"),
       "unknown part 'tractor' (a seat's parts: sequencer, drogue, word, recovery_chute, harness, man_alone, seat_alone)"},
      {seat_with_parts("parts: [sequencer, drogue, word, word, recovery_chute, harness, man_alone, seat_alone]"),
       "the part 'word' is listed twice"},
      {seat_with_parts("parts: [sequencer, word, drogue, recovery_chute, harness, man_alone, seat_alone]"),
       "the part 'drogue' is listed after 'word': a seat's parts run in this order"},
      {seat_with_parts("parts: [sequencer, drogue, word, recovery_chute, harness, seat_alone]"),
       "the seat lists no man_alone (the man alone after separation (sec. III.H)): every seat has its sequencer"},
      {seat_with_parts("parts: [sequencer, recovery_chute, harness, man_alone, seat_alone]", true),
       "nothing extracts the recovery canopy"},
      {seat_with_parts("parts: [sequencer, word, recovery_chute, harness, man_alone, seat_alone]"),
       "a drogue: block, but the seat's parts do not list drogue"},
      {seat_with_parts("parts: []"), "expected a list of the seat's parts"},
      {seat_with_parts("parts: sequencer"), "expected a list of the seat's parts"},
  };
  for (const Case& c : cases) {
    const std::string msg = refusal(c.system);
    EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
    EXPECT_NE(msg.find("sys.yaml:"), std::string::npos) << msg;  // file:line:col
  }
  {  // the WORD listed without its block: one message, at the list
    std::string s = bundled_seat();
    const std::size_t a = s.find("\nword:"), b = s.find("\nsequencer:");
    s.erase(a, b - a);
    const std::string msg = refusal(s);
    EXPECT_NE(msg.find("sys.yaml:19:8: parts: the part 'word' is listed, and the file has no word: block"),
              std::string::npos) << msg;
    EXPECT_EQ(msg.find("word.attach_point_ccs_ft"), std::string::npos) << msg;  // not one per key of the block
  }
  // a drogue test starts the seat on its drogue
  const std::string msg = test::case_refusal(dir, "configs/cases/drogue-seat-250kt.yaml", seat_without_drogue());
  EXPECT_NE(msg.find("stage 'seat_drogue' starts a seat on its drogue, and a seat of"), std::string::npos) << msg;
}

}  // namespace seat_parts_tests
