// Ejection seats as components of an assembly (sim/components/ejection_seat; issue
// "One architecture for any escape system"): one seat as a component runs the seat
// system's sequence; two crew side by side are two components whose events and
// channels carry their names, and in straight flight fly the same escape one seat
// width apart; the loader names what is wrong with such a system.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "fit/prediction.hpp"
#include "fit/record.hpp"
#include "fit/synth.hpp"
#include "sim/components/carrier.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/man_alone.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/seat_alone.hpp"
#include "sim/components/word.hpp"
#include "sim/config/loader.hpp"
#include "sim/core/units.hpp"
#include "sim/simulate.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace ejection_seat_tests {

using namespace icarus;
using icarus::test::src;
namespace fs = std::filesystem;

namespace {

using icarus::test::temp_dir;

// A case of flight-250kt-10000ft.yaml's carrier and end with another system file.
std::string case_for(const fs::path& dir, const std::string& system_text, const std::string& end = "time_s: 6.0") {
  const std::string path = test::case_with_system(dir, "configs/cases/flight-250kt-10000ft.yaml", system_text);
  std::string c = test::slurp(path);
  c.replace(c.find("end:\n  time_s: 60.0"), 19, "end:\n  " + end);
  std::ofstream(path) << c;
  return path;
}

std::string seat_block(const std::string& name, const std::string& extra = "") {
  return "  - ejection_seat:\n      name: " + name + "\n      system: " + src("configs/systems/seu3a.yaml") + "\n" + extra;
}

const std::string header = "schema: icarus-system/1\nname: test seats\ncomponents:\n";


}  // namespace

// The same seat, once as the seat system and once as the one component of an
// assembly. Both go through the same path (a seat system run alone is one ejection
// seat with no name in an assembly: simulate()), so the numbers are not near but the
// same: every event at the same time, every channel of every row equal, only the
// names differ. A difference of any size means the two paths diverged again.
TEST(EjectionSeat, OneSeatAsAComponentRunsTheSeatSystemsSequence) {
  const fs::path dir = temp_dir("seat_one");
  const Model alone = config::load_case(src("configs/cases/flight-250kt-10000ft.yaml"));
  const Model comp = config::load_case(case_for(dir, header + seat_block("pilot")));
  ASSERT_TRUE(comp.assembly);
  SimOptions opt;
  opt.end_time_s = 6.0;
  const Trajectory a = simulate(alone, alone.nominal(), opt);
  const Trajectory b = simulate(comp, comp.nominal(), opt);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ("pilot." + a.events[i].name, b.events[i].name);
    EXPECT_EQ(a.events[i].t_s, b.events[i].t_s) << a.events[i].name;
  }
  ASSERT_EQ(b.summary.seats.size(), 1u);
  const Summary& sa = a.summary;
  const Summary& sb = b.summary.seats[0];
  EXPECT_EQ(sb.component, "pilot");
  EXPECT_EQ(sb.dri, sa.dri);
  EXPECT_EQ(sb.seat_man.magnitude.value, sa.seat_man.magnitude.value);
  EXPECT_EQ(sb.man_alone.magnitude.value, sa.man_alone.magnitude.value);
  EXPECT_EQ(sb.riser_tension_lbf[0].value, sa.riser_tension_lbf[0].value);
  EXPECT_EQ(sb.apex_altitude_ft, sa.apex_altitude_ft);
  EXPECT_EQ(sb.mode, sa.mode);
  EXPECT_EQ(sb.word_mode, sa.word_mode);
  ASSERT_TRUE(sb.full_inflation);
  EXPECT_EQ(sb.full_inflation_t_s, sa.full_inflation_t_s);
  // every channel, under the component's name, holds the same numbers in every row
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.channels.size(), b.channels.size());
  EXPECT_EQ(b.channels[0].name, "t");
  int differing = 0;
  for (std::size_t c = 1; c < a.channels.size(); ++c) {
    ASSERT_EQ("pilot." + a.channels[c].name, b.channels[c].name);
    for (std::size_t r = 0; r < a.rows(); ++r) {
      const double va = a.at(r, static_cast<int>(c)), vb = b.at(r, static_cast<int>(c));
      if (!(va == vb || (std::isnan(va) && std::isnan(vb))) && differing++ < 5)
        ADD_FAILURE() << a.channels[c].name << " row " << r << ": " << va << " alone, " << vb << " as a component";
    }
  }
  EXPECT_EQ(differing, 0);
  fs::remove_all(dir);
}

// Two crew side by side (configs/systems/two-crew-seu3a.yaml): every event is named by
// its seat, both complete their sequence, and in straight level flight (no carrier
// rotation: a lateral offset changes nothing but the position) the two seats fly the
// same escape 2.5 ft apart: the same event times, the same altitudes, z apart by the
// installation offset.
TEST(EjectionSeat, TwoCrewSideBySideAreTwoComponentsOneSeatWidthApart) {
  const Model m = config::load_case(src("configs/cases/two-crew-250kt.yaml"));
  const Trajectory t = simulate(m, m.nominal());
  std::map<std::string, double> pilot, copilot;
  for (const auto& e : t.events) {
    if (e.name.rfind("pilot.", 0) == 0) pilot[e.name.substr(6)] = e.t_s;
    else if (e.name.rfind("copilot.", 0) == 0) copilot[e.name.substr(8)] = e.t_s;
    else ADD_FAILURE() << "event of no seat: " << e.name;
  }
  for (const char* e : {"rail_exit", "word_ignition", "seat_man_separation", "full_inflation"}) {
    ASSERT_TRUE(pilot.count(e)) << e;
    ASSERT_TRUE(copilot.count(e)) << e;
  }
  ASSERT_EQ(pilot.size(), copilot.size());
  // the end event is the pilot's full inflation, 2 s after it
  EXPECT_EQ(t.summary.end_reason, "end_event");
  EXPECT_NEAR(t.summary.t_end_s, pilot["full_inflation"] + 2.0, 1e-9);
  // Each seat's step control sees the other's states too, so event times agree to the
  // integrator's tolerance (rtol 1e-8 on 0.1-s event scales), not to round-off.
  for (const auto& [name, ts] : pilot) EXPECT_NEAR(copilot.at(name), ts, 1e-5) << name;
  const int pz = t.column("pilot.seat.z"), cz = t.column("copilot.seat.z");
  const int py = t.column("pilot.man.y"), cy = t.column("copilot.man.y");
  ASSERT_GE(pz, 0);
  ASSERT_GE(cz, 0);
  ASSERT_GE(py, 0);
  ASSERT_GE(cy, 0);
  int compared = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (!std::isnan(t.at(r, pz))) {
      EXPECT_NEAR(t.at(r, cz) - t.at(r, pz), 2.5, 1e-6) << "row " << r;
      ++compared;
    }
    if (!std::isnan(t.at(r, py))) {
      EXPECT_NEAR(t.at(r, cy), t.at(r, py), 1e-3) << "row " << r;
    }
  }
  EXPECT_GT(compared, 300);
  ASSERT_EQ(t.summary.seats.size(), 2u);
  EXPECT_EQ(t.summary.seats[0].component, "pilot");
  EXPECT_EQ(t.summary.seats[1].component, "copilot");
  EXPECT_NEAR(t.summary.seats[1].dri, t.summary.seats[0].dri, 1e-4);
  EXPECT_TRUE(t.summary.full_inflation);
  // the trajectory holds each seat's channels under its name
  const auto names = model_channels(m);
  std::set<std::string> set;
  for (const auto& c : names) set.insert(c.name);
  for (const char* c : {"pilot.seat.az", "copilot.seat.az", "copilot.man.ax", "pilot.line.riser_left.tension"})
    EXPECT_TRUE(set.count(c)) << c;
}

// Issue 31: two seats of one system that differ are configuration. The copilot's
// `parameters: own` binds his seat's and its units' parameters as his own (copilot.k_RC,
// copilot.T_C_scale, ...: every one the pilot's seat binds, under his name), at the seat
// file's nominals: the run is the shared system's bit for bit. His catapult 5 % up moves
// his seat alone: his DRI and peak up, the pilot's the nominal run's to the integrator's
// tolerance (each seat's step control sees the other's states), his own full inflation
// the shared system's with T_C_scale 1.05 for both; and his fill distance his recovery
// chute's alone. A value other than shared or own is refused at the key.
TEST(EjectionSeat, TwoSeatsOfOneSystemDifferWhenOneOwnsItsParameters) {
  const fs::path dir = temp_dir("two_crew_own");
  const std::string shared = test::replace_all(test::slurp(src("configs/systems/two-crew-seu3a.yaml")),
                                               "system: seu3a.yaml", "system: " + src("configs/systems/seu3a.yaml"));
  const std::string own = test::replace_all(shared, "      name: copilot\n", "      name: copilot\n      parameters: own\n");
  ASSERT_NE(own, shared);
  const Model ms = config::load_case(test::case_with_system(dir, "configs/cases/two-crew-250kt.yaml", shared));
  const Model mo = config::load_case(test::case_with_system(dir, "configs/cases/two-crew-250kt.yaml", own));
  const auto ids = bound_parameters(mo);
  auto bound = [&](const ParamId& id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };
  const auto shared_ids = bound_parameters(ms);
  for (const ParamId& id : shared_ids) {
    EXPECT_TRUE(bound(id)) << param_name(id);                            // the pilot's
    EXPECT_TRUE(bound(ParamId(id.role, "copilot"))) << param_name(id);  // and the copilot's own
    EXPECT_EQ(mo.nominal()[ParamId(id.role, "copilot")], ms.nominal()[id]) << param_name(id);
  }
  EXPECT_EQ(ids.size(), 2 * shared_ids.size());
  const Trajectory ts = simulate(ms, ms.nominal()), to = simulate(mo, mo.nominal());
  ASSERT_EQ(to.data.size(), ts.data.size());
  for (std::size_t i = 0; i < to.data.size(); ++i)
    if (!(to.data[i] == ts.data[i]) && !(std::isnan(to.data[i]) && std::isnan(ts.data[i]))) {
      ADD_FAILURE() << "value " << i << " (row " << i / to.channels.size() << ", " << to.channels[i % to.channels.size()].name
                    << "): " << to.data[i] << " != " << ts.data[i];
      break;
    }
  // his catapult alone
  ParameterSet p = mo.nominal();
  p[ParamId(Param::T_C_scale, "copilot")] = 1.05;
  const Trajectory t = simulate(mo, p);
  ParameterSet both = ms.nominal();
  both[Param::T_C_scale] = 1.05;
  const Trajectory tb = simulate(ms, both);
  ASSERT_EQ(t.summary.seats.size(), 2u);
  const Summary &pilot = t.summary.seats[0], &copilot = t.summary.seats[1];
  EXPECT_NEAR(pilot.dri, ts.summary.seats[0].dri, 1e-4);
  EXPECT_NEAR(pilot.full_inflation_t_s, ts.summary.seats[0].full_inflation_t_s, 1e-5);
  EXPECT_GT(copilot.dri, ts.summary.seats[1].dri + 0.3);
  EXPECT_NEAR(copilot.dri, tb.summary.seats[1].dri, 1e-4);
  EXPECT_NEAR(copilot.full_inflation_t_s, tb.summary.seats[1].full_inflation_t_s, 1e-5);
  // his fill distance alone
  ParameterSet k = mo.nominal();
  k[ParamId(Param::k_RC, "copilot")] = 1.3 * k[ParamId(Param::k_RC, "copilot")];
  const Trajectory tk = simulate(mo, k);
  EXPECT_NEAR(tk.summary.seats[0].full_inflation_t_s, ts.summary.seats[0].full_inflation_t_s, 1e-5);
  EXPECT_GT(tk.summary.seats[1].full_inflation_t_s, ts.summary.seats[1].full_inflation_t_s + 0.1);
  // refused at the key
  const std::string msg = test::case_refusal(dir, "configs/cases/two-crew-250kt.yaml",
                                             test::replace_all(own, "parameters: own", "parameters: mine"));
  for (const char* n : {"sys.yaml:", "ejection_seat.parameters", "'shared'"})
    EXPECT_NE(msg.find(n), std::string::npos) << msg;
  fs::remove_all(dir);
}

// Two crew leave one aircraft: the carrier is one component whose seven wind-axis
// states (V, chi, gamma, mu, x, y, z) the assembly integrates once, and each seat
// reads them from there (before, each seat integrated a copy of the aircraft). Shown
// on the state's layout, and on the seats' carrier channels: after the carrier's
// altitude in the state is changed by 100 ft, both seats' carrier.y moves by exactly
// 100 ft (they read that one slice; a seat with its own copy would not move).
TEST(EjectionSeat, TwoCrewLeaveOneAircraftIntegratedOnce) {
  const Model m = config::load_case(src("configs/cases/two-crew-250kt.yaml"));
  ASSERT_TRUE(m.assembly);
  ASSERT_EQ(m.carrier.state_size(), 7);
  const Environment env{m.settings.atmosphere, m.settings.wind_efcs_ft_s, m.settings.terrain_elevation_ft, &m.carrier,
                        &m.settings};
  Assembly a(*m.assembly, m.nominal(), env);
  int carriers = 0, seats = 0, aircraft_slices = 0, seat_states = 0, alone_states = 0, chute_states = 0;
  const CarrierComponent* carrier = nullptr;
  for (const auto& c : a.components()) {
    if (auto* cc = dynamic_cast<const CarrierComponent*>(c.get())) {
      ++carriers;
      carrier = cc;
    }
    if (dynamic_cast<const EjectionSeatComponent*>(c.get())) {
      ++seats;
      for (const auto& sl : c->slices()) seat_states += sl.size;
    }
    if (dynamic_cast<const SeatAloneComponent*>(c.get()) || dynamic_cast<const ManAloneComponent*>(c.get()))
      for (const auto& sl : c->slices()) alone_states += sl.size;
    if (dynamic_cast<const RecoveryChuteComponent*>(c.get()) || dynamic_cast<const DrogueComponent*>(c.get()) ||
        dynamic_cast<const WordComponent*>(c.get()))
      for (const auto& sl : c->slices()) chute_states += sl.size;
    for (const auto& sl : c->slices())
      if (sl.name.find("aircraft") != std::string::npos || sl.name == "carrier") ++aircraft_slices;
  }
  ASSERT_EQ(carriers, 1);
  EXPECT_EQ(seats, 2);
  EXPECT_EQ(aircraft_slices, 1);
  const int seat_only = StateLayout(7).size - 7;  // one seat's sequence, no carrier
  EXPECT_EQ(seat_states, 2 * seat_only);
  EXPECT_EQ(alone_states, 2 * 2 * 13);  // each seat's man alone and seat alone, components of their own
  EXPECT_EQ(seat_only, 13);             // the seat/man alone
  // its drogue, WORD and recovery chute (the two canopies with their tau, docs P-11; the
  // recovery chute with its bag's strip, docs P-15)
  EXPECT_EQ(chute_states, 2 * (7 + 6 + 8));
  EXPECT_EQ(a.size(), 7 + 2 * seat_only + 2 * (7 + 6 + 8) + 2 * 2 * 13 + 2);  // + each harness's riser twist (docs P-10)

  std::vector<double> y = a.release_state(Release{});
  auto channel = [&](const std::string& name) -> const ChannelSpec* {
    for (const auto& ch : a.channels())
      if (ch.name == name) return &ch;
    return nullptr;
  };
  const ChannelSpec* pilot = channel("pilot.carrier.y");
  const ChannelSpec* copilot = channel("copilot.carrier.y");
  ASSERT_TRUE(pilot && copilot);
  // the seats' carrier altitude at t = 0 as their channels read it (the assembly's
  // evaluation of an instant for the outputs is each seat's recorder's)
  auto seat_carrier_y = [&](std::vector<double>& state) {
    a.evaluate(0.0, state.data());
    return std::vector<double>{pilot->value(), copilot->value()};
  };
  const std::vector<double> before = seat_carrier_y(y);
  EXPECT_EQ(before[0], before[1]);
  const int at = static_cast<int>(carrier->state(y.data()) - y.data());
  y[static_cast<std::size_t>(at + 5)] += 100.0;  // the aircraft's altitude y
  const std::vector<double> after = seat_carrier_y(y);
  EXPECT_DOUBLE_EQ(after[0] - before[0], 100.0);
  EXPECT_DOUBLE_EQ(after[1] - before[1], 100.0);
}

// A sequenced ejection (the copilot's handle pull 0.4 s after the pilot's,
// `handle_pull_delay_s`): in straight level flight the copilot flies the pilot's escape
// 0.4 s later, every event of his sequence at the pilot's time plus the delay (to the
// integrator's tolerance, as above), and both complete.
TEST(EjectionSeat, ASequencedEjectionDelaysTheSecondSeatsWholeSequence) {
  const fs::path dir = temp_dir("seat_sequenced");
  std::string sys = test::slurp(src("configs/systems/two-crew-seu3a.yaml"));
  sys = test::replace_all(sys, "system: seu3a.yaml", "system: " + src("configs/systems/seu3a.yaml"));
  const std::string at = "r_AC_ft: [14.0, 1.0, 1.25]";
  ASSERT_NE(sys.find(at), std::string::npos);
  sys = test::replace_all(sys, at, at + "\n      handle_pull_delay_s: 0.4");
  const Model m = config::load_case(test::case_with_system(dir, "configs/cases/two-crew-250kt.yaml", sys));
  const Trajectory t = simulate(m, m.nominal());
  std::map<std::string, double> pilot, copilot;
  for (const auto& e : t.events) {
    if (e.name.rfind("pilot.", 0) == 0) pilot[e.name.substr(6)] = e.t_s;
    if (e.name.rfind("copilot.", 0) == 0) copilot[e.name.substr(8)] = e.t_s;
  }
  // the run ends 2 s after the pilot's full inflation; the copilot's, 0.4 s later, is in it
  // (word_release and recovery_container_open: each seat's own sequencer, which senses
  // its own seat at its own SBR ignition)
  for (const char* e : {"catapult_unlock", "rail_exit", "sbr_burnout", "word_release", "recovery_container_open",
                        "word_ignition", "seat_man_separation", "full_inflation"}) {
    ASSERT_TRUE(pilot.count(e) && copilot.count(e)) << e;
    // 5e-5 s: the two seats' events are located in one shared step sequence, each to the
    // integrator's error (rtol 1e-8) amplified by 2-4 s of a swinging body's dynamics
    // (full inflation 1.3e-5 s off with the two-leg bridle, docs P-12); a sequencing
    // error (an event on the other seat's clock) is the 0.4 s
    EXPECT_NEAR(copilot[e], pilot[e] + 0.4, 5e-5) << e;
  }
  EXPECT_NEAR(t.summary.seats[1].dri, t.summary.seats[0].dri, 1e-4);
  EXPECT_EQ(t.summary.seats[1].mode, t.summary.seats[0].mode);
  EXPECT_NEAR(t.summary.seats[1].mode_keas, t.summary.seats[0].mode_keas, 1e-3);
  EXPECT_GT(t.summary.seats[1].mode_keas, 200.0);  // sensed, not the default
  fs::remove_all(dir);
}

TEST(EjectionSeat, TheLoaderNamesWhatIsWrongWithASystemOfSeats) {
  const fs::path dir = temp_dir("seat_bad");
  auto expect_error = [&](const std::string& system_text, const std::string& expect, const std::string& end = "time_s: 6.0") {
    const std::string c = case_for(dir, system_text, end);
    try {
      config::load_case(c);
      ADD_FAILURE() << "loaded: " << expect;
    } catch (const config::ConfigException& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  // a seat system file that is not there: the error names the file
  expect_error(header + "  - ejection_seat:\n      name: pilot\n      system: nowhere.yaml\n", "nowhere.yaml");
  // seats with bodies of other kinds from handle pull: those bodies have no start
  const std::string ballast =
      "  - rigid_body:\n      name: ballast\n      weight_lbf: 100\n      inertia_slug_ft2: {Ixx: 1, Iyy: 1, "
      "Izz: 1, Ixy: 0, Ixz: 0, Iyz: 0}\n      aerodynamics: {drag_area_ft2: 2}\n";
  expect_error(header + seat_block("pilot") + ballast, "bodies beside its ejection seats");
  // a line to a point a seat's body does not publish: the error lists those it does
  expect_error(header + seat_block("pilot") + ballast +
                   "  - line:\n      name: tie\n      from: pilot.man.knee\n      to: ballast\n      length_ft: 5\n"
                   "      stiffness_lbf_ft: 100\n",
               "body 'pilot.man' has no attachment point 'knee' (points: riser_left, riser_right)");
  // an end event of the seat system's names: the seats' names are required
  expect_error(header + seat_block("pilot"), "unknown event 'full_inflation'", "time_s: 6.0\n  event: full_inflation");
  // two seats of one name
  expect_error(header + seat_block("pilot") + seat_block("pilot"), "two components are named 'pilot'");
  fs::remove_all(dir);
}

// The drogue, the WORD and the recovery chute read, in the derivatives pass, the air
// their seat's sequence computes in that same pass (docs G-3): each must be evaluated
// after its seat. An assembly built in another order is refused when it is
// built, naming the two components, instead of reading the previous evaluation's values.
TEST(EjectionSeat, AUnitBeforeTheSeatItReadsFromIsRefused) {
  const Model m = config::load_case(src("configs/cases/zero-zero.yaml"));
  const ParameterSet p = m.nominal();
  // where add_with_its_units puts each unit that reads its seat
  int drogue_at = -1, word_at = -1, chute_at = -1;
  {
    std::vector<std::unique_ptr<Component>> units;
    EjectionSeatComponent::add_with_its_units(std::make_unique<EjectionSeatComponent>(m, p), units);
    for (std::size_t i = 0; i < units.size(); ++i) {
      const Component* c = units[i].get();
      if (dynamic_cast<const DrogueComponent*>(c)) drogue_at = static_cast<int>(i);
      if (dynamic_cast<const WordComponent*>(c)) word_at = static_cast<int>(i);
      if (dynamic_cast<const RecoveryChuteComponent*>(c)) chute_at = static_cast<int>(i);
    }
    ASSERT_TRUE(drogue_at > 0 && word_at > 0 && chute_at > 0);
  }
  auto build = [&](int moved) {
    std::vector<std::unique_ptr<Component>> units;
    EjectionSeatComponent::add_with_its_units(std::make_unique<EjectionSeatComponent>(m, p), units);
    std::vector<std::unique_ptr<Component>> parts;
    parts.push_back(std::make_unique<CarrierComponent>(m.carrier));
    if (moved >= 0) parts.push_back(std::move(units[static_cast<std::size_t>(moved)]));
    for (auto& u : units)
      if (u) parts.push_back(std::move(u));
    return std::make_unique<Assembly>(std::move(parts), Environment{});
  };
  EXPECT_NO_THROW(build(-1));  // the order add_with_its_units makes
  for (const auto& [moved, reader] :
       {std::pair<int, const char*>{drogue_at, "the drogue"}, {word_at, "the WORD"}, {chute_at, "the recovery chute"}}) {
    try {
      build(moved);
      ADD_FAILURE() << reader << " before its seat was accepted";
    } catch (const std::logic_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(reader), std::string::npos) << what;
      EXPECT_NE(what.find("(#2)"), std::string::npos) << what;  // the unit moved before its seat
      EXPECT_NE(what.find("(#3)"), std::string::npos) << what;  // the seat, one place later
      EXPECT_NE(what.find("must come after it"), std::string::npos) << what;
    }
  }
}

// A line of another component tied to a seat's body: a 40 lb survival kit lowered on a
// 15 ft line (2,000 lbf/ft) from the man's C.G., in the recovery drop test of
// drop-man-chute.yaml (the kit released with the man, at his C.G.). Shown two ways.
// Newton's third law across components: at every row where the line is taut, the
// man's total force less his aerodynamic force and the risers' (his specific-force
// channel times his weight, less force.man_aero and force.risers, body axes), turned to
// EFCS by his attitude channels, is the line's tension along the line from him to the
// kit, to 1e-6 of it (the channels' own arithmetic; an outside load dropped or put in
// the wrong axes misses by the whole tension). And in the descent the man falls at the
// rate of his canopy carrying the kit too: the mean rate over 15-30 s (over the canopy's
// swing) is sqrt((W_M + W_RC + W_kit) / (W_M + W_RC)) = 1.079 times the rate without the
// kit, to 1 % (the kit's 1 ft^2 and the density a faster descent reaches change it by
// 0.2 %; a kit that did not pull the man would give 1.000).
TEST(EjectionSeat, ALineOfAnotherComponentPullsTheSeatsMan) {
  const fs::path dir = temp_dir("seat_kit");
  const std::string system = header + seat_block("pilot") +
                             "  - rigid_body:\n      name: kit\n      weight_lbf: 40.0\n      inertia_slug_ft2: {Ixx: 0.3, "
                             "Iyy: 0.3, Izz: 0.3, Ixy: 0, Ixz: 0, Iyz: 0}\n      aerodynamics: {drag_area_ft2: 1.0}\n"
                             "  - line:\n      name: lowering_line\n      from: pilot.man\n      to: kit\n"
                             "      length_ft: 15.0\n      stiffness_lbf_ft: 2000.0\n";
  std::string path = test::case_with_system(dir, "configs/cases/drop-man-chute.yaml", system);
  {
    std::string c = test::slurp(path);
    c.replace(c.find("time_s: 20.0"), 12, "time_s: 30.0");
    std::ofstream(path) << c;
  }
  const Model m = config::load_case(path);
  ASSERT_TRUE(m.assembly);
  const Trajectory t = simulate(m, m.nominal());
  const SeatSystem seat = config::load_system(src("configs/systems/seu3a.yaml"));
  const double W_M = seat.man.mass.mass_slug * units::g0_ft_s2;
  auto col = [&](const std::string& n) {
    const int c = t.column(n);
    EXPECT_GE(c, 0) << n;
    return c;
  };
  auto vec = [&](std::size_t r, const std::string& base, const char* a, const char* b, const char* c) {
    return Vec3(t.at(r, col(base + a)), t.at(r, col(base + b)), t.at(r, col(base + c)));
  };
  const int T = col("line.lowering_line.tension");
  int taut = 0;
  double peak = 0.0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double tension = t.at(r, T);
    if (!(tension > 1.0)) continue;
    ++taut;
    peak = std::max(peak, tension);
    const Vec3 F_B = W_M * vec(r, "pilot.man.", "ax", "ay", "az") - vec(r, "pilot.force.man_aero.", "x", "y", "z") -
                     vec(r, "pilot.force.risers.", "x", "y", "z");
    const Vec3 e = vec(r, "pilot.man.", "psi", "theta", "phi") * units::deg;
    const Mat3 A_ME = modified_euler_dcm(e.x(), e.y(), e.z());
    const Vec3 along = (vec(r, "kit.", "x", "y", "z") - vec(r, "pilot.man.", "x", "y", "z")).normalized();
    EXPECT_LT((A_ME.transpose() * F_B - tension * along).norm(), 1e-6 * tension) << "row " << r;
  }
  EXPECT_GT(taut, 1000);   // taut through the descent
  EXPECT_GT(peak, 1000.0);  // and snatched when the man's canopy opened
  // the run's summary reads as the seat's: its man's descent and its canopy's inflation
  ASSERT_EQ(t.summary.seats.size(), 1u);
  EXPECT_EQ(t.summary.final_descent_rate_ft_s, t.summary.seats[0].final_descent_rate_ft_s);
  EXPECT_TRUE(t.summary.full_inflation);
  EXPECT_EQ(t.summary.full_inflation_t_s, t.summary.seats[0].full_inflation_t_s);

  // the same drop without the kit: the seat system alone
  std::string plain = test::slurp(src("configs/cases/drop-man-chute.yaml"));
  plain.replace(plain.find("time_s: 20.0"), 12, "time_s: 30.0");
  plain.replace(plain.find("system: ../systems/seu3a.yaml"), 29, "system: " + src("configs/systems/seu3a.yaml"));
  std::ofstream(dir / "plain.yaml") << plain;
  const Model m0 = config::load_case((dir / "plain.yaml").string());
  const Trajectory t0 = simulate(m0, m0.nominal());
  auto mean_rate = [](const Trajectory& tr, const std::string& y) {
    const int c = tr.column(y), tc = tr.column("t");
    double t1 = 0, y1 = 0, t2 = 0, y2 = 0;
    bool first = true;
    for (std::size_t r = 0; r < tr.rows(); ++r) {
      const double ts = tr.at(r, tc);
      if (ts < 15.0 || ts > 30.0) continue;
      if (first) {
        t1 = ts;
        y1 = tr.at(r, c);
        first = false;
      }
      t2 = ts;
      y2 = tr.at(r, c);
    }
    return (y1 - y2) / (t2 - t1);
  };
  const double with_kit = mean_rate(t, "pilot.man.y"), without = mean_rate(t0, "man.y");
  const double W_RC = seat.recovery_chute.weight_lbf;
  const double expected = std::sqrt((W_M + W_RC + 40.0) / (W_M + W_RC));
  EXPECT_NEAR(with_kit / without, expected, 0.01 * expected) << with_kit << " ft/s with the kit, " << without << " without";
  fs::remove_all(dir);
}

// docs R-2 and issue 31's thought experiment, as configuration: a seat with a second
// recovery canopy (a 24 ft canopy on the man's riser points, its pack opened by a
// pilot chute 1.0 s after the seat's seat_man_separation, its own fill distance
// reserve.k_RC), from handle pull at 250 KEAS / 10,000 ft. Its pack opens at the
// separation + its delay to 1e-9 s; a longer fill distance of its own moves its full
// inflation later and leaves the seat's canopy's where it was; and under both canopies
// the man descends at sqrt((W + W_reserve) / W x S_main / (S_main + S_reserve)) = 0.775 of
// his rate under the seat's canopy alone (mean over 30-60 s; 0.779 measured: each canopy
// of a cluster leans off the vertical and loses a little drag), to 2 %.
TEST(EjectionSeat, ASeatWithASecondCanopyOnTheManIsConfiguration) {
  const fs::path dir = temp_dir("seat_reserve");
  const std::string reserve =
      "  - canopy:\n      name: reserve\n      parameters: own\n      nominal_diameter_ft: 24.0\n      weight_lbf: 10.0\n"
      "      fill_distance_ft: 120.0\n      fill_exponent: 2.0\n      coefficients:\n"
      "        alpha_deg: [0.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0, 90.0]\n"
      "        C_TP: [1.974, 1.944, 1.859, 1.727, 1.480, 1.234, 1.053, 0.987]\n"
      "        C_NP: [0.000, 0.103, 0.193, 0.260, 0.300, 0.260, 0.150, 0.000]\n"
      "      deployment: {method: pilot_chute, on: crew.seat_man_separation, delay_s: 1.0, launch_speed_ft_s: 25.0, "
      "pilot_drag_area_ft2: 4.5}\n"
      "  - line: {name: reserve_right, from: crew.man.riser_right, to: reserve, length_ft: 24.0, stiffness_lbf_ft: 1500.0}\n"
      "  - line: {name: reserve_left, from: crew.man.riser_left, to: reserve, length_ft: 24.0, stiffness_lbf_ft: 1500.0}\n";
  const Model m = config::load_case(case_for(dir, header + seat_block("crew") + reserve, "time_s: 60.0"));
  ParameterSet p = m.nominal();
  const Trajectory t = simulate(m, p);
  const auto sep = t.event_time("crew.seat_man_separation"), opens = t.event_time("reserve.deployment");
  const auto full = t.event_time("reserve.full_inflation"), seat_full = t.event_time("crew.full_inflation");
  ASSERT_TRUE(sep && opens && full && seat_full);
  EXPECT_NEAR(*opens - *sep, 1.0, 1e-9);
  EXPECT_GT(*full, *seat_full);
  ASSERT_EQ(p[ParamId(Param::k_RC, "reserve")], 120.0);
  p[ParamId(Param::k_RC, "reserve")] = 160.0;
  const Trajectory longer = simulate(m, p);
  EXPECT_GT(*longer.event_time("reserve.full_inflation"), *full + 0.5);
  EXPECT_EQ(*longer.event_time("crew.full_inflation"), *seat_full);
  // the descent under the two canopies against the seat's canopy alone
  const Model m0 = config::load_case(case_for(dir, header + seat_block("crew"), "time_s: 60.0"));
  const Trajectory t0 = simulate(m0, m0.nominal());
  auto mean_rate = [](const Trajectory& tr) {
    const int c = tr.column("crew.man.y");
    std::size_t a = 0, b = 0;
    for (std::size_t r = 0; r < tr.rows(); ++r) {
      if (tr.at(r, 0) < 30.0) a = r + 1;
      if (tr.at(r, 0) <= 60.0) b = r;
    }
    return (tr.at(a, c) - tr.at(b, c)) / (tr.at(b, 0) - tr.at(a, 0));
  };
  const SeatSystem seat = config::load_system(src("configs/systems/seu3a.yaml"));
  const double W = seat.man.mass.mass_slug * units::g0_ft_s2 + seat.recovery_chute.weight_lbf;
  const double S_main = 28.0 * 28.0, S_reserve = 24.0 * 24.0;  // the same C_TP(0) on D0^2 / pi
  const double expected = std::sqrt((W + 10.0) / W * S_main / (S_main + S_reserve));
  EXPECT_NEAR(mean_rate(t) / mean_rate(t0), expected, 0.02 * expected);
  fs::remove_all(dir);
}

// A record of a two-crew test names each seat's bodies and lines under the seat's name
// (pilot.seat, copilot.riser_right) and its events (pilot.rail_exit); synthesised at
// the nominal parameters it holds what the run holds: the pilot's seat pan
// accelerometer during the catapult stroke (about 13 g up the spine), the copilot's
// riser snatch (thousands of lbf), the rail exit at the run's time.
TEST(EjectionSeat, ARecordOfTwoCrewNamesEachSeatsBodiesLinesAndEvents) {
  const fs::path dir = temp_dir("seat_record");
  std::ofstream(dir / "spec.yaml") << "schema: icarus-record/1\nid: two-crew\nkind: flight\ncase: "
                                   << src("configs/cases/two-crew-250kt.yaml") << R"(
time_zero_s: 0.0
channels:
  pilot_az: {quantity: specific_force, body: pilot.seat, axis: z, unit: g, sigma: 0.1, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 0.3}}
  copilot_riser: {quantity: line_tension, line: copilot.riser_right, unit: lbf, sigma: 10, sampling: {rate_hz: 500, t_start_s: 1.9, t_end_s: 2.6}}
events:
  pilot.rail_exit: {sigma_s: 0.002}
)";
  const Model m = config::load_case(src("configs/cases/two-crew-250kt.yaml"));
  fit::TestRecord spec = fit::load_record_spec((dir / "spec.yaml").string());
  fit::SynthRequest req;
  req.noise = false;
  const fit::TestRecord rec = fit::synthesize(spec, m, m.nominal(), req);
  double az_min = 0.0, riser_max = 0.0;
  for (std::size_t i = 0; i < rec.t_s.size(); ++i) {
    if (!std::isnan(rec.values[0][i])) az_min = std::min(az_min, rec.values[0][i]);
    if (!std::isnan(rec.values[1][i])) riser_max = std::max(riser_max, rec.values[1][i]);
  }
  EXPECT_LT(az_min, -10.0);
  EXPECT_GT(riser_max, 1000.0);
  const Trajectory t = simulate(m, m.nominal());
  ASSERT_EQ(rec.events.size(), 1u);
  EXPECT_NEAR(rec.events[0].t_s, t.event_time("pilot.rail_exit").value(), 1e-9);
  // a seat path name is refused, with the system's names listed
  std::ofstream(dir / "bad.yaml") << "schema: icarus-record/1\nid: bad\nkind: flight\ncase: "
                                  << src("configs/cases/two-crew-250kt.yaml") << R"(
time_zero_s: 0.0
channels:
  az: {quantity: specific_force, body: seat, axis: z, unit: g, sigma: 0.1, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 0.3}}
)";
  try {
    fit::load_record_spec((dir / "bad.yaml").string());
    ADD_FAILURE() << "a seat-path body loaded";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(std::string(e.what()).find("pilot.seat"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
}  // namespace ejection_seat_tests
