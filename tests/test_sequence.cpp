// The SEU-3/A sequencer (sec. II decision table, as data) and the whole sequence
// from handle pull to full inflation (sec. III.D-I).
#include <gtest/gtest.h>

#include <set>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <tuple>

#include "sim/components/assembly.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/line.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/sequencer.hpp"
#include "sim/components/word.hpp"
#include "sim/config/loader.hpp"
#include "sim/core/units.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/simulate.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace sequence_tests {

using namespace icarus;

// outside the anonymous namespace: a test fixture's parameter, and the fixture is not
// in the main file of a unity build (-Wsubobject-linkage)
struct Expect {
  const char* file;
  const char* row;
  const char* word_mode;
  bool drogue_before_word;  // drogue line stretch before WORD ignition (Drogue-WORD)
  bool container_at_release;// container opens at WORD release (below Y_RCO) or at 14,000 ft
};

void PrintTo(const Expect& e, std::ostream* os) { *os << e.file; }

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }

// Events that must come in this order in every mode (each present). The bundled seat's
// canopy leaves a deployment bag (docs P-7): it fills from canopy stretch, after line
// stretch (seat/man separation).
const char* ordered[] = {"catapult_ignition",   "catapult_unlock",       "sbr_ignition",
                         "word_release",        "word_ignition",         "recovery_line_stretch",
                         "firing_lanyard_stretch", "seat_man_separation", "canopy_stretch",
                         "spreader_gun_fire",   "full_inflation"};
}  // namespace

class DecisionTable : public ::testing::TestWithParam<Expect> {};

TEST_P(DecisionTable, BundledCaseTakesItsRowInTheDocumentedOrder) {
  const Expect e = GetParam();
  const Model m = config::load_case(src(std::string("configs/cases/") + e.file + ".yaml"));
  SimOptions o;
  o.output_rate_hz = 100;
  const Trajectory t = simulate(m, m.nominal(), o);
  EXPECT_EQ(t.summary.mode, e.row) << e.file;
  EXPECT_EQ(t.summary.word_mode, e.word_mode) << e.file;
  // The sequencer (its own component) sensed the seat at SBR ignition: KEAS = V sqrt(rho /
  // rho_0) from the seat's recorded airspeed and height at that instant, and released
  // the WORD its row's delay later.
  const double t_sbr = *t.event_time("sbr_ignition");
  std::size_t r_sbr = 0;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.at(r, 0) == t_sbr && !std::isnan(t.at(r, t.column("seat.airspeed")))) r_sbr = r;
  ASSERT_EQ(t.at(r_sbr, 0), t_sbr) << e.file << ": no row at SBR ignition";
  const double rho = atmosphere(m.settings.atmosphere, t.at(r_sbr, t.column("seat.y"))).density_slug_ft3;
  const double rho0 = atmosphere(AtmosphereModel::us1976, 0.0).density_slug_ft3;
  EXPECT_NEAR(t.summary.mode_keas,
              units::ft_s_to_kt(t.at(r_sbr, t.column("seat.airspeed")) * std::sqrt(rho / rho0)), 1e-9)
      << e.file;
  const Param delays[3] = {Param::delay_short, Param::delay_intermediate, Param::delay_long};
  int delay = -1;
  for (const SequencerRow& row : m.system.sequencer.rows)
    if (row.name == e.row) delay = row.delay;
  ASSERT_GE(delay, 0) << e.file;
  EXPECT_NEAR(*t.event_time("word_release") - t_sbr, m.nominal()[delays[delay]], 1e-12) << e.file;
  double prev = -1.0;
  for (const char* name : ordered) {
    const auto te = t.event_time(name);
    ASSERT_TRUE(te) << e.file << ": no " << name;
    EXPECT_GE(*te, prev) << e.file << ": " << name << " out of order";
    prev = *te;
  }
  const double wi = *t.event_time("word_ignition"), wr = *t.event_time("word_release");
  const auto dls = t.event_time("drogue_line_stretch");
  if (e.drogue_before_word) {
    ASSERT_TRUE(dls) << e.file;
    EXPECT_LT(*dls, wi) << e.file;
  } else if (e.container_at_release) {
    // docs E-3: the Inertia-WORD with the container open: the drogue is not deployed
    // (sec. III.D, "the drogue chute opening equations are not computed")
    EXPECT_FALSE(dls) << e.file;
    const auto nd = t.event_time("drogue_not_deployed");
    ASSERT_TRUE(nd) << e.file;
    EXPECT_EQ(*nd, wi) << e.file;
  } else {
    // docs E-3: the container shut (above 14,000 ft), the drogue stays on its line to the
    // fired WORD and stretches behind it (sec. II)
    ASSERT_TRUE(dls) << e.file;
    EXPECT_GT(*dls, wi) << e.file;
    EXPECT_FALSE(t.event_time("drogue_not_deployed")) << e.file;
  }
  const double open = *t.event_time("recovery_container_open");
  if (e.container_at_release) {
    EXPECT_NEAR(open, wr, 1e-12) << e.file;
  } else {
    // above 14,000 ft the container opens within 50 ft of 14,000 ft (US 1976: pressure
    // altitude = geometric altitude), found on the recorded seat height
    EXPECT_GT(open, wr + 1.0) << e.file;
    const int cy = t.column("seat.y");
    double best = 1e9, y_at = 0;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const double d = std::abs(t.at(r, 0) - open);
      if (d < best && !std::isnan(t.at(r, cy))) { best = d; y_at = t.at(r, cy); }
    }
    EXPECT_LT(best, 0.011) << e.file;
    EXPECT_NEAR(y_at, 14000.0, 50.0) << e.file;
  }
  // the man ends under a full canopy (or on the ground after it)
  EXPECT_TRUE(t.summary.full_inflation) << e.file;
  EXPECT_GT(t.summary.full_inflation_altitude_ft, m.settings.terrain_elevation_ft) << e.file;
}

INSTANTIATE_TEST_SUITE_P(
    Rows, DecisionTable,
    // the short delay of the recalibrated seat (0.3 s since docs E-3; 1.5 s before, which
    // let the drogue stretch first and gave every low-speed row the Drogue-WORD) fires
    // the WORD before the drogue's line stretches at 0-200 KEAS: the report's low-speed
    // Inertia-WORD (sec. II)
    ::testing::Values(Expect{"zero-zero", "low-speed-low-altitude", "inertia-word", false, true},
                      Expect{"sled-150kt", "low-speed-low-altitude", "inertia-word", false, true},
                      Expect{"flight-200kt-20000ft", "low-speed-high-altitude", "inertia-word", false, false},
                      Expect{"flight-300kt-5000ft", "high-speed-low-altitude", "drogue-word", true, true},
                      Expect{"sled-450kt", "high-speed-low-altitude", "drogue-word", true, true},
                      Expect{"flight-250kt-10000ft", "high-speed-mid-altitude", "drogue-word", true, true},
                      Expect{"flight-400kt-12000ft", "high-speed-mid-altitude", "drogue-word", true, true},
                      Expect{"flight-300kt-25000ft", "high-speed-high-altitude", "drogue-word", true, false}),
    [](const ::testing::TestParamInfo<Expect>& i) {
      std::string n = i.param.file;
      for (char& c : n)
        if (c == '-') c = '_';
      return n;
    });

TEST(Sequence, FullInflationConvergesUnderToleranceHalving) {
  const Model m = config::load_case(src("configs/cases/flight-300kt-5000ft.yaml"));
  SimOptions a, b;
  a.record = b.record = false;
  a.end_time_s = b.end_time_s = 4.0;  // full inflation at 3.1 s (docs P-11)
  a.step = b.step = m.settings.step;
  b.step->rtol *= 0.5;
  b.step->atol *= 0.5;
  const Trajectory ta = simulate(m, m.nominal(), a), tb = simulate(m, m.nominal(), b);
  ASSERT_TRUE(ta.event_time("full_inflation") && tb.event_time("full_inflation"));
  EXPECT_LT(std::abs(*ta.event_time("full_inflation") - *tb.event_time("full_inflation")), 1e-4);
  for (const char* e : {"drogue_line_stretch", "recovery_line_stretch", "spreader_gun_fire", "seat_man_separation"})
    EXPECT_LT(std::abs(*ta.event_time(e) - *tb.event_time(e)), 1e-4) << e;
}

TEST(Sequence, SeparationConservesPositionAndVelocityOfTheParts) {
  // At separation the man and the seat alone start where the seat/man was: their
  // mass-weighted C.G. and momentum equal the seat/man's (sec. III.H-I initial values).
  const Model m = config::load_case(src("configs/cases/zero-zero.yaml"));
  const Trajectory t = simulate(m, m.nominal());
  const auto ts = t.event_time("seat_man_separation");
  ASSERT_TRUE(ts);
  const StateSnapshot& s = t.summary.separation_state;
  ASSERT_TRUE(s.valid);
  // first row after separation: man and seat alone present, seat/man absent
  std::size_t r = 0;
  while (r < t.rows() && t.at(r, 0) < *ts) ++r;
  ASSERT_LT(r, t.rows());
  EXPECT_TRUE(std::isnan(t.at(r, t.column("seat.x"))));
  const double Wm = m.system.man.weight_lbf, Wsa = m.system.seat_alone.weight_lbf;
  const double dt = t.at(r, 0) - *ts;  // < 1 output interval
  for (const char* ax : {"x", "y", "z"}) {
    const int i = std::string("xyz").find(ax[0]);
    const double cg = (Wm * t.at(r, t.column(std::string("man.") + ax)) +
                       Wsa * t.at(r, t.column(std::string("seat_alone.") + ax))) / (Wm + Wsa);
    EXPECT_NEAR(cg, s.position_ft[i] + s.velocity_efcs_ft_s[i] * dt, 0.05 + 20.0 * dt * dt) << ax;
  }
}

TEST(Sequence, DriOfTheSeatManMatchesItsAccelerationChannel) {
  const Model m = config::load_case(src("configs/cases/zero-zero.yaml"));
  const Trajectory t = simulate(m, m.nominal());
  EXPECT_GT(t.summary.dri, 5.0);
  EXPECT_LT(t.summary.dri, 40.0);
  // the DRI of the catapult + rocket stroke exceeds the peak headward g of a slower
  // pulse only by the dynamic overshoot (<= 1.5 for any single pulse)
  EXPECT_LT(t.summary.dri, 1.5 * t.summary.seat_man.magnitude.value);
}

// The sequencer's decision (SequencerComponent::sense; issue 31: its physics and its
// declarations in one class): the first row of the decision table holding the sensed
// KEAS and pressure altitude (bands closed below, open above), its delay parameter and
// the container's opening pressure; no row: an error naming both.
TEST(SequencerUnit, TakesTheFirstRowHoldingTheSensedStateAndNamesAGap) {
  const Model m = config::load_case(std::string(ICARUS_SOURCE_DIR) + "/configs/cases/sled-300kt.yaml");
  const Sequencer& spec = m.system.sequencer;
  auto row = [&](double keas, double alt) { return SequencerComponent::sense(spec, 0.16, keas, alt); };
  auto delay = [&](const SequencerComponent::RunState& s) {
    return SequencerComponent::delay_parameter_of(spec.rows.at(static_cast<std::size_t>(s.row)).delay);
  };
  EXPECT_EQ(spec.rows[static_cast<std::size_t>(row(224.9, 0.0).row)].name, "low-speed-low-altitude");
  EXPECT_EQ(delay(row(224.9, 0.0)), Param::delay_short);
  EXPECT_EQ(spec.rows[static_cast<std::size_t>(row(225.0, 0.0).row)].name, "high-speed-low-altitude");  // 225 opens the next band
  EXPECT_EQ(delay(row(225.0, 0.0)), Param::delay_intermediate);
  const SequencerComponent::RunState s = row(400.0, 7000.0);
  EXPECT_EQ(spec.rows[static_cast<std::size_t>(s.row)].name, "high-speed-mid-altitude");
  EXPECT_EQ(delay(s), Param::delay_long);
  EXPECT_EQ(s.row, 3);
  EXPECT_EQ(s.keas, 400.0);
  EXPECT_EQ(s.pressure_altitude_ft, 7000.0);
  EXPECT_FALSE(s.container_open || s.word_released);
  EXPECT_DOUBLE_EQ(s.Y_RCO_psf, atmosphere(AtmosphereModel::us1976, 14000.0).pressure_psf);
  try {
    row(2500.0, 0.0);
    ADD_FAILURE() << "no row covers 2,500 KEAS";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("2500.0 KEAS"), std::string::npos) << e.what();
  }
}

// The seat/man body as a unit of its own (sim/seat/seat_man_body.*): riding the
// carrier (nothing integrated, the carrier's seat point published), on the rails from
// catapult unlock (where the carrier holds it), free when the last slider block leaves
// its rail, gone at separation; its guards follow its stage. Free, at rest in still
// air, upright, with every force element off: gravity alone.
TEST(SeatManBodyUnit, ItsStageMovesThroughLockedRailsFreeAndItsForcesFollow) {
  const Model m = config::load_case(std::string(ICARUS_SOURCE_DIR) + "/configs/cases/zero-zero.yaml");
  const ParameterSet p = m.nominal();
  const int nc = m.carrier.state_size();
  SeatManBodyDynamics body(m, p, nc);
  SeatWitnessTable table;
  body.declare_witnesses(table);
  table.finish();
  ASSERT_EQ(table.size(), 10);  // catapult separation, six slider blocks, DART start and end, ground
  EXPECT_EQ(table.witnesses()[body.witnesses().block_exit[3]].name, "slider_block_4_exit");
  EXPECT_EQ(table.witnesses()[body.witnesses().ground].direction, Crossing::falling);
  const SeatManBodyDynamics::Witnesses& w = body.witnesses();
  using Stage = SeatManBodyDynamics::Stage;
  std::vector<double> y(static_cast<std::size_t>(nc + 13), 0.0), dy(y.size(), 0.0);
  m.carrier.initial_state(y.data());
  EXPECT_TRUE(body.locked() && body.active() && !body.moving());
  for (int g = 0; g < 10; ++g) EXPECT_FALSE(body.guard_active(g)) << g;
  Outputs out = Outputs::inactive();
  CarrierInstant now(m.carrier);
  now.evaluate(0.0, y.data(), dy.data());
  const CarrierKinematics kin = now.kinematics();
  body.forces(0.0, now, y.data(), dy.data(), &out, Vec3::Zero(), Vec3::Zero(), AirState{});
  for (int i = nc; i < nc + 13; ++i) EXPECT_EQ(dy[i], 0.0);  // riding the carrier
  EXPECT_NEAR(out.accel_g.norm(), 1.0, 1e-9);  // a stand at rest: 1 g against gravity
  body.unlock(kin, y.data() + nc);
  double held[13];
  locked_seat_state(m.system, kin, held);
  for (int i = 0; i < 13; ++i) EXPECT_EQ(y[nc + i], held[i]);
  EXPECT_EQ(body.stage(), Stage::on_rails);
  EXPECT_TRUE(body.state().catapult_on && body.guard_active(w.catapult_separation) && body.guard_active(w.ground));
  for (int b = 0; b < 5; ++b) EXPECT_FALSE(body.block_exit(b)) << b;
  EXPECT_TRUE(body.block_exit(5));  // the last: rail exit
  EXPECT_EQ(body.stage(), Stage::free);
  EXPECT_FALSE(body.guard_active(w.block_exit[0]));
  EXPECT_TRUE(body.guard_active(w.dart_start));
  body.dart_start();
  EXPECT_TRUE(body.guard_active(w.dart_end) && !body.guard_active(w.dart_start));
  body.dart_end();
  body.catapult_separation();
  // free, upright (SMCS = EFCS), at rest in still air, nothing on: gravity alone
  std::fill(y.begin() + nc, y.end(), 0.0);
  y[nc + 6] = 1.0;
  y[nc + 11] = 500.0;
  std::fill(dy.begin(), dy.end(), 0.0);
  const AirState air = atmosphere(AtmosphereModel::us1976, 500.0);
  now.evaluate(1.0, y.data(), dy.data());
  body.forces(1.0, now, y.data(), dy.data(), nullptr, Vec3::Zero(), Vec3::Zero(), air);
  EXPECT_NEAR(dy[nc + 1], -units::g0_ft_s2, 1e-9);  // vdot: body y is up
  for (int i : {0, 2, 3, 4, 5}) EXPECT_NEAR(dy[nc + i], 0.0, 1e-12) << i;
  body.separate();
  EXPECT_FALSE(body.active() || body.moving());
  EXPECT_FALSE(body.guard_active(w.ground));
}

// The seat system's witnesses, declared by its units (sim/seat/witnesses.hpp): its
// phase boundaries, each logged one a known event name; every id given once. Its
// tension-only lines are line components of their own now (the drogue's bridle, the
// WORD's lanyard and the risers: each one silent witness, either direction, its kink), and the
// sequencer's container altitude is its component's (silent: its reaction logs the
// event, which WORD release may log first).
TEST(SeatWitnesses, EachUnitDeclaresItsOwnPhaseBoundariesOnceAndEachLineItsKink) {
  const Model m = config::load_case(std::string(ICARUS_SOURCE_DIR) + "/configs/cases/sled-300kt.yaml");
  const SeatManDynamics dyn(m, m.nominal());
  const std::vector<Witness>& w = dyn.witnesses();
  const std::vector<std::string>& known = known_event_names();
  const int n = static_cast<int>(w.size());
  const auto assembly = make_assembly(m, m.nominal(), Environment{});
  int lines = 0, containers = 0;
  std::vector<std::string> line_names;
  for (const auto& c : assembly->components()) {
    if (dynamic_cast<const WordComponent*>(c.get()) || dynamic_cast<const DrogueComponent*>(c.get()))
      for (const Witness& x : c->witnesses()) {
        EXPECT_NE(x.direction, Crossing::either) << x.name << ": a line's kink";
      }
    if (dynamic_cast<const LineComponent*>(c.get())) {
      line_names.push_back(c->name());
      ASSERT_EQ(c->witnesses().size(), 1u) << c->name();
      const Witness& x = c->witnesses()[0];
      EXPECT_EQ(x.name, c->name() + ".taut");
      EXPECT_FALSE(x.logged);
      EXPECT_EQ(x.direction, Crossing::either);
      ++lines;
    }
    if (dynamic_cast<const SequencerComponent*>(c.get()))
      for (const Witness& x : c->witnesses()) {
        EXPECT_EQ(x.name, "recovery_container_open");
        EXPECT_FALSE(x.logged);
        EXPECT_EQ(x.direction, Crossing::rising);  // pressure rises as the seat descends
        ++containers;
      }
  }
  EXPECT_EQ(lines, 5);  // (the bridle's two legs, docs P-12)
  EXPECT_EQ(line_names, (std::vector<std::string>{"drogue_bridle", "drogue_bridle_lower", "word_lanyard", "riser_right",
                                                  "riser_left"}));
  EXPECT_EQ(containers, 1);
  for (int i = 0; i < n; ++i) {
    EXPECT_NE(w[i].direction, Crossing::either) << w[i].name;
    EXPECT_NE(std::find(known.begin(), known.end(), w[i].name), known.end()) << w[i].name;
  }
  const auto& wb = dyn.seat_man_body().witnesses();
  const std::vector<int> ids = {wb.catapult_separation, wb.block_exit[0], wb.block_exit[5], wb.dart_start,
                                wb.dart_end, wb.ground};
  for (std::size_t a = 0; a < ids.size(); ++a) {
    EXPECT_GE(ids[a], 0);
    EXPECT_LT(ids[a], n);
    for (std::size_t b = a + 1; b < ids.size(); ++b) EXPECT_NE(ids[a], ids[b]);
  }
}

// The recovery chute's witnesses, declared by its component (sim/components/
// recovery_chute.*): recovery line stretch and spreader-gun fire silent (their
// reactions log them, and another event may too), canopy extracted and riser stretch
// (seat/man separation) logged under their known names; its two risers' kinks are the
// risers' own (line components, right after it).
TEST(SeatWitnesses, TheRecoveryChuteDeclaresItsPhaseEnds) {
  const Model m = config::load_case(std::string(ICARUS_SOURCE_DIR) + "/configs/cases/sled-300kt.yaml");
  const Environment env{m.settings.atmosphere, m.settings.wind_efcs_ft_s, m.settings.terrain_elevation_ft,
                        &m.carrier, &m.settings};
  const std::unique_ptr<Assembly> a = make_assembly(m, m.nominal(), env);
  const RecoveryChuteComponent* chute = nullptr;
  for (const auto& c : a->components())
    if (auto* rc = dynamic_cast<const RecoveryChuteComponent*>(c.get())) chute = rc;
  ASSERT_TRUE(chute);
  const std::vector<Witness>& w = chute->witnesses();
  ASSERT_EQ(w.size(), 6u);  // (its risers' kinks are theirs: line components)
  const std::vector<std::tuple<std::string, Crossing, bool>> expected = {
      {"recovery_line_stretch", Crossing::rising, false},   {"recovery_canopy_extracted", Crossing::rising, true},
      {"spreader_gun_fire", Crossing::rising, false},       {"seat_man_separation", Crossing::rising, true},
      {"full_inflation", Crossing::rising, true},  // tau reaches 1 (docs P-11: the fill by distance)
      {"canopy_stretch", Crossing::rising, false}};  // the strip reaches l_RECOV (docs P-15; its reaction logs it)
  const std::vector<std::string>& known = known_event_names();
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(w[i].name, std::get<0>(expected[i]));
    EXPECT_EQ(w[i].direction, std::get<1>(expected[i])) << w[i].name;
    EXPECT_EQ(w[i].logged, std::get<2>(expected[i])) << w[i].name;
    if (i < 4) {
      EXPECT_NE(std::find(known.begin(), known.end(), w[i].name), known.end()) << w[i].name;
    }
  }
}

// Each unit's slice, as it declares it: laid out after the carrier's states, contiguous,
// in the fixed order, with the sizes of a rigid body (13) and a point mass (6).
// A seat system's events are its components' declarations: the sequence's (its units'
// phase boundaries, its timed events, what its reactions log) and its seat alone's.
// The fixed list a record is checked against before its case is read is the same set,
// each name once, for a sled case (every unit present) and a drop test of the recovery
// subsystem (a run that starts later declares the same events: they are the system's).
TEST(SeatEvents, TheKnownNamesAreWhatTheSeatSystemsComponentsDeclare) {
  const std::vector<std::string>& known = known_event_names();
  const std::set<std::string> known_set(known.begin(), known.end());
  EXPECT_EQ(known_set.size(), known.size());
  for (const char* c : {"sled-300kt", "drop-man-chute"}) {
    const Model m = config::load_case(std::string(ICARUS_SOURCE_DIR) + "/configs/cases/" + c + ".yaml");
    const std::vector<std::string> declared = model_event_names(m);
    const std::set<std::string> declared_set(declared.begin(), declared.end());
    EXPECT_EQ(declared_set.size(), declared.size()) << c;
    EXPECT_EQ(declared_set, known_set) << c;
  }
}

TEST(SeatSlices, TheLayoutIsTheUnitsSlicesOneAfterAnother) {
  const Model m = config::load_case(std::string(ICARUS_SOURCE_DIR) + "/configs/cases/flight-300kt-5000ft.yaml");
  const SeatManDynamics dyn(m, m.nominal());
  const std::vector<SeatSlice> sl = dyn.slices();
  // the drogue, the WORD, the recovery chute, the man alone and the seat alone are
  // components of their own (sim/components/)
  ASSERT_EQ(sl.size(), 1u);
  int next = m.carrier.state_size();
  EXPECT_GT(next, 0) << "an aircraft carrier integrates its own states";
  for (const SeatSlice& s : sl) {
    EXPECT_EQ(s.offset, next) << s.body;
    EXPECT_TRUE(s.size == 13 || s.size == 6) << s.body;
    next += s.size;
  }
  EXPECT_EQ(next, dyn.size());
  EXPECT_EQ(std::string(sl[0].body), "seat/man");
  EXPECT_EQ(sl[0].offset, dyn.layout().seat);
}

// Each unit declares its own channels (sim/seat/channels.hpp): the channel list, the
// row and the fit's body and line names come from that one table. Every name is
// declared once; every column belongs to a body or line a unit declared (or to the
// carrier and force elements the seat/man body declares); a rigid body has attitude,
// rates and specific force, a point mass has none; a run's row is as wide as the list.
TEST(SeatChannels, EachUnitDeclaresItsChannelsOnce) {
  const SeatChannelTable& t = SeatManDynamics::channel_table();
  const auto& ch = trajectory_channels();
  ASSERT_EQ(ch.size(), t.columns().size() + 1);
  EXPECT_EQ(ch[0].name, "t");
  std::set<std::string> names;
  for (std::size_t i = 0; i < t.columns().size(); ++i) {
    EXPECT_EQ(ch[i + 1].name, t.columns()[i].first);
    EXPECT_TRUE(names.insert(t.columns()[i].first).second) << "declared twice: " << t.columns()[i].first;
  }
  std::vector<std::string> owners = {"carrier.", "force.", "moment."};
  for (const auto& [body, rigid] : t.bodies()) {
    owners.push_back(body + ".");
    for (const char* c : {".x", ".y", ".z", ".xdot", ".ydot", ".zdot"}) EXPECT_TRUE(names.count(body + c)) << body << c;
    for (const char* c : {".psi", ".theta", ".phi", ".p", ".q", ".r", ".ax", ".ay", ".az"})
      EXPECT_EQ(names.count(body + c), rigid ? 1u : 0u) << body << c;
  }
  for (const auto& l : t.lines()) {
    owners.push_back("line." + l + ".");
    EXPECT_TRUE(names.count("line." + l + ".tension")) << l;
  }
  for (const auto& n : names) {
    bool owned = false;
    for (const auto& o : owners) owned = owned || n.rfind(o, 0) == 0;
    EXPECT_TRUE(owned) << n << " belongs to no declared body or line";
  }
  // the seat/man (the drogue, the WORD, the recovery chute, the man alone and the seat
  // alone: their own components), and no line of its own
  EXPECT_EQ(t.bodies().size(), 1u);
  EXPECT_EQ(t.lines().size(), 0u);
  // a run's channels are the sequence's, then its drogue's (9: its 7 and its bridle's two
  // legs, docs P-12), its
  // WORD's (8: its 7 and its lanyard), its recovery chute's (15: its 12 with the bag's
  // strip, docs P-15, its two risers and its harness's riser twist, docs P-10), its man
  // alone's (30: his 24, his aerodynamic force and the risers' on him)
  // and its seat alone's (18), each a component of its own (sim/components/drogue.*,
  // word.*, recovery_chute.*, man_alone.*, seat_alone.*), and its rows are as wide as
  // that list
  const Model m = config::load_case(std::string(ICARUS_SOURCE_DIR) + "/configs/cases/sled-150kt.yaml");
  const std::vector<Channel> run = model_channels(m);
  ASSERT_EQ(run.size(), ch.size() + 9 + 8 + 15 + 30 + 18);
  for (std::size_t i = 0; i < ch.size(); ++i) EXPECT_EQ(run[i].name, ch[i].name);
  EXPECT_EQ(run[ch.size()].name, "drogue.x");
  EXPECT_EQ(run[ch.size() + 7].name, "line.drogue_bridle.tension");
  EXPECT_EQ(run[ch.size() + 8].name, "line.drogue_bridle_lower.tension");
  EXPECT_EQ(run[ch.size() + 9].name, "word.x");
  EXPECT_EQ(run[ch.size() + 15].name, "word.thrust");
  EXPECT_EQ(run[ch.size() + 16].name, "line.word_lanyard.tension");
  const std::size_t chute = ch.size() + 17;
  EXPECT_EQ(run[chute].name, "chute.x");
  EXPECT_EQ(run[chute + 11].name, "chute.strip");
  EXPECT_EQ(run[chute + 13].name, "line.riser_left.tension");
  EXPECT_EQ(run[chute + 14].name, "chute.twist");
  EXPECT_EQ(run[chute + 15].name, "man.x");
  EXPECT_EQ(run[chute + 15 + 29].name, "force.risers.z");
  EXPECT_EQ(run[chute + 15 + 30].name, "seat_alone.x");
  EXPECT_EQ(run.back().name, "seat_alone.rdot");
  SimOptions opt;
  opt.end_time_s = 0.2;
  const Trajectory tr = simulate(m, m.nominal(), opt);
  ASSERT_GT(tr.rows(), 0u);
  ASSERT_EQ(tr.channels.size(), run.size());
  EXPECT_EQ(tr.data.size(), tr.rows() * run.size());
}
}  // namespace sequence_tests
