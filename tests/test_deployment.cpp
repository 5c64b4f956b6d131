// A drop test from release (issue "Real test articles and real telemetry"; docs
// formulation.md R-1): the payload leaves the aircraft with its canopy packed, the
// pilot chute or the static line deploys it, the lines pay out of the bag to line
// stretch, then the fill of sec. III.G. What must hold: before the pack opens the
// payload flies as it would alone; line stretch comes when the longest line reaches its
// length (a static line's at the static line's length plus the lines' from the
// aircraft); the line-stretch start of the same file is the run it was before; a
// release start without a deployment is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fit/record.hpp"
#include "fit/synth.hpp"
#include "sim/config/loader.hpp"
#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/core/units.hpp"
#include "sim/simulate.hpp"
#include "tests/test_util.hpp"

namespace deployment_tests {

using namespace icarus;
using icarus::test::src;
namespace fs = std::filesystem;

namespace {

const std::string release_case = "configs/cases/drop-test-c9-release.yaml";

std::string bundled_system() { return test::slurp(src("configs/systems/drop-test-c9.yaml")); }

// The bundled drop-test system with its `deployment:` block replaced by `block` (each
// line indented under the canopy), or removed when empty.
std::string with_deployment(const std::string& block) {
  std::string s = bundled_system();
  const auto at = s.find("      deployment:");
  const auto end = s.find("  - line:", at);
  s.replace(at, end - at, block);
  return s;
}

double value_at_event(const Trajectory& t, const std::string& channel, double t_event, bool after) {
  const int c = t.column(channel);
  EXPECT_GE(c, 0) << channel;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.event_row[r] && std::abs(t.at(r, 0) - t_event) < 1e-12) {
      if (!after) return t.at(r, c);
      if (r + 1 < t.rows() && t.event_row[r + 1]) return t.at(r + 1, c);
    }
  ADD_FAILURE() << "no event row at " << t_event;
  return NAN;
}

// A case `case_rel` on the system `text` (written beside it as sys.yaml) is refused by the
// loader with every one of `needles` in its message.
void expect_case_refused(const fs::path& dir, const std::string& case_rel, const std::string& text,
                         const std::vector<std::string>& needles) {
  const std::string msg = test::case_refusal(dir, case_rel, text);
  if (msg.empty()) ADD_FAILURE() << "accepted: " << needles.front();
  for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << msg;
}

}  // namespace

TEST(Deployment, BeforeThePackOpensThePayloadFliesAsItWouldAlone) {
  const Model m = config::load_case(src(release_case));
  const Trajectory t = simulate(m, m.nominal());
  const double t_open = *t.event_time("canopy.deployment");
  EXPECT_DOUBLE_EQ(t_open, m.nominal()[Param::t_deploy]);  // the pack opens at t_deploy after release
  // the same payload with no canopy and no lines
  const fs::path dir = test::temp_dir("deployment_alone");
  std::string sys = bundled_system();
  sys = sys.substr(0, sys.find("  - canopy:"));
  const Model alone = config::load_case(test::case_with_system(dir, release_case, sys));
  SimOptions opt;
  opt.end_time_s = t_open;
  const Trajectory a = simulate(alone, alone.nominal(), opt);
  ASSERT_GT(a.rows(), 100u);
  for (const std::string ch : {"payload.x", "payload.y", "payload.xdot", "payload.ydot", "payload.theta", "payload.q"}) {
    const int ct = t.column(ch), ca = a.column(ch);
    ASSERT_GE(ct, 0);
    ASSERT_GE(ca, 0);
    // the same right-hand side on the same steps: equal to rounding
    for (std::size_t r = 0; r + 1 < a.rows(); ++r)
      EXPECT_NEAR(t.at(r, ct), a.at(r, ca), 1e-9 * (1.0 + std::abs(a.at(r, ca)))) << ch << " at " << a.at(r, 0);
  }
  // the canopy is absent (empty cells) until then
  const int cx = t.column("canopy.x");
  for (std::size_t r = 0; r < t.rows() && t.at(r, 0) < t_open - 1e-9; ++r) EXPECT_TRUE(std::isnan(t.at(r, cx)));
  fs::remove_all(dir);
}

TEST(Deployment, PilotChuteLineStretchComesWhenTheLongestLineReachesItsLength) {
  const Model m = config::load_case(src(release_case));
  SimOptions opt;
  opt.rows_at_events = true;
  const Trajectory t = simulate(m, m.nominal(), opt);
  const double t_open = *t.event_time("canopy.deployment");
  const double t_ls = *t.event_time("canopy.line_stretch");
  ASSERT_GT(t_ls, t_open);
  // the fill starts at line stretch and ends when the canopy has flown k_RC through the
  // air (docs P-11; the trapezoid rule over the rows, 1e-3)
  EXPECT_DOUBLE_EQ(*t.event_time("canopy.fill_start"), t_ls);
  EXPECT_NEAR(test::integral_of(t, "canopy.airspeed", t_ls, *t.event_time("canopy.full_inflation")) /
                  m.nominal()[Param::k_RC],
              1.0, 1e-3);
  // at line stretch the longest line is at its length: the canopy 27 ft from the
  // farther riser attachment (payload pose from its channels)
  auto at_ls = [&](const std::string& ch) { return value_at_event(t, ch, t_ls, false); };
  const Mat3 A_BE = modified_euler_dcm(at_ls("payload.psi") * units::deg, at_ls("payload.theta") * units::deg,
                                       at_ls("payload.phi") * units::deg);
  const Vec3 r_P(at_ls("payload.x"), at_ls("payload.y"), at_ls("payload.z"));
  const Vec3 r_C(at_ls("canopy.x"), at_ls("canopy.y"), at_ls("canopy.z"));
  double longest = 0.0;
  for (const Vec3& rho : {Vec3(0.0, 0.45, -1.0), Vec3(0.0, -0.45, -1.0)})  // attach_points_ft
    longest = std::max(longest, (r_C - (r_P + A_BE.transpose() * rho)).norm());
  EXPECT_NEAR(longest, 27.0, 1e-4);  // length_ft (the channels carry the angles to 1e-13 deg)
  // packed, then slack until line stretch: no tension on either riser before it (a load
  // cell reads zero there, not nothing)
  for (const char* line : {"line.riser_right.tension", "line.riser_left.tension"}) {
    const int c = t.column(line);
    for (std::size_t r = 0; r < t.rows() && t.at(r, 0) < t_ls - 1e-9; ++r)
      EXPECT_EQ(t.at(r, c), 0.0) << line << " at " << t.at(r, 0);
  }
  // the pilot chute leaves the pack at its launch speed relative to the payload: the
  // canopy is above the payload and moving up relative to it just after the pack opens
  const double dy_open = value_at_event(t, "canopy.ydot", t_open, true) - value_at_event(t, "payload.ydot", t_open, true);
  EXPECT_NEAR(dy_open, 25.0, 1.0);  // launch_speed_ft_s along the pack's axis (the payload is upright)
  // the snatch: the risers' peak comes after line stretch, not before
  EXPECT_GT(t.summary.line_peaks.front().second.t_s, t_ls);
  EXPECT_GT(t.summary.line_peaks.front().second.value, 100.0);
}

TEST(Deployment, StaticLineStretchesAtItsLengthThenTheLinesAtTheirs) {
  const double L_s = 15.0;
  const fs::path dir = test::temp_dir("deployment_static");
  const std::string sys = with_deployment(
      "      deployment:\n        method: static_line\n        static_line_length_ft: 15.0\n        strip_force_lbf: 15.0\n");
  const Model m = config::load_case(test::case_with_system(dir, release_case, sys));
  SimOptions opt;
  opt.rows_at_events = true;
  const Trajectory t = simulate(m, m.nominal(), opt);
  const auto t_open = t.event_time("canopy.deployment");
  const auto t_ls = t.event_time("canopy.line_stretch");
  ASSERT_TRUE(t_open && t_ls);
  ASSERT_GT(*t_ls, *t_open);
  // the aircraft flies on at the release velocity from the pack's position at release
  const int ix = t.column("payload.x"), iy = t.column("payload.y");
  const double x0 = t.at(0, ix), y0 = t.at(0, iy);
  const double V0 = t.at(0, t.column("payload.xdot"));  // released level: the release velocity
  EXPECT_NEAR(V0, units::kt_to_ft_s(80.0), 0.5);        // 80 KTAS at 3,000 ft
  const double pack_z = -1.0;  // the riser attachments' mean, body z (up: the payload is upright at release)
  auto anchor = [&](double tt) { return Vec3(x0 + V0 * tt, y0 - pack_z, 0.0); };
  // at line stretch the canopy is in its bag at the static line's end: L_s from the anchor
  const Vec3 c(value_at_event(t, "canopy.x", *t_ls, false), value_at_event(t, "canopy.y", *t_ls, false),
               value_at_event(t, "canopy.z", *t_ls, false));
  EXPECT_NEAR((c - anchor(*t_ls)).norm(), L_s, 1e-6);
  // and it leaves the bag free: integrated from there on (it falls behind the aircraft)
  const int cx = t.column("canopy.x");
  const double later = *t_ls + 0.5;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.at(r, 0) >= later) {
      EXPECT_LT(t.at(r, cx), anchor(t.at(r, 0)).x() - 1.0);
      break;
    }
  EXPECT_TRUE(t.summary.full_inflation);
  fs::remove_all(dir);
}

TEST(Deployment, TheLineStretchStartIgnoresTheDeploymentBitForBit) {
  const fs::path dir = test::temp_dir("deployment_ignored");
  const Model with = config::load_case(src("configs/cases/drop-test-c9.yaml"));
  const Model without =
      config::load_case(test::case_with_system(dir, "configs/cases/drop-test-c9.yaml", with_deployment("")));
  const Trajectory a = simulate(with, with.nominal()), b = simulate(without, without.nominal());
  ASSERT_EQ(a.channels.size(), b.channels.size());
  EXPECT_EQ(a.data, b.data);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) EXPECT_EQ(a.events[i].t_s, b.events[i].t_s);
  fs::remove_all(dir);
}

TEST(Deployment, AReleaseStartNeedsADeploymentAndAKnownMethod) {
  const fs::path dir = test::temp_dir("deployment_refused");
  try {
    config::load_case(test::case_with_system(dir, release_case, with_deployment("")));
    ADD_FAILURE() << "a release start without a deployment was accepted";
  } catch (const config::ConfigException& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("start.stage"), std::string::npos) << msg;
    EXPECT_NE(msg.find("canopy 'canopy'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("deployment"), std::string::npos) << msg;
  }
  try {
    config::load_case(test::case_with_system(
        dir, release_case, with_deployment("      deployment:\n        method: thrown_bag\n")));
    ADD_FAILURE() << "an unknown deployment method was accepted";
  } catch (const config::ConfigException& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("sys.yaml:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("deployment.method"), std::string::npos) << msg;
    EXPECT_NE(msg.find("thrown_bag"), std::string::npos) << msg;
  }
  fs::remove_all(dir);
}

// The canopy's mass scale (m_RC_scale) is a fit parameter of a canopy component: a
// heavier canopy in its bag decelerates less under the same pilot chute, so line
// stretch comes later.
TEST(Deployment, AHeavierCanopyReachesLineStretchLater) {
  const Model m = config::load_case(src(release_case));
  ParameterSet heavy = m.nominal();
  heavy[Param::m_RC_scale] = 2.0;
  SimOptions opt;
  opt.record = false;
  const double t1 = *simulate(m, m.nominal(), opt).event_time("canopy.line_stretch");
  const double t2 = *simulate(m, heavy, opt).event_time("canopy.line_stretch");
  EXPECT_GT(t2, t1 + 0.01);
}

// docs P-11, a fill finite at low speed: the drop test's payload at line stretch at 10 ft/s
// (a near-hover release). The printed clock fixes t_f = k_RC / V_0 there, 14.8 s, while the
// canopy falls with its payload at 20-50 ft/s; by distance it is full once it has flown
// k_RC through the air, which the fall gives in a few seconds.
TEST(FillLaw, AtLowSpeedTheDistanceFillFollowsTheFallWhereTheClockWaits) {
  const fs::path dir = test::temp_dir("fill_low_speed");
  double V0 = 0.0;
  auto fill_time = [&](const std::string& law, double* distance_over_k) {
    std::string sys = test::replace_all(bundled_system(), "fill_law: distance", "fill_law: " + law);
    std::string c = test::replace_all(test::slurp(src("configs/cases/drop-test-c9.yaml")), "speed_ktas: 80.0", "speed_ktas: 5.92484");
    c = test::replace_all(c, "system: ../systems/drop-test-c9.yaml", "system: sys.yaml");
    std::ofstream(dir / "sys.yaml") << sys;
    std::ofstream(dir / "case.yaml") << c;
    Model m = config::load_case((dir / "case.yaml").string());
    m.settings.end_time_s = 30.0;
    const Trajectory t = simulate(m, m.nominal());
    const double t_full = t.event_time("canopy.full_inflation").value_or(NAN);
    V0 = t.at(0, t.column("payload.airspeed"));
    if (distance_over_k) *distance_over_k = test::integral_of(t, "canopy.airspeed", 0.0, t_full) / m.nominal()[Param::k_RC];
    return t_full;
  };
  double flown = 0.0;
  const double by_clock = fill_time("clock", nullptr), by_distance = fill_time("distance", &flown);
  EXPECT_NEAR(V0, 10.0, 1e-4);
  EXPECT_NEAR(by_clock, 150.0 / V0, 1e-9);  // k_RC / V_0
  EXPECT_LT(by_distance, 0.5 * by_clock);
  EXPECT_NEAR(flown, 1.0, 1e-3);
  fs::remove_all(dir);
}

// Before its release the payload hangs under the aircraft (docs/fitting.md, "Before the
// release"): a record that starts 1 s before time zero reads 1 g and no rotation there,
// and its track moves at the release velocity, where the model's own t = 0 state (the
// free fall begun) read 0.3 g of drag. After the release the record is the one that
// starts at release, row for row.
TEST(Deployment, BeforeTheReleaseThePayloadHangsUnderTheAircraftAt1g) {
  const Model m = config::load_case(src(release_case));
  fit::TestRecord spec = fit::load_record_spec(src("testdata/specs/drop-c9-release.yaml"));
  spec.case_path = src(release_case);
  fit::SynthRequest req;
  req.noise = false;
  const fit::TestRecord at_release = fit::synthesize(spec, m, m.nominal(), req);
  fit::TestRecord early = spec;
  early.time_zero_s = 1.0;  // the box logs 1 s before the release
  for (auto& c : early.channels) c.sampling.t_end_s += 1.0;
  const fit::TestRecord hanging = fit::synthesize(early, m, m.nominal(), req);
  const int ax = hanging.channel_index("payload_ax"), ay = hanging.channel_index("payload_ay"),
            az = hanging.channel_index("payload_az"), q = hanging.channel_index("payload_q"),
            x = hanging.channel_index("payload_track_x");
  const double V = m.settings.drop.true_airspeed_ft_s;
  int before = 0;
  for (std::size_t i = 0; i < hanging.t_s.size(); ++i) {
    const double t = hanging.t_s[i];
    auto v = [&](int c) { return hanging.values[static_cast<std::size_t>(c)][i]; };
    if (t < 1.0 - 1e-9) {
      if (!std::isnan(v(ax))) {
        ++before;
        EXPECT_NEAR(std::sqrt(v(ax) * v(ax) + v(ay) * v(ay) + v(az) * v(az)), 1.0, 1e-9) << "t " << t;
        EXPECT_NEAR(v(q), 0.0, 1e-12) << "t " << t;
      }
      if (!std::isnan(v(x))) {
        EXPECT_NEAR(v(x), at_release.values[static_cast<std::size_t>(x)][0] - V * (1.0 - t), 1e-6) << "t " << t;
      }
    }
  }
  EXPECT_EQ(before, 500);  // the 500 Hz box's second before the release
  // after the release: the record from release, shifted by 1 s
  std::size_t j = 0;
  int compared = 0;
  for (std::size_t i = 0; i < hanging.t_s.size(); ++i) {
    if (hanging.t_s[i] < 1.0 - 1e-9) continue;
    while (j < at_release.t_s.size() && at_release.t_s[j] < hanging.t_s[i] - 1.0 - 1e-9) ++j;
    if (j >= at_release.t_s.size() || std::abs(at_release.t_s[j] - (hanging.t_s[i] - 1.0)) > 1e-9) continue;
    const double a = hanging.values[static_cast<std::size_t>(ax)][i], b = at_release.values[static_cast<std::size_t>(ax)][j];
    if (std::isnan(a) || std::isnan(b)) continue;
    EXPECT_NEAR(a, b, 1e-6) << "t " << hanging.t_s[i];
    ++compared;
  }
  EXPECT_GT(compared, 3000);
}

// docs R-2: a canopy opened by another's event. The bundled two-stage drop (a drogue at
// line stretch, the C-9 main's timer from the drogue's full inflation): the main's pack
// opens exactly main.t_deploy after that event (3.0 s nominal; 3.6 with --set), packed
// until then (its risers carry nothing, it is in no row), the drogue's bridle is cut as
// it opens (empty ever after), and the payload settles under the main at the rate where
// its weight and the two drag areas balance, sqrt(2 W / (rho (S C_D + S C_D payload)))
// at its final altitude, within 2 % (its swing and the canopy's added air).
TEST(Deployment, AMainOpensItsTimersDelayAfterItsDroguesFullInflation) {
  const Model m = config::load_case(src("configs/cases/drop-test-two-stage.yaml"));
  for (double delay : {3.0, 3.6}) {
    ParameterSet p = m.nominal();
    ASSERT_EQ(p[ParamId(Param::t_deploy, "main")], 3.0);
    p[ParamId(Param::t_deploy, "main")] = delay;
    const Trajectory t = simulate(m, p);
    const auto full = t.event_time("drogue.full_inflation"), opens = t.event_time("main.deployment");
    const auto stretch = t.event_time("main.line_stretch");
    ASSERT_TRUE(full && opens && stretch) << delay;
    EXPECT_NEAR(*opens - *full, delay, 1e-9);
    EXPECT_GT(*stretch, *opens);
    EXPECT_TRUE(t.event_time("main.full_inflation")) << delay;
    const int bridle = t.column("line.drogue_bridle.tension"), riser = t.column("line.riser_right.tension"),
              main_x = t.column("main.x");
    int packed_rows = 0, cut_rows = 0;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const double ts = t.at(r, 0);
      if (ts < *opens) {
        EXPECT_FALSE(std::isfinite(t.at(r, main_x))) << ts;
        EXPECT_EQ(t.at(r, riser), 0.0) << ts;
        ++packed_rows;
      } else if (ts > *opens) {
        EXPECT_FALSE(std::isfinite(t.at(r, bridle)) && t.at(r, bridle) != 0.0) << ts;
        ++cut_rows;
      }
    }
    EXPECT_GT(packed_rows, 100);
    EXPECT_GT(cut_rows, 100);
  }
  // the equilibrium descent under the main (C_D0 0.8 on pi D0^2 / 4: C_TP(0) on D0^2 / pi)
  const Trajectory t = simulate(m, m.nominal());
  const std::size_t last = t.rows() - 1;
  const double W = 200.0 + 14.5, S_CD = 1.974 * 28.0 * 28.0 / M_PI + 6.0;
  const double rho = atmosphere(AtmosphereModel::us1976, t.at(last, t.column("payload.y"))).density_slug_ft3;
  EXPECT_NEAR(t.at(last, t.column("payload.airspeed")), std::sqrt(2.0 * W / (rho * S_CD)),
              0.02 * std::sqrt(2.0 * W / (rho * S_CD)));
}

// The run's summary reads the canopy the payload descends under at the end: a drogue
// whose full inflation starts the main's timer is a stage before it, and so is one whose
// every line is cut on an event (the same drogue, the main opened by an altitude switch);
// summary.json's full_inflation is the main's, its descent counts only the main, and
// `canopies` still has each one's own.
TEST(Deployment, ATwoStageSystemsSummaryReadsItsMainNotTheDrogueBeforeIt) {
  const fs::path dir = test::temp_dir("two_stage_summary");
  std::string sys = test::slurp(src("configs/systems/drop-test-two-stage.yaml"));
  const std::string baro = test::replace_all(
      test::replace_all(sys, "on: drogue.full_inflation    # the timer starts when the drogue is full (docs R-2)", "on: baro.fired"),
      "delay_s: 3.0                 # main.t_deploy; assumed", "delay_s: 0.0") +
                           "  - altitude_switch:\n      name: baro\n      body: payload\n      height_above_terrain_ft: 5900.0\n";
  ASSERT_NE(baro.find("on: baro.fired"), std::string::npos);
  for (const std::string& system : {sys, baro}) {
    const Model m = config::load_case(test::case_with_system(dir, "configs/cases/drop-test-two-stage.yaml", system));
    SimOptions opt;
    opt.rows_at_events = true;
    const Trajectory t = simulate(m, m.nominal(), opt);
    const Summary& s = t.summary;
    const auto drogue_full = t.event_time("drogue.full_inflation"), main_full = t.event_time("main.full_inflation");
    ASSERT_TRUE(drogue_full && main_full);
    ASSERT_GT(*main_full, *drogue_full + 1.0);
    ASSERT_TRUE(s.full_inflation);
    EXPECT_EQ(s.full_inflation_t_s, *main_full);
    EXPECT_NEAR(s.full_inflation_altitude_ft, value_at_event(t, "main.y", *main_full, false), 1e-6);
    ASSERT_EQ(s.canopies.size(), 2u);
    EXPECT_EQ(s.canopies[0].name, "drogue");
    EXPECT_EQ(s.canopies[0].full_inflation_t_s, *drogue_full);
    EXPECT_EQ(s.canopies[1].full_inflation_t_s, *main_full);
    // the descent is the main's: carried after its full inflation, on its drag area alone
    ASSERT_TRUE(s.canopy_carrying && s.steady_descent);
    EXPECT_GE(s.canopy_carrying_t_s, *main_full);
    const double S_CD = 1.974 * 28.0 * 28.0 / M_PI + 6.0, W = 200.0 + 14.5;
    const double rho = atmosphere(AtmosphereModel::us1976, s.steady_descent_altitude_ft).density_slug_ft3;
    EXPECT_NEAR(s.steady_descent_rate_ft_s, std::sqrt(2.0 * W / (rho * S_CD)), 0.05 * std::sqrt(2.0 * W / (rho * S_CD)));
  }
  fs::remove_all(dir);
}

// docs R-2 refused at the key: an event no component logs, a static line's `on`, a
// line_stretch start whose canopies all wait, canopies at a release that wait for one
// another.
TEST(Deployment, ACanopyOpenedByAnEventNamesAKnownEventAndSomethingOpensFirst) {
  const fs::path dir = test::temp_dir("deployment_on_refused");
  const std::string sys = test::slurp(src("configs/systems/drop-test-two-stage.yaml"));
  const std::string two = "configs/cases/drop-test-two-stage.yaml";
  auto refused = [&](const std::string& text, const std::string& case_rel, const std::vector<std::string>& needles) {
    expect_case_refused(dir, case_rel, text, needles);
  };
  refused(test::replace_all(sys, "on: drogue.full_inflation", "on: drogue.full_inflaton"), two,
          {"sys.yaml:4", "deployment.on", "no component logs the event 'drogue.full_inflaton'"});
  refused(test::replace_all(sys, "        method: pilot_chute\n", "        method: static_line\n        static_line_length_ft: 10.0\n"),
          two, {"sys.yaml:", "deployment.on", "static line"});
  // the drogue waiting for the main's full inflation: nothing is at line stretch
  const std::string drogue_waits = test::replace_all(
      sys, "      line_twist: free               # one bridle: nothing to twist\n",
      "      line_twist: free\n      deployment: {method: pilot_chute, on: main.full_inflation, delay_s: 0.5, "
      "launch_speed_ft_s: 25.0, pilot_drag_area_ft2: 0.8}\n");
  ASSERT_NE(drogue_waits, sys);
  // and they wait for each other: neither opens at any start (refused in the system file)
  for (const std::string& c : {two, std::string("configs/cases/drop-test-c9-release.yaml")})
    refused(drogue_waits, c, {"sys.yaml:28:", "deployment.on", "canopy 'drogue' never opens", "'main.full_inflation'"});
  // the drogue on an altitude switch instead: it opens, but not at the start's line stretch
  const std::string drogue_on_switch =
      test::replace_all(drogue_waits, "on: main.full_inflation,", "on: baro.fired,") +
      "  - altitude_switch: {name: baro, body: payload, height_above_terrain_ft: 5000.0}\n";
  refused(drogue_on_switch, two, {"start.stage", "every canopy", "waits packed"});
  // an event listed twice; a canopy waiting for its own event (it comes only after it
  // opens); two canopies waiting for each other beside a drogue that opens at line
  // stretch: none of the three is the whole system, and both are refused at their key
  refused(test::replace_all(sys, "on: drogue.full_inflation ", "on: [drogue.full_inflation, drogue.full_inflation] "), two,
          {"sys.yaml:46:", "deployment.on", "'drogue.full_inflation' is listed twice"});
  refused(test::replace_all(sys, "on: drogue.full_inflation ", "on: main.full_inflation "), two,
          {"sys.yaml:46:", "deployment.on", "canopy 'main' never opens", "'main.full_inflation'"});
  const auto main_at = sys.find("  - canopy:\n      name: main"), line_at = sys.find("  - line:", main_at);
  ASSERT_NE(main_at, std::string::npos);
  std::string reserve = test::replace_all(sys.substr(main_at, line_at - main_at), "name: main", "name: reserve");
  reserve = test::replace_all(reserve, "on: drogue.full_inflation ", "on: main.full_inflation ");
  const std::string with_reserve =
      std::string(sys).insert(line_at, reserve) +
      "  - line: {name: reserve_right, from: payload.riser_right, to: reserve, length_ft: 27.0, stiffness_lbf_ft: 400.0}\n"
      "  - line: {name: reserve_left, from: payload.riser_left, to: reserve, length_ft: 27.0, stiffness_lbf_ft: 400.0}\n";
  refused(test::replace_all(with_reserve, "on: drogue.full_inflation ", "on: reserve.full_inflation "), two,
          {"sys.yaml:", "deployment.on", "never opens", "'reserve.full_inflation'"});
  // the same reserve on the main's full inflation, the main on the drogue's: it opens
  const Model m = config::load_case(test::case_with_system(dir, two, with_reserve));
  EXPECT_TRUE(simulate(m, m.nominal()).event_time("reserve.deployment"));
  fs::remove_all(dir);
}

// docs R-2: an altitude switch fires once, as its body descends through its setting,
// and its event opens a pack like any other. The two-stage drop with the main on a
// switch at 5,700 ft above the terrain (no delay): the main's pack opens at the row
// where the payload is at 5,700 ft above the terrain (interpolated between rows, to
// 0.01 ft); with the terrain at 200 ft it fires 200 ft higher, earlier, and set as
// `altitude_ft: 5700` above sea level it fires where the first did; a setting above the
// start is never crossed downward, and nothing opens.
// Refused at the key: both settings or neither, a body the assembly does not have.
TEST(Deployment, AnAltitudeSwitchFiresAsItsBodyDescendsThroughItsSetting) {
  const fs::path dir = test::temp_dir("altitude_switch");
  std::string sys = test::slurp(src("configs/systems/drop-test-two-stage.yaml"));
  sys = test::replace_all(sys, "on: drogue.full_inflation    # the timer starts when the drogue is full (docs R-2)",
                          "on: baro.fired");
  sys = test::replace_all(sys, "delay_s: 3.0                 # main.t_deploy; assumed", "delay_s: 0.0");
  const std::string agl = sys + "  - altitude_switch:\n      name: baro\n      body: payload\n      height_above_terrain_ft: 5700.0\n";
  const std::string two = "configs/cases/drop-test-two-stage.yaml";
  auto fired_at = [&](const std::string& system, const std::string& terrain, double* y_ft) -> double {
    std::string path = test::case_with_system(dir, two, system);
    std::string c = test::slurp(path);
    c = test::replace_all(c, "terrain_elevation_ft: 0.0", "terrain_elevation_ft: " + terrain);
    std::ofstream(path) << c;
    const Model m = config::load_case(path);
    const Trajectory t = simulate(m, m.nominal());
    const auto fired = t.event_time("baro.fired"), opens = t.event_time("main.deployment");
    EXPECT_TRUE(fired && opens);
    if (!fired || !opens) return NAN;
    EXPECT_EQ(*opens, *fired);
    // the payload's height at the event, interpolated between the 200 Hz rows around it
    // (a 115 ft/s fall that curves by g over 5 ms: 1e-4 ft from the line)
    const int cy = t.column("payload.y");
    *y_ft = NAN;
    for (std::size_t r = 1; r < t.rows(); ++r)
      if (t.at(r - 1, 0) <= *fired && t.at(r, 0) > *fired) {
        const double f = (*fired - t.at(r - 1, 0)) / (t.at(r, 0) - t.at(r - 1, 0));
        *y_ft = t.at(r - 1, cy) + f * (t.at(r, cy) - t.at(r - 1, cy));
      }
    return *fired;
  };
  double y0 = 0, y1 = 0, y2 = 0;
  const double t0 = fired_at(agl, "0.0", &y0);
  EXPECT_NEAR(y0, 5700.0, 0.01);
  const double t1 = fired_at(agl, "200.0", &y1);
  EXPECT_NEAR(y1, 5900.0, 0.01);
  EXPECT_LT(t1, t0 - 1.0);  // 200 ft higher on a fall of 110-115 ft/s
  const double t2 = fired_at(test::replace_all(agl, "height_above_terrain_ft: 5700.0", "altitude_ft: 5700.0"), "200.0", &y2);
  EXPECT_NEAR(y2, 5700.0, 0.01);
  EXPECT_NEAR(t2, t0, 1e-6);  // (the terrain moves nothing else but the ground: the same fall)
  // a setting above the start (5,700 ft above a terrain at 1,000 ft: 6,700 ft, the drop
  // starts at 6,000) is never crossed downward: it does not fire, and the main stays packed
  {
    std::string path = test::case_with_system(dir, two, agl);
    std::string c = test::replace_all(test::slurp(path), "terrain_elevation_ft: 0.0", "terrain_elevation_ft: 1000.0");
    std::ofstream(path) << c;
    const Model m = config::load_case(path);
    const Trajectory t = simulate(m, m.nominal());
    EXPECT_FALSE(t.event_time("baro.fired"));
    EXPECT_FALSE(t.event_time("main.deployment"));
  }
  auto refused = [&](const std::string& text, const std::vector<std::string>& needles) {
    expect_case_refused(dir, two, text, needles);
  };
  refused(agl + "      altitude_ft: 5000.0\n", {"sys.yaml:", "altitude_switch", "not both"});
  refused(test::replace_all(agl, "      height_above_terrain_ft: 5700.0\n", ""), {"sys.yaml:", "missing required key 'height_above_terrain_ft'"});
  refused(test::replace_all(agl, "body: payload", "body: cargo"), {"sys.yaml:", "altitude_switch.body", "cargo"});
  fs::remove_all(dir);
}

}  // namespace deployment_tests
