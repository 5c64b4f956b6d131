#include "sim/seat/recovery_chute.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/core/units.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

namespace {
using seat::body_point;
using seat::particle;
using seat::particle_rate;
using seat::Point;
}  // namespace

RecoveryChuteOutputs RecoveryChuteOutputs::inactive() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RecoveryChuteOutputs o;
  o.r_E = o.v_E = Vec3::Constant(nan);
  o.airspeed_ft_s = o.tau = o.drag_area_ft2 = o.alpha_rad = o.added_mass_slug = nan;
  return o;
}

RecoveryChuteDynamics::RecoveryChuteDynamics(const RecoveryChute& spec, const ParameterSet& p, const Vec3& wind_efcs,
                                             int slice)
    : rc_(spec), p_(p), wind_(wind_efcs), slice_(slice) {
  s_.fill.law = spec.fill_law;
  s_.fill.k_ft = p[Param::k_RC];
}

double RecoveryChuteDynamics::mass_slug() const {
  return p_[Param::m_RC_scale] * rc_.mass_slug;  // a test's unknown (1: the file's weight)
}

// sec. III.G: r_RC = r_S + A^T r_SRC, rdot_RC = A^T (V_S + w x r_SRC).
void RecoveryChuteDynamics::leave_container(double* y, const double* pack_point6) {
  std::copy(pack_point6, pack_point6 + 6, y + slice_);
  s_.out = true;
  s_.stage = Stage::extraction;
}

void RecoveryChuteDynamics::start_on_risers() { s_.stage = Stage::on_risers; }

void RecoveryChuteDynamics::canopy_extracted() { s_.stage = Stage::firing_lanyard; }

double RecoveryChuteDynamics::fire_spreader_gun(double t, double speed_ft_s) {
  if (s_.stage == Stage::firing_lanyard) s_.stage = Stage::lines_and_risers;
  s_.out = true;
  s_.filling = true;
  return s_.fill.start(t, speed_ft_s);  // (the distance law's tau starts at 0: its slice's start)
}

void RecoveryChuteDynamics::separate() { s_.stage = Stage::on_risers; }

void RecoveryChuteDynamics::start_strip(double* y) {
  s_.stripping = true;
  y[slice_ + strip_index()] = 0.0;
}

void RecoveryChuteDynamics::write_strip_rate(const double* y, double* dy, double riser_tension_lbf) const {
  if (!progressive_strip()) return;
  double rate = 0.0;
  if (s_.stripping && y[slice_ + strip_index()] < rc_.l_RECOV_ft) {
    const double m_per_ft = mass_slug() / rc_.l_RECOV_ft;  // m', as G-1's unfurling canopy
    rate = std::sqrt(std::max(riser_tension_lbf - rc_.F_CH_lbf, 0.0) / m_per_ft);
  }
  dy[slice_ + strip_index()] = rate;
}

void RecoveryChuteDynamics::canopy_stretch(double* y, const Vec3& suspension_E) {
  double* c = y + slice_;
  const Vec3 r(c[0], c[1], c[2]);
  const Vec3 d = r - suspension_E;
  const double s = y[slice_ + strip_index()];
  if (d.norm() > s) {
    const Vec3 back = r - s * d.normalized();
    for (int i = 0; i < 3; ++i) c[i] = back[i];
  }
  y[slice_ + strip_index()] = 0.0;
  s_.stripping = false;
}

double RecoveryChuteDynamics::riser_gap_ft(const double* y, const double* seat, const Mat3& A_SE) const {
  const Point mid = body_point(seat, A_SE, rc_.r_SR_ft);
  return (Vec3(y[slice_], y[slice_ + 1], y[slice_ + 2]) - mid.r).norm();
}

double RecoveryChuteDynamics::phase_end_guard_ft(const double* y, const double* seat, const Mat3& A_SE) const {
  const double gap = riser_gap_ft(y, seat, A_SE);
  switch (s_.stage) {
    case Stage::extraction: return gap - rc_.l_RECOV_ft;                                  // canopy extracted
    case Stage::firing_lanyard: return gap - (rc_.l_RECOV_ft + rc_.l_SG_ft + rc_.l_FL_ft);  // spreader gun
    case Stage::lines_and_risers: return gap - (rc_.l_SL_ft + rc_.l_riser_ft);             // separation
    default: return 0.0;
  }
}

Vec3 RecoveryChuteDynamics::strip_out_force(const Vec3& dv) const {
  if (dv.norm() <= 1e-9) return Vec3::Zero();
  return rc_.F_OSO_lbf * std::tanh(dv.norm() / 0.1) * dv.normalized();
}

// docs P-7, E-3: the stows resist the lines' payout only. A line whose end comes back
// (payout < 0) forms a slack loop; it is not pulled back into its stow, and the stow
// cannot tow the bag (with tanh both ways the bag was held at a fixed gap by the stows'
// friction, towed by the seat at up to F_LS, and never reached line stretch at zero/zero).
Vec3 RecoveryChuteDynamics::line_stow_force(const Vec3& u, double payout_ft_s) const {
  return rc_.F_LS_lbf * std::tanh(std::max(payout_ft_s, 0.0) / 0.1) * u;
}

Wrench RecoveryChuteDynamics::reaction_on_seat(const double* y, const double* s, const Mat3& A_SE) const {
  // a force F (EFCS) on the seat/man at body point rho (SMCS)
  auto at = [&](const Vec3& F_E, const Vec3& rho) { return Wrench{F_E, rho.cross(A_SE * F_E)}; };
  const Point c = particle(y + slice_);
  if (s_.stage == Stage::extraction)  // docs G-2: F_OSO's reaction at the pack, r_SRC
    return at(strip_out_force(c.v - body_point(s, A_SE, rc_.r_SRC_ft).v), rc_.r_SRC_ft);
  if (rc_.bag && s_.stage == Stage::lines_and_risers) {  // docs P-7: F_LS's at the riser midpoint r_SR
    const Point mid = body_point(s, A_SE, rc_.r_SR_ft);
    const Vec3 r_RRC = c.r - mid.r;
    const double gap = r_RRC.norm();
    if (gap > 1e-9) {
      const Vec3 u = r_RRC / gap;
      return at(line_stow_force(u, u.dot(c.v - mid.v)), rc_.r_SR_ft);
    }
  }
  return Wrench{Vec3::Zero(), Vec3::Zero()};
}

void RecoveryChuteDynamics::before_separation_forces(double t, const double* y, double* dy, const double* s,
                                                     const Mat3& A_SE, const Vec3& F_chute, const AirState& air,
                                                     RecoveryChuteOutputs* d) const {
  const auto& rc = rc_;
  const double m_RC = mass_slug();
  const Point c = particle(y + slice_);
  const double rho = air.density_slug_ft3;
  const Vec3 V_A = c.v - wind_;  // rdot_ARC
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
    if (s_.stage == Stage::extraction) {
      F -= strip_out_force(c.v - body_point(s, A_SE, rc.r_SRC_ft).v);
    } else if (s_.stage == Stage::lines_and_risers && gap > 1e-9) {
      const Vec3 u = r_RRC / gap;
      F -= line_stow_force(u, u.dot(c.v - mid.v));  // d|r_RRC|/dt
    }
    a = F / m_RC - Vec3(0.0, units::g0_ft_s2, 0.0);
  } else if (s_.stage == Stage::extraction) {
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
    const Vec3 F_OSO = strip_out_force(dv);  // docs G-2 (its reaction: reaction_on_seat)
    a = (-mdot * dv - E * V_A + F_chute - F_OSO) / m_x - Vec3(0.0, units::g0_ft_s2, 0.0);
  } else if (s_.stage == Stage::firing_lanyard) {
    // Phase 2, firing-lanyard extension: collapsed canopy, whole mass.
    drag_area = parachute::collapsed_drag_area_ft2(rc.D0_ft, rc.k_SQ, C_TP0);
    const double E = 0.5 * rho * drag_area * V_A.norm();
    a = (-E * V_A + F_chute) / m_RC - Vec3(0.0, units::g0_ft_s2, 0.0);
  } else {
    // Phase 3, suspension lines and risers paying out: the canopy fills from
    // spreader-gun fire, free of the seat until riser stretch.
    tau = this->tau(t, y);
    const parachute::CanopyLoad cl = parachute::canopy_load(rc.D0_ft, rc.k_SQ, rc.coefficients, p_[Param::n_RC], tau,
                                                            false, s_.fill.rate_time_s(V_A.norm()), rho, V_A, r_RRC,
                                                            p_[Param::CDS_RC_scale] * overinflation(t));
    drag_area = cl.drag_area_ft2;
    m_a = cl.added_mass_slug;
    a = (cl.force - Vec3(0.0, m_RC * units::g0_ft_s2, 0.0)) / (m_RC + m_a);
  }
  particle_rate(dy + slice_, c.v, a);
  write_tau_rate(y, dy, V_A.norm());
  if (progressive_strip()) dy[slice_ + strip_index()] = 0.0;  // (docs P-15: from line stretch)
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

void RecoveryChuteDynamics::on_risers_forces(double t, const double* y, double* dy, const Vec3& F_lines,
                                             const Vec3& suspension_E, const AirState& air,
                                             RecoveryChuteOutputs* d) const {
  // sec. III.G phases 3-5: the chute as a point mass with included + apparent air mass,
  // on its risers (F_MRC: tension-only springs to the man's attach points, line
  // components of their own, and the harness damper's reaction, docs P-6: F_lines)
  const RecoveryChute& rc = rc_;
  const double* c = y + slice_;
  const Vec3 r_RC(c[0], c[1], c[2]), v_RC(c[3], c[4], c[5]);

  // Canopy aerodynamics. V_ARC = rdot_RC - W; alpha_RC from r_RRC (riser midpoint to
  // canopy); S C_D = S_p tau^n C_D while filling (S_p = D0^2/pi), collapsed outside the
  // table; the air of the man alone (docs G-3).
  const double rho = air.density_slug_ft3;
  const Vec3 V_A = v_RC - wind_;
  const Vec3 r_RRC = r_RC - suspension_E;
  const double tau = s_.full ? 1.0 : this->tau(t, y);
  parachute::CanopyLoad cl;
  const bool out_of_bag = s_.filling || s_.full;
  if (out_of_bag) {
    cl = parachute::canopy_load(rc.D0_ft, rc.k_SQ, rc.coefficients, p_[Param::n_RC], tau, s_.full,
                                s_.fill.rate_time_s(V_A.norm()), rho, V_A, r_RRC,
                                p_[Param::CDS_RC_scale] * overinflation(t));
  } else {  // docs P-7: still stripping out of its bag, the bag's drag
    cl.drag_area_ft2 = rc.bag_drag_area_ft2;
    cl.force = -0.5 * rho * rc.bag_drag_area_ft2 * V_A.norm() * V_A;
    cl.alpha_rad = parachute::canopy_alpha_rad(V_A, r_RRC);
  }
  const double m_RC = mass_slug();
  const Vec3 a_RC = (cl.force + F_lines - Vec3(0.0, m_RC * units::g0_ft_s2, 0.0)) / (m_RC + cl.added_mass_slug);
  particle_rate(dy + slice_, v_RC, a_RC);
  write_tau_rate(y, dy, V_A.norm());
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
double RecoveryChuteDynamics::overinflation(double t) const {
  if (!rc_.overinflates) return 1.0;
  return parachute::overinflation_factor(p_[Param::Cx], s_.full, t - s_.t_full_s, p_[Param::t_Cx]);
}

}  // namespace icarus
