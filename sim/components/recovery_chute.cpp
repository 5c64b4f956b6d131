#include "sim/components/recovery_chute.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/bodies/rigid_body.hpp"
#include "sim/components/assembly.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/man_alone.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/components/sequencer.hpp"
#include "sim/components/word.hpp"
#include "sim/core/units.hpp"
#include "sim/forces/elastic_line.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

namespace {
using seat::body_point;
using seat::particle;
using seat::particle_rate;
using seat::Point;
}  // namespace

// --- its physics (sec. III.G) ---------------------------------------------------------

RecoveryChuteComponent::RunState RecoveryChuteComponent::initial_state(const RecoveryChute& spec, const ParameterSet& p) {
  RunState s;
  s.fill = parachute::FillProgress::of(spec.fill_law, p[Param::k_RC]);
  return s;
}

double RecoveryChuteComponent::mass_slug(const RecoveryChute& spec, const ParameterSet& p) {
  return p[Param::m_RC_scale] * spec.mass_slug;  // a test's unknown (1: the file's weight)
}

// sec. III.G: r_RC = r_S + A^T r_SRC, rdot_RC = A^T (V_S + w x r_SRC).
void RecoveryChuteComponent::leave_container(RunState& s, double* c, const double* pack_point6) {
  std::copy(pack_point6, pack_point6 + 6, c);
  s.out = true;
  s.stage = Stage::extraction;
}

double RecoveryChuteComponent::fire_spreader_gun(RunState& s, double t, double speed_ft_s) {
  if (s.stage == Stage::firing_lanyard) s.stage = Stage::lines_and_risers;
  s.out = true;
  s.filling = true;
  return s.fill.start(t, speed_ft_s);  // (the distance law's tau starts at 0: its slice's start)
}

void RecoveryChuteComponent::start_strip(const RecoveryChute& spec, RunState& s, double* c) {
  s.stripping = true;
  c[strip_index(spec)] = 0.0;
}

void RecoveryChuteComponent::write_strip_rate(const RecoveryChute& spec, const ParameterSet& p, const RunState& s, const double* c,
                           double* dc, double riser_tension_lbf) {
  if (!progressive_strip(spec)) return;
  double rate = 0.0;
  if (s.stripping && c[strip_index(spec)] < spec.l_RECOV_ft) {
    const double m_per_ft = mass_slug(spec, p) / spec.l_RECOV_ft;  // m', as G-1's unfurling canopy
    rate = std::sqrt(std::max(riser_tension_lbf - spec.F_CH_lbf, 0.0) / m_per_ft);
  }
  dc[strip_index(spec)] = rate;
}

void RecoveryChuteComponent::canopy_stretch(const RecoveryChute& spec, RunState& s, double* c, const Vec3& suspension_E) {
  const Vec3 r(c[0], c[1], c[2]);
  const Vec3 d = r - suspension_E;
  const double strip = c[strip_index(spec)];
  if (d.norm() > strip) {
    const Vec3 back = r - strip * d.normalized();
    for (int i = 0; i < 3; ++i) c[i] = back[i];
  }
  c[strip_index(spec)] = 0.0;
  s.stripping = false;
}

void RecoveryChuteComponent::full_inflation(const RecoveryChute& spec, RunState& s, double t, double* c) {
  s.full = true;
  s.t_full_s = t;
  if (distance_fill(spec)) c[point_states] = 1.0;  // docs P-11: tau held at 1 from now
}

double RecoveryChuteComponent::riser_gap_ft(const RecoveryChute& spec, const double* c, const double* seat, const Mat3& A_SE) {
  const Point mid = body_point(seat, A_SE, spec.r_SR_ft);
  return (Vec3(c[0], c[1], c[2]) - mid.r).norm();
}

double RecoveryChuteComponent::phase_end_guard_ft(const RecoveryChute& spec, const RunState& s, const double* c, const double* seat,
                               const Mat3& A_SE) {
  const double gap = riser_gap_ft(spec, c, seat, A_SE);
  switch (s.stage) {
    case Stage::extraction: return gap - spec.l_RECOV_ft;                                    // canopy extracted
    case Stage::firing_lanyard: return gap - (spec.l_RECOV_ft + spec.l_SG_ft + spec.l_FL_ft);  // spreader gun
    case Stage::lines_and_risers: return gap - (spec.l_SL_ft + spec.l_riser_ft);             // separation
    default: return 0.0;
  }
}

Vec3 RecoveryChuteComponent::strip_out_force(const RecoveryChute& spec, const Vec3& dv) {
  if (dv.norm() <= 1e-9) return Vec3::Zero();
  return spec.F_OSO_lbf * std::tanh(dv.norm() / 0.1) * dv.normalized();
}

// docs P-7, E-3: the stows resist the lines' payout only. A line whose end comes back
// (payout < 0) forms a slack loop; it is not pulled back into its stow, and the stow
// cannot tow the bag (with tanh both ways the bag was held at a fixed gap by the stows'
// friction, towed by the seat at up to F_LS, and never reached line stretch at zero/zero).
Vec3 RecoveryChuteComponent::line_stow_force(const RecoveryChute& spec, const Vec3& u, double payout_ft_s) {
  return spec.F_LS_lbf * std::tanh(std::max(payout_ft_s, 0.0) / 0.1) * u;
}

Wrench RecoveryChuteComponent::reaction_on_seat(const RecoveryChute& spec, const RunState& st, const double* y, const double* s,
                             const Mat3& A_SE) {
  // a force F (EFCS) on the seat/man at body point rho (SMCS)
  auto at = [&](const Vec3& F_E, const Vec3& rho) { return Wrench{F_E, rho.cross(A_SE * F_E)}; };
  const Point c = particle(y);
  if (st.stage == Stage::extraction)  // docs G-2: F_OSO's reaction at the pack, r_SRC
    return at(strip_out_force(spec, c.v - body_point(s, A_SE, spec.r_SRC_ft).v), spec.r_SRC_ft);
  if (spec.bag && st.stage == Stage::lines_and_risers) {  // docs P-7: F_LS's at the riser midpoint r_SR
    const Point mid = body_point(s, A_SE, spec.r_SR_ft);
    const Vec3 r_RRC = c.r - mid.r;
    const double gap = r_RRC.norm();
    if (gap > 1e-9) {
      const Vec3 u = r_RRC / gap;
      return at(line_stow_force(spec, u, u.dot(c.v - mid.v)), spec.r_SR_ft);
    }
  }
  return Wrench{Vec3::Zero(), Vec3::Zero()};
}

void RecoveryChuteComponent::before_separation_forces(const RecoveryChute& rc, const ParameterSet& p, const Vec3& wind,
                                       const RunState& st, double t, const double* y, double* dy, const double* s,
                                       const Mat3& A_SE, const Vec3& F_chute, const AirState& air,
                                       RecoveryChuteOutputs* d) {
  const double m_RC = mass_slug(rc, p);
  const Point c = particle(y);
  const double rho = air.density_slug_ft3;
  const Vec3 V_A = c.v - wind;  // rdot_ARC
  const Point mid = body_point(s, A_SE, rc.r_SR_ft);
  const Vec3 r_RRC = c.r - mid.r;
  const double gap = r_RRC.norm();
  const double C_TP0 = rc.coefficients.values()[0];
  Vec3 a;
  double drag_area = 0.0, tau = 0.0, m_a = 0.0;
  if (rc.bag) {
    // docs P-7: the canopy in its deployment bag, one point mass m_RC with the bag's
    // drag; phase 1 strips the bag from the container (F_OSO, as G-2), phases 1-2 the
    // WORD lanyard pulls it, and in phase 3 the lines pay out of their stows against
    // F_LS along the line (r_RRC), reacted on the seat/man at the riser midpoint r_SR
    // (reaction_on_seat).
    drag_area = rc.bag_drag_area_ft2;
    Vec3 F = -0.5 * rho * drag_area * V_A.norm() * V_A + F_chute;
    if (st.stage == Stage::extraction) {
      F -= strip_out_force(rc, c.v - body_point(s, A_SE, rc.r_SRC_ft).v);
    } else if (st.stage == Stage::lines_and_risers && gap > 1e-9) {
      const Vec3 u = r_RRC / gap;
      F -= line_stow_force(rc, u, u.dot(c.v - mid.v));  // d|r_RRC|/dt
    }
    a = F / m_RC - Vec3(0.0, units::g0_ft_s2, 0.0);
  } else if (st.stage == Stage::extraction) {
    // Phase 1, extraction: the unfurled mass m_RCX = m_RC |r_RRC| / l_RECOV gains
    // mass from the pack at m' |rdot_RC - rdot_RCC| (m' = m_RC / l_RECOV); Newton's law
    // for it with the momentum of the entering mass (docs G-1):
    // m_RCX a = -mdot (v - v_RCC) - E v_A + F_WRC - F_OSO - m_RCX g.
    const Point pack = body_point(s, A_SE, rc.r_SRC_ft);
    const Vec3 dv = c.v - pack.v;
    const double m_x = std::clamp(m_RC * gap / rc.l_RECOV_ft, 0.02 * m_RC, m_RC);
    const double mdot = m_RC / rc.l_RECOV_ft * dv.norm();
    drag_area = parachute::collapsed_drag_area_ft2(rc.D0_ft, rc.k_SQ, C_TP0) * std::min(gap / rc.l_RECOV_ft, 1.0);
    const double E = 0.5 * rho * drag_area * V_A.norm();
    const Vec3 F_OSO = strip_out_force(rc, dv);  // docs G-2 (its reaction: reaction_on_seat)
    a = (-mdot * dv - E * V_A + F_chute - F_OSO) / m_x - Vec3(0.0, units::g0_ft_s2, 0.0);
  } else if (st.stage == Stage::firing_lanyard) {
    // Phase 2, firing-lanyard extension: collapsed canopy, whole mass.
    drag_area = parachute::collapsed_drag_area_ft2(rc.D0_ft, rc.k_SQ, C_TP0);
    const double E = 0.5 * rho * drag_area * V_A.norm();
    a = (-E * V_A + F_chute) / m_RC - Vec3(0.0, units::g0_ft_s2, 0.0);
  } else {
    // Phase 3, suspension lines and risers paying out: the canopy fills from
    // spreader-gun fire, free of the seat until riser stretch.
    tau = RecoveryChuteComponent::tau(rc, st, t, y);
    const parachute::CanopyLoad cl = parachute::canopy_load(rc.D0_ft, rc.k_SQ, rc.coefficients, p[Param::n_RC], tau,
                                                            false, st.fill.rate_time_s(V_A.norm()), rho, V_A, r_RRC,
                                                            p[Param::CDS_RC_scale] * overinflation(rc, p, st, t));
    drag_area = cl.drag_area_ft2;
    m_a = cl.added_mass_slug;
    a = (cl.force - Vec3(0.0, m_RC * units::g0_ft_s2, 0.0)) / (m_RC + m_a);
  }
  particle_rate(dy, c.v, a);
  write_tau_rate(rc, st, y, dy, V_A.norm());
  if (progressive_strip(rc)) dy[strip_index(rc)] = 0.0;  // (docs P-15: from line stretch)
  if (d) {
    d->r_E = c.r;
    d->v_E = c.v;
    d->airspeed_ft_s = V_A.norm();
    d->tau = tau;
    d->drag_area_ft2 = drag_area;
    d->alpha_rad = parachute::canopy_alpha_rad(V_A, r_RRC);
    d->added_mass_slug = m_a;  // (the risers carry nothing yet: their channels stay NaN)
  }
}

void RecoveryChuteComponent::on_risers_forces(const RecoveryChute& rc, const ParameterSet& p, const Vec3& wind, const RunState& s,
                               double t, const double* y, double* dy, const Vec3& F_lines, const Vec3& suspension_E,
                               const AirState& air, RecoveryChuteOutputs* d) {
  // sec. III.G phases 3-5: the chute as a point mass with included + apparent air mass,
  // on its risers (F_MRC: tension-only springs to the man's attach points, line
  // components of their own, and the harness damper's reaction, docs P-6: F_lines)
  const double* c = y;
  const Vec3 r_RC(c[0], c[1], c[2]), v_RC(c[3], c[4], c[5]);

  // Canopy aerodynamics. V_ARC = rdot_RC - W; alpha_RC from r_RRC (riser midpoint to
  // canopy); S C_D = S_p tau^n C_D while filling (S_p = D0^2/pi), collapsed outside the
  // table; the air of the man alone (docs G-3).
  const double rho = air.density_slug_ft3;
  const Vec3 V_A = v_RC - wind;
  const Vec3 r_RRC = r_RC - suspension_E;
  const double tau = s.full ? 1.0 : RecoveryChuteComponent::tau(rc, s, t, y);
  parachute::CanopyLoad cl;
  const bool out_of_bag = s.filling || s.full;
  if (out_of_bag) {
    cl = parachute::canopy_load(rc.D0_ft, rc.k_SQ, rc.coefficients, p[Param::n_RC], tau, s.full,
                                s.fill.rate_time_s(V_A.norm()), rho, V_A, r_RRC,
                                p[Param::CDS_RC_scale] * overinflation(rc, p, s, t));
  } else {  // docs P-7: still stripping out of its bag, the bag's drag
    cl.drag_area_ft2 = rc.bag_drag_area_ft2;
    cl.force = -0.5 * rho * rc.bag_drag_area_ft2 * V_A.norm() * V_A;
    cl.alpha_rad = parachute::canopy_alpha_rad(V_A, r_RRC);
  }
  const double m_RC = mass_slug(rc, p);
  const Vec3 a_RC = (cl.force + F_lines - Vec3(0.0, m_RC * units::g0_ft_s2, 0.0)) / (m_RC + cl.added_mass_slug);
  particle_rate(dy, v_RC, a_RC);
  write_tau_rate(rc, s, y, dy, V_A.norm());
  if (d) {
    d->r_E = r_RC;
    d->v_E = v_RC;
    d->airspeed_ft_s = V_A.norm();
    d->tau = out_of_bag ? tau : 0.0;
    d->drag_area_ft2 = cl.drag_area_ft2;
    d->alpha_rad = cl.alpha_rad;
    d->added_mass_slug = cl.added_mass_slug;
  }
}

// docs P-13, as the canopy component's: Cx while it fills, ramping back to 1 over t_Cx
// from full inflation (the printed drag area, exactly 1, without the seat file's keys)
double RecoveryChuteComponent::overinflation(const RecoveryChute& spec, const ParameterSet& p, const RunState& s, double t) {
  if (!spec.overinflates) return 1.0;
  return parachute::overinflation_factor(p[Param::Cx], s.full, t - s.t_full_s, p[Param::t_Cx]);
}

// --- the component ---------------------------------------------------------------------

RecoveryChuteComponent::RecoveryChuteComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      sys_(seat.model().system),
      spec_(sys_.recovery_chute),
      p_(seat.params()),
      wind_(seat.model().settings.wind_efcs_ft_s),
      s_(initial_state(spec_, p_)),
      starts_on_risers_(seat.model().settings.start == StartStage::man_chute) {
  state_ = declare_state(std::string("recovery chute (x y z xdot ydot zdot") + (distance_fill(spec_) ? " tau" : "") +
                             (progressive_strip(spec_) ? " strip" : "") + ")",
                         state_size(spec_));
  // its fill (k_RC, n), drag-area and mass scales (its risers' k_SRC and eta_RC are
  // theirs, the harness damper's c_H the harness's)
  declare_parameters_as_own(seat.owns_parameters());  // issue 31: NAME.ID
  declare_parameters({Param::k_RC, Param::n_RC, Param::CDS_RC_scale, Param::m_RC_scale});
  if (sys_.recovery_chute.overinflates) declare_parameters({Param::Cx, Param::t_Cx});  // docs P-13
  // sec. III.G: recovery line stretch (the WORD lanyard taut with the container open:
  // its reaction logs it, as the container's opening may), the ends of phases 1, 2
  // (spreader-gun fire, logged by its reaction) and 3 (riser stretch: seat/man
  // separation); each riser's taut or slack in phases 4-5 is the riser's own witness
  line_stretch_ = declare_witness("recovery_line_stretch", Crossing::rising, false);
  canopy_extracted_ = declare_witness("recovery_canopy_extracted", Crossing::rising, true);
  firing_lanyard_ = declare_witness("spreader_gun_fire", Crossing::rising, false);
  riser_stretch_ = declare_witness("seat_man_separation", Crossing::rising, true);
  line_stretch_event_ = declare_event("recovery_line_stretch");
  spreader_gun_event_ = declare_event("spreader_gun_fire");
  firing_lanyard_stretch_event_ = declare_event("firing_lanyard_stretch");  // docs P-7 (a bagged canopy)
  full_inflation_event_ = declare_event("full_inflation");
  // docs P-11: filling by distance, full when its tau reaches 1 (the clock: a timed
  // event t_fRC after spreader-gun fire)
  if (distance_fill(spec_)) full_w_ = declare_witness("full_inflation", Crossing::rising, true);
  canopy_stretch_event_ = declare_event("canopy_stretch");  // docs P-7
  if (progressive_strip(spec_)) canopy_stretch_w_ = declare_witness("canopy_stretch", Crossing::rising, false);  // docs P-15
  container_open_event_ = event_name("recovery_container_open");  // its seat's sequencer's
  // its channels, NaN while packed (the risers' are theirs)
  const std::string pre = seat.name().empty() ? std::string() : seat.name() + ".";
  const std::string n = pre + body_name + ".";
  const RecoveryChuteOutputs& o = out_;
  declare_channel3(n, "x", "y", "z", "ft", [&o] { return o.r_E; });
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", [&o] { return o.v_E; });
  declare_channel(n + "airspeed", "ft/s", [&o] { return o.airspeed_ft_s; });
  declare_channel(n + "tau", "-", [&o] { return o.tau; });
  declare_channel(n + "drag_area", "ft^2", [&o] { return o.drag_area_ft2; });
  declare_channel(n + "alpha", "deg", [&o] { return o.alpha_rad / units::deg; });
  declare_channel(n + "added_mass", "slug", [&o] { return o.added_mass_slug; });
  // docs P-15: the canopy stripped out of its bag (0 before line stretch and after canopy stretch)
  if (progressive_strip(spec_)) declare_channel(n + "strip", "ft", [this] { return strip_ft_; });
  body_ = seat_point_mass(pre + body_name);
}

LineSpec RecoveryChuteComponent::riser_spec(const EjectionSeatComponent& seat, int side) {
  const SeatSystem& sys = seat.model().system;
  LineSpec l = LineSpec::of_seat(seat.name(), riser_names[side]);  // summary.json: peak_line_tension_lbf.riser_*
  const std::string pre = l.prefix();
  l.from = pre + "man." + riser_names[side];  // r_MRR, r_MLR
  l.to = pre + body_name;
  if (seat.model().settings.start != StartStage::man_chute) l.enters_on = {pre + "seat_man_separation"};
  l.free_length_ft = sys.recovery_chute.l_SL_ft + sys.recovery_chute.l_riser_ft;
  l.stiffness_param = seat.parameter(Param::k_SRC);
  l.hysteresis_param = seat.parameter(Param::eta_RC);  // docs P-1
  l.hysteresis_velocity_ft_s = sys.recovery_chute.riser_hysteresis_velocity_ft_s;
  return l;
}

bool RecoveryChuteComponent::pays_out(const std::string& line_name) const {
  const std::string pre = name().empty() ? std::string() : name() + ".";
  return progressive_strip(spec_) && (line_name == pre + riser_names[0] || line_name == pre + riser_names[1]);
}

// The midpoint of his riser attach points (r_RRC runs from it), from his 13 states.
Vec3 RecoveryChuteComponent::riser_midpoint(const double* y) const {
  const double* man = man_->state(y);
  const Mat3 A_ME = seat::attitude(man);
  return Vec3(man[10], man[11], man[12]) + A_ME.transpose() * (0.5 * (sys_.man.r_MRR + sys_.man.r_MLR));
}

std::vector<std::string> RecoveryChuteComponent::extractor_cut_on(const SeatSystem& sys, const std::string& pre) {
  if (sys.recovery_chute.progressive_strip) return {pre + "spreader_gun_fire"};
  return {pre + "spreader_gun_fire", pre + "seat_man_separation"};
}

void RecoveryChuteComponent::kinematics(double, const double* y) {
  body_.active = s_.out;
  if (body_.active && body_.referenced) body_.set_point_state(state(y));
}

void RecoveryChuteComponent::connect(Assembly& assembly) {
  const std::string pre = name().empty() ? std::string() : name() + ".";
  // the bodies it is tied to. The man's pose and air are published for it (and he reads
  // his air there: one atmosphere evaluation); the seat/man's it reads from the seat's
  // state (it needs them in phases 1-3 only, so the seat publishes nothing more for it)
  // and puts its reaction into the seat's body.
  seat_body_ = assembly.find_body(pre + "seat");
  man_body_ = assembly.attachment(pre + "man").first;
  const std::string who = "recovery chute of '" + name() + "'";
  if (!seat_body_) throw std::logic_error(who + ": its seat publishes no seat/man body");
  // its seat's other subsystems, parts under the seat's name, and its lines by theirs
  man_ = &assembly.required_part<const ManAloneComponent>(name(), who);
  word_ = assembly.part<const WordComponent>(name());
  if (!word_ && sys_.has_word) throw std::logic_error(who + ": the assembly has no word");
  sequencer_ = &assembly.required_part<const SequencerComponent>(name(), who);
  drogue_ = assembly.part<const DrogueComponent>(name());  // (none: its WORD extracts it, issue 31)
  if (!drogue_ && sys_.has_drogue) throw std::logic_error(who + ": the assembly has no drogue");
  if (!drogue_ && !word_) throw std::logic_error(who + ": nothing extracts it (no drogue, no WORD)");
  if (word_) lanyard_ = &assembly.required_part<const LineComponent>(pre + WordComponent::lanyard_name, who);
  for (int side = 0; side < 2; ++side)
    riser_[side] = &assembly.required_part<const LineComponent>(pre + riser_names[side], who);
  // its phase 1-3 derivative reads the air its seat computed in the same
  // derivatives pass (and the WORD lanyard's pull of the forces pass)
  reads_in_the_same_pass(seat_, "the recovery chute: the air its seat computed (derivatives pass)");
}

bool RecoveryChuteComponent::seat_moving() const { return seat_.seat_man_body().moving(); }
bool RecoveryChuteComponent::on_man() const { return s_.out && man_ && man_->free(); }

// The V of t_fRC = k_RC / V: the airspeed of the body carrying the risers, from its
// 13 states (u v w p q r lambda0-3 x y z).
double RecoveryChuteComponent::airspeed_of(const double* b) const {
  return (Vec3(b[0], b[1], b[2]) - seat::attitude(b) * wind_).norm();
}


// docs P-8: the drogue's bridle to the pack in its container, |r_DC - r_SRC| - (l_DCL +
// l_SLDC), positive when taut.
double RecoveryChuteComponent::drogue_bridle_to_pack_ft(const double* y) const {
  const double* s = seat_.seat_man_state(y);
  const Vec3 pack = Vec3(s[10], s[11], s[12]) + seat::attitude(s).transpose() * sys_.recovery_chute.r_SRC_ft;
  return drogue_->bridle_stretch_ft(y, pack);
}

// A man_chute start (a drop or sled test of the recovery subsystem): the canopy on the
// man's risers at line stretch, trailing behind their midpoint at the start velocity,
// neither riser stretched (docs P-4). His seat placed him (his state is in y: the seat,
// released before this, writes his slice), trailing his risers or upright (docs P-9).
void RecoveryChuteComponent::release(const Release&, double* y) {
  if (!starts_on_risers_) return;
  s_.stage = Stage::on_risers;
  const double* man = man_->state(y);  // his pose as his seat placed him
  const Mat3 A_ME = seat::attitude(man);
  const Vec3 v_E = A_ME.transpose() * Vec3(man[0], man[1], man[2]);
  const Vec3 r_M(man[10], man[11], man[12]);
  const Vec3 pR = r_M + A_ME.transpose() * sys_.man.r_MRR, pL = r_M + A_ME.transpose() * sys_.man.r_MLR;
  const Vec3 mid = 0.5 * (pR + pL);
  const double len = sys_.recovery_chute.l_SL_ft + sys_.recovery_chute.l_riser_ft;
  const Vec3 r = mid - trail_at_line_stretch_ft(mid, v_E.normalized(), {pR, pL}, {len, len}) * v_E.normalized();
  double* c = state(y);
  for (int i = 0; i < 3; ++i) {
    c[i] = r[i];
    c[3 + i] = v_E[i];
  }
}

void RecoveryChuteComponent::on_start(double, double* y, EventControl& ctl) {
  if (starts_on_risers_) fire_spreader_gun(airspeed_of(man_->state(y)), ctl);  // t_fRC = k_RC / V_M
}

// Spreader-gun fire starts the fill: t_fRC = k_RC / V (sec. III.G phase 3).
void RecoveryChuteComponent::fire_spreader_gun(double speed_ft_s, EventControl& ctl) {
  const double t_fill_s = fire_spreader_gun(s_, ctl.t_s(), speed_ft_s);
  ctl.log(spreader_gun_event_);
  if (!distance_fill(spec_)) schedule(ctl, ctl.t_s() + t_fill_s, timed_full_inflation, full_inflation_event_);
}

// The canopy leaves its pack (sec. III.G): r_RC = r_S + A^T r_SRC, rdot_RC = A^T (V_S +
// w x r_SRC).
void RecoveryChuteComponent::leave_container(double* y, EventControl& ctl) {
  const double* s = seat_.seat_man_state(y);
  const seat::Point p = seat::body_point(s, seat::attitude(s), sys_.recovery_chute.r_SRC_ft);
  const double pack[6] = {p.r.x(), p.r.y(), p.r.z(), p.v.x(), p.v.y(), p.v.z()};
  leave_container(s_, state(y), pack);
  ctl.log(line_stretch_event_);
}

// What depends on the state alone: the reaction on the seat/man (phases 1-3) into its
// published body (phases 3-5: its risers and the harness are their own components).
void RecoveryChuteComponent::forces(double, const double* y) {
  if (!s_.out || on_man()) return;
  if (s_.before_separation() && seat_moving()) {
    const double* s = seat_.seat_man_state(y);
    seat_A_ = seat::attitude(s);
    const Wrench w = reaction_on_seat(spec_, s_, state(y), s, seat_A_);
    seat_body_->force_E += w.force;  // EFCS at the seat/man C.G.
    seat_body_->moment_B += w.moment;  // SMCS
  }
}

void RecoveryChuteComponent::evaluate(double t, const double* y, double* dy, RecoveryChuteOutputs* d) {
  if (!s_.out) return;
  double* rate = slice(dy, state_);
  if (on_man()) {
    // on the man's risers: what they and the harness damper's reaction put on it (their
    // forces pass), along the line from their attach midpoint, in his air (docs G-3)
    const Vec3 suspension = 0.5 * (riser_[0]->from_r() + riser_[1]->from_r());  // (their forces pass)
    on_risers_forces(spec_, p_, wind_, s_, t, state(y), rate, body_.force_E, suspension, man_body_->air, d);
    write_strip_rate(spec_, p_, s_, state(y), rate, riser_[0]->tension_lbf() + riser_[1]->tension_lbf());  // docs P-15
  } else if (s_.before_separation() && seat_moving()) {
    // with what its extractor's line put on it in the forces pass (the WORD's lanyard,
    // docs P-8 the drogue's bridle; phases 1-2), in the seat/man's air (docs G-3: its
    // seat's, of this instant too), at the pose its forces pass took
    before_separation_forces(spec_, p_, wind_, s_, t, state(y), rate, seat_.seat_man_state(y), seat_A_, body_.force_E,
                             seat_.dynamics().principal_air(), d);
  }
}

void RecoveryChuteComponent::derivatives(double t, const double* y, double* dy) { evaluate(t, y, dy, nullptr); }

void RecoveryChuteComponent::output_derivatives(double t, const double* y, double* dy) {
  out_ = RecoveryChuteOutputs{};
  evaluate(t, y, dy, &out_);
  strip_ft_ = s_.out ? payout_ft(spec_, s_, state(y)) : std::numeric_limits<double>::quiet_NaN();
}

bool RecoveryChuteComponent::witness_active(int i) const {
  if (i == full_w_) return s_.filling && !s_.full;  // docs P-11
  if (i == canopy_stretch_w_) return s_.stripping;  // docs P-15
  if (!seat_moving()) return false;
  if (i == line_stretch_) {
    if (!sequencer_->container_open() || s_.stage != Stage::packed) return false;
    if (!word_) return drogue_->line_stretched();  // docs P-8: its bridle, once the drogue has stretched
    return lanyard_->stage() == LineComponent::Stage::in;  // the WORD ignited, its lanyard not cut
  }
  if (i == canopy_extracted_) return s_.stage == Stage::extraction;
  if (i == firing_lanyard_) return s_.stage == Stage::firing_lanyard;
  if (i == riser_stretch_) return s_.stage == Stage::lines_and_risers;
  return false;
}

void RecoveryChuteComponent::witness_values(double, const double* y, double* g) const {
  if (full_w_ >= 0 && witness_active(full_w_)) g[full_w_] = full_inflation_guard(state(y));
  if (canopy_stretch_w_ >= 0 && witness_active(canopy_stretch_w_)) g[canopy_stretch_w_] = canopy_stretch_guard(spec_, state(y));
  const double* s = seat_.seat_man_state(y);
  if (witness_active(line_stretch_)) {
    if (word_) {
      // the WORD lanyard from the head box r_SRCC to the rocket, |r_WRD - r_SRCC| - l_WRDL
      const double* w = word_->state(y);
      const Vec3 r_W(w[0], w[1], w[2]), r_S(s[10], s[11], s[12]);
      g[line_stretch_] = (r_W - r_S - seat::attitude(s).transpose() * sys_.word.r_SRCC).norm() - sys_.word.l_WRDL_ft;
    } else {
      g[line_stretch_] = drogue_bridle_to_pack_ft(y);  // docs P-8
    }
  }
  if (seat_moving() && s_.before_separation()) {  // the guard ending phase 1, 2 or 3
    const int i = s_.stage == Stage::extraction       ? canopy_extracted_
                  : s_.stage == Stage::firing_lanyard ? firing_lanyard_
                                                      : riser_stretch_;
    g[i] = phase_end_guard_ft(spec_, s_, state(y), s, seat::attitude(s));
  }
}

void RecoveryChuteComponent::on_witness(int i, double* y, EventControl& ctl) {
  if (i == full_w_) {
    full_inflation(spec_, s_, ctl.t_s(), state(y));  // phase 5 (docs P-11)
  } else if (i == canopy_stretch_w_) {
    // docs P-15: the canopy out of its bag; its fill starts (t_fRC = k_RC / V_M)
    canopy_stretch(spec_, s_, state(y), riser_midpoint(y));
    ctl.log(canopy_stretch_event_);
    fire_spreader_gun(airspeed_of(man_->state(y)), ctl);
  } else if (i == line_stretch_) {
    leave_container(y, ctl);
  } else if (i == canopy_extracted_) {
    s_.stage = Stage::firing_lanyard;  // phase 2
  } else if (i == firing_lanyard_) {
    if (spec_.bag) {  // docs P-7: the WORD pulls the bag on, lines first (phase 3)
      s_.stage = Stage::lines_and_risers;
      ctl.log(firing_lanyard_stretch_event_);
    } else {
      fire_spreader_gun(airspeed_of(seat_.seat_man_state(y)), ctl);  // t_fRC = k_RC / V_S (its seat cuts the WORD lanyard)
    }
  } else if (i == riser_stretch_) {
    s_.stage = Stage::on_risers;  // on the man's risers (phase 4); the seat/man leaves the run on this event
    // docs P-7: line stretch; the canopy strips out of its bag for t_BS, then fills (docs
    // P-15: or strips progressively, by the tension, to canopy stretch)
    if (progressive_strip(spec_)) start_strip(spec_, s_, state(y));
    else if (spec_.bag)
      schedule(ctl, ctl.t_s() + sys_.recovery_chute.t_BS_s, timed_canopy_stretch, canopy_stretch_event_);
  }
}

void RecoveryChuteComponent::on_timed(int id, double* y, EventControl& ctl) {
  if (id == timed_full_inflation) full_inflation(spec_, s_, ctl.t_s(), state(y));  // phase 5 (by the clock: no tau state)
  if (id == timed_canopy_stretch) fire_spreader_gun(airspeed_of(man_->state(y)), ctl);  // docs P-7: t_fRC = k_RC / V_M
}

// Its seat's container opens: a WORD lanyard already taut (held by the head box) pulls
// the canopy out at once.
void RecoveryChuteComponent::on_event(const std::string& name, double* y, EventControl& ctl) {
  if (name != container_open_event_ || s_.stage != Stage::packed) return;
  if (!word_) {  // docs P-8: a drogue already pulling on a taut bridle takes the pack out now
    if (drogue_->line_stretched() && drogue_bridle_to_pack_ft(y) >= 0.0) leave_container(y, ctl);
    return;
  }
  if (!word_->burning()) return;
  const double* s = seat_.seat_man_state(y);
  const double* w = word_->state(y);
  const Vec3 box = Vec3(s[10], s[11], s[12]) + seat::attitude(s).transpose() * sys_.word.r_SRCC;
  if ((Vec3(w[0], w[1], w[2]) - box).norm() >= sys_.word.l_WRDL_ft) leave_container(y, ctl);
}

bool RecoveryChuteComponent::after_step(double, double* y) {
  settle_point_mass_step(name(), "recovery chute", state(y), s_.out);
  return false;
}

}  // namespace icarus
