// Man alone + recovery chute (sec. III.G phases 3-5, III.H): drop tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sim/components/seat_alone.hpp"
#include "sim/config/loader.hpp"
#include "sim/core/ode.hpp"
#include "sim/core/units.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/seat/points.hpp"
#include "sim/components/assembly.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/harness.hpp"
#include "sim/components/line.hpp"
#include "sim/components/man_alone.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/word.hpp"
#include "sim/simulate.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace recovery_tests {

using namespace icarus;

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }

Model drop_at(double altitude_ft, double terrain_ft, double end_s) {
  Model m = config::load_case(src("configs/cases/drop-man-chute.yaml"));
  m.settings.drop.altitude_ft = altitude_ft;
  m.settings.terrain_elevation_ft = terrain_ft;
  m.settings.end_time_s = end_s;
  m.settings.output_rate_hz = 100;
  return m;
}

// Mean descent rate while the man passes within +-band of the altitude.
double descent_rate_at(const Trajectory& t, double altitude, double band) {
  const int cy = t.column("man.y"), cv = t.column("man.ydot");
  double sum = 0;
  int n = 0;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (std::abs(t.at(r, cy) - altitude) < band) {
      sum += -t.at(r, cv);
      ++n;
    }
  EXPECT_GT(n, 10);
  return sum / n;
}
}  // namespace

// The chute's phases 1-3 (its statics) on a seat/man whose 13 states start y (the
// chute's at 13): its derivative into dy and its reaction on the seat (force EFCS,
// moment SMCS).
void before_separation(const RecoveryChute& spec, const ParameterSet& p, const RecoveryChuteComponent::RunState& rc,
                       std::vector<double>& y, std::vector<double>& dy, const Mat3& A, const Vec3& F_lanyard,
                       const AirState& air, Vec3& F_seat, Vec3& M_seat) {
  RecoveryChuteComponent::before_separation_forces(spec, p, Vec3::Zero(), rc, 0.0, y.data() + 13, dy.data() + 13,
                                                   y.data(), A, F_lanyard, air, nullptr);
  const Wrench r = RecoveryChuteComponent::reaction_on_seat(spec, rc, y.data() + 13, y.data(), A);
  F_seat = r.force;
  M_seat = r.moment;
}

TEST(Recovery, SteadyDescentRateAtSeaLevelAnd20000ft) {
  // W = 1/2 rho V^2 (S C_D): canopy S_p C_TP(0) plus the man's drag area (the bundled
  // man-alone table has |C_F| = C_D(M) at every attitude).
  for (double alt : {0.0, 20000.0}) {
    const Model m = drop_at(alt + 1500.0, alt - 5000.0, 90.0);
    const Trajectory t = simulate(m, m.nominal());
    const auto& rc = m.system.recovery_chute;
    const double W = m.system.man.weight_lbf + rc.weight_lbf;
    const double rho = atmosphere(AtmosphereModel::us1976, alt).density_slug_ft3;
    const double SCD = parachute::projected_area_ft2(rc.D0_ft) * rc.coefficients.values()[0] + m.system.man.aero.area_ft2;
    const double expected = std::sqrt(2.0 * W / (rho * SCD));
    EXPECT_NEAR(descent_rate_at(t, alt, 50.0) / expected, 1.0, 0.01) << alt;
  }
}

TEST(Recovery, FillStartsAtSpreaderGunAndEndsAtKOverV) {
  Model m = config::load_case(src("configs/cases/drop-man-chute.yaml"));
  m.system.recovery_chute.fill_law = parachute::FillLaw::clock;  // the printed t_fRC (docs P-11)
  const Trajectory t = simulate(m, m.nominal());
  ASSERT_TRUE(t.event_time("spreader_gun_fire"));
  ASSERT_TRUE(t.event_time("full_inflation"));
  const double V0 = m.settings.drop.true_airspeed_ft_s;
  EXPECT_NEAR(*t.event_time("full_inflation") - *t.event_time("spreader_gun_fire"), m.nominal()[Param::k_RC] / V0, 1e-9);
  // tau channel runs 0 -> 1 over the fill, then stays at 1
  const int ct = t.column("chute.tau");
  EXPECT_NEAR(t.at(0, ct), 0.0, 1e-12);
  EXPECT_NEAR(t.at(t.rows() - 1, ct), 1.0, 1e-12);
  EXPECT_TRUE(t.summary.full_inflation);
  EXPECT_NEAR(t.summary.full_inflation_t_s, *t.event_time("full_inflation"), 1e-12);
}

// docs P-11, the fill by distance (the default): tau is the distance the canopy has flown
// through the air since spreader-gun fire over k_RC, so full inflation comes when that
// distance is k_RC, whatever the canopy's speed did (here it falls from 250 to 30 ft/s
// during the fill, and the clock's k_RC / V_0 would end it at 0.6 s, 3.3 s too soon).
// Tolerances: the trapezoid rule over the 1 kHz rows, about 1e-4 of the distance.
TEST(Recovery, ByDistanceTheFillEndsWhenTheCanopyHasFlownKRcThroughTheAir) {
  const Model m = config::load_case(src("configs/cases/drop-man-chute.yaml"));
  ASSERT_EQ(m.system.recovery_chute.fill_law, parachute::FillLaw::distance);
  const Trajectory t = simulate(m, m.nominal());
  const double t0 = *t.event_time("spreader_gun_fire"), t1 = *t.event_time("full_inflation");
  const double k = m.nominal()[Param::k_RC];
  EXPECT_NEAR(test::integral_of(t, "chute.airspeed", t0, t1) / k, 1.0, 1e-3);
  EXPECT_GT(t1 - t0, 2.0 * k / m.settings.drop.true_airspeed_ft_s) << "the canopy slows as it fills";
  // tau on every row is the distance so far over k, then 1
  const int ct = t.column("chute.tau");
  for (std::size_t r = 0; r < t.rows(); r += 50) {
    const double tr = t.at(r, 0);
    const double expected = tr < t1 ? test::integral_of(t, "chute.airspeed", t0, tr) / k : 1.0;
    EXPECT_NEAR(t.at(r, ct), expected, 1e-3) << "t " << tr;
  }
}

TEST(Recovery, LongerFillDistanceLowersTheOpeningLoad) {
  // Knacke: the opening load falls as the fill time grows. Both k_RC and n shape it.
  const Model m = config::load_case(src("configs/cases/drop-man-chute.yaml"));
  ParameterSet p = m.nominal();
  SimOptions o;
  o.record = false;
  o.end_time_s = 4.0;
  auto peak = [&](double k, double n) {
    p[Param::k_RC] = k;
    p[Param::n_RC] = n;
    return simulate(m, p, o).summary.riser_tension_lbf[0].value;
  };
  const double short_fill = peak(120.0, 2.0), long_fill = peak(300.0, 2.0);
  EXPECT_GT(short_fill, 1.2 * long_fill);
  EXPECT_NE(peak(200.0, 1.0), peak(200.0, 3.0));
}

TEST(Recovery, EnergyIsConservedAcrossRiserStretchWithAeroOff) {
  // Man (rigid body) and canopy (point mass) joined by the two risers, gravity on,
  // aerodynamics off, negligible air mass: kinetic + potential + stored riser energy is
  // constant to 1e-6 relative while the risers snatch taut and rebound.
  Model m = config::load_case(src("configs/cases/drop-man-chute.yaml"));
  m.system.recovery_chute.D0_ft = 1e-3;
  m.system.recovery_chute.coefficients =
      Table("zero", {TableAxis{"alpha", {0.0, 180.0}, Extrapolation::error}}, {"C_TP", "C_NP"}, {0, 0, 0, 0});
  m.system.man.aero.coefficients = Table();
  const ParameterSet p = test::printed_terms_off(m.nominal());  // no dissipating line or harness
  // the run's components (the canopy and the man alone are components beside the
  // seat), released as the drop test starts them: seat absent, canopy on the man's risers
  const Environment env{m.settings.atmosphere, m.settings.wind_efcs_ft_s, m.settings.terrain_elevation_ft,
                        &m.carrier, &m.settings};
  const std::unique_ptr<Assembly> a = make_assembly(m, p, env);
  RecoveryChuteComponent* chute_c = nullptr;
  const ManAloneComponent* man_c = nullptr;
  for (const auto& c : a->components()) {
    if (auto* rc = dynamic_cast<RecoveryChuteComponent*>(c.get())) chute_c = rc;
    if (auto* mc = dynamic_cast<const ManAloneComponent*>(c.get())) man_c = mc;
  }
  ASSERT_TRUE(chute_c && man_c);
  std::vector<double> y = a->release_state(Release{});
  ASSERT_TRUE(man_c->free());
  RecoveryChuteComponent::RunState on_risers;  // out, full, on the man's risers
  on_risers.stage = RecoveryChuteComponent::Stage::on_risers;
  on_risers.out = on_risers.full = true;
  chute_c->restore(on_risers);
  const int chute_at = chute_c->slices().front().offset, man_at = man_c->slices().front().offset;
  // man upright at 3000 ft, tumbling slowly; canopy 20 ft above moving up at 60 ft/s
  const Quat4 q = quaternion_from_dcm(rot_x(90 * units::deg));
  std::fill(y.begin() + man_at, y.begin() + man_at + 13, 0.0);
  std::fill(y.begin() + chute_at, y.begin() + chute_at + 6, 0.0);
  double* s = y.data() + man_at;
  s[3] = 0.3; s[4] = -0.2; s[5] = 0.1;
  for (int i = 0; i < 4; ++i) s[6 + i] = q[i];
  s[11] = 3000.0;
  double* c = y.data() + chute_at;
  c[1] = 3023.0; c[4] = 60.0; c[3] = 5.0;
  const auto& man = m.system.man;
  const double mc = m.system.recovery_chute.mass_slug, g = units::g0_ft_s2;
  auto channel = [&](const std::string& name) {
    for (const auto& ch : a->channels())
      if (ch.name == name) return ch.value;
    ADD_FAILURE() << "no channel " << name;
    return std::function<double()>([] { return 0.0; });
  };
  const auto tension_right = channel("line.riser_right.tension"), tension_left = channel("line.riser_left.tension");
  auto energy = [&](const std::vector<double>& st, double* stored) {
    const double* b = st.data() + man_at;
    const Vec3 V(b[0], b[1], b[2]), w(b[3], b[4], b[5]);
    const double* cc = st.data() + chute_at;
    a->evaluate(0.0, st.data());
    const double k = p[Param::k_SRC];
    double e_spring = 0;  // 1/2 k x^2 = T^2 / (2k) for each undamped riser
    for (double T : {tension_right(), tension_left()}) e_spring += 0.5 * T * T / k;
    if (stored) *stored = e_spring;
    return 0.5 * man.mass.mass_slug * V.squaredNorm() + 0.5 * w.dot(man.mass.inertia * w) +
           man.mass.mass_slug * g * b[11] + 0.5 * mc * (cc[3] * cc[3] + cc[4] * cc[4] + cc[5] * cc[5]) +
           mc * g * cc[1] + e_spring;
  };
  const double E0 = energy(y, nullptr);
  const int n = a->size();
  DormandPrince dp(n);
  StepControl sc;
  sc.rtol = sc.atol = 1e-12;
  auto rhs = [&](double tt, const double* yy, double* dd) { a->derivatives(tt, yy, dd); };
  double t = 0, h = 1e-4, max_spring = 0;
  rhs(t, y.data(), dp.k_first());
  while (t < 3.0) {
    const double hs = std::min({h, 3.0 - t, 2e-3});
    const double err = dp.attempt(rhs, t, y.data(), hs, sc);
    if (err <= 1.0) {
      std::copy(dp.y_new(), dp.y_new() + n, y.begin());
      dp.accept_fsal();
      t += hs;
      double stored;
      energy(y, &stored);
      max_spring = std::max(max_spring, stored);
    }
    h = hs * DormandPrince::step_factor(err);
  }
  EXPECT_GT(max_spring, 10.0);  // the risers did stretch (ft lbf)
  EXPECT_LT(std::abs(energy(y, nullptr) - E0) / std::abs(E0), 1e-6);
}

TEST(Recovery, DropOutputsLeaveTheSeatChannelsEmpty) {
  const Model m = config::load_case(src("configs/cases/drop-man-chute.yaml"));
  SimOptions o;
  o.end_time_s = 1.0;
  const Trajectory t = simulate(m, m.nominal(), o);
  EXPECT_TRUE(std::isnan(t.at(0, t.column("seat.x"))));
  EXPECT_FALSE(std::isnan(t.at(0, t.column("man.x"))));
  EXPECT_FALSE(t.summary.seat_man.seen);
  EXPECT_TRUE(t.summary.man_alone.seen);
}

TEST(DrogueTest, SeatDescendsAtTheDrogueTerminalSpeedAndTheBridleCarriesTheDrogueDrag) {
  // A drogue-only test (start stage seat_drogue): at terminal descent the bridle
  // carries the drogue's drag q S_p C_TP(0), and W = q (S_S C_S + S_p C_TP(0)). The bundled
  // seat table has |C_F| = 1 + 0.35 M^2 at every attitude. Tolerance 1.5%: descending
  // into denser air the seat decelerates by ~V^2/(2H) g (H ~ 30,000 ft), a ~0.8% lag.
  const Model m = config::load_case(src("configs/cases/drogue-seat-250kt.yaml"));
  const Trajectory t = simulate(m, m.nominal());
  ASSERT_TRUE(t.event_time("drogue_line_stretch"));
  ASSERT_TRUE(t.event_time("drogue_full_inflation"));
  EXPECT_FALSE(t.event_time("word_release"));  // no sequencer in a drogue test
  const auto& dr = m.system.drogue;
  const std::size_t r = t.rows() - 1;
  const double y = t.at(r, t.column("seat.y")), V = -t.at(r, t.column("seat.ydot"));
  const AirState air = atmosphere(AtmosphereModel::us1976, y);
  const double q = 0.5 * air.density_slug_ft3 * V * V, M = V / air.speed_of_sound_ft_s;
  const double SCD_drogue = parachute::projected_area_ft2(dr.D0_ft) * dr.coefficients.values()[0];
  // (the bridle's two legs, docs P-12, 2.8 ft apart at the seat on 18 ft: their pulls
  // 9 deg apart, so the sum of their tensions is the drogue's drag to 0.3 %)
  ASSERT_TRUE(dr.r_lower_bridle_attach);
  const double T = t.at(r, t.column("line.drogue_bridle.tension")) + t.at(r, t.column("line.drogue_bridle_lower.tension"));
  EXPECT_NEAR(T / (q * SCD_drogue), 1.0, 0.015);
  const double W = m.system.weight_lbf + dr.mass_slug * units::g0_ft_s2;
  const double SCD = m.system.seat_man_aero.area_ft2 * (1 + 0.35 * M * M) + SCD_drogue;
  EXPECT_NEAR(V / std::sqrt(2 * W / (air.density_slug_ft3 * SCD)), 1.0, 0.015);
}
// The recovery chute's physics alone (the statics of sim/components/recovery_chute.*),
// without the seat system around it.
TEST(RecoveryChuteUnit, ItsStageMovesOnlyThroughItsFivePhases) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  RecoveryChute printed = m.system.recovery_chute;
  printed.bag = false;  // the printed canopy-first extraction (docs P-7 off)
  printed.fill_law = parachute::FillLaw::clock;
  using RC = RecoveryChuteComponent;
  using Stage = RC::Stage;
  RC::RunState rc = RC::initial_state(printed, p);
  EXPECT_EQ(rc.stage, Stage::packed);
  EXPECT_FALSE(rc.out);
  std::vector<double> y(6, 0.0);
  const double pack[6] = {1, 2, 3, 4, 5, 6};
  RC::leave_container(rc, y.data(), pack);
  EXPECT_EQ(rc.stage, Stage::extraction);
  EXPECT_TRUE(rc.out && rc.before_separation());
  for (int i = 0; i < 6; ++i) EXPECT_EQ(y[i], pack[i]);  // r_RC, rdot_RC of the pack point
  rc.stage = Stage::firing_lanyard;  // the canopy extracted (the component's reaction)
  // t_fRC = k_RC / V at spreader-gun fire (sec. III.G phase 3)
  EXPECT_DOUBLE_EQ(RC::fire_spreader_gun(rc, 2.0, 250.0), p[Param::k_RC] / 250.0);
  EXPECT_EQ(rc.stage, Stage::lines_and_risers);
  EXPECT_DOUBLE_EQ(rc.fill.t_start_s, 2.0);
  rc.stage = Stage::on_risers;  // separated (the component's reaction)
  EXPECT_FALSE(rc.before_separation() || rc.full);
  RC::full_inflation(printed, rc, 3.0, y.data());
  EXPECT_TRUE(rc.full);
  EXPECT_EQ(rc.t_full_s, 3.0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(y[i], pack[i]) << "by the clock, no tau state to hold";
}

TEST(RecoveryChuteUnit, PhaseTwoIsTheCollapsedCanopysDragAndWeightAndPhaseOneReactsTheStripOutOnTheSeat) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  RecoveryChute spec = m.system.recovery_chute;
  spec.bag = false;  // the printed canopy-first extraction (docs P-7 off)
  // state: the seat/man's 13 (upright, at rest, 1000 ft) then the chute's 6
  std::vector<double> y(20, 0.0), dy(20, 0.0);  // the seat's 13, the chute's 6 and its tau (docs P-11)
  y[6] = 1.0;  // lambda0: SMCS = EFCS
  y[11] = 1000.0;
  using RC = RecoveryChuteComponent;
  RC::RunState rc = RC::initial_state(spec, p);
  using Stage = RC::Stage;
  double pack[6];
  const Vec3 pack_r = Vec3(0, 1000, 0) + spec.r_SRC_ft;
  for (int i = 0; i < 3; ++i) pack[i] = pack_r[i];
  pack[3] = 0.0; pack[4] = -120.0; pack[5] = 0.0;  // falling at 120 ft/s in still air
  RC::leave_container(rc, y.data() + 13, pack);
  const AirState air = atmosphere(AtmosphereModel::us1976, 1000.0);
  const Mat3 I = Mat3::Identity();
  Vec3 F_seat = Vec3::Zero(), M_seat = Vec3::Zero();
  const Vec3 F_lanyard(0.0, 40.0, 0.0);

  // Phase 1: the strip-out force F_OSO opposes the canopy's motion out of the pack; its
  // reaction is the seat's, at r_SRC (its magnitude: F_OSO tanh(120 / 0.1) = F_OSO).
  before_separation(spec, p, rc, y, dy, I, F_lanyard, air, F_seat, M_seat);
  EXPECT_NEAR(F_seat.y(), -spec.F_OSO_lbf, 1e-9 * spec.F_OSO_lbf);
  EXPECT_NEAR(F_seat.x(), 0.0, 1e-12);
  const Vec3 M_expected = spec.r_SRC_ft.cross(F_seat);
  EXPECT_NEAR((M_seat - M_expected).norm(), 0.0, 1e-9 * spec.F_OSO_lbf);

  // Phase 2: whole mass, collapsed drag area D0^2 / (pi k_SQ) C_TP(0) (sec. III.G):
  // a = (-1/2 rho S V |V| + F_lanyard) / m_RC - g
  rc.stage = Stage::firing_lanyard;  // the canopy extracted
  F_seat.setZero();
  before_separation(spec, p, rc, y, dy, I, F_lanyard, air, F_seat, M_seat);
  const double S = spec.D0_ft * spec.D0_ft / (3.14159265358979323846 * spec.k_SQ) * spec.coefficients.values()[0];
  const double a_y = (0.5 * air.density_slug_ft3 * S * 120.0 * 120.0 + 40.0) / spec.mass_slug - units::g0_ft_s2;
  EXPECT_NEAR(dy[13 + 4], a_y, 1e-9 * std::abs(a_y));
  EXPECT_EQ(dy[13 + 1], -120.0);  // ydot
  EXPECT_EQ(F_seat, Vec3::Zero());  // nothing on the seat in phase 2 but the lanyard (the caller's)
}

// docs P-7, the deployment bag (lines first), the unit alone: phases 1-3 carry one point
// mass m_RC with the bag's drag; phase 1 reacts the strip-out on the seat at r_SRC as
// printed; phase 3 pays the lines out against F_LS along the line, reacted at the riser
// midpoint r_SR; the WORD pulls it to line stretch; on the risers it keeps the bag's
// drag and no air mass until the fill starts (canopy stretch).
TEST(RecoveryChuteUnit, ABaggedCanopyFliesOnTheBagsDragUntilItFills) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  RecoveryChute spec = m.system.recovery_chute;
  spec.fill_law = parachute::FillLaw::clock;  // tau by the clock first (docs P-11: the distance law below)
  spec.progressive_strip = false;  // P-7's timed strip (no strip state: docs P-15)
  ASSERT_TRUE(spec.bag) << "the bundled seat deploys its canopy from a bag";
  ASSERT_GT(spec.bag_drag_area_ft2, 0.0);
  ASSERT_GT(spec.F_LS_lbf, 0.0);
  std::vector<double> y(20, 0.0), dy(20, 0.0);  // the seat's 13, the chute's 6 and its tau (docs P-11)
  y[6] = 1.0;  // the seat/man upright at rest at 1000 ft: SMCS = EFCS
  y[11] = 1000.0;
  using RC = RecoveryChuteComponent;
  RC::RunState rc = RC::initial_state(spec, p);
  using Stage = RC::Stage;
  const Vec3 pack_r = Vec3(0, 1000, 0) + spec.r_SRC_ft;
  double pack[6] = {pack_r.x(), pack_r.y(), pack_r.z(), 0.0, -120.0, 0.0};  // falling at 120 ft/s
  RC::leave_container(rc, y.data() + 13, pack);
  const AirState air = atmosphere(AtmosphereModel::us1976, 1000.0);
  const Mat3 I = Mat3::Identity();
  const Vec3 F_lanyard(0.0, 40.0, 0.0);
  const double rho = air.density_slug_ft3, m_RC = spec.mass_slug, g = units::g0_ft_s2;
  const double drag = 0.5 * rho * spec.bag_drag_area_ft2 * 120.0 * 120.0;  // up, on a falling bag
  Vec3 F_seat = Vec3::Zero(), M_seat = Vec3::Zero();
  // phase 1: bag drag + lanyard - F_OSO (opposing its motion out of the pack) - weight
  before_separation(spec, p, rc, y, dy, I, F_lanyard, air, F_seat, M_seat);
  EXPECT_NEAR(dy[13 + 4], (drag + 40.0 + spec.F_OSO_lbf) / m_RC - g, 1e-9 * g);
  EXPECT_NEAR(F_seat.y(), -spec.F_OSO_lbf, 1e-9 * spec.F_OSO_lbf);
  // phase 2: the bag's drag and the lanyard alone (no collapsed canopy, no mass gathered)
  rc.stage = Stage::firing_lanyard;  // the canopy extracted
  F_seat.setZero();
  before_separation(spec, p, rc, y, dy, I, F_lanyard, air, F_seat, M_seat);
  EXPECT_NEAR(dy[13 + 4], (drag + 40.0) / m_RC - g, 1e-9 * g);
  EXPECT_EQ(F_seat, Vec3::Zero());
  // phase 3: the lines pay out (the bag 10 ft below the riser midpoint, moving away at
  // 120 ft/s): F_LS holds the bag toward the seat, its reaction pulls the seat at r_SR
  rc.stage = Stage::lines_and_risers;  // the firing lanyard stretched: the lines pay out
  const Vec3 mid = Vec3(0, 1000, 0) + spec.r_SR_ft;
  y[13 + 0] = mid.x(); y[13 + 1] = mid.y() - 10.0; y[13 + 2] = mid.z();
  F_seat.setZero(); M_seat.setZero();
  before_separation(spec, p, rc, y, dy, I, F_lanyard, air, F_seat, M_seat);
  const double F_LS = spec.F_LS_lbf * std::tanh(120.0 / 0.1);
  EXPECT_NEAR(dy[13 + 4], (drag + 40.0 + F_LS) / m_RC - g, 1e-9 * g);
  EXPECT_NEAR(F_seat.y(), -F_LS, 1e-9 * F_LS);
  EXPECT_NEAR((M_seat - spec.r_SR_ft.cross(F_seat)).norm(), 0.0, 1e-9 * F_LS);
  // docs E-3: the stows only resist payout. The bag coming back toward the seat (rising
  // at 5 ft/s, 10 ft below it) feels no stow force and the seat no reaction: a slack
  // line is not pulled back into its stow (with tanh both ways the stows towed the bag
  // at a fixed gap and it never reached line stretch at zero/zero)
  y[13 + 4] = 5.0;
  F_seat.setZero(); M_seat.setZero();
  before_separation(spec, p, rc, y, dy, I, F_lanyard, air, F_seat, M_seat);
  const double drag_up = -0.5 * rho * spec.bag_drag_area_ft2 * 5.0 * 5.0;
  EXPECT_NEAR(dy[13 + 4], (drag_up + 40.0) / m_RC - g, 1e-9 * g);
  EXPECT_EQ(F_seat, Vec3::Zero());
  y[13 + 4] = -120.0;
  // on the risers before canopy stretch: the bag's drag, no air mass, tau 0
  rc.stage = Stage::on_risers;  // separated
  std::vector<double> z(20, 0.0), dz(20, 0.0);  // man's 13 upright at 1000 ft, then the chute (and its tau, docs P-11)
  z[6] = 1.0; z[11] = 1000.0;
  z[13 + 1] = 1010.0; z[13 + 4] = -120.0;  // 10 ft above him: the risers slack
  RecoveryChuteOutputs out = RecoveryChuteOutputs{};
  // (its risers are lines of their own: slack, they put nothing on it)
  const Vec3 riser_mid = Vec3(0, 1000, 0) + 0.5 * (m.system.man.r_MRR + m.system.man.r_MLR);
  RC::on_risers_forces(spec, p, Vec3::Zero(), rc, 0.05, z.data() + 13, dz.data() + 13, Vec3::Zero(), riser_mid, air, &out);
  EXPECT_NEAR(dz[13 + 4], drag / m_RC - g, 1e-9 * g);
  EXPECT_EQ(out.added_mass_slug, 0.0);
  EXPECT_EQ(out.tau, 0.0);
  EXPECT_DOUBLE_EQ(out.drag_area_ft2, spec.bag_drag_area_ft2);
  // canopy stretch: the fill starts, t_fRC = k_RC / V
  EXPECT_DOUBLE_EQ(RC::fire_spreader_gun(rc, 0.05, 200.0), p[Param::k_RC] / 200.0);
  RC::on_risers_forces(spec, p, Vec3::Zero(), rc, 0.05 + 0.5 * p[Param::k_RC] / 200.0, z.data() + 13, dz.data() + 13, Vec3::Zero(), riser_mid, air, &out);
  EXPECT_NEAR(out.tau, 0.5, 1e-12);
  EXPECT_GT(out.added_mass_slug, 0.0);
  // docs P-11, the fill by distance: tau is the state after the chute's 6 and grows at
  // |V_A| / k_RC, 120 / k_RC here; m_a_dot is its bracket's slope at that rate (the
  // clock's at t_f = k_RC / 120), so the same state gives the same load as the clock
  spec.fill_law = parachute::FillLaw::distance;
  RC::RunState rd = RC::initial_state(spec, p);
  rd.stage = Stage::on_risers;
  RC::fire_spreader_gun(rd, 0.05, 200.0);
  EXPECT_EQ(RC::state_size(spec), 7);
  z[13 + 6] = 0.5;
  RecoveryChuteOutputs by_distance = RecoveryChuteOutputs{};
  RC::on_risers_forces(spec, p, Vec3::Zero(), rd, 99.0, z.data() + 13, dz.data() + 13, Vec3::Zero(), riser_mid, air, &by_distance);  // (t is not read)
  EXPECT_NEAR(dz[13 + 6], 120.0 / p[Param::k_RC], 1e-12);
  EXPECT_DOUBLE_EQ(by_distance.tau, 0.5);
  RecoveryChute clock_spec = spec;
  clock_spec.fill_law = parachute::FillLaw::clock;
  RC::RunState rk = RC::initial_state(clock_spec, p);
  rk.stage = Stage::on_risers;
  RC::fire_spreader_gun(rk, 0.05, 120.0);
  std::vector<double> dk(20, 0.0);
  RecoveryChuteOutputs by_clock = RecoveryChuteOutputs{};
  RC::on_risers_forces(clock_spec, p, Vec3::Zero(), rk, 0.05 + 0.5 * p[Param::k_RC] / 120.0, z.data() + 13, dk.data() + 13, Vec3::Zero(), riser_mid, air, &by_clock);
  EXPECT_NEAR(by_clock.tau, 0.5, 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(dz[13 + i], dk[13 + i], 1e-9 * (1.0 + std::abs(dk[13 + i]))) << i;
}

// docs P-7 in the sequence: line stretch (seat/man separation), the WORD cut loose,
// canopy stretch t_BS later, where the fill starts with t_fRC = k_RC / V_M (the man's
// airspeed then); the WORD's lanyard carries the bag through phase 3. Without the
// bag (the printed extraction) the spreader gun fires before separation.
TEST(Recovery, ABaggedCanopyFillsFromCanopyStretchAfterLineStretch) {
  Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  test::use_timed_strip(m);  // P-7's (the bundled seat strips progressively since docs P-17)
  m.system.recovery_chute.fill_law = parachute::FillLaw::clock;  // t_fRC = k_RC / V_M (docs P-11: the printed law)
  const Trajectory t = simulate(m, m.nominal());
  const double t_sep = *t.event_time("seat_man_separation"), t_cs = *t.event_time("canopy_stretch");
  EXPECT_NEAR(t_cs - t_sep, m.system.recovery_chute.t_BS_s, 1e-9);
  ASSERT_TRUE(t.event_time("firing_lanyard_stretch"));
  EXPECT_LT(*t.event_time("firing_lanyard_stretch"), t_sep);
  EXPECT_EQ(*t.event_time("spreader_gun_fire"), t_cs);
  // full inflation k_RC / V_M after canopy stretch, V_M interpolated between the 1 kHz
  // rows around it (the snatch decelerates him at ~20 g: 1e-4 relative holds the
  // interpolation)
  const int ct = t.column("t"), cv = t.column("man.airspeed"), cl = t.column("line.word_lanyard.tension");
  std::size_t r1 = 1;
  while (r1 + 1 < t.rows() && t.at(r1, ct) < t_cs) ++r1;
  const double w = (t_cs - t.at(r1 - 1, ct)) / (t.at(r1, ct) - t.at(r1 - 1, ct));
  const double V_M = (1 - w) * t.at(r1 - 1, cv) + w * t.at(r1, cv);
  const double t_fill = *t.event_time("full_inflation") - t_cs;
  EXPECT_NEAR(t_fill / (m.nominal()[Param::k_RC] / V_M), 1.0, 1e-4);
  // the lanyard pulls in phase 3 (after the firing lanyard's length), nothing after line stretch
  double phase3 = 0.0, after = 0.0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double tr = t.at(r, ct), T = t.at(r, cl);
    if (!std::isfinite(T)) continue;
    if (tr > *t.event_time("firing_lanyard_stretch") && tr < t_sep) phase3 = std::max(phase3, T);
    if (tr > t_sep + 1e-6) after = std::max(after, T);
  }
  EXPECT_GT(phase3, 1.0);
  EXPECT_EQ(after, 0.0);
  // the printed extraction: the spreader gun fires before separation
  Model printed = m;
  printed.system.recovery_chute.bag = false;
  const Trajectory u = simulate(printed, printed.nominal());
  EXPECT_LT(*u.event_time("spreader_gun_fire"), *u.event_time("seat_man_separation"));
  EXPECT_FALSE(u.event_time("canopy_stretch"));
}

// The drogue's physics (DrogueComponent's statics; issue 31: one class with its
// component's declarations).
TEST(DrogueUnit, TheContainerFliesOnItsOwnDragAndTheBridlePullsItsAnchorAsHardAsTheDrogue) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  const Drogue& dr = m.system.drogue;
  using D = DrogueComponent;
  D::RunState drogue = D::initial_state(dr, p);
  EXPECT_EQ(drogue.stage, D::Stage::stowed);
  EXPECT_EQ(drogue.fill.k_ft, p[Param::k_DC]);
  ASSERT_EQ(D::state_size(dr), 7);  // its point mass, then its tau (docs P-11: the fill by distance)
  std::vector<double> y = {0.0, 2000.0, 0.0, 150.0, 20.0, 0.0, 0.0}, dy(7, 0.0);  // projected (sec. III.D)
  drogue.stage = D::Stage::container;
  const AirState air = atmosphere(AtmosphereModel::us1976, 2000.0);
  const seat::Point anchor{Vec3(-5.0, 2000.0, 0.0), Vec3(150.0, 0.0, 0.0)};

  // sec. III.D: a = -E_C V_A - g e_y, E_C = 1/2 rho C_DC(M) S_C |V_A| / m_C; no line yet
  // (a bridle force given before line stretch is not the container's)
  D::forces(dr, p, Vec3::Zero(), drogue, 0.0, y.data(), dy.data(), Vec3(1e4, 0.0, 0.0), anchor.r, air, nullptr);
  const Vec3 V(150.0, 20.0, 0.0);
  const double E_C = 0.5 * air.density_slug_ft3 * dr.container_cd.eval1(V.norm() / air.speed_of_sound_ft_s) *
                     dr.container_area_ft2 * V.norm() / dr.container_mass_slug;
  EXPECT_NEAR(dy[3], -E_C * 150.0, 1e-12 * E_C * 150.0);
  EXPECT_NEAR(dy[4], -E_C * 20.0 - units::g0_ft_s2, 1e-9);
  EXPECT_DOUBLE_EQ(D::line_stretch_guard_ft(dr, y.data(), anchor.r), 5.0 - dr.l_DCL_ft);

  // Line stretch: t_fDC = k_DC / V_AS; then the bridle's pull (the bridle is a line of
  // its own: sim/components/line.*) enters the drogue chute's equation as one more force,
  // a = (F_canopy + F_bridle - m g) / (m_DC + m_a): the same derivative with and without
  // it differs by F_bridle / (m_DC + m_a), along it and no more than F_bridle / m_DC.
  EXPECT_DOUBLE_EQ(D::line_stretch(drogue, 0.5, 200.0), p[Param::k_DC] / 200.0);
  EXPECT_EQ(drogue.stage, D::Stage::chute);
  const double L = dr.l_DCL_ft + dr.l_SLDC_ft;
  y[0] = anchor.r.x() + L + 1.0;
  y[3] = 150.0; y[4] = 0.0;  // moving with the anchor
  DrogueOutputs out = DrogueOutputs{};
  std::vector<double> dy0(7, 0.0);
  const Vec3 F_bridle = -p[Param::k_SDC] * 1.0 * Vec3::UnitX();  // taut 1 ft: toward the anchor
  D::forces(dr, p, Vec3::Zero(), drogue, 0.5, y.data(), dy0.data(), Vec3::Zero(), anchor.r, air, nullptr);
  D::forces(dr, p, Vec3::Zero(), drogue, 0.5, y.data(), dy.data(), F_bridle, anchor.r, air, &out);
  const Vec3 da(dy[3] - dy0[3], dy[4] - dy0[4], dy[5] - dy0[5]);
  EXPECT_NEAR(da.normalized().dot(F_bridle.normalized()), 1.0, 1e-12);
  EXPECT_GT(da.norm(), 0.0);
  EXPECT_LE(da.norm() * p[Param::m_DC_scale] * dr.mass_slug, F_bridle.norm() * (1.0 + 1e-12));
  EXPECT_DOUBLE_EQ(out.tau, 0.0);  // filling starts at line stretch
  EXPECT_NEAR(dy[6], 150.0 / p[Param::k_DC], 1e-12);  // dtau/dt = |V_ADC| / k_DC (docs P-11)
  EXPECT_DOUBLE_EQ(D::bridle_stretch_ft(dr, y.data(), anchor.r), 1.0);
}

// The WORD rocket's physics (WordComponent::ignite, ::rocket_forces; issue 31: one class
// with its component's declarations).
TEST(WordUnit, ItIgnitesOnItsAxisAtTheSeatPointAndThrustsWithItsTableAgainstDragLinesAndWeight) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  const SeatSystem& sys = m.system;
  const Word& wd = sys.word;
  using Stage = WordComponent::Stage;
  WordComponent::RunState word;
  word.stage = Stage::released;
  // the seat upright at 3000 ft moving at 100 ft/s along x, not rotating
  std::vector<double> y(19, 0.0), dy(19, 0.0);  // the seat's 13 states, then the WORD's 6
  y[0] = 100.0;
  y[6] = 1.0;
  y[11] = 3000.0;
  double* w = y.data() + 13;
  WordComponent::ignite(wd, sys.u_RR + sys.u_LR, word, 0.7, w, y.data(), Mat3::Identity(), std::nullopt);  // Inertia-WORD
  EXPECT_EQ(word.stage, Stage::burning);
  EXPECT_FALSE(word.drogue_mode);
  EXPECT_EQ(word.t_ignition_s, 0.7);
  const Vec3 u = wd.inertia_axis_smcs ? Vec3(*wd.inertia_axis_smcs) : Vec3(-(sys.u_RR + sys.u_LR).normalized());
  const Vec3 r0 = Vec3(0, 3000, 0) + wd.r_SWRDA + wd.d_cg_ft * u;
  const seat::Point at = seat::particle(w);
  EXPECT_NEAR((at.r - r0).norm(), 0.0, 1e-9);
  EXPECT_NEAR((at.v - Vec3(100, 0, 0)).norm(), 0.0, 1e-12);

  // a = (-E V_A + T u + F_lines) / m - g e_y at 0.05 s of burn
  const AirState air = atmosphere(AtmosphereModel::us1976, at.r.y());
  const Vec3 F_lines(-30.0, 0.0, 10.0);
  WordComponent::rocket_forces(wd, Vec3::Zero(), word, 0.75, w, dy.data() + 13, F_lines, std::nullopt, air, nullptr);
  const double E = 0.5 * air.density_slug_ft3 * wd.cd.eval1(100.0 / air.speed_of_sound_ft_s) * wd.area_ft2 * 100.0;
  const Vec3 a = (-E * Vec3(100, 0, 0) + wd.thrust_lbf.eval1(0.05) * u + F_lines) / wd.mass_slug -
                 Vec3(0, units::g0_ft_s2, 0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(dy[13 + 3 + i], a[i], 1e-9 * a.norm());
  EXPECT_GT(wd.thrust_lbf.eval1(0.05), 0.0);  // burning, so the test sees the thrust

}

// The seat alone's physics (SeatAloneComponent::separate, ::derivative; issue 31: one class
// with its component's declarations).
TEST(SeatAloneUnit, ItLeavesWithTheVelocityOfItsPointInTheTumblingSeat) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  const SeatAlone& spec = m.system.seat_alone;
  std::vector<double> y(26, 0.0), dy(26, 0.0);
  // the seat/man at 2000 ft, 150 ft/s along x, pitching at 2 rad/s, SMCS = EFCS
  y[0] = 150.0;
  y[4] = 2.0;
  y[6] = 1.0;
  y[11] = 2000.0;
  SeatAloneComponent::separate(spec, y.data() + 13, y.data(), Mat3::Identity());
  const double* b = y.data() + 13;
  const Vec3 V = Vec3(150, 0, 0) + Vec3(0, 2, 0).cross(spec.r_SSA);  // V_S + w x r_SSA (sec. III.I)
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(b[i], V[i]);
    EXPECT_DOUBLE_EQ(b[3 + i], i == 1 ? 2.0 : 0.0);  // w_SA = w_S
    EXPECT_DOUBLE_EQ(b[10 + i], (Vec3(0, 2000, 0) + spec.r_SSA)[i]);
  }
  EXPECT_DOUBLE_EQ(b[6], 1.0);  // the seat's quaternion
  // the derivative: position rate is the EFCS velocity, gravity is in the body-axis forces
  SeatAloneComponent::Outputs d;
  SeatAloneComponent::derivative(spec, p, Vec3::Zero(), AtmosphereModel::us1976, b, dy.data() + 13, &d);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(dy[13 + 10 + i], V[i], 1e-12 * V.norm());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(d.v_E[i], V[i], 1e-12 * V.norm());
  EXPECT_EQ(d.r_E, Vec3(b[10], b[11], b[12]));
}

// The seat alone stops where it lands while the run goes on: at zero/zero it leaves the
// man, falls, and from its event seat_alone_ground_impact its channels are empty (its
// slice no longer integrated) while the man's go on; before it, it is above the terrain.
TEST(SeatAloneUnit, ItStopsWhereItLandsAndTheRunGoesOn) {
  const Model m = config::load_case(src("configs/cases/zero-zero.yaml"));
  SimOptions o;
  o.output_rate_hz = 100.0;
  const Trajectory t = simulate(m, m.nominal(), o);
  double t_land = -1.0, t_sep = -1.0;
  for (const auto& e : t.events) {
    if (e.name == "seat_alone_ground_impact") t_land = e.t_s;
    if (e.name == "seat_man_separation") t_sep = e.t_s;
  }
  ASSERT_GT(t_sep, 0.0);
  ASSERT_GT(t_land, t_sep);
  const int ct = t.column("t"), cy = t.column("seat_alone.y"), cm = t.column("man.y");
  int before = 0, after = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double ts = t.at(r, ct);
    if (ts > t_sep + 0.01 && ts < t_land - 0.01) {
      EXPECT_GT(t.at(r, cy), m.settings.terrain_elevation_ft) << ts;
      ++before;
    } else if (ts > t_land + 0.01) {
      EXPECT_TRUE(std::isnan(t.at(r, cy))) << ts;
      EXPECT_TRUE(std::isfinite(t.at(r, cm))) << ts;
      ++after;
    }
  }
  EXPECT_GT(before, 10);
  EXPECT_GT(after, 10);
}

// The man alone's physics (ManAloneComponent::separate, ::derivative; issue 31: one class
// with his component's declarations).
TEST(ManAloneUnit, TheRisersWrenchAndGravityAloneMoveHimWhenHisAerodynamicsAreOff) {
  Model m = config::load_case(src("configs/cases/drop-man-chute.yaml"));
  m.system.man.aero.coefficients = Table();  // no aerodynamic force or moment
  const ParameterSet p = test::printed_terms_off(m.nominal());  // no rate damping
  const ManAlone& man = m.system.man;
  // separation from a seat/man upright at 3000 ft, 80 ft/s forward, not rotating
  std::vector<double> seat(13, 0.0), y(13, 0.0), dy(13, 0.0);
  seat[0] = 80.0;
  seat[6] = 1.0;
  seat[11] = 3000.0;
  ManAloneComponent::separate(man, y.data(), seat.data(), Mat3::Identity());
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(y[10 + i], (Vec3(0, 3000, 0) + man.r_SM)[i]);
  EXPECT_DOUBLE_EQ(y[0], 80.0);
  // a riser pull F at the C.G. plus a moment M, as the risers (line components) and his
  // harness put them on his body: V_dot = F / m_M + gravity (body axes = EFCS here),
  // w_dot = I^-1 M (w = 0: no gyroscopic term); his force.risers outputs are their share
  const Wrench risers{Vec3(-50.0, 400.0, 10.0), Vec3(5.0, -20.0, 3.0)};
  const OutsideLoad on_body{risers.force, risers.moment, risers.force};
  const AirState air = atmosphere(AtmosphereModel::us1976, 3000.0);
  ManAloneOutputs out = ManAloneOutputs::inactive();
  ManAloneComponent::derivative(man, p, Vec3::Zero(), y.data(), dy.data(), ManAloneComponent::A_ME(y.data()), risers, air,
                                &out, &on_body);
  EXPECT_EQ(out.risers.force, risers.force);
  EXPECT_EQ(out.risers.moment, risers.moment);
  const Vec3 a = risers.force / man.mass.mass_slug - Vec3(0, units::g0_ft_s2, 0);
  const Vec3 w_dot = man.mass.inertia.ldlt().solve(risers.moment);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dy[i], a[i], 1e-9 * a.norm());
    EXPECT_NEAR(dy[3 + i], w_dot[i], 1e-9 * w_dot.norm());
  }
}

// A seat system case's assembly with its components' stages as a run to t_end left them
// (the seat's units, its drogue's, its recovery chute's), the state there, and its seat's
// sequence alone with the same stages (no drogue or canopy tied to it).
struct MidRun {
  std::unique_ptr<Assembly> assembly;
  std::unique_ptr<SeatManDynamics> alone;
  std::vector<double> y;
};
MidRun mid_run(const Model& m, const ParameterSet& p, double t_end_s) {
  const Environment env{m.settings.atmosphere, m.settings.wind_efcs_ft_s, m.settings.terrain_elevation_ft,
                        &m.carrier, &m.settings};
  MidRun r{make_assembly(m, p, env), std::make_unique<SeatManDynamics>(m, p), {}};
  SimOptions o;
  o.record = false;
  o.end_time_s = t_end_s;
  o.at_end = [&r](const Assembly& ran) {
    r.assembly->take_stages_of(ran);
    for (const auto& c : ran.components())
      if (const auto* es = dynamic_cast<const EjectionSeatComponent*>(c.get()))
        r.alone->restore_stages(es->dynamics());
  };
  r.y = simulate(m, p, o).state_at_end;
  return r;
}

// Phases 4-5 across components: the risers are line components and the harness damper
// a force element of its own (sim/components/line.*, harness.*). At an instant the
// risers carry the man (sled-300kt, 0.4 s after separation), re-derived from the
// state: each riser's tension is k_SRC (L - L0) (1 + eta tanh(Ldot / v_h)) from the
// man's attach point to the canopy (docs P-1), to 1e-9; what the risers and the harness
// put on the canopy and on the man cancel (Newton's third law across three components:
// the canopy's total force plus the man's, turned to EFCS, is zero to 1e-9 of the
// tension); the man's body carries nothing else (his force in his axes is the harness's
// risers_on_man, to 1e-12), and the channels read the lines' tensions.
TEST(RecoveryChuteComponent, TheRisersAndTheHarnessCarryTheManAndPullTheCanopyBack) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  const double t_sep = simulate(m, p).event_time("seat_man_separation").value();
  const double t_s = t_sep + 0.4;
  MidRun run = mid_run(m, p, t_s);
  Assembly& a = *run.assembly;
  a.evaluate(t_s, run.y.data());
  const LineComponent* riser[2] = {nullptr, nullptr};
  const HarnessComponent* harness = nullptr;
  for (const auto& c : a.components()) {
    if (auto* l = dynamic_cast<const LineComponent*>(c.get())) {
      if (l->name() == "riser_right") riser[0] = l;
      if (l->name() == "riser_left") riser[1] = l;
    }
    if (auto* h = dynamic_cast<const HarnessComponent*>(c.get())) harness = h;
  }
  ASSERT_TRUE(riser[0] && riser[1] && harness);
  const Body* man = a.find_body("man");
  const Body* chute = a.find_body("chute");
  ASSERT_TRUE(man && chute && man->active && chute->active);
  const auto& rc = m.system.recovery_chute;
  const double L0 = rc.l_SL_ft + rc.l_riser_ft;
  double T_sum = 0.0;
  for (int side = 0; side < 2; ++side) {
    const Vec3 rho = side == 0 ? m.system.man.r_MRR : m.system.man.r_MLR;
    const Vec3 d = chute->r_E - man->point_position(rho);
    const double L = d.norm(), Ldot = d.dot(chute->v_E - man->point_velocity(rho)) / L;
    ASSERT_GT(L, L0) << "riser " << side << " is taut at " << t_s << " s";
    const double T = p[Param::k_SRC] * (L - L0) * (1.0 + p[Param::eta_RC] * std::tanh(Ldot / rc.riser_hysteresis_velocity_ft_s));
    EXPECT_NEAR(riser[side]->tension_lbf(), T, 1e-9 * T) << side;
    const int ch = static_cast<int>(std::find_if(a.channels().begin(), a.channels().end(), [&](const ChannelSpec& c) {
                                      return c.name == std::string("line.") + (side == 0 ? "riser_right" : "riser_left") +
                                                           ".tension";
                                    }) - a.channels().begin());
    ASSERT_LT(ch, static_cast<int>(a.channels().size()));
    EXPECT_EQ(a.channels()[static_cast<std::size_t>(ch)].value(), riser[side]->tension_lbf());
    T_sum += T;
  }
  const Vec3 on_man_E = man->A_BE.transpose() * harness->risers_on_man().force;
  EXPECT_NEAR((chute->force_E + on_man_E).norm(), 0.0, 1e-9 * T_sum);
  EXPECT_NEAR((man->force_B - harness->risers_on_man().force).norm(), 0.0, 1e-12 * T_sum);
  EXPECT_NEAR((man->moment_B - harness->risers_on_man().moment).norm(), 0.0, 1e-12 * T_sum);
  EXPECT_GT(p[Param::c_H], 0.0) << "the bundled harness damps: its share is in the sums above";
}

// Phase 1 across components (sim/components/recovery_chute.*): the canopy's strip-out
// reaction reaches the seat/man through its published body (the chute's forces pass)
// and enters the sequence's equations. The seat/man's acceleration in the assembly minus
// that of its sequence evaluated alone (no canopy or drogue tied to it: the WORD lanyard
// then pulls nothing, and the drogue's bridle is on the WORD, so the reaction is the
// only difference) is A_SE F / m_S, and F drags the
// seat along the canopy's motion out of the pack (docs G-2: F_OSO opposes that motion).
TEST(RecoveryChuteComponent, TheStripOutReactionPullsTheSeatThroughItsPublishedBody) {
  const Model m = config::load_case(src("configs/cases/flight-300kt-5000ft.yaml"));
  const ParameterSet p = m.nominal();
  MidRun run = mid_run(m, p, 1.60);  // (line stretch at 1.561 s, extracted at 1.664 s)
  const std::unique_ptr<Assembly>& a = run.assembly;
  SeatManDynamics& alone = *run.alone;
  std::vector<double>& y = run.y;
  std::vector<double> dy(y.size()), dz(static_cast<std::size_t>(alone.size()));
  const RecoveryChuteComponent* chute = nullptr;
  for (const auto& c : a->components())
    if (const auto* rc = dynamic_cast<const RecoveryChuteComponent*>(c.get())) chute = rc;
  ASSERT_TRUE(chute);
  ASSERT_EQ(chute->stage(), RecoveryChuteComponent::Stage::extraction);
  a->derivatives(1.60, y.data(), dy.data());
  alone(1.60, y.data(), dz.data());  // its layout is the assembly's first states
  const int at = alone.layout().seat;
  const double* s = y.data() + at;
  const Mat3 A_SE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  const Wrench F = RecoveryChuteComponent::reaction_on_seat(m.system.recovery_chute, chute->run_state(), chute->state(y.data()), s, A_SE);
  const auto& spec = m.system.recovery_chute;
  EXPECT_GT(F.force.norm(), 0.5 * spec.F_OSO_lbf) << "the canopy strips out of its pack fast (tanh near 1)";
  EXPECT_LE(F.force.norm(), spec.F_OSO_lbf * (1 + 1e-12));
  const double* c = chute->state(y.data());
  const Vec3 pack_v = seat::body_point(s, A_SE, spec.r_SRC_ft).v;
  EXPECT_GT(F.force.dot(Vec3(c[3], c[4], c[5]) - pack_v), 0.0);
  const Vec3 expected = A_SE * F.force / m.system.seat_man.mass_slug;
  const Vec3 got = Vec3(dy[at], dy[at + 1], dy[at + 2]) - Vec3(dz[at], dz[at + 1], dz[at + 2]);
  EXPECT_NEAR((got - expected).norm(), 0.0, 1e-9 * expected.norm()) << got.transpose() << " vs " << expected.transpose();
  EXPECT_NEAR((F.moment - spec.r_SRC_ft.cross(A_SE * F.force)).norm(), 0.0, 1e-12 * F.moment.norm());
}

// Before WORD ignition the drogue's bridle pulls the seat/man at r_SWRDR, through its
// published body (the bridle, a line of its own: sim/components/line.*): in a drogue test
// (the drogue on the seat from line stretch, no WORD) the seat/man's acceleration in
// the assembly minus that of its sequence evaluated alone (no drogue tied to it) is
// A_SE F / m_S, F the bridle's pull (k_SDC times its stretch, toward the drogue).
TEST(DrogueComponent, TheBridlePullsTheSeatThroughItsPublishedBody) {
  const Model m = config::load_case(src("configs/cases/drogue-seat-250kt.yaml"));
  ParameterSet p = m.nominal();
  p[Param::eta_SDC] = 0.0;  // its legs the printed spring (docs P-1)
  const double t_s = 0.3;  // the drogue filling on its bridle
  MidRun run = mid_run(m, p, t_s);
  const std::unique_ptr<Assembly>& a = run.assembly;
  SeatManDynamics& alone = *run.alone;
  std::vector<double>& y = run.y;
  std::vector<double> dy(y.size()), dz(static_cast<std::size_t>(alone.size()));
  const DrogueComponent* drogue = nullptr;
  for (const auto& c : a->components())
    if (const auto* dc = dynamic_cast<const DrogueComponent*>(c.get())) drogue = dc;
  ASSERT_TRUE(drogue);
  ASSERT_TRUE(drogue->line_stretched());
  for (const auto& c : a->components())
    if (const auto* wc = dynamic_cast<const WordComponent*>(c.get())) {
      ASSERT_FALSE(wc->burning()) << "a drogue test has no WORD";
    }
  a->derivatives(t_s, y.data(), dy.data());
  alone(t_s, y.data(), dz.data());
  const int at = alone.layout().seat;
  const double* s = y.data() + at;
  const Mat3 A_SE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  const double* dc = drogue->state(y.data());
  // each leg's pull (-F_SDC), from r_SWRDR and (docs P-12) from the lower attach point
  auto pull = [&](const Vec3& r_attach) {
    const seat::Point anchor = seat::body_point(s, A_SE, r_attach);
    const Vec3 to_drogue = Vec3(dc[0], dc[1], dc[2]) - anchor.r;
    const double stretch = to_drogue.norm() - (m.system.drogue.l_DCL_ft + m.system.drogue.l_SLDC_ft);
    EXPECT_GT(stretch, 0.0) << "the bridle is taut at " << t_s << " s";
    return Vec3(p[Param::k_SDC] * std::max(stretch, 0.0) * to_drogue.normalized());
  };
  const Vec3 F_upper = pull(m.system.word.r_SWRDR);
  ASSERT_TRUE(m.system.drogue.r_lower_bridle_attach);
  const Vec3 F = F_upper + pull(*m.system.drogue.r_lower_bridle_attach);
  EXPECT_NEAR(drogue->bridle().tension_lbf(), F_upper.norm(), 1e-9 * F_upper.norm());
  const Vec3 expected = A_SE * F / m.system.seat_man.mass_slug;
  const Vec3 got = Vec3(dy[at], dy[at + 1], dy[at + 2]) - Vec3(dz[at], dz[at + 1], dz[at + 2]);
  EXPECT_NEAR((got - expected).norm(), 0.0, 1e-9 * expected.norm()) << got.transpose() << " vs " << expected.transpose();
}

// After WORD ignition above 14,000 ft the container stays shut and the WORD hangs on
// its lanyard from the head box r_SRCC (sec. III.F, F-3): its pull reaches the seat/man
// through its published body (the lanyard, a line of its own: sim/components/line.*). At an
// instant the lanyard is taut (flight-300kt-25000ft), the seat/man's acceleration in
// the assembly minus that of its sequence evaluated alone (no WORD, drogue or canopy tied
// to it; the drogue's bridle is on the WORD then and the canopy is packed, so the
// lanyard is the only difference) is A_SE F / m_S, F = -F_SWRD: k_SWRD times the
// lanyard's stretch, from the head box toward the WORD.
TEST(WordComponent, ItsLanyardPullsTheHeadBoxThroughTheSeatsPublishedBody) {
  const Model m = config::load_case(src("configs/cases/flight-300kt-25000ft.yaml"));
  ParameterSet p = m.nominal();
  p[Param::eta_WRD] = 0.0;  // the printed spring (its hysteresis, docs E-3, is the line's own test)
  // an instant the lanyard is taut, the container still shut
  const Trajectory rec = simulate(m, p);
  const int ct = rec.column("line.word_lanyard.tension");
  const double t_ign = rec.event_time("word_ignition").value(), t_open = rec.event_time("recovery_container_open").value();
  double t_s = -1.0;
  for (std::size_t r = 0; r < rec.rows() && t_s < 0.0; ++r)
    if (rec.at(r, 0) > t_ign + 0.05 && rec.at(r, 0) < t_open && rec.at(r, ct) > 20.0) t_s = rec.at(r, 0);
  ASSERT_GT(t_s, 0.0) << "the lanyard is never taut between ignition and the container's opening";
  MidRun run = mid_run(m, p, t_s);
  const std::unique_ptr<Assembly>& a = run.assembly;
  SeatManDynamics& alone = *run.alone;
  std::vector<double>& y = run.y;
  std::vector<double> dy(y.size()), dz(static_cast<std::size_t>(alone.size()));
  const WordComponent* word = nullptr;
  for (const auto& c : a->components())
    if (const auto* wc = dynamic_cast<const WordComponent*>(c.get())) word = wc;
  ASSERT_TRUE(word);
  ASSERT_TRUE(word->burning() && word->lanyard().stage() == LineComponent::Stage::in);
  a->derivatives(t_s, y.data(), dy.data());
  alone(t_s, y.data(), dz.data());
  const int at = alone.layout().seat;
  const double* s = y.data() + at;
  const Mat3 A_SE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  const seat::Point box = seat::body_point(s, A_SE, m.system.word.r_SRCC);
  const double* w = word->state(y.data());
  const Vec3 to_word = Vec3(w[0], w[1], w[2]) - box.r;
  const double stretch = to_word.norm() - m.system.word.l_WRDL_ft;
  ASSERT_GT(stretch, 0.0) << "the lanyard is taut at " << t_s << " s";
  const Vec3 F = p[Param::k_SWRD] * stretch * to_word.normalized();  // -F_SWRD, undamped as printed
  const Vec3 expected = A_SE * F / m.system.seat_man.mass_slug;
  const Vec3 got = Vec3(dy[at], dy[at + 1], dy[at + 2]) - Vec3(dz[at], dz[at + 1], dz[at + 2]);
  EXPECT_NEAR((got - expected).norm(), 0.0, 1e-9 * expected.norm()) << got.transpose() << " vs " << expected.transpose();
}


// docs P-15: the progressive strip. A bundled case on the seat file with the bag's
// `canopy_hold_force_lbf` in place of its `strip_time_s`.
namespace {
std::string progressive_case(const std::filesystem::path& dir, const std::string& case_name, double hold_lbf) {
  const std::string& at = test::bundled_bag_hold_line;  // (the bundled seat's since docs P-17: F_CH 5 lbf)
  const std::string sys = test::slurp(src("configs/systems/seu3a.yaml"));
  EXPECT_NE(sys.find(at), std::string::npos);
  return test::case_with_system(dir, "configs/cases/" + case_name + ".yaml",
                                test::replace_all(sys, at, "    canopy_hold_force_lbf: " + std::to_string(hold_lbf)));
}
}  // namespace

// At 300 KEAS: from line stretch (separation) the canopy pays out of its bag at
// s_dot = sqrt((T - F_CH) / m'), m' = m_RC / l_RECOV, with the risers taut throughout (no
// rebound), to canopy stretch at s = l_RECOV, where the spreader gun fires and the WORD's
// lanyard, which pulled the bag through the strip, is cut; there the canopy's point comes
// back to the risers' own length with their stretch, so their pull does not jump.
TEST(Recovery, AProgressiveStripPaysTheCanopyOutUnderTensionToCanopyStretch) {
  const std::filesystem::path dir = test::temp_dir("progressive_strip");
  Model m = config::load_case(progressive_case(dir, "sled-300kt", 5.0));
  m.settings.end_time_s = 2.0;
  SimOptions o;
  o.output_rate_hz = 1000.0;
  const Trajectory t = simulate(m, m.nominal(), o);
  const auto sep = t.event_time("seat_man_separation"), cs = t.event_time("canopy_stretch"),
             sg = t.event_time("spreader_gun_fire");
  ASSERT_TRUE(sep && cs && sg);
  EXPECT_GT(*cs, *sep + 0.02);
  EXPECT_EQ(*sg, *cs);
  const auto& rc = m.system.recovery_chute;
  const double m_per_ft = rc.mass_slug / rc.l_RECOV_ft;
  const int cst = t.column("chute.strip"), cr = t.column("line.riser_right.tension"),
            cl = t.column("line.riser_left.tension"), cw = t.column("line.word_lanyard.tension");
  ASSERT_GE(cst, 0);
  const int mx = t.column("man.x"), cx = t.column("chute.x");
  auto gap = [&](std::size_t r) {
    return (Vec3(t.at(r, cx), t.at(r, cx + 1), t.at(r, cx + 2)) - Vec3(t.at(r, mx), t.at(r, mx + 1), t.at(r, mx + 2))).norm();
  };
  double last = 0.0, before = std::nan(""), after = std::nan("");
  int law_rows = 0;
  for (std::size_t r = 1; r < t.rows(); ++r) {
    const double ts = t.at(r, 0), s = t.at(r, cst), T = t.at(r, cr) + t.at(r, cl);
    if (ts > *sep + 1e-9 && ts < *cs - 1e-9) {
      EXPECT_GT(T, rc.F_CH_lbf) << ts << ": the risers slack during the strip";
      EXPECT_GE(s, last) << ts;
      EXPECT_LT(s, rc.l_RECOV_ft + 1e-9) << ts;
      EXPECT_TRUE(std::isfinite(t.at(r, cw))) << ts << ": the WORD's lanyard cut before canopy stretch";
      last = s;
      // the law, between rows 1 ms apart, after the first 10 ms of the strip's onset
      const double tp = t.at(r - 1, 0);
      if (tp > *sep + 0.01 && ts - tp > 1e-4) {
        const double Tp = t.at(r - 1, cr) + t.at(r - 1, cl);
        const double rate = (s - t.at(r - 1, cst)) / (ts - tp);
        const double law = 0.5 * (std::sqrt((T - rc.F_CH_lbf) / m_per_ft) + std::sqrt((Tp - rc.F_CH_lbf) / m_per_ft));
        EXPECT_NEAR(rate / law, 1.0, 0.01) << ts;
        ++law_rows;
      }
    }
    // the rows either side of canopy stretch (1 ms apart): the man-to-canopy distance less
    // what was stripped before it, the distance after it
    if (t.at(r - 1, 0) < *cs && ts > *cs) {
      EXPECT_GT(t.at(r - 1, cst), rc.l_RECOV_ft - 0.2);
      before = gap(r - 1) - t.at(r - 1, cst);
      after = gap(r);
    }
    if (ts > *cs + 1e-9) {
      EXPECT_EQ(s, 0.0) << ts;
      EXPECT_TRUE(std::isnan(t.at(r, cw))) << ts << ": the WORD's lanyard still on after canopy stretch";
    }
  }
  EXPECT_GT(law_rows, 50);
  ASSERT_TRUE(std::isfinite(before) && std::isfinite(after));
  EXPECT_NEAR(after, before, 0.25) << "the canopy's point back at the risers' length with their stretch";
  std::filesystem::remove_all(dir);
}

// The timed strip's peak load on the man at 450 KEAS hangs on t_BS (the bag rebounds on
// the risers and a fill started on the rebound is snatched again: 27 g at 0.02 s, 24 g at
// 0.06 s, docs P-7); the progressive strip has no such time, and its hold force, from 2
// to 10 lbf, moves the peak by less than half a g.
TEST(Recovery, TheProgressiveStripsPeakLoadDoesNotHangOnTheStripsTiming) {
#ifdef ICARUS_SANITIZED
  GTEST_SKIP() << "five 450 KEAS runs; the strip's code runs under the sanitizers in the test above";
#endif
  const std::filesystem::path dir = test::temp_dir("progressive_strip_peak");
  auto peak = [&](const Model& m, const ParameterSet& p) {
    Model run = m;
    run.settings.end_time_s = 3.0;
    const Trajectory t = simulate(run, p);
    EXPECT_TRUE(t.summary.man_alone.seen);
    return t.summary.man_alone.magnitude.value;
  };
  auto timed = [&](const std::string& t_bs) {
    const std::filesystem::path d = dir / ("timed" + t_bs);
    std::filesystem::create_directories(d);
    EXPECT_NE(test::slurp(src("configs/systems/seu3a.yaml")).find(test::bundled_bag_hold_line), std::string::npos);
    const Model m = config::load_case(
        test::case_with_system(d, "configs/cases/sled-450kt.yaml", test::seat_file_with_timed_strip(std::stod(t_bs))));
    EXPECT_EQ(m.system.recovery_chute.t_BS_s, std::stod(t_bs));
    return peak(m, m.nominal());
  };
  EXPECT_GT(std::abs(timed("0.02") - timed("0.06")), 2.0);
  double lo = 1e9, hi = 0.0;
  for (double hold : {2.0, 5.0, 10.0}) {
    const std::filesystem::path d = dir / std::to_string(static_cast<int>(hold));
    std::filesystem::create_directories(d);
    const Model m = config::load_case(progressive_case(d, "sled-450kt", hold));
    const double g = peak(m, m.nominal());
    lo = std::min(lo, g);
    hi = std::max(hi, g);
  }
  EXPECT_LT(hi - lo, 0.5) << lo << " - " << hi << " g";
  std::filesystem::remove_all(dir);
}

// Both strips at once are refused, with the key.
TEST(Recovery, ATimedAndAProgressiveStripTogetherAreRefused) {
  const std::filesystem::path dir = test::temp_dir("progressive_strip_both");
  const std::string& at = test::bundled_bag_hold_line;
  const std::string sys = test::slurp(src("configs/systems/seu3a.yaml"));
  EXPECT_NE(sys.find(at), std::string::npos);
  const std::string c = test::case_with_system(dir, "configs/cases/sled-300kt.yaml",
                                               test::replace_all(sys, at, at + "\n    strip_time_s: 0.04"));
  try {
    config::load_case(c);
    ADD_FAILURE() << "accepted both strips";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("deployment_bag.strip_time_s: give strip_time_s (a timed strip) or "
                                         "canopy_hold_force_lbf"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace recovery_tests
