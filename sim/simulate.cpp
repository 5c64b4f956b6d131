#include "sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "sim/analysis/dri.hpp"
#include "sim/dynamics.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/core/units.hpp"

namespace icarus {

int Trajectory::column(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i].name == name) return static_cast<int>(i);
  return -1;
}

std::optional<double> Trajectory::event_time(const std::string& name) const {
  for (const auto& e : events)
    if (e.name == name) return e.t_s;
  return std::nullopt;
}

void locked_seat_state(const SeatSystem& sys, const CarrierKinematics& k, double* s) {
  // Initial conditions of sec. III.A: D_AS = D_CA^T D_SC^T, r_AS = r_AC + D_CA^T r_CS,
  // r_S = r_A + A_AE^T r_AS, w_S = D_AS^T w_A, V_S = D_AS^T (V_A + w_A x r_AS),
  // A_SE = D_AS^T A_AE.
  const Mat3 D_AS = sys.D_CA.transpose() * sys.D_SC0.transpose();
  const Vec3 r_AS = sys.r_AC_ft + sys.D_CA.transpose() * sys.r_CS0_ft;
  const Vec3 r_S = k.r_A + k.A_AE.transpose() * r_AS;
  const Vec3 w_S = D_AS.transpose() * k.omega_A;
  const Vec3 V_S = D_AS.transpose() * (k.V_A + k.omega_A.cross(r_AS));
  const Quat4 q = quaternion_from_dcm(D_AS.transpose() * k.A_AE);
  s[0] = V_S.x(); s[1] = V_S.y(); s[2] = V_S.z();
  s[3] = w_S.x(); s[4] = w_S.y(); s[5] = w_S.z();
  s[6] = q[0]; s[7] = q[1]; s[8] = q[2]; s[9] = q[3];
  s[10] = r_S.x(); s[11] = r_S.y(); s[12] = r_S.z();
}

namespace {

constexpr double g = units::g0_ft_s2;

std::vector<Channel> make_channels_impl() {
  std::vector<Channel> c = {{"t", "s"}};
  auto add3 = [&](const std::string& base, const char* a, const char* b, const char* cc,
                  const char* unit) {
    c.push_back({base + a, unit});
    c.push_back({base + b, unit});
    c.push_back({base + cc, unit});
  };
  add3("seat.", "x", "y", "z", "ft");
  add3("seat.", "xdot", "ydot", "zdot", "ft/s");
  add3("seat.", "u", "v", "w", "ft/s");
  add3("seat.", "p", "q", "r", "deg/s");
  add3("seat.", "psi", "theta", "phi", "deg");
  add3("seat.", "ax", "ay", "az", "g");
  add3("seat.", "pdot", "qdot", "rdot", "deg/s^2");
  c.push_back({"seat.airspeed", "ft/s"});
  c.push_back({"seat.mach", "-"});
  c.push_back({"seat.qbar", "psf"});
  c.push_back({"seat.alpha", "deg"});
  c.push_back({"seat.beta", "deg"});
  c.push_back({"seat.exposure", "-"});
  c.push_back({"seat.rail_travel", "ft"});
  add3("carrier.", "x", "y", "z", "ft");
  c.push_back({"carrier.speed", "ft/s"});
  add3("carrier.", "psi", "theta", "phi", "deg");  // APCS attitude (A_AE)
  for (const char* f : {"catapult", "sbr", "slider", "aero", "dart", "aps"})
    add3(std::string("force.") + f + ".", "x", "y", "z", "lbf");
  add3("moment.total.", "l", "m", "n", "ft*lbf");
  add3("man.", "x", "y", "z", "ft");
  add3("man.", "xdot", "ydot", "zdot", "ft/s");
  add3("man.", "u", "v", "w", "ft/s");
  add3("man.", "p", "q", "r", "deg/s");
  add3("man.", "psi", "theta", "phi", "deg");
  add3("man.", "ax", "ay", "az", "g");
  add3("man.", "pdot", "qdot", "rdot", "deg/s^2");
  c.push_back({"man.airspeed", "ft/s"});
  c.push_back({"man.alpha", "deg"});
  c.push_back({"man.beta", "deg"});
  add3("force.man_aero.", "x", "y", "z", "lbf");
  add3("force.risers.", "x", "y", "z", "lbf");
  add3("chute.", "x", "y", "z", "ft");
  add3("chute.", "xdot", "ydot", "zdot", "ft/s");
  c.push_back({"chute.airspeed", "ft/s"});
  c.push_back({"chute.tau", "-"});
  c.push_back({"chute.drag_area", "ft^2"});
  c.push_back({"chute.alpha", "deg"});
  c.push_back({"chute.added_mass", "slug"});
  c.push_back({"line.riser_right.tension", "lbf"});
  c.push_back({"line.riser_left.tension", "lbf"});
  add3("drogue.", "x", "y", "z", "ft");
  add3("drogue.", "xdot", "ydot", "zdot", "ft/s");
  c.push_back({"drogue.tau", "-"});
  c.push_back({"line.drogue_bridle.tension", "lbf"});
  add3("word.", "x", "y", "z", "ft");
  add3("word.", "xdot", "ydot", "zdot", "ft/s");
  c.push_back({"word.thrust", "lbf"});
  c.push_back({"line.word_lanyard.tension", "lbf"});
  add3("seat_alone.", "x", "y", "z", "ft");
  add3("seat_alone.", "xdot", "ydot", "zdot", "ft/s");
  add3("seat_alone.", "p", "q", "r", "deg/s");
  add3("seat_alone.", "psi", "theta", "phi", "deg");
  add3("seat_alone.", "ax", "ay", "az", "g");
  add3("seat_alone.", "pdot", "qdot", "rdot", "deg/s^2");
  return c;
}

// Output convention for psi and phi: (-180, 180] deg, so a seat at zero heading does
// not jump between 0 and 360 (the report's [0, 360) range is kept internally).
Vec3 euler_out_deg(const Mat3& A) {
  const ModifiedEuler e = modified_euler_angles(A);
  auto wrap = [](double a) { return a > units::pi ? a - 2.0 * units::pi : a; };
  return Vec3(wrap(e.psi), e.theta, wrap(e.phi)) / units::deg;
}

void fill_row(double t, const Outputs& d, std::vector<double>& row) {
  row.clear();
  auto push3 = [&](const Vec3& v) { row.push_back(v.x()); row.push_back(v.y()); row.push_back(v.z()); };
  row.push_back(t);
  push3(d.r_S);
  push3(d.v_E);
  push3(d.V_S);
  push3(d.w_S / units::deg);
  push3(euler_out_deg(d.A_SE));
  push3(d.accel_g);
  push3(d.w_dot_S / units::deg);
  row.push_back(d.aero.airspeed_ft_s);
  row.push_back(d.aero.mach);
  row.push_back(d.aero.qbar_psf);
  row.push_back(d.aero.alpha_rad / units::deg);
  row.push_back(d.aero.beta_rad / units::deg);
  row.push_back(d.aero.exposure);
  row.push_back(d.rail_travel);
  push3(d.kin.r_A);
  row.push_back(d.carrier_speed);
  push3(euler_out_deg(d.kin.A_AE));
  for (const Wrench* w : {&d.catapult, &d.sbr, &d.slider, &d.aero_w, &d.dart, &d.aps}) push3(w->force);
  push3(d.total.moment);
  push3(d.man_r);
  push3(d.man_v_E);
  push3(d.man_V);
  push3(d.man_w / units::deg);
  push3(euler_out_deg(d.A_ME));
  push3(d.man_accel_g);
  push3(d.man_w_dot / units::deg);
  row.push_back(d.man_aero.airspeed_ft_s);
  row.push_back(d.man_aero.alpha_rad / units::deg);
  row.push_back(d.man_aero.beta_rad / units::deg);
  push3(d.man_aero_w.force);
  push3(d.man_risers.force);
  push3(d.chute_r);
  push3(d.chute_v_E);
  row.push_back(d.chute_airspeed);
  row.push_back(d.chute_tau);
  row.push_back(d.chute_drag_area_ft2);
  row.push_back(d.chute_alpha_rad / units::deg);
  row.push_back(d.chute_added_mass_slug);
  row.push_back(d.riser_tension_lbf[0]);
  row.push_back(d.riser_tension_lbf[1]);
  push3(d.drogue_r);
  push3(d.drogue_v_E);
  row.push_back(d.drogue_tau);
  row.push_back(d.bridle_tension_lbf);
  push3(d.word_r);
  push3(d.word_v_E);
  row.push_back(d.word_thrust_lbf);
  row.push_back(d.lanyard_tension_lbf);
  push3(d.sa_r);
  push3(d.sa_v_E);
  push3(d.sa_w / units::deg);
  push3(euler_out_deg(d.A_SAE));
  push3(d.sa_accel_g);
  push3(d.sa_w_dot / units::deg);
}

StateSnapshot snapshot(double t, const Outputs& d) {
  StateSnapshot s;
  s.valid = true;
  s.t_s = t;
  s.position_ft = d.r_S;
  s.velocity_efcs_ft_s = d.v_E;
  // velocity of the carrier point coincident with the seat/man C.G.
  const Vec3 r_AS = d.kin.A_AE * (d.r_S - d.kin.r_A);
  const Vec3 v_point = d.kin.A_AE.transpose() * (d.kin.V_A + d.kin.omega_A.cross(r_AS));
  s.velocity_rel_carrier_ft_s = d.v_E - v_point;
  s.body_velocity_ft_s = d.V_S;
  s.rates_deg_s = d.w_S / units::deg;
  s.euler_deg = euler_out_deg(d.A_SE);
  s.airspeed_ft_s = d.aero.airspeed_ft_s;
  s.alpha_deg = d.aero.alpha_rad / units::deg;
  s.beta_deg = d.aero.beta_rad / units::deg;
  s.mach = d.aero.mach;
  return s;
}

enum class Timed {
  catapult_ignition, catapult_unlock, sbr_ignition, sbr_burnout, full_inflation,
  drogue_projection, word_release, word_ignition, drogue_full_inflation
};
struct TimedEvent {
  double t;
  Timed what;
};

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
  }
  return "?";
}

// Peaks of every active body and line from one evaluated instant.
void update_peaks(Summary& sm, double t, const Outputs& d, const Phase& ph) {
  if (ph.seat_active) {
    sm.seat_man.update(t, d.accel_g);
    sm.apex_altitude_ft = std::max(sm.apex_altitude_ft, d.r_S.y());
  }
  if (ph.man_active) sm.apex_altitude_ft = std::max(sm.apex_altitude_ft, d.man_r.y());
  if (ph.seat_alone_active) sm.seat_alone.update(t, d.sa_accel_g);
  if (ph.drogue_deployed && d.bridle_tension_lbf > sm.bridle_tension_lbf.value) sm.bridle_tension_lbf = {d.bridle_tension_lbf, t};
  if (ph.word_active && !ph.word_lanyard_cut && d.lanyard_tension_lbf > sm.lanyard_tension_lbf.value)
    sm.lanyard_tension_lbf = {d.lanyard_tension_lbf, t};
  if (ph.man_active) {
    sm.man_alone.update(t, d.man_accel_g);
    for (int i = 0; i < 2; ++i)
      if (d.riser_tension_lbf[i] > sm.riser_tension_lbf[i].value) sm.riser_tension_lbf[i] = {d.riser_tension_lbf[i], t};
  }
}

// The name of state y[i] for messages: body and component.
std::string state_name(const StateLayout& L, int i) {
  static const char* rigid[13] = {"u (body x velocity)", "v (body y velocity)", "w (body z velocity)", "p (roll rate)",
                                  "q (pitch rate)", "r (yaw rate)", "lambda0", "lambda1", "lambda2", "lambda3",
                                  "x (EFCS)", "y (EFCS, altitude)", "z (EFCS)"};
  static const char* point[6] = {"x", "y (altitude)", "z", "x velocity", "y velocity", "z velocity"};
  if (i < L.seat) return fmt::format("carrier state {}", i);
  if (i < L.chute) return fmt::format("seat/man {}", rigid[i - L.seat]);
  if (i < L.man) return fmt::format("recovery chute {}", point[i - L.chute]);
  if (i < L.drogue) return fmt::format("man alone {}", rigid[i - L.man]);
  if (i < L.word) return fmt::format("drogue chute {}", point[i - L.drogue]);
  if (i < L.seat_alone) return fmt::format("WORD rocket {}", point[i - L.word]);
  return fmt::format("seat alone {}", rigid[i - L.seat_alone]);
}

// After each accepted step: every state finite, and no body faster than any escape
// system body can be (a diverging run is stopped where it diverges).
void check_state(const StateLayout& L, const Phase& ph, const std::vector<double>& y) {
  for (int i = 0; i < static_cast<int>(y.size()); ++i)
    if (!std::isfinite(y[i]))
      throw SimulationError(fmt::format("the state {} became {} (first non-finite quantity)", state_name(L, i), y[i]));
  // Mach 18: an ejected seat reaches a few hundred ft/s, a WORD rocket or a canopy
  // snatched on its lines a few thousand
  constexpr double max_speed_ft_s = 2e4;
  auto check = [&](bool active, int at, bool rigid, const char* body) {
    if (!active) return;
    // rigid body: u v w in body axes (a rotation keeps the norm); point mass: xdot ydot zdot
    const double* v = y.data() + at + (rigid ? 0 : 3);
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (speed > max_speed_ft_s)
      throw SimulationError(fmt::format("the {} reached {:.4g} ft/s (more than {:g} ft/s): the run diverged", body,
                                        speed, max_speed_ft_s));
  };
  check(ph.seat_active, L.seat, true, "seat/man");
  check(ph.man_active, L.man, true, "man alone");
  check(ph.seat_alone_active, L.seat_alone, true, "seat alone");
  check(ph.chute_active, L.chute, false, "recovery chute");
  check(ph.drogue_active, L.drogue, false, "drogue chute");
  check(ph.word_active, L.word, false, "WORD rocket");
}

// "parameters away from nominal: k_SRC = 1e+07 (nominal 400)", or "all parameters nominal".
std::string describe_overrides(const Model& model, const ParameterSet& p) {
  const ParameterSet nominal = model.nominal();
  std::string s;
  for (const auto& info : all_params())
    if (p[info.id] != nominal[info.id])
      s += fmt::format("{}{} = {:g} (nominal {:g})", s.empty() ? "" : ", ", info.name, p[info.id], nominal[info.id]);
  return s.empty() ? "all parameters nominal" : "parameters away from nominal: " + s;
}

void check_parameters(const ParameterSet& p) {
  for (const auto& info : all_params())
    if (const std::string err = check_value(info, p[info.id]); !err.empty()) throw SimulationError("parameter " + err);
}

}  // namespace

namespace {
// A rigid body released upright in straight flight (body x along the flight path, z
// down: rot_x(90 deg) of the wind axes), at rest in rotation. Writes its 13 states and
// returns its A_BE; v_E is the release velocity (EFCS).
Mat3 release_upright(const DropStart& d, double* b, Vec3& v_E) {
  const Mat3 A_WE = modified_euler_dcm(d.heading_rad, d.flight_path_rad, 0.0);
  const Mat3 A_BE = rot_x(90.0 * units::deg) * A_WE;
  v_E = A_WE.transpose() * Vec3(d.true_airspeed_ft_s, 0.0, 0.0);
  const Vec3 V = A_BE * v_E;
  const Quat4 q = quaternion_from_dcm(A_BE);
  b[0] = V.x(); b[1] = V.y(); b[2] = V.z();
  b[3] = b[4] = b[5] = 0.0;
  b[6] = q[0]; b[7] = q[1]; b[8] = q[2]; b[9] = q[3];
  b[10] = 0.0; b[11] = d.altitude_ft; b[12] = 0.0;
  return A_BE;
}
// A point mass trailing `len` behind `anchor` at the release velocity.
void trail(double* p, const Vec3& anchor, double len, const Vec3& v_E) {
  const Vec3 r = anchor - len * v_E.normalized();
  p[0] = r.x(); p[1] = r.y(); p[2] = r.z();
  p[3] = v_E.x(); p[4] = v_E.y(); p[5] = v_E.z();
}

// Initial state of a man-alone + recovery-chute run (a drop or sled test of the
// recovery subsystem): the man upright, the canopy trailing on straight risers at line
// stretch, both at the start velocity.
void start_man_chute(const SeatSystem& sys, const DropStart& d, const StateLayout& L, std::vector<double>& y) {
  Vec3 v_E;
  const Mat3 A_ME = release_upright(d, y.data() + L.man, v_E);
  const Vec3 r_M(0.0, d.altitude_ft, 0.0);
  const Vec3 mid = r_M + A_ME.transpose() * (0.5 * (sys.man.r_MRR + sys.man.r_MLR));
  trail(y.data() + L.chute, mid, sys.recovery_chute.l_SL_ft + sys.recovery_chute.l_riser_ft, v_E);
}

// Initial state of a drogue test: the seat/man upright and its drogue chute trailing
// at line stretch (|r_WRDDC| = l_DCL).
void start_seat_drogue(const SeatSystem& sys, const DropStart& d, const StateLayout& L, std::vector<double>& y) {
  Vec3 v_E;
  const Mat3 A_SE = release_upright(d, y.data() + L.seat, v_E);
  const Vec3 r_S(0.0, d.altitude_ft, 0.0);
  trail(y.data() + L.drogue, r_S + A_SE.transpose() * sys.word.r_SWRDR, sys.drogue.l_DCL_ft, v_E);
}
}  // namespace

void PeakSet::update(double t, const Vec3& a) {
  if (!seen) {
    for (int i = 0; i < 3; ++i) max[i] = min[i] = {a[i], t};
    magnitude = {a.norm(), t};
    seen = true;
    return;
  }
  for (int i = 0; i < 3; ++i) {
    if (a[i] > max[i].value) max[i] = {a[i], t};
    if (a[i] < min[i].value) min[i] = {a[i], t};
  }
  if (a.norm() > magnitude.value) magnitude = {a.norm(), t};
}

const std::vector<Channel>& trajectory_channels() {
  static const std::vector<Channel> c = make_channels_impl();
  return c;
}

Trajectory simulate(const Model& model, const ParameterSet& params, const SimOptions& opt) {
  check_parameters(params);
  const SeatSystem& sys = model.system;
  SeatManDynamics ode(model, params);
  const int n = ode.size(), nc = ode.carrier_size();
  const StepControl sc = opt.step.value_or(model.settings.step);
  const double t_end = opt.end_time_s.value_or(model.settings.end_time_s);
  const double rate = opt.output_rate_hz > 0 ? opt.output_rate_hz : model.settings.output_rate_hz;
  const double dt_out = 1.0 / rate;

  Trajectory traj;
  traj.channels = trajectory_channels();
  const std::size_t ncol = traj.channels.size();
  // reserve at most 64k rows: the end time is an upper bound (an end event or ground
  // impact usually comes first), so a long one must not allocate up front
  if (opt.record)
    traj.data.reserve(std::min<std::size_t>(
        opt.sample_times.empty() ? static_cast<std::size_t>(std::min(t_end * rate, 1e9) + 8) : opt.sample_times.size(),
        std::size_t{1} << 16) * ncol);

  const StateLayout L = ode.layout();
  std::vector<double> y(n, 0.0), row, dy(n);
  model.carrier.initial_state(y.data());
  std::vector<TimedEvent> timed;
  const bool from_handle_pull = model.settings.start == StartStage::handle_pull;
  if (from_handle_pull) {
    locked_seat_state(sys, model.carrier.kinematics(0.0, y.data()), y.data() + L.seat);
    timed = {{sys.t_CI_s, Timed::catapult_ignition},
             {params[Param::t_CU], Timed::catapult_unlock},
             {params[Param::t_RI], Timed::sbr_ignition},
             {params[Param::t_RI] + sys.sbr_burn_time_s, Timed::sbr_burnout},
             {params[Param::t_DP], Timed::drogue_projection}};
    if (params[Param::t_CU] < sys.t_CI_s)
      throw SimulationError(fmt::format("t_CU = {} s is before catapult ignition t_CI = {} s",
                                        params[Param::t_CU], sys.t_CI_s));
  } else if (model.settings.start == StartStage::man_chute) {
    ode.phase.seat_active = false;
    ode.phase.locked = false;
    ode.phase.engaged = 0u;
    ode.phase.rc_stage = 4;
    start_man_chute(sys, model.settings.drop, L, y);
  } else {
    // seat/man in free flight, out of the cockpit, its drogue at line stretch
    ode.phase.locked = false;
    ode.phase.engaged = 0u;
    ode.phase.rail_exit = true;
    ode.phase.dart_started = true;
    ode.phase.drogue_active = true;
    start_seat_drogue(sys, model.settings.drop, L, y);
  }
  auto by_time = [](const TimedEvent& a, const TimedEvent& b) { return a.t < b.t; };
  std::stable_sort(timed.begin(), timed.end(), by_time);
  std::size_t next_timed = 0;
  // Timed events scheduled by an event (full_inflation at t_SG + t_f).
  auto schedule = [&](TimedEvent e) {
    auto it = std::upper_bound(timed.begin() + static_cast<std::ptrdiff_t>(next_timed), timed.end(), e, by_time);
    timed.insert(it, e);
  };

  Summary& sm = traj.summary;
  std::vector<double> dri_t, dri_a;  // headward acceleration of the seat/man for the DRI

  Outputs diag;
  // One output row at t (the phase in force now); regular rows also feed the DRI.
  auto fill = [&](double t, const double* ys) {
    ode.evaluate(t, ys, dy.data(), &diag);
    const Phase& ph = ode.phase;
    auto rates = [&](const double* v, int body) { return Vec3(v[body + 3], v[body + 4], v[body + 5]); };
    if (ph.seat_active) diag.w_dot_S = ph.locked ? Vec3::Zero() : rates(dy.data(), L.seat);
    if (ph.man_active) diag.man_w_dot = rates(dy.data(), L.man);
    if (ph.seat_alone_active) {
      diag.sa_w = rates(ys, L.seat_alone);
      diag.sa_w_dot = rates(dy.data(), L.seat_alone);
    }
  };
  auto push_row = [&](double t, bool event_row) {
    fill_row(t, diag, row);
    // make_channels() and fill_row() must list the same channels in the same order
    if (row.size() != ncol) throw std::logic_error("trajectory row does not match its channel list");
    if ((traj.data.size() + ncol) * sizeof(double) > opt.max_output_bytes)
      throw SimulationError(fmt::format(
          "the trajectory reached the output limit of {} MiB at t = {:.6g} s ({} rows of {} channels at {:g} Hz, end "
          "time {:g} s); lower output.rate_hz or end.time_s, or raise the limit (--max-output-mb)",
          opt.max_output_bytes >> 20, t, traj.data.size() / ncol, ncol, rate, t_end));
    traj.data.insert(traj.data.end(), row.begin(), row.end());
    if (opt.rows_at_events) traj.event_row.push_back(event_row ? 1 : 0);
  };
  auto sample = [&](double t, const double* ys) {
    fill(t, ys);
    update_peaks(sm, t, diag, ode.phase);
    if (ode.phase.seat_active) {
      dri_t.push_back(t);
      dri_a.push_back(-diag.accel_g.z());
    }
    if (opt.record) push_row(t, false);
  };
  // Rows on both sides of an event (SimOptions::rows_at_events): a jump in a channel
  // is then in the rows exactly, for sensor filters that must see it.
  auto event_row = [&](double t, const double* ys) {
    if (!opt.rows_at_events || !opt.record) return;
    fill(t, ys);
    push_row(t, true);
  };
  double t_stop = t_end;  // may move earlier: end.event + end.delay_s
  auto log_event = [&](const std::string& name, double te) {
    traj.events.push_back({name, te});
    ++traj.stats.events;
    if (!model.settings.end_event.empty() && name == model.settings.end_event)
      t_stop = std::min(t_stop, te + model.settings.end_delay_s);
  };

  double t = 0.0;
  long k_out = 0;
  bool stop = false;
  std::string end_reason = "end_time";

  bool open_container = false;
  // The seat/man now: its attitude, a body point in EFCS (sec. III.A-G initial values
  // of every body deployed from it: r_S + A^T rho, A^T (V_S + w_S x rho + v_rel)), and
  // its airspeed (the V_S / V_AS of the filling times and the sequencer).
  auto seat_A = [&]() {
    const double* st = y.data() + L.seat;
    return dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9]));
  };
  auto seat_point = [&](const Vec3& rho, const Vec3& v_rel, double* out6) {
    const double* st = y.data() + L.seat;
    const Mat3 A = seat_A();
    const Vec3 V(st[0], st[1], st[2]), w(st[3], st[4], st[5]), r(st[10], st[11], st[12]);
    const Vec3 rp = r + A.transpose() * rho, vp = A.transpose() * (V + w.cross(rho) + v_rel);
    for (int i = 0; i < 3; ++i) { out6[i] = rp[i]; out6[3 + i] = vp[i]; }
  };
  auto seat_airspeed = [&]() {
    const double* st = y.data() + L.seat;
    return (Vec3(st[0], st[1], st[2]) - seat_A() * model.settings.wind_efcs_ft_s).norm();
  };
  // The canopy leaves its pack when the WORD lanyard stretches with the container open
  // (sec. III.G): r_RC = r_S + A^T r_SRC, rdot_RC = A^T (V_S + w x r_SRC).
  auto recovery_line_stretch = [&]() {
    seat_point(sys.recovery_chute.r_SRC_ft, Vec3::Zero(), y.data() + L.chute);
    ode.phase.chute_active = true;
    ode.phase.rc_stage = 1;
    log_event("recovery_line_stretch", t);
  };
  auto container_open_now = [&]() {
    ode.phase.container_open = true;
    log_event("recovery_container_open", t);
    if (ode.phase.word_active) {  // a lanyard already taut (held by the head box) pulls the canopy at once
      const double* st = y.data() + L.seat;
      const Mat3 A = dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9]));
      const Vec3 box = Vec3(st[10], st[11], st[12]) + A.transpose() * sys.word.r_SRCC;
      if ((Vec3(y[L.word], y[L.word + 1], y[L.word + 2]) - box).norm() >= sys.word.l_WRDL_ft) recovery_line_stretch();
    }
  };
  auto apply_timed = [&](const TimedEvent& e) {
    switch (e.what) {
      case Timed::catapult_ignition: break;  // thrust builds against the lock
      case Timed::catapult_unlock:
        ode.phase.locked = false;
        ode.phase.catapult_on = true;
        locked_seat_state(sys, model.carrier.kinematics(t, y.data()), y.data() + nc);
        break;
      case Timed::sbr_ignition: {
        ode.phase.sbr_on = true;
        // The sequencer senses the seat's equivalent airspeed and pressure altitude now
        // and picks its decision-table row (sec. II; docs S-1).
        const double* st = y.data() + L.seat;
        const Mat3 A = dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9]));
        const Vec3 V_air = Vec3(st[0], st[1], st[2]) - A * model.settings.wind_efcs_ft_s;
        const AirState air = atmosphere(model.settings.atmosphere, st[11]);
        const double rho0 = atmosphere(AtmosphereModel::us1976, 0.0).density_slug_ft3;
        const double keas = units::ft_s_to_kt(V_air.norm() * std::sqrt(air.density_slug_ft3 / rho0));
        const double alt_p = pressure_altitude_ft(air.pressure_psf);
        int row = -1;
        for (std::size_t i = 0; i < sys.sequencer.rows.size(); ++i) {
          const auto& r = sys.sequencer.rows[i];
          if (keas >= r.keas_lo && keas < r.keas_hi && alt_p >= r.alt_lo_ft && alt_p < r.alt_hi_ft) {
            row = static_cast<int>(i);
            break;
          }
        }
        if (row < 0)
          throw SimulationError(fmt::format("no sequencer row covers {:.1f} KEAS at {:.0f} ft pressure altitude "
                                            "(sbr_ignition, t = {:.4f} s)", keas, alt_p, t));
        const auto& r = sys.sequencer.rows[row];
        ode.phase.row = row;
        ode.phase.Y_RCO_psf = atmosphere(AtmosphereModel::us1976, r.Y_RCO_ft).pressure_psf;
        sm.mode = r.name;
        sm.mode_keas = keas;
        sm.mode_pressure_altitude_ft = alt_p;
        const Param delays[3] = {Param::delay_short, Param::delay_intermediate, Param::delay_long};
        schedule({t + params[delays[r.delay]], Timed::word_release});
        break;
      }
      case Timed::drogue_projection: {
        // sec. III.D: r_DC = r_S + A_SE^T r_SDC, rdot_DC = A_SE^T (V_S + w_S x r_SDC + V_DP)
        seat_point(sys.drogue.r_SDC, sys.drogue.V_DP, y.data() + L.drogue);
        ode.phase.drogue_active = true;
        break;
      }
      case Timed::drogue_full_inflation: break;  // tau_DC reaches 1: m_a_dot drops to 0 (a restart)
      case Timed::word_release: {
        ode.phase.word_released = true;
        schedule({t + params[Param::dt_WRDI], Timed::word_ignition});
        const double p_seat = atmosphere(model.settings.atmosphere, y[L.seat + 11]).pressure_psf;
        if (p_seat >= ode.phase.Y_RCO_psf) open_container = true;  // below Y_RCO: the container opens
        break;
      }
      case Timed::word_ignition: {
        // sec. III.F: r_WRD = r_S + A^T r_SWRDA + d_WRDCG u_WRD, rdot = A^T (V_S + w x r_SWRDA)
        const double* st = y.data() + L.seat;
        const Mat3 A = dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9]));
        const Vec3 V(st[0], st[1], st[2]), w(st[3], st[4], st[5]), r(st[10], st[11], st[12]);
        Vec3 u;
        if (ode.phase.drogue_deployed) {
          // Drogue-WORD: along the line to the drogue chute
          const Vec3 r_DC(y[L.drogue], y[L.drogue + 1], y[L.drogue + 2]);
          u = (r_DC - r - A.transpose() * sys.word.r_SWRDR).normalized();
          ode.phase.word_drogue_mode = true;
        } else {
          // Inertia-WORD: opposite the sustainer thrust, u_WRD = -A^T (u_RR + u_LR)/|..|
          u = -(A.transpose() * (sys.u_RR + sys.u_LR)).normalized();
          ode.phase.u_WRD_inertia = u;  // the drogue stays on its line to the WORD (docs E-3)
        }
        const Vec3 rw = r + A.transpose() * sys.word.r_SWRDA + sys.word.d_cg_ft * u;
        const Vec3 vw = A.transpose() * (V + w.cross(sys.word.r_SWRDA));
        double* wd = y.data() + L.word;
        for (int i = 0; i < 3; ++i) { wd[i] = rw[i]; wd[3 + i] = vw[i]; }
        ode.phase.word_active = true;
        ode.phase.t_WRDI_s = t;
        sm.word_mode = ode.phase.word_drogue_mode ? "drogue-word" : "inertia-word";
        break;
      }
      case Timed::sbr_burnout: ode.phase.sbr_on = false; break;
      case Timed::full_inflation: {
        ode.phase.chute_full = true;
        sm.full_inflation = true;
        sm.full_inflation_t_s = t;
        sm.full_inflation_altitude_ft = y[L.man + 11];
        break;
      }
    }
    log_event(timed_event_name(e.what), t);
    if (open_container) {
      open_container = false;
      container_open_now();
    }
  };
  // Spreader-gun fire starts the fill: t_fRC = k_RC / V with the speed of the body
  // carrying the risers (sec. III.G phase 3).
  auto spreader_gun_fire = [&](double speed_ft_s) {
    ode.phase.chute_active = true;
    ode.phase.t_SG_s = t;
    ode.phase.t_fill_s = parachute::fill_time_s(params[Param::k_RC], std::max(speed_ft_s, 1.0));
    log_event("spreader_gun_fire", t);
    schedule({t + ode.phase.t_fill_s, Timed::full_inflation});
  };
  if (model.settings.start == StartStage::seat_drogue) {
    const Vec3 V_S(y[L.seat], y[L.seat + 1], y[L.seat + 2]);
    const Mat3 A = dcm_from_quaternion(Quat4(y[L.seat + 6], y[L.seat + 7], y[L.seat + 8], y[L.seat + 9]));
    ode.phase.drogue_deployed = true;
    ode.phase.t_LSDC_s = 0.0;
    ode.phase.t_fDC_s = parachute::fill_time_s(params[Param::k_DC], std::max((V_S - A * model.settings.wind_efcs_ft_s).norm(), 1.0));
    log_event("drogue_line_stretch", 0.0);
    schedule({ode.phase.t_fDC_s, Timed::drogue_full_inflation});
  }
  if (model.settings.start == StartStage::man_chute) {
    ode.phase.man_active = true;
    const Vec3 V_M(y[L.man], y[L.man + 1], y[L.man + 2]);
    const Vec3 wind_M = dcm_from_quaternion(Quat4(y[L.man + 6], y[L.man + 7], y[L.man + 8], y[L.man + 9])) *
                        model.settings.wind_efcs_ft_s;
    spreader_gun_fire((V_M - wind_M).norm());
  }
  // Seat/man separation at riser stretch (sec. III.H-I): MACS and SACS start equal to
  // SMCS; r_M = r_S + A^T r_SM, V_M = V_S + w x r_SM, w_M = w_S (same for the seat alone).
  auto separate = [&]() {
    const double* st = y.data() + L.seat;
    const Mat3 A = dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9]));
    const Vec3 V(st[0], st[1], st[2]), w(st[3], st[4], st[5]), r(st[10], st[11], st[12]);
    auto place = [&](int off, const Vec3& rho) {
      double* b = y.data() + off;
      const Vec3 Vb = V + w.cross(rho), rb = r + A.transpose() * rho;
      for (int i = 0; i < 3; ++i) { b[i] = Vb[i]; b[3 + i] = w[i]; b[10 + i] = rb[i]; }
      for (int i = 0; i < 4; ++i) b[6 + i] = st[6 + i];
    };
    place(L.man, sys.man.r_SM);
    place(L.seat_alone, sys.seat_alone.r_SSA);
    ode.evaluate(t, y.data(), dy.data(), &diag);
    sm.separation_state = snapshot(t, diag);
    ode.phase.seat_active = false;
    ode.phase.man_active = true;
    ode.phase.seat_alone_active = true;
    ode.phase.rc_stage = 4;
  };
  auto apply_guard = [&](int i) {
    if (SeatManDynamics::silent(i)) return;  // line taut/slack: restart only
    // these three log their own event (they may be reached another way too)
    if (i != g_container_altitude && i != g_recovery_line_stretch && i != g_spreader_gun)
      log_event(guard_event_name(i), t);
    if (i == g_catapult_separation) ode.phase.catapult_on = false;
    else if (i >= g_block_first && i < g_block_first + 6) {
      ode.phase.engaged &= ~(1u << (i - g_block_first));
      if (ode.phase.engaged == 0u) {
        ode.phase.rail_exit = true;
        log_event("rail_exit", t);
        ode.evaluate(t, y.data(), dy.data(), &diag);
        sm.rail_exit = snapshot(t, diag);
      }
    } else if (i == g_dart_start) { ode.phase.dart_started = true; ode.phase.dart_on = true; }
    else if (i == g_dart_end) ode.phase.dart_on = false;
    else if (i == g_ground || i == g_ground_man) { stop = true; end_reason = "ground_impact"; }
    else if (i == g_drogue_line_stretch) {
      // Drogue-WORD mode: t_fDC = k_DC / V_AS with the seat airspeed now (sec. III.E)
      const double V_AS = seat_airspeed();
      ode.phase.drogue_deployed = true;
      ode.phase.t_LSDC_s = t;
      ode.phase.t_fDC_s = parachute::fill_time_s(params[Param::k_DC], std::max(V_AS, 1.0));
      schedule({t + ode.phase.t_fDC_s, Timed::drogue_full_inflation});
    } else if (i == g_container_altitude) {
      container_open_now();
    } else if (i == g_recovery_line_stretch) {
      recovery_line_stretch();
    } else if (i == g_canopy_extracted) ode.phase.rc_stage = 2;
    else if (i == g_spreader_gun) {
      ode.phase.rc_stage = 3;
      ode.phase.word_lanyard_cut = true;
      spreader_gun_fire(seat_airspeed());  // t_fRC = k_RC / V_S
    } else if (i == g_separation) {
      separate();
    } else if (i == g_ground_seat_alone) {
      ode.phase.seat_alone_active = false;
    }
  };

  // events at t = 0 come before the first sample
  auto process_timed_at = [&](double tt) {
    bool any = false;
    while (next_timed < timed.size() && timed[next_timed].t <= tt) {
      if (!any) {  // left-side peak sample
        ode.evaluate(t, y.data(), dy.data(), &diag);
        update_peaks(sm, t, diag, ode.phase);
        event_row(t, y.data());
      }
      any = true;
      const TimedEvent e = timed[next_timed++];
      apply_timed(e);
    }
    if (any) {
      ode.evaluate(t, y.data(), dy.data(), &diag);
      update_peaks(sm, t, diag, ode.phase);
      event_row(t, y.data());
    }
    return any;
  };
  process_timed_at(0.0);
  // Output rows: the regular grid k * dt_out, or exactly the caller's sample times.
  const std::vector<double>& grid = opt.sample_times;
  const bool on_grid = !grid.empty();
  auto sample_time = [&](long k) {
    if (!on_grid) return static_cast<double>(k) * dt_out;
    return k < static_cast<long>(grid.size()) ? grid[static_cast<std::size_t>(k)]
                                              : std::numeric_limits<double>::infinity();
  };
  if (on_grid) {
    for (std::size_t i = 0; i < grid.size(); ++i)
      if (!(grid[i] >= 0.0) || (i > 0 && grid[i] < grid[i - 1]))
        throw std::invalid_argument("SimOptions::sample_times must be non-negative and non-decreasing");
    for (; k_out < static_cast<long>(grid.size()) && grid[static_cast<std::size_t>(k_out)] <= 0.0; ++k_out)
      sample(0.0, y.data());
  } else {
    sample(0.0, y.data());
    k_out = 1;
  }

  DormandPrince dp(n);
  std::vector<double> gv0(n_guards, 0.0), gv1(n_guards, 0.0), yev(n), gtmp(n_guards);
  // Integrate only the bodies present (their slices of the state vector).
  auto active_ranges = [&]() {
    const Phase& ph = ode.phase;
    std::vector<std::pair<int, int>> r;
    if (nc > 0) r.push_back({0, nc});
    if (ph.seat_active && !ph.locked) r.push_back({L.seat, L.seat + 13});
    if (ph.chute_active) r.push_back({L.chute, L.chute + 6});
    if (ph.man_active) r.push_back({L.man, L.man + 13});
    if (ph.drogue_active) r.push_back({L.drogue, L.drogue + 6});
    if (ph.word_active) r.push_back({L.word, L.word + 6});
    if (ph.seat_alone_active) r.push_back({L.seat_alone, L.seat_alone + 13});
    return r;
  };
  auto restart = [&]() {
    dp.set_active(active_ranges());
    ode(t, y.data(), dp.k_first());
    std::fill(gv0.begin(), gv0.end(), 0.0);
    ode.guards(t, y.data(), gv0.data());
  };
  restart();
  double h = sc.h_init;
  bool last_rejected = false;
  int aimed_tries = 0;
  // How far past an estimated guard root an aimed step ends: a kink in the force
  // straddled by this much costs a local error of order k v delta^3 / m, far below
  // the tolerance for any line of the model.
  constexpr double aim_past_s = 1e-7;
  const long max_steps = 20'000'000;
  std::string last_trial_failure;

  try {
  while (!stop && t < t_stop) {
    const double t_target = next_timed < timed.size() ? std::min(timed[next_timed].t, t_stop) : t_stop;
    if (t_target <= t) {  // a timed event is due now
      if (process_timed_at(t)) restart();
      if (t >= t_stop) break;
      continue;
    }
    bool snapped = false;
    double hs = std::min({h, sc.h_max});
    if (t + hs >= t_target - 1e-13) { hs = t_target - t; snapped = true; }
    // A trial stage far outside the model's range (an extrapolated altitude below the
    // atmosphere table, say) is a rejected step, not the end of the run: the step is
    // shrunk, and the message is kept in case the step collapses.
    double err;
    try {
      err = dp.attempt(ode, t, y.data(), hs, sc);
    } catch (const TableRangeError& e) {
      err = std::numeric_limits<double>::infinity();
      last_trial_failure = e.what();
    } catch (const std::domain_error& e) {
      err = std::numeric_limits<double>::infinity();
      last_trial_failure = e.what();
    }
    if (!std::isfinite(err) || err > 1.0) {
      ++traj.stats.steps_rejected;
      last_rejected = true;
      h = hs * (std::isfinite(err) ? DormandPrince::step_factor(err) : 0.2);
      // A rejected step that straddles a guard root (a line going taut, a thrust
      // cut-off) was rejected for the kink or jump there. Shrinking step by step onto
      // it costs ~10 tries; instead aim the next try just past the root (linear
      // estimate of the guard), so it is accepted and the root is located on its
      // dense output. Three aimed tries at most, then the plain controller.
      if (std::isfinite(err) && aimed_tries < 3) {
        std::fill(gtmp.begin(), gtmp.end(), 0.0);
        ode.guards(t + hs, dp.y_new(), gtmp.data());
        double theta = 2.0;
        for (int i = 0; i < n_guards; ++i) {
          if (!ode.guard_active(i) || gv0[i] == 0.0) continue;
          if ((gv0[i] < 0.0) == (gtmp[i] < 0.0)) continue;
          theta = std::min(theta, gv0[i] / (gv0[i] - gtmp[i]));
        }
        if (theta < 1.0) {
          h = theta * hs + aim_past_s;
          ++aimed_tries;
        }
      }
      if (h < sc.h_min)
        throw SimulationError(fmt::format("step size collapsed to {:.3g} s at t = {:.9g} s{}", h, t,
                                          last_trial_failure.empty() ? "" : " (a trial step: " + last_trial_failure + ")"));
      continue;
    }
    aimed_tries = 0;
    if (++traj.stats.steps_accepted > max_steps)
      throw SimulationError(fmt::format("more than {} steps before t = {:.9g} s", max_steps, t));
    const double t1 = snapped ? t_target : t + hs;
    const double* y1 = dp.y_new();
    std::fill(gv1.begin(), gv1.end(), 0.0);
    ode.guards(t1, y1, gv1.data());

    // State events: earliest sign change of an active guard, located on the dense output.
    double t_ev = t1;
    int first = -1;
    for (int i = 0; i < n_guards; ++i) {
      if (!ode.guard_active(i)) continue;
      const bool cross = SeatManDynamics::either_direction(i)
                             ? ((gv0[i] < 0.0 && gv1[i] >= 0.0) || (gv0[i] > 0.0 && gv1[i] <= 0.0))
                             : SeatManDynamics::rising(i) ? (gv0[i] < 0.0 && gv1[i] >= 0.0)
                                                          : (gv0[i] > 0.0 && gv1[i] <= 0.0);
      if (!cross) continue;
      auto gfun = [&](double tau) {
        dp.dense((tau - t) / hs, yev.data());
        ode.guards(tau, yev.data(), gtmp.data());
        return gtmp[i];
      };
      const double root = find_root(gfun, t, t1, gv0[i], gv1[i], 1e-13);
      if (root < t_ev || first < 0) { t_ev = root; first = i; }
    }

    const double t_step_end = first >= 0 ? t_ev : t1;
    // Output samples in (t, t_step_end].
    while (true) {
      const double ts = sample_time(k_out);
      if (ts > t_step_end + 1e-12 || ts > t_stop + 1e-12) break;
      dp.dense((ts - t) / hs, yev.data());
      sample(ts, yev.data());
      ++k_out;
    }
    if (first >= 0) {
      dp.dense((t_ev - t) / hs, y.data());
      t = t_ev;
      ode.evaluate(t, y.data(), dy.data(), &diag);
      update_peaks(sm, t, diag, ode.phase);
      event_row(t, y.data());
      // every guard that crosses at (numerically) the same instant fires together
      std::fill(gtmp.begin(), gtmp.end(), 0.0);
      ode.guards(t, y.data(), gtmp.data());
      std::vector<int> fire = {first};
      for (int i = 0; i < n_guards; ++i) {
        if (i == first || !ode.guard_active(i)) continue;
        if (SeatManDynamics::silent(i)) continue;  // a kink only: the restart handles it
        const bool cross = SeatManDynamics::rising(i) ? (gv0[i] < 0.0 && gtmp[i] >= -1e-12)
                                                 : (gv0[i] > 0.0 && gtmp[i] <= 1e-12);
        if (cross) fire.push_back(i);
      }
      for (int i : fire) apply_guard(i);
      if (!stop) {
        ode.evaluate(t, y.data(), dy.data(), &diag);
        update_peaks(sm, t, diag, ode.phase);
      }
      event_row(t, y.data());
      restart();
      // A line guard that just crossed sits at ~0 on either side of its root: start it on
      // the side it crossed to, so the same crossing is not found again.
      for (int i = 0; i < n_guards; ++i)
        if (SeatManDynamics::silent(i) && ode.guard_active(i) && std::abs(gv0[i]) < 1e-9) gv0[i] = gv1[i];
      h = hs;
      continue;
    }
    std::copy(y1, y1 + n, y.begin());
    t = t1;
    dp.accept_fsal();
    // Quaternion normalisation (sec. III.B); rare, since A_SE is built from lambda/|lambda|.
    bool renormalised = false;
    for (const int body : {L.seat, L.man, L.seat_alone}) {
      double* q = y.data() + body + RigidBodyState::lambda;
      const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (qn > 0.0 && std::abs(qn - 1.0) > 1e-10) {
        for (int i = 0; i < 4; ++i) q[i] /= qn;
        renormalised = true;
      }
    }
    if (renormalised) ode(t, y.data(), dp.k_first());
    std::swap(gv0, gv1);
    // no growth right after a rejection (Hairer, Norsett & Wanner II.4): it stops the
    // grow-reject cycle at a line snatch
    h = hs * (last_rejected ? std::min(1.0, DormandPrince::step_factor(err)) : DormandPrince::step_factor(err));
    last_rejected = false;
    check_state(L, ode.phase, y);
  }
  } catch (const std::exception& e) {
    // the first failure, with when it happened and what was set away from nominal (a
    // blow-up is reported where it starts, not as its downstream symptom)
    throw SimulationError(fmt::format("at t = {:.6g} s: {}; {}", t, e.what(), describe_overrides(model, params)));
  }

  // A last row at the end time when it is off the output grid.
  if (opt.record && !on_grid) {
    const std::size_t nr = traj.rows();
    if (nr == 0 || std::abs(traj.at(nr - 1, 0) - t) > 1e-12) sample(t, y.data());
  }
  ode.evaluate(t, y.data(), dy.data(), &diag);
  if (ode.phase.seat_active) sm.final_state = snapshot(t, diag);
  sm.final_descent_rate_ft_s = ode.phase.man_active ? -diag.man_v_E.y() : -diag.v_E.y();
  if (dri_t.size() >= 2) {
    const DriResult dri = dynamic_response_index(dri_t, dri_a);
    sm.dri = dri.dri;
    sm.dri_t_s = dri.t_peak_s;
  }
  if (end_reason == "end_time" && t_stop < t_end) end_reason = "end_event";
  sm.t_end_s = t;
  sm.end_reason = end_reason;
  traj.state_at_end = y;
  traj.phase_at_end = ode.phase;
  traj.stats.rhs_evaluations = ode.evaluations;
  return traj;
}

}  // namespace icarus
