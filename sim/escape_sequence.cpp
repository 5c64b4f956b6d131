#include "sim/escape_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <fmt/format.h>

#include "sim/forces/elastic_line.hpp"
#include "sim/core/units.hpp"
#include "sim/simulate.hpp"

namespace icarus {

namespace {

// The timed events of the sequence (their ids in the integrator's queue).
enum class Timed : int {
  catapult_ignition, catapult_unlock, sbr_ignition, sbr_burnout, full_inflation,
  drogue_projection, word_release, word_ignition, drogue_full_inflation, canopy_stretch
};

constexpr int timed_event_count = static_cast<int>(Timed::canopy_stretch) + 1;

// What reactions log besides their witnesses' names and the timed events (one name per
// constant, so the sequence's event list cannot miss one).
constexpr const char* rail_exit_event = "rail_exit";                            // the last slider block's exit
constexpr const char* firing_lanyard_stretch_event = "firing_lanyard_stretch";  // docs P-7 (a bagged canopy)

const char* timed_event_name(Timed w) {
  switch (w) {
    case Timed::catapult_ignition: return "catapult_ignition";
    case Timed::catapult_unlock: return "catapult_unlock";
    case Timed::sbr_ignition: return "sbr_ignition";
    case Timed::sbr_burnout: return "sbr_burnout";
    case Timed::full_inflation: return "full_inflation";
    case Timed::drogue_projection: return "drogue_projection";
    case Timed::word_release: return "word_release";
    case Timed::word_ignition: return "word_ignition";
    case Timed::drogue_full_inflation: return "drogue_full_inflation";
    case Timed::canopy_stretch: return "canopy_stretch";
  }
  return "?";
}

TimedEventSpec timed(double t, Timed w) { return {t, static_cast<int>(w), timed_event_name(w)}; }

Mat3 release_upright(const DropStart& d, double* b, Vec3& v_E) {
  return icarus::release_upright(d.true_airspeed_ft_s, d.altitude_ft, d.flight_path_rad, d.heading_rad, b, v_E);
}
// A point mass trailing `len` behind `anchor` at the release velocity.
void trail(double* p, const Vec3& anchor, double len, const Vec3& v_E) {
  const Vec3 r = anchor - len * v_E.normalized();
  p[0] = r.x(); p[1] = r.y(); p[2] = r.z();
  p[3] = v_E.x(); p[4] = v_E.y(); p[5] = v_E.z();
}

// The name of state y[i] for messages: the unit's body and the component.
std::string state_name(const SeatManDynamics& dyn, int i) {
  static const char* rigid[13] = {"u (body x velocity)", "v (body y velocity)", "w (body z velocity)", "p (roll rate)",
                                  "q (pitch rate)", "r (yaw rate)", "lambda0", "lambda1", "lambda2", "lambda3",
                                  "x (EFCS)", "y (EFCS, altitude)", "z (EFCS)"};
  static const char* point[6] = {"x", "y (altitude)", "z", "x velocity", "y velocity", "z velocity"};
  for (const SeatSlice& sl : dyn.slices())
    if (i >= sl.offset && i < sl.offset + sl.size)
      return fmt::format("{} {}", sl.body, sl.size == 13 ? rigid[i - sl.offset] : point[i - sl.offset]);
  return fmt::format("carrier state {}", i);
}

}  // namespace

EscapeSequence::EscapeSequence(const Model& m, const ParameterSet& p)
    : model_(m), sys_(m.system), p_(p), ode_(m, p), L_(ode_.layout()), witnesses_(ode_.witnesses()) {}

std::vector<double> EscapeSequence::initial_state(double* man) {
  std::vector<double> y(static_cast<std::size_t>(ode_.size()), 0.0);
  model_.carrier.initial_state(y.data());
  const DropStart& d = model_.settings.drop;
  switch (model_.settings.start) {
    case StartStage::handle_pull:
      locked_seat_state(sys_, model_.carrier.kinematics(0.0, y.data()), y.data() + L_.seat);
      if (p_[Param::t_CU] < sys_.t_CI_s)
        throw SimulationError(fmt::format("t_CU = {} s is before catapult ignition t_CI = {} s", p_[Param::t_CU],
                                          sys_.t_CI_s));
      break;
    case StartStage::man_chute: {
      // a drop or sled test of the recovery subsystem: the man upright, the canopy
      // trailing on straight risers at line stretch, both at the start velocity
      if (!man) throw std::logic_error("a man_chute start without the seat's man alone component");
      ode_.seat_man_body().start_absent();
      ode_.recovery_chute().start_on_risers();
      Vec3 v_E;
      const Mat3 A_ME = release_upright(d, man, v_E);
      const Vec3 r_M(0.0, d.altitude_ft, 0.0);
      // at line stretch behind the riser midpoint, neither riser stretched (docs P-4)
      const Vec3 pR = r_M + A_ME.transpose() * sys_.man.r_MRR, pL = r_M + A_ME.transpose() * sys_.man.r_MLR;
      const Vec3 mid = 0.5 * (pR + pL);
      const double len = sys_.recovery_chute.l_SL_ft + sys_.recovery_chute.l_riser_ft;
      trail(y.data() + L_.chute, mid, trail_at_line_stretch_ft(mid, v_E.normalized(), {pR, pL}, {len, len}), v_E);
      break;
    }
    case StartStage::line_stretch:
    case StartStage::release:
      throw std::logic_error("a seat system does not start at line_stretch or release (the loader refuses it)");
    case StartStage::seat_drogue: {
      // a drogue test: the seat/man in free flight, out of the cockpit, its drogue
      // trailing at line stretch (|r_WRDDC| = l_DCL)
      ode_.seat_man_body().start_free();
      ode_.drogue().start_trailing();  // placed below, at line stretch
      Vec3 v_E;
      const Mat3 A_SE = release_upright(d, y.data() + L_.seat, v_E);
      const Vec3 r_S(0.0, d.altitude_ft, 0.0);
      trail(y.data() + L_.drogue, r_S + A_SE.transpose() * sys_.word.r_SWRDR, sys_.drogue.l_DCL_ft, v_E);
      break;
    }
  }
  return y;
}

std::vector<TimedEventSpec> EscapeSequence::initial_timed_events() const {
  if (model_.settings.start != StartStage::handle_pull) return {};
  const double t0 = sys_.t_handle_pull_s;  // 0 alone; a sequenced ejection's delay
  return {timed(t0 + sys_.t_CI_s, Timed::catapult_ignition), timed(t0 + p_[Param::t_CU], Timed::catapult_unlock),
          timed(t0 + p_[Param::t_RI], Timed::sbr_ignition),
          timed(t0 + (p_[Param::t_RI] + sys_.sbr_burn_time_s), Timed::sbr_burnout),
          timed(t0 + p_[Param::t_DP], Timed::drogue_projection)};
}

std::vector<std::string> EscapeSequence::event_names() const {
  std::vector<std::string> out;
  auto add = [&out](const std::string& n) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  };
  // the phase boundaries (logged by the integrator, or by their reactions under the
  // witness's name), not the tension-only lines' kinks
  for (int i = 0; i < ode_.first_line_kink(); ++i) add(witnesses_[static_cast<std::size_t>(i)].name);
  for (int k = 0; k < timed_event_count; ++k) add(timed_event_name(static_cast<Timed>(k)));
  for (const char* n : {rail_exit_event, firing_lanyard_stretch_event}) add(n);
  return out;
}

Mat3 EscapeSequence::seat_A(const double* y) const {
  const double* st = y + L_.seat;
  return dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9]));
}

// A seat/man body point in EFCS (sec. III.A-G initial values of every body deployed
// from it): r_S + A^T rho, A^T (V_S + w_S x rho + v_rel).
void EscapeSequence::seat_point(const double* y, const Vec3& rho, const Vec3& v_rel, double* out6) const {
  const double* st = y + L_.seat;
  const Mat3 A = seat_A(y);
  const Vec3 V(st[0], st[1], st[2]), w(st[3], st[4], st[5]), r(st[10], st[11], st[12]);
  const Vec3 rp = r + A.transpose() * rho, vp = A.transpose() * (V + w.cross(rho) + v_rel);
  for (int i = 0; i < 3; ++i) {
    out6[i] = rp[i];
    out6[3 + i] = vp[i];
  }
}

// The seat/man airspeed (the V_S / V_AS of the filling times and the sequencer).
double EscapeSequence::seat_airspeed(const double* y) const {
  const double* st = y + L_.seat;
  return (Vec3(st[0], st[1], st[2]) - seat_A(y) * model_.settings.wind_efcs_ft_s).norm();
}

// The man alone's airspeed (the V of the fill time once the risers carry him).
double EscapeSequence::man_airspeed(const double* y) const {
  const double* m = ode_.man_state(y);
  const Vec3 wind_M = dcm_from_quaternion(Quat4(m[6], m[7], m[8], m[9])) * model_.settings.wind_efcs_ft_s;
  return (Vec3(m[0], m[1], m[2]) - wind_M).norm();
}

// The canopy leaves its pack when the WORD lanyard stretches with the container open
// (sec. III.G): r_RC = r_S + A^T r_SRC, rdot_RC = A^T (V_S + w x r_SRC).
void EscapeSequence::recovery_line_stretch(double* y, EventControl& ctl) {
  double pack[6];
  seat_point(y, sys_.recovery_chute.r_SRC_ft, Vec3::Zero(), pack);
  ode_.recovery_chute().leave_container(y, pack);
  ctl.log("recovery_line_stretch");
}

void EscapeSequence::container_open_now(double* y, EventControl& ctl) {
  ode_.sequencer().open_container();
  ctl.log("recovery_container_open");
  if (ode_.word().burning()) {  // a lanyard already taut (held by the head box) pulls the canopy at once
    const double* st = y + L_.seat;
    const Vec3 box = Vec3(st[10], st[11], st[12]) + seat_A(y).transpose() * sys_.word.r_SRCC;
    if ((Vec3(y[L_.word], y[L_.word + 1], y[L_.word + 2]) - box).norm() >= sys_.word.l_WRDL_ft)
      recovery_line_stretch(y, ctl);
  }
}

// Spreader-gun fire starts the fill: t_fRC = k_RC / V with the speed of the body
// carrying the risers (sec. III.G phase 3).
void EscapeSequence::spreader_gun_fire(double speed_ft_s, EventControl& ctl) {
  const double t_fill_s = ode_.recovery_chute().fire_spreader_gun(ctl.t_s(), speed_ft_s);
  ctl.log("spreader_gun_fire");
  ctl.schedule(ctl.t_s() + t_fill_s, static_cast<int>(Timed::full_inflation), timed_event_name(Timed::full_inflation));
}

// Seat/man separation at riser stretch (sec. III.H-I): MACS starts equal to SMCS;
// r_M = r_S + A^T r_SM, V_M = V_S + w x r_SM, w_M = w_S. The man alone and the seat alone
// are components of their own (sim/components/man_alone.*, seat_alone.*): each takes the
// seat/man's state on the event seat_man_separation, before the integrator restarts.
void EscapeSequence::separate() {
  ode_.seat_man_body().separate();
  ode_.recovery_chute().separate();
}

void EscapeSequence::on_start(double t0, double* y, EventControl& ctl) {
  if (model_.settings.start == StartStage::seat_drogue) {
    // the drogue at line stretch: t_fDC = k_DC / V_AS (sec. III.E)
    const double t_fill_s = ode_.drogue().line_stretch(t0, seat_airspeed(y));
    ctl.log("drogue_line_stretch");
    ctl.schedule(t0 + t_fill_s, static_cast<int>(Timed::drogue_full_inflation),
                 timed_event_name(Timed::drogue_full_inflation));
  }
  if (model_.settings.start == StartStage::man_chute) spreader_gun_fire(man_airspeed(y), ctl);  // his component released him free
}

void EscapeSequence::on_witness(int i, double* y, EventControl& ctl) {
  const double t = ctl.t_s();
  SeatManBodyDynamics& body = ode_.seat_man_body();
  const SeatManBodyDynamics::Witnesses& wb = body.witnesses();
  const RecoveryChuteDynamics::Witnesses& wc = ode_.recovery_chute().witnesses();
  if (i == wb.catapult_separation) {
    body.catapult_separation();
  } else if (const int b = body.block_of(i); b >= 0) {
    if (body.block_exit(b)) ctl.log(rail_exit_event);
  } else if (i == wb.dart_start) {
    body.dart_start();
  } else if (i == wb.dart_end) {
    body.dart_end();
  } else if (i == wb.ground) {
    ctl.stop("ground_impact");
  } else if (i == ode_.drogue().witnesses().line_stretch) {
    // Drogue-WORD mode: t_fDC = k_DC / V_AS with the seat airspeed now (sec. III.E)
    const double t_fill_s = ode_.drogue().line_stretch(t, seat_airspeed(y));
    ctl.schedule(t + t_fill_s, static_cast<int>(Timed::drogue_full_inflation),
                 timed_event_name(Timed::drogue_full_inflation));
  } else if (i == ode_.sequencer().witnesses().container_altitude) {
    container_open_now(y, ctl);
  } else if (i == wc.line_stretch) {
    recovery_line_stretch(y, ctl);
  } else if (i == wc.canopy_extracted) {
    ode_.recovery_chute().canopy_extracted();
  } else if (i == wc.firing_lanyard) {
    if (ode_.recovery_chute().bagged()) {  // docs P-7: the WORD pulls the bag on, lines first
      ode_.recovery_chute().lines_paying_out();
      ctl.log(firing_lanyard_stretch_event);
    } else {
      ode_.word().cut_lanyard();
      spreader_gun_fire(seat_airspeed(y), ctl);  // t_fRC = k_RC / V_S
    }
  } else if (i == wc.riser_stretch) {
    separate();
    // docs P-7: line stretch; the WORD is cut loose, the canopy strips out of its bag
    // for t_BS, then fills
    if (ode_.recovery_chute().bagged()) {
      ode_.word().cut_lanyard();
      ctl.schedule(t + sys_.recovery_chute.t_BS_s, static_cast<int>(Timed::canopy_stretch),
                   timed_event_name(Timed::canopy_stretch));
    }
  }
  // the tension-only lines (taut or slack): a restart only
}

void EscapeSequence::on_timed(int id, double* y, EventControl& ctl) {
  const double t = ctl.t_s();
  switch (static_cast<Timed>(id)) {
    case Timed::catapult_ignition: break;  // thrust builds against the lock
    case Timed::catapult_unlock:
      ode_.seat_man_body().unlock(ode_.carrier_kinematics(t, y), y + L_.seat);
      break;
    case Timed::sbr_ignition: {
      ode_.seat_man_body().sbr_ignition();
      // The sequencer senses the seat's equivalent airspeed and pressure altitude now
      // and takes its decision-table row (sec. II; docs S-1; sim/seat/sequencer.*).
      const double* st = y + L_.seat;
      const Vec3 V_air = Vec3(st[0], st[1], st[2]) - seat_A(y) * model_.settings.wind_efcs_ft_s;
      const AirState air = atmosphere(model_.settings.atmosphere, st[11]);
      const double rho0 = atmosphere(AtmosphereModel::us1976, 0.0).density_slug_ft3;
      const double keas = units::ft_s_to_kt(V_air.norm() * std::sqrt(air.density_slug_ft3 / rho0));
      const double alt_p = pressure_altitude_ft(air.pressure_psf);
      SequencerDynamics& seq = ode_.sequencer();
      const SequencerRow& r = seq.sense(t, keas, alt_p);
      choice_.mode = r.name;
      choice_.keas = keas;
      choice_.pressure_altitude_ft = alt_p;
      ctl.schedule(t + p_[seq.delay_parameter()], static_cast<int>(Timed::word_release),
                   timed_event_name(Timed::word_release));
      break;
    }
    case Timed::drogue_projection: {
      // sec. III.D: r_DC = r_S + A_SE^T r_SDC, rdot_DC = A_SE^T (V_S + w_S x r_SDC + V_DP)
      double state6[6];
      seat_point(y, sys_.drogue.r_SDC, sys_.drogue.V_DP, state6);
      ode_.drogue().project(y, state6);
      break;
    }
    case Timed::drogue_full_inflation: break;  // tau_DC reaches 1: m_a_dot drops to 0 (a restart)
    case Timed::word_release: {
      ode_.word().release();
      ctl.schedule(t + p_[Param::dt_WRDI], static_cast<int>(Timed::word_ignition), timed_event_name(Timed::word_ignition));
      const double p_seat = atmosphere(model_.settings.atmosphere, y[L_.seat + 11]).pressure_psf;
      if (p_seat >= ode_.sequencer().container_opening_pressure_psf())
        container_open_now(y, ctl);  // below Y_RCO: the container opens
      break;
    }
    case Timed::word_ignition: {
      // sec. III.F (sim/seat/word.cpp): Drogue-WORD when the drogue's line has stretched
      const std::optional<Vec3> drogue_r =
          ode_.drogue().line_stretched() ? std::optional<Vec3>(ode_.drogue().position(y)) : std::nullopt;
      ode_.word().ignite(t, y, y + L_.seat, seat_A(y), drogue_r);
      choice_.word_mode = ode_.word().drogue_mode() ? "drogue-word" : "inertia-word";
      break;
    }
    case Timed::sbr_burnout: ode_.seat_man_body().sbr_burnout(); break;
    case Timed::full_inflation: ode_.recovery_chute().full_inflation(); break;
    case Timed::canopy_stretch: spreader_gun_fire(man_airspeed(y), ctl); break;  // docs P-7: t_fRC = k_RC / V_M
  }
}

bool EscapeSequence::after_step(double, double* y) {
  // Quaternion normalisation (sec. III.B); rare, since A_SE is built from lambda/|lambda|.
  bool renormalised = false;
  renormalised |= normalise_quaternion(y + L_.seat);  // (the man's is his component's)
  // (a shared carrier's state is its component's: not this sequence's to check)
  const int n = ode_.size();
  for (int i = ode_.carrier_shared() ? ode_.carrier_size() : 0; i < n; ++i)
    if (!std::isfinite(y[i]))
      throw SimulationError(fmt::format("the state {} became {} (first non-finite quantity)", state_name(ode_, i), y[i]));
  auto check = [&](bool active, int at, bool rigid, const char* body) {
    if (!active) return;
    // rigid body: u v w in body axes (a rotation keeps the norm); point mass: xdot ydot zdot
    const double* v = y + at + (rigid ? 0 : 3);
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (speed > max_body_speed_ft_s)
      throw SimulationError(fmt::format("the {} reached {:.4g} ft/s (more than {:g} ft/s): the run diverged", body,
                                        speed, max_body_speed_ft_s));
  };
  check(ode_.seat_man_body().active(), L_.seat, true, "seat/man");
  check(ode_.recovery_chute().out(), L_.chute, false, "recovery chute");
  check(ode_.drogue().out(), L_.drogue, false, "drogue chute");
  check(ode_.word().burning(), L_.word, false, "WORD rocket");
  return renormalised;
}

}  // namespace icarus
