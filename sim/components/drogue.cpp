#include "sim/components/drogue.hpp"

#include "sim/bodies/rigid_body.hpp"
#include "sim/components/assembly.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/components/word.hpp"
#include "sim/core/units.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

DrogueComponent::RunState DrogueComponent::initial_state(const Drogue& spec, const ParameterSet& p) {
  RunState s;
  s.fill = parachute::FillProgress::of(spec.fill_law, p[Param::k_DC]);
  return s;
}

double DrogueComponent::line_stretch(RunState& s, double t, double seat_airspeed_ft_s) {
  s.stage = Stage::chute;
  return s.fill.start(t, seat_airspeed_ft_s);  // (the distance law's tau is 0 until now)
}

double DrogueComponent::line_stretch_guard_ft(const Drogue& dr, const double* st, const Vec3& anchor_r) {
  return (Vec3(st[0], st[1], st[2]) - anchor_r).norm() - dr.l_DCL_ft;
}

double DrogueComponent::bridle_stretch_ft(const Drogue& dr, const double* st, const Vec3& anchor_r) {
  return (Vec3(st[0], st[1], st[2]) - anchor_r).norm() - (dr.l_DCL_ft + dr.l_SLDC_ft);
}

void DrogueComponent::forces(const Drogue& dr, const ParameterSet& p, const Vec3& wind, const RunState& s, double t,
                             const double* st, double* ds, const Vec3& bridle, const Vec3& anchor_r, const AirState& air,
                             DrogueOutputs* d) {
  const seat::Point dc = seat::particle(st);
  const double rho = air.density_slug_ft3;
  const Vec3 V_A = dc.v - wind;  // V_ADC (erratum 5: ydot_DC, not ydot_A)
  const double k_m = p[Param::m_DC_scale];  // a test's unknown (1: the file's weights)
  Vec3 a;
  if (s.stage == Stage::container) {
    // E_C = .5 rho C_DC S_C V_ADC / m_C (the printed E_C omits S_C)
    const double V = V_A.norm();
    const double E_C = 0.5 * rho * dr.container_cd.eval1(V / air.speed_of_sound_ft_s) * dr.container_area_ft2 * V /
                       (k_m * dr.container_mass_slug);
    a = -E_C * V_A - Vec3(0.0, units::g0_ft_s2, 0.0);
  } else {
    // on its bridle (its reaction F_DCS = -A_SE F_SDC on the seat, or F_DCW = -F_WDC on
    // the WORD, is the bridle's)
    const bool by_distance = distance_fill(dr);
    const double tau_state = by_distance ? st[point_states] : 0.0;
    const double tau = s.fill.tau(t, tau_state);
    const parachute::CanopyLoad cl = parachute::canopy_load(dr.D0_ft, dr.k_SQ, dr.coefficients, 1.0, tau, tau >= 1.0,
                                                            s.fill.rate_time_s(V_A.norm()), rho, V_A,
                                                            dc.r - anchor_r, p[Param::CDS_DC_scale]);
    if (by_distance) ds[point_states] = s.full ? 0.0 : s.fill.tau_rate(V_A.norm(), tau_state);
    const double m_DC = k_m * dr.mass_slug;
    a = (cl.force + bridle - Vec3(0.0, m_DC * units::g0_ft_s2, 0.0)) / (m_DC + cl.added_mass_slug);
    if (d) d->tau = tau;
  }
  seat::particle_rate(ds, dc.v, a);
  if (d) {
    d->r_E = dc.r;
    d->v_E = dc.v;
  }
}


DrogueComponent::DrogueComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      sys_(seat.model().system),
      wind_(seat.model().settings.wind_efcs_ft_s),
      p_(seat.params()),
      s_(initial_state(sys_.drogue, seat.params())),
      start_(seat.model().settings.start),
      t_projection_s_(sys_.t_handle_pull_s + seat.params()[Param::t_DP]) {
  state_ = declare_state(distance_fill(sys_.drogue) ? "drogue chute (x y z xdot ydot zdot tau)"
                                                    : "drogue chute (x y z xdot ydot zdot)",
                         state_size(sys_.drogue));
  // its projection time (sec. III.D), fill distance, drag-area and mass scales (III.E);
  // its bridle's k_SDC is the bridle's
  declare_parameters_as_own(seat.owns_parameters());  // issue 31: NAME.ID
  declare_parameters({Param::t_DP, Param::k_DC, Param::CDS_DC_scale, Param::m_DC_scale});
  // sec. III.E: line stretch (|r_WRDDC| reaches l_DCL); its bridle's taut or slack is
  // the bridle's own witness
  line_stretch_w_ = declare_witness("drogue_line_stretch", Crossing::rising, true);
  projection_event_ = declare_event("drogue_projection");
  line_stretch_event_ = declare_event("drogue_line_stretch");  // a drogue test's start logs it too
  full_inflation_event_ = declare_event("drogue_full_inflation");
  // docs E-3: the Inertia-WORD mode with the recovery container open (sec. III.D: "the
  // drogue chute opening equations are not computed")
  if (sys_.has_word) not_deployed_event_ = declare_event("drogue_not_deployed");
  // docs P-11: filling by distance, it is full when its tau reaches 1 (the clock: a
  // timed event t_fDC after line stretch)
  if (distance_fill(sys_.drogue)) full_w_ = declare_witness("drogue_full_inflation", Crossing::rising, true);
  // its recovery chute's, which cut its bridle when it has no WORD (docs P-8)
  spreader_gun_event_ = event_name("spreader_gun_fire");
  separation_event_ = event_name("seat_man_separation");
  container_open_event_ = event_name("recovery_container_open");
  word_ignition_event_ = event_name("word_ignition");
  const std::string pre = seat.name().empty() ? std::string() : seat.name() + ".";
  const std::string n = pre + body_name + ".";
  const DrogueOutputs& o = out_;
  declare_channel3(n, "x", "y", "z", "ft", [&o] { return o.r_E; });
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", [&o] { return o.v_E; });
  declare_channel(n + "tau", "-", [&o] { return o.tau; });
  body_ = seat_point_mass(pre + body_name);
}

LineSpec DrogueComponent::bridle_spec(const EjectionSeatComponent& seat) {
  const SeatSystem& sys = seat.model().system;
  LineSpec l = LineSpec::of_seat(seat.name(), bridle_name);  // summary.json: peak_line_tension_lbf.drogue_bridle
  const std::string pre = l.prefix();
  l.from = pre + "seat.drogue_bridle";  // r_SWRDR
  l.to = pre + body_name;
  // out with its container (a drogue test: at line stretch)
  l.enters_on = {pre + "drogue_projection", pre + "drogue_line_stretch"};
  if (sys.has_word) {
    l.later_ends = {{{pre + "word_ignition"}, pre + WordComponent::body_name, pre + body_name}};  // F_DCW = -F_WDC
    l.cut_on = {pre + "drogue_not_deployed"};  // docs E-3
  } else {
    // docs P-8: from the container's opening the pack in it (r_SRC), then the canopy out
    // of it; cut where the WORD's lanyard would be (spreader-gun fire, a bag's line
    // stretch at seat/man separation; the progressive strip's canopy stretch, P-15)
    l.later_ends = {{{pre + "recovery_container_open"}, pre + "seat.recovery_container", pre + body_name},
                    {{pre + "recovery_line_stretch"}, pre + RecoveryChuteComponent::body_name, pre + body_name}};
    l.cut_on = RecoveryChuteComponent::extractor_cut_on(sys, pre);
  }
  l.free_length_ft = sys.drogue.l_DCL_ft + sys.drogue.l_SLDC_ft;
  l.stiffness_param = seat.parameter(Param::k_SDC);
  l.hysteresis_param = seat.parameter(Param::eta_SDC);  // docs P-1, P-12 (0: the printed spring)
  l.hysteresis_velocity_ft_s = sys.drogue.bridle_hysteresis_velocity_ft_s;
  return l;
}

std::optional<LineSpec> DrogueComponent::lower_bridle_spec(const EjectionSeatComponent& seat) {
  const SeatSystem& sys = seat.model().system;
  if (!sys.drogue.r_lower_bridle_attach) return std::nullopt;
  const LineSpec upper = bridle_spec(seat);
  LineSpec l(lower_bridle_name);
  l.owner = seat.name();  // (its peak in the summary's line peaks, by its name)
  const std::string pre = l.prefix();
  l.from = pre + "seat." + lower_bridle_name;
  l.to = upper.to;
  l.enters_on = upper.enters_on;
  // the bridle release, as the upper leg is taken over: by the WORD at its release (with
  // the lower leg kept, the drogue would hang the seat from its bottom once the WORD's
  // lanyard pays out: above 14,000 ft it then tumbled at 1,600 deg/s), without a WORD by
  // the recovery pack as its container opens (docs P-8)
  l.cut_on = {pre + (sys.has_word ? "word_release" : "recovery_container_open")};
  l.free_length_ft = upper.free_length_ft;
  l.stiffness_param = upper.stiffness_param;
  l.hysteresis_param = upper.hysteresis_param;
  l.hysteresis_velocity_ft_s = upper.hysteresis_velocity_ft_s;
  return l;
}

void DrogueComponent::connect(Assembly& assembly) {
  const std::string bridle = (name().empty() ? std::string() : name() + ".") + bridle_name;
  bridle_ = &assembly.required_part<const LineComponent>(bridle, "drogue of '" + name() + "'");
  lower_bridle_ = assembly.part<const LineComponent>(bridle + "_lower");  // docs P-12 (lower_bridle_name), if it has one
  reads_in_the_same_pass(seat_, "the drogue: the air its seat computed (derivatives pass)");
}

bool DrogueComponent::seat_moving() const { return seat_.seat_man_body().moving(); }

void DrogueComponent::kinematics(double, const double* y) {
  body_.active = out();
  if (body_.active && body_.referenced) body_.set_point_state(state(y));
}

// A drogue test (the case's seat_drogue start): the seat/man released upright in free
// flight by its seat, the drogue trailing it at line stretch, |r_WRDDC| = l_DCL.
void DrogueComponent::release(const Release&, double* y) {
  if (start_ != StartStage::seat_drogue) return;
  s_.stage = Stage::container;  // out from the start, trailing at line stretch (which follows at once)
  const DropStart& d = seat_.model().settings.drop;
  double seat13[13];  // the seat/man's pose as its seat placed it
  Vec3 v_E;
  const Mat3 A_SE = release_upright(d.true_airspeed_ft_s, d.altitude_ft, d.flight_path_rad, d.heading_rad, seat13, v_E);
  const Vec3 at = Vec3(0.0, d.altitude_ft, 0.0) + A_SE.transpose() * sys_.drogue.r_bridle_attach;
  const Vec3 r = at - sys_.drogue.l_DCL_ft * v_E.normalized();
  double* c = state(y);
  for (int i = 0; i < 3; ++i) {
    c[i] = r[i];
    c[3 + i] = v_E[i];
  }
}

void DrogueComponent::on_start(double t0, double* y, EventControl& ctl) {
  if (start_ == StartStage::handle_pull) schedule(ctl, t_projection_s_, timed_projection, projection_event_);
  if (start_ == StartStage::seat_drogue) {
    line_stretch(t0, y, ctl);
    ctl.log(line_stretch_event_);
  }
}

// Line stretch (sec. III.E): t_fDC = k_DC / V_AS, the seat/man's airspeed now.
void DrogueComponent::line_stretch(double t, const double* y, EventControl& ctl) {
  const double* s = seat_.seat_man_state(y);
  const double V_AS = (Vec3(s[0], s[1], s[2]) - seat::attitude(s) * wind_).norm();
  const double t_fill_s = line_stretch(s_, t, V_AS);
  if (!distance_fill(sys_.drogue)) schedule(ctl, t + t_fill_s, timed_full_inflation, full_inflation_event_);
}

void DrogueComponent::evaluate(double t, const double* y, double* dy, DrogueOutputs* d) {
  if (!out()) return;
  // what its bridle put on it in the forces pass, its canopy along the bridle from the
  // bridle's other end (on line stretch only), in the air its seat evaluated for this
  // instant (docs G-3)
  Vec3 anchor = Vec3::Zero();
  if (line_stretched()) {
    if (!bridle_->present())
      throw std::logic_error("drogue of '" + name() + "': its chute fills on a bridle with no other end");
    anchor = bridle_->from_r();  // (its forces pass)
    // docs P-12: with its second leg on, its canopy's axis from between the legs' seat
    // ends (where their pull acts when they share it)
    if (lower_bridle_ && lower_bridle_->present()) anchor = 0.5 * (anchor + lower_bridle_->from_r());
  }
  forces(sys_.drogue, p_, wind_, s_, t, state(y), slice(dy, state_), body_.force_E, anchor,
         seat_.dynamics().principal_air(), d);
}

void DrogueComponent::derivatives(double t, const double* y, double* dy) { evaluate(t, y, dy, nullptr); }

void DrogueComponent::output_derivatives(double t, const double* y, double* dy) {
  out_ = DrogueOutputs{};
  evaluate(t, y, dy, &out_);
}

bool DrogueComponent::witness_active(int i) const {
  if (i == full_w_) return s_.stage == Stage::chute && !s_.full;
  return i == line_stretch_w_ && seat_moving() && s_.stage == Stage::container;
}

// |r_WRDDC| - l_DCL from its bridle's other end now (the seat's r_SWRDR, the WORD once it
// burns; without a WORD the pack once the container opens)
void DrogueComponent::witness_values(double, const double* y, double* g) const {
  if (witness_active(line_stretch_w_))
    g[line_stretch_w_] = line_stretch_guard_ft(sys_.drogue, state(y), bridle_->from_position());
  // docs P-11, the fill by distance: tau - 1 after line stretch (full inflation)
  if (full_w_ >= 0 && witness_active(full_w_)) g[full_w_] = state(y)[point_states] - 1.0;
}

void DrogueComponent::on_witness(int i, double* y, EventControl& ctl) {
  if (i == line_stretch_w_) line_stretch(ctl.t_s(), y, ctl);  // Drogue-WORD mode (sec. III.E)
  if (i == full_w_) {  // docs P-11: tau reached 1; it is held at 1 from now
    s_.full = true;
    state(y)[point_states] = 1.0;
  }
}

// docs P-8: without a WORD its bridle is cut when the WORD's lanyard would be (spreader-
// gun fire; a bag's line stretch, at seat/man separation), and it leaves the run.
// docs E-3: a WORD that ignites before the drogue's line has stretched (the Inertia-WORD,
// sec. III.D) with the recovery container open (the low-altitude rows: it opens at the
// WORD's release) leaves the drogue unopened, as the report computes it: the WORD takes
// the recovery canopy up alone. With the container shut (above 14,000 ft) the drogue
// stays on its line to the WORD and is pulled out by it (sec. II).
void DrogueComponent::on_event(const std::string& name, double*, EventControl& ctl) {
  if (!sys_.has_word && out() && (name == spreader_gun_event_ || name == separation_event_)) s_.stage = Stage::released;
  if (name == container_open_event_) s_.recovery_container_open = true;
  if (sys_.has_word && name == word_ignition_event_ && s_.recovery_container_open &&
      (s_.stage == Stage::stowed || s_.stage == Stage::container)) {
    s_.stage = Stage::released;
    ctl.log(not_deployed_event_);
  }
}

void DrogueComponent::on_timed(int id, double* y, EventControl&) {
  if (id == timed_projection && s_.stage == Stage::stowed) {
    // sec. III.D: r_DC = r_S + A_SE^T r_SDC, rdot_DC = A_SE^T (V_S + w_S x r_SDC + V_DP)
    const double* s = seat_.seat_man_state(y);
    const Mat3 A = seat::attitude(s);
    const Vec3 V(s[0], s[1], s[2]), w(s[3], s[4], s[5]), r(s[10], s[11], s[12]);
    const Vec3& rho = sys_.drogue.r_SDC;
    const Vec3 rp = r + A.transpose() * rho, vp = A.transpose() * (V + w.cross(rho) + sys_.drogue.V_DP);
    double* c = state(y);
    for (int i = 0; i < 3; ++i) {
      c[i] = rp[i];
      c[3 + i] = vp[i];
    }
    s_.stage = Stage::container;
  }
  // timed_full_inflation: tau_DC reaches 1, m_a_dot drops to 0 (a restart)
}

bool DrogueComponent::after_step(double, double* y) {
  settle_point_mass_step(name(), "drogue chute", state(y), out());
  return false;
}

}  // namespace icarus
