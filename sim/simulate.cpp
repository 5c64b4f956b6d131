#include "sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "sim/analysis/dri.hpp"
#include "sim/dynamics.hpp"
#include "sim/escape_sequence.hpp"
#include "sim/components/canopy.hpp"
#include "sim/components/line.hpp"
#include "sim/components/rigid_body.hpp"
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

void fill_row(double t, const Outputs& d, std::vector<double>& row) {
  row.clear();
  auto push3 = [&](const Vec3& v) { row.push_back(v.x()); row.push_back(v.y()); row.push_back(v.z()); };
  row.push_back(t);
  push3(d.r_S);
  push3(d.v_E);
  push3(d.V_S);
  push3(d.w_S / units::deg);
  push3(euler_output_deg(d.A_SE));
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
  push3(euler_output_deg(d.kin.A_AE));
  for (const Wrench* w : {&d.catapult, &d.sbr, &d.slider, &d.aero_w, &d.dart, &d.aps}) push3(w->force);
  push3(d.total.moment);
  push3(d.man_r);
  push3(d.man_v_E);
  push3(d.man_V);
  push3(d.man_w / units::deg);
  push3(euler_output_deg(d.A_ME));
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
  push3(euler_output_deg(d.A_SAE));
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
  s.euler_deg = euler_output_deg(d.A_SE);
  s.airspeed_ft_s = d.aero.airspeed_ft_s;
  s.alpha_deg = d.aero.alpha_rad / units::deg;
  s.beta_deg = d.aero.beta_rad / units::deg;
  s.mach = d.aero.mach;
  return s;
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

namespace {

// Resource guard: one more row may not take the trajectory past SimOptions::max_output_bytes.
void check_output_limit(const Trajectory& traj, const SimOptions& opt, double t, double rate, double t_end) {
  const std::size_t ncol = traj.channels.size();
  if ((traj.data.size() + ncol) * sizeof(double) > opt.max_output_bytes)
    throw SimulationError(fmt::format(
        "the trajectory reached the output limit of {} MiB at t = {:.6g} s ({} rows of {} channels at {:g} Hz, end "
        "time {:g} s); lower output.rate_hz or end.time_s, or raise the limit (--max-output-mb)",
        opt.max_output_bytes >> 20, t, traj.data.size() / ncol, ncol, rate, t_end));
}

// Watches a run (a HybridObserver): one evaluation of the outputs per instant feeds the
// trajectory rows, the peaks, the DRI and the snapshots the summary takes at named
// events. Rows are at the sample times (regular grid or the caller's) and, with
// SimOptions::rows_at_events, on both sides of every event time.
class RunRecorder : public HybridObserver {
 public:
  RunRecorder(EscapeSequence& seq, const SimOptions& opt, Trajectory& traj, double rate, double t_end)
      : seq_(seq), ode_(seq.dynamics()), L_(seq.layout()), opt_(opt), traj_(traj), rate_(rate), t_end_(t_end),
        dy_(static_cast<std::size_t>(ode_.size())), ncol_(traj.channels.size()) {}

  void on_sample(double t, const double* y) override {
    evaluate(t, y);
    update_peaks(traj_.summary, t, diag_, seq_.phase());
    if (seq_.phase().seat_active) {
      dri_t_.push_back(t);
      dri_a_.push_back(-diag_.accel_g.z());
    }
    if (opt_.record) push_row(t, false);
  }
  void on_before_events(double t, const double* y) override {
    evaluate(t, y);
    update_peaks(traj_.summary, t, diag_, seq_.phase());
    before_ = diag_;
    if (opt_.rows_at_events && opt_.record) push_row(t, true);
  }
  void on_after_events(double t, const double* y, const std::vector<HybridEvent>& now) override {
    evaluate(t, y);
    update_peaks(traj_.summary, t, diag_, seq_.phase());
    Summary& sm = traj_.summary;
    for (const auto& e : now) {
      if (e.name == "rail_exit") sm.rail_exit = snapshot(t, diag_);
      if (e.name == "seat_man_separation") sm.separation_state = snapshot(t, before_);  // the seat/man as it separates
      if (e.name == "full_inflation") {
        sm.full_inflation = true;
        sm.full_inflation_t_s = t;
        sm.full_inflation_altitude_ft = diag_.man_r.y();
      }
    }
    if (opt_.rows_at_events && opt_.record) push_row(t, true);
  }
  // The last row (at the end time, when it is off the output grid) and the summary.
  void finish(double t, const double* y, bool on_grid, const std::string& end_reason) {
    if (opt_.record && !on_grid) {
      const std::size_t nr = traj_.rows();
      if (nr == 0 || std::abs(traj_.at(nr - 1, 0) - t) > 1e-12) on_sample(t, y);
    }
    evaluate(t, y);
    Summary& sm = traj_.summary;
    const Phase& ph = seq_.phase();
    if (ph.seat_active) sm.final_state = snapshot(t, diag_);
    sm.final_descent_rate_ft_s = ph.man_active ? -diag_.man_v_E.y() : -diag_.v_E.y();
    if (dri_t_.size() >= 2) {
      const DriResult dri = dynamic_response_index(dri_t_, dri_a_);
      sm.dri = dri.dri;
      sm.dri_t_s = dri.t_peak_s;
    }
    const SequencerChoice& c = seq_.sequencer_choice();
    sm.mode = c.mode;
    sm.mode_keas = c.keas;
    sm.mode_pressure_altitude_ft = c.pressure_altitude_ft;
    sm.word_mode = c.word_mode;
    sm.t_end_s = t;
    sm.end_reason = end_reason;
  }

 private:
  // The outputs at t under the phase in force now, with the angular accelerations
  // from the derivative (zero for the seat while locked to the carrier).
  void evaluate(double t, const double* y) {
    ode_.evaluate(t, y, dy_.data(), &diag_);
    const Phase& ph = seq_.phase();
    auto rates = [&](const double* v, int body) { return Vec3(v[body + 3], v[body + 4], v[body + 5]); };
    if (ph.seat_active) diag_.w_dot_S = ph.locked ? Vec3::Zero() : rates(dy_.data(), L_.seat);
    if (ph.man_active) diag_.man_w_dot = rates(dy_.data(), L_.man);
    if (ph.seat_alone_active) {
      diag_.sa_w = rates(y, L_.seat_alone);
      diag_.sa_w_dot = rates(dy_.data(), L_.seat_alone);
    }
  }
  void push_row(double t, bool event_row) {
    fill_row(t, diag_, row_);
    // make_channels() and fill_row() must list the same channels in the same order
    if (row_.size() != ncol_) throw std::logic_error("trajectory row does not match its channel list");
    check_output_limit(traj_, opt_, t, rate_, t_end_);
    traj_.data.insert(traj_.data.end(), row_.begin(), row_.end());
    if (opt_.rows_at_events) traj_.event_row.push_back(event_row ? 1 : 0);
  }

  EscapeSequence& seq_;
  SeatManDynamics& ode_;
  const StateLayout L_;
  const SimOptions& opt_;
  Trajectory& traj_;
  double rate_, t_end_;
  std::vector<double> dy_, row_;
  std::size_t ncol_;
  Outputs diag_, before_;
  std::vector<double> dri_t_, dri_a_;  // headward acceleration of the seat/man for the DRI
};

}  // namespace

namespace {

// Watches a run of an assembly: rows from the channels its components declare, the
// peaks of each rigid body's specific force and of each line's tension, the apex, the
// first canopy's full inflation.
class AssemblyRecorder : public HybridObserver {
 public:
  AssemblyRecorder(Assembly& a, const SimOptions& opt, Trajectory& traj, double rate, double t_end)
      : a_(a), opt_(opt), traj_(traj), rate_(rate), t_end_(t_end) {
    for (const auto& c : a.components()) {
      if (auto* rb = dynamic_cast<const RigidBodyComponent*>(c.get())) {
        bodies_.push_back(rb);
        traj.summary.body_peaks.push_back({rb->name(), PeakSet{}});
      }
      if (auto* l = dynamic_cast<const LineComponent*>(c.get())) {
        lines_.push_back(l);
        traj.summary.line_peaks.push_back({l->name(), PeakValue{}});
      }
      if (auto* cn = dynamic_cast<const CanopyComponent*>(c.get()); cn && first_canopy_.empty()) {
        first_canopy_ = cn->name();
        canopy_body_ = a.find_body(cn->name());
      }
    }
    for (const auto& ch : a.channels()) traj.channels.push_back({ch.name, ch.unit});
  }
  void on_sample(double t, const double* y) override {
    observe(t, y);
    if (opt_.record) push_row(t, false);
  }
  void on_before_events(double t, const double* y) override {
    observe(t, y);
    if (opt_.rows_at_events && opt_.record) push_row(t, true);
  }
  void on_after_events(double t, const double* y, const std::vector<HybridEvent>& now) override {
    observe(t, y);
    for (const auto& e : now)
      if (!first_canopy_.empty() && e.name == first_canopy_ + ".full_inflation" && !traj_.summary.full_inflation) {
        traj_.summary.full_inflation = true;
        traj_.summary.full_inflation_t_s = t;
        traj_.summary.full_inflation_altitude_ft = canopy_body_->r_E.y();
      }
    if (opt_.rows_at_events && opt_.record) push_row(t, true);
  }
  void finish(double t, const double* y, bool on_grid, const std::string& end_reason) {
    if (opt_.record && !on_grid) {
      const std::size_t nr = traj_.rows();
      if (nr == 0 || std::abs(traj_.at(nr - 1, 0) - t) > 1e-12) on_sample(t, y);
    }
    a_.evaluate(t, y);
    Summary& sm = traj_.summary;
    if (!bodies_.empty()) sm.final_descent_rate_ft_s = -bodies_.front()->body().v_E.y();
    sm.t_end_s = t;
    sm.end_reason = end_reason;
  }

 private:
  void observe(double t, const double* y) {
    a_.evaluate(t, y);
    Summary& sm = traj_.summary;
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const Body& b = bodies_[i]->body();
      if (!b.active) continue;
      sm.apex_altitude_ft = std::max(sm.apex_altitude_ft, b.r_E.y());
      sm.body_peaks[i].second.update(t, bodies_[i]->specific_force_g());
    }
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const double T = lines_[i]->tension_lbf();
      if (T > sm.line_peaks[i].second.value) sm.line_peaks[i].second = {T, t};
    }
  }
  void push_row(double t, bool event_row) {
    check_output_limit(traj_, opt_, t, rate_, t_end_);
    for (const auto& ch : a_.channels()) traj_.data.push_back(ch.value());
    if (opt_.rows_at_events) traj_.event_row.push_back(event_row ? 1 : 0);
  }

  Assembly& a_;
  const SimOptions& opt_;
  Trajectory& traj_;
  double rate_, t_end_;
  std::vector<const RigidBodyComponent*> bodies_;
  std::vector<const LineComponent*> lines_;
  std::string first_canopy_;
  const Body* canopy_body_ = nullptr;
};

struct RunSetup {
  StepControl step;
  double t_end, rate;
  HybridOptions hybrid;
};
RunSetup run_setup(const Model& model, const SimOptions& opt) {
  RunSetup r;
  r.step = opt.step.value_or(model.settings.step);
  r.t_end = opt.end_time_s.value_or(model.settings.end_time_s);
  r.rate = opt.output_rate_hz > 0 ? opt.output_rate_hz : model.settings.output_rate_hz;
  for (std::size_t i = 0; i < opt.sample_times.size(); ++i)
    if (!(opt.sample_times[i] >= 0.0) || (i > 0 && opt.sample_times[i] < opt.sample_times[i - 1]))
      throw std::invalid_argument("SimOptions::sample_times must be non-negative and non-decreasing");
  HybridOptions& ho = r.hybrid;
  ho.step = r.step;
  ho.t_end_s = r.t_end;
  ho.sample_times = opt.sample_times;  // empty: the regular grid k / rate
  ho.sample_interval_s = 1.0 / r.rate;
  ho.observe_events = true;            // the peaks see both sides of every event
  ho.end_event = model.settings.end_event;
  ho.end_delay_s = model.settings.end_delay_s;
  ho.event_tolerance_s = 1e-13;
  return r;
}

// reserve at most 64k rows: the end time is an upper bound (an end event or ground
// impact usually comes first), so a long one must not allocate up front
void reserve_rows(Trajectory& traj, const SimOptions& opt, const RunSetup& r) {
  if (opt.record)
    traj.data.reserve(std::min<std::size_t>(opt.sample_times.empty()
                                                ? static_cast<std::size_t>(std::min(r.t_end * r.rate, 1e9) + 8)
                                                : opt.sample_times.size(),
                                            std::size_t{1} << 16) *
                      traj.channels.size());
}

// The general integrator on one run; a failure is reported where it happened, with
// what was set away from nominal (a blow-up is reported where it starts, not as its
// downstream symptom).
HybridResult run_hybrid(HybridSystem& sys, std::vector<double> y0, std::vector<TimedEventSpec> timed,
                        const RunSetup& setup, HybridObserver& observer, const Model& model, const ParameterSet& params) {
  try {
    return integrate_hybrid(sys, 0.0, std::move(y0), std::move(timed), setup.hybrid, &observer);
  } catch (const HybridError& e) {
    throw SimulationError(fmt::format("at t = {:.6g} s: {}; {}", e.t_s, e.what(), describe_overrides(model, params)));
  }
}

// The integrator's events, counts and final state into the trajectory.
void take_result(Trajectory& traj, HybridResult& res, long rhs_evaluations) {
  for (const auto& e : res.events) traj.events.push_back({e.name, e.t_s});
  traj.stats.steps_accepted = res.stats.steps_accepted;
  traj.stats.steps_rejected = res.stats.steps_rejected;
  traj.stats.events = res.stats.events;
  traj.stats.rhs_evaluations = rhs_evaluations;
  traj.state_at_end = std::move(res.y);
}

// A system of components (sim/components/): its assembly released at line stretch.
Trajectory simulate_assembly(const Model& model, const ParameterSet& params, const SimOptions& opt) {
  const RunSetup setup = run_setup(model, opt);
  const Environment env{model.settings.atmosphere, model.settings.wind_efcs_ft_s, model.settings.terrain_elevation_ft};
  Assembly assembly(*model.assembly, params, env);
  const DropStart& d = model.settings.drop;
  std::vector<double> y0 = assembly.release_state({d.true_airspeed_ft_s, d.altitude_ft, d.flight_path_rad, d.heading_rad});
  Trajectory traj;
  AssemblyRecorder recorder(assembly, opt, traj, setup.rate, setup.t_end);
  reserve_rows(traj, opt, setup);
  HybridResult res = run_hybrid(assembly, std::move(y0), {}, setup, recorder, model, params);
  recorder.finish(res.t_s, res.y.data(), !opt.sample_times.empty(), res.end_reason);
  take_result(traj, res, assembly.evaluations());
  return traj;
}

}  // namespace

std::vector<Channel> model_channels(const Model& model) {
  if (!model.assembly) return trajectory_channels();
  const Assembly a(*model.assembly, model.nominal(), Environment{});
  std::vector<Channel> out;
  for (const auto& ch : a.channels()) out.push_back({ch.name, ch.unit});
  return out;
}

std::vector<std::string> model_event_names(const Model& model) {
  if (!model.assembly) return known_event_names();
  return Assembly(*model.assembly, model.nominal(), Environment{}).event_names();
}

// A short composition: the escape sequence as a hybrid system, its recorder as the
// integrator's observer, the general event integrator between them.
Trajectory simulate(const Model& model, const ParameterSet& params, const SimOptions& opt) {
  check_parameters(params);
  if (model.assembly) return simulate_assembly(model, params, opt);
  const RunSetup setup = run_setup(model, opt);
  Trajectory traj;
  traj.channels = trajectory_channels();
  reserve_rows(traj, opt, setup);

  EscapeSequence seq(model, params);
  std::vector<double> y0 = seq.initial_state();
  RunRecorder recorder(seq, opt, traj, setup.rate, setup.t_end);
  HybridResult res = run_hybrid(seq, std::move(y0), seq.initial_timed_events(), setup, recorder, model, params);
  recorder.finish(res.t_s, res.y.data(), !opt.sample_times.empty(), res.end_reason);
  take_result(traj, res, seq.dynamics().evaluations);
  traj.phase_at_end = seq.phase();
  return traj;
}

}  // namespace icarus
