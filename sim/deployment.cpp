// Deployment bodies of TR-3098 sec. III.D-G and III.I, before seat/man separation:
// the drogue container / drogue chute, the WORD rocket, the recovery chute in phases
// 1-3 (extraction, firing lanyard, lines and risers) and the seat alone. The man
// alone with the canopy on its risers (phases 4-5) is in dynamics.cpp.
#include <algorithm>
#include <cmath>

#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"
#include "sim/forces/elastic_line.hpp"
#include "sim/forces/parachute.hpp"

namespace icarus {

namespace {
constexpr double g_ft_s2 = units::g0_ft_s2;

struct Point {
  Vec3 r, v;  // EFCS position and velocity
};
// A point fixed in a rigid body: r_B + A^T rho, A^T (V + w x rho).
Point body_point(const double* s, const Mat3& A, const Vec3& rho) {
  const Vec3 V(s[0], s[1], s[2]), w(s[3], s[4], s[5]), r(s[10], s[11], s[12]);
  return {r + A.transpose() * rho, A.transpose() * (V + w.cross(rho))};
}
Point particle(const double* p) { return {Vec3(p[0], p[1], p[2]), Vec3(p[3], p[4], p[5])}; }
void particle_rate(double* dp, const Vec3& v, const Vec3& a) {
  dp[0] = v.x(); dp[1] = v.y(); dp[2] = v.z();
  dp[3] = a.x(); dp[4] = a.y(); dp[5] = a.z();
}
}  // namespace

double SeatManDynamics::riser_gap_ft(const double* y) const {
  const double* s = y + layout_.seat;
  const Mat3 A = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  const Point mid = body_point(s, A, sys_.recovery_chute.r_SR_ft);
  return (Vec3(y[layout_.chute], y[layout_.chute + 1], y[layout_.chute + 2]) - mid.r).norm();
}

void SeatManDynamics::deployment(double t, const double* y, double* dy, Outputs* d, Vec3& seat_F_E, Vec3& seat_M,
                                 const AirState& air) const {
  const Vec3& wind = model_.settings.wind_efcs_ft_s;
  const AtmosphereModel atm = model_.settings.atmosphere;
  const bool seat = phase.seat_active && !phase.locked;
  const double* s = y + layout_.seat;
  const Mat3 A_SE = seat ? dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9])) : Mat3::Identity();
  // a force F (EFCS) on the seat/man at body point rho (SMCS)
  auto on_seat = [&](const Vec3& F_E, const Vec3& rho) {
    seat_F_E += F_E;
    seat_M += rho.cross(A_SE * F_E);
  };

  const Point word = phase.word_active ? particle(y + layout_.word) : Point{};
  Vec3 F_word = Vec3::Zero();   // line forces on the WORD
  Vec3 F_chute = Vec3::Zero();  // line forces on the recovery chute (phases 1-2)

  // --- Drogue container (sec. III.D) / drogue chute (III.E) ---------------------------
  if (phase.drogue_active) {
    const Point dc = particle(y + layout_.drogue);
    const double rho = air.density_slug_ft3;
    const Vec3 V_A = dc.v - wind;  // V_ADC (erratum 5: ydot_DC, not ydot_A)
    const auto& dr = sys_.drogue;
    const double k_m = p_[Param::m_DC_scale];  // a test's unknown (1: the file's weights)
    Vec3 a;
    if (!phase.drogue_deployed) {
      // E_C = .5 rho C_DC S_C V_ADC / m_C (the printed E_C omits S_C)
      const double V = V_A.norm();
      const double E_C = 0.5 * rho * dr.container_cd.eval1(V / air.speed_of_sound_ft_s) * dr.container_area_ft2 * V /
                         (k_m * dr.container_mass_slug);
      a = -E_C * V_A - Vec3(0.0, g_ft_s2, 0.0);
    } else {
      // Bridle: to the seat's WORD-drogue attach point before WORD ignition, to the
      // WORD after it; F_SDC = -k_SDC (|r_WRDDC| - l_DCL - l_SLDC) r/|r| when taut.
      const Point anchor = phase.word_active ? word : body_point(s, A_SE, sys_.word.r_SWRDR);
      const ElasticLine bridle{p_[Param::k_SDC], dr.l_DCL_ft + dr.l_SLDC_ft, 0.0};
      const LineState ls = evaluate_line(bridle, anchor.r, dc.r, anchor.v, dc.v);
      if (phase.word_active) F_word -= ls.force_on_B;  // F_DCW = -F_WDC
      else if (seat) on_seat(-ls.force_on_B, sys_.word.r_SWRDR);  // F_DCS = -A_SE F_SDC
      const double tau = std::clamp((t - phase.t_LSDC_s) / phase.t_fDC_s, 0.0, 1.0);
      const parachute::CanopyLoad cl = parachute::canopy_load(dr.D0_ft, dr.k_SQ, dr.coefficients, 1.0, tau, tau >= 1.0,
                                                              phase.t_fDC_s, rho, V_A, dc.r - anchor.r,
                                                              p_[Param::CDS_DC_scale]);
      const double m_DC = k_m * dr.mass_slug;
      a = (cl.force + ls.force_on_B - Vec3(0.0, m_DC * g_ft_s2, 0.0)) / (m_DC + cl.added_mass_slug);
      if (d) {
        d->drogue_tau = tau;
        d->bridle_tension_lbf = ls.tension_lbf;
      }
    }
    particle_rate(dy + layout_.drogue, dc.v, a);
    if (d) {
      d->drogue_r = dc.r;
      d->drogue_v_E = dc.v;
      if (!phase.drogue_deployed) d->bridle_tension_lbf = 0.0;
    }
  }

  // --- WORD lanyard: to the head box while the container is shut (sec. III.F), to the
  // canopy during extraction and firing-lanyard extension (III.G phases 1-2) --------
  const auto& wd = sys_.word;
  if (phase.word_active && !phase.word_lanyard_cut) {
    const ElasticLine lanyard{p_[Param::k_SWRD], wd.l_WRDL_ft, 0.0};
    if (!phase.container_open && seat) {
      const Point box = body_point(s, A_SE, wd.r_SRCC);
      const LineState ls = evaluate_line(lanyard, box.r, word.r, box.v, word.v);
      F_word += ls.force_on_B;                // F_SWRD
      on_seat(-ls.force_on_B, wd.r_SRCC);     // F_WRDS = -A_SE F_SWRD
      if (d) d->lanyard_tension_lbf = ls.tension_lbf;
    } else if (phase.rc_stage == 1 || phase.rc_stage == 2) {
      const Point rc = particle(y + layout_.chute);
      const LineState ls = evaluate_line(lanyard, rc.r, word.r, rc.v, word.v);
      F_word += ls.force_on_B;   // F_RCW
      F_chute -= ls.force_on_B;  // F_WRC = -F_RCW
      if (d) d->lanyard_tension_lbf = ls.tension_lbf;
    } else if (d) {
      d->lanyard_tension_lbf = 0.0;
    }
  }

  // --- WORD rocket (sec. III.F) -----------------------------------------------------------
  if (phase.word_active) {
    const Vec3 V_A = word.v - wind;
    const double V = V_A.norm();
    const double E = 0.5 * air.density_slug_ft3 * wd.cd.eval1(V / air.speed_of_sound_ft_s) * wd.area_ft2 * V;
    Vec3 u = phase.u_WRD_inertia;
    if (phase.word_drogue_mode && phase.drogue_active && phase.drogue_deployed) {
      const Vec3 r = Vec3(y[layout_.drogue], y[layout_.drogue + 1], y[layout_.drogue + 2]) - word.r;  // r_WRDDC
      if (r.norm() > 1e-9) u = r.normalized();
    }
    const double T = wd.thrust_lbf.eval1(t - phase.t_WRDI_s);
    const Vec3 a = (-E * V_A + T * u + F_word) / wd.mass_slug - Vec3(0.0, g_ft_s2, 0.0);
    particle_rate(dy + layout_.word, word.v, a);
    if (d) {
      d->word_r = word.r;
      d->word_v_E = word.v;
      d->word_thrust_lbf = T;
    }
  }

  // --- Recovery chute before separation (sec. III.G phases 1-3) -------------------------
  if (phase.chute_active && phase.rc_stage >= 1 && phase.rc_stage <= 3 && seat) {
    const auto& rc = sys_.recovery_chute;
    const double m_RC = p_[Param::m_RC_scale] * rc.mass_slug;  // a test's unknown (1: the file's weight)
    const Point c = particle(y + layout_.chute);
    const double rho = air.density_slug_ft3;
    const Vec3 V_A = c.v - wind;  // rdot_ARC
    const Point mid = body_point(s, A_SE, rc.r_SR_ft);
    const Vec3 r_RRC = c.r - mid.r;
    const double gap = r_RRC.norm();
    const double C_TP0 = rc.coefficients.values()[0];
    Vec3 a;
    double drag_area = 0.0, tau = 0.0, m_a = 0.0;
    if (phase.rc_stage == 1) {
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
      // Strip-out force opposes the canopy's motion out of the pack; its reaction is on the seat.
      Vec3 F_OSO = Vec3::Zero();
      if (dv.norm() > 1e-9) F_OSO = rc.F_OSO_lbf * std::tanh(dv.norm() / 0.1) * dv.normalized();
      on_seat(F_OSO, rc.r_SRC_ft);
      a = (-mdot * dv - E * V_A + F_chute - F_OSO) / m_x - Vec3(0.0, g_ft_s2, 0.0);
    } else if (phase.rc_stage == 2) {
      // Phase 2, firing-lanyard extension: collapsed canopy, whole mass.
      drag_area = parachute::collapsed_drag_area_ft2(rc.D0_ft, rc.k_SQ, C_TP0);
      const double E = 0.5 * rho * drag_area * V_A.norm();
      a = (-E * V_A + F_chute) / m_RC - Vec3(0.0, g_ft_s2, 0.0);
    } else {
      // Phase 3, suspension lines and risers paying out: the canopy fills from
      // spreader-gun fire, free of the seat until riser stretch.
      tau = std::clamp((t - phase.t_SG_s) / phase.t_fill_s, 0.0, 1.0);
      const parachute::CanopyLoad cl = parachute::canopy_load(rc.D0_ft, rc.k_SQ, rc.coefficients, p_[Param::n_RC],
                                                              tau, false, phase.t_fill_s, rho, V_A, r_RRC,
                                                              p_[Param::CDS_RC_scale]);
      drag_area = cl.drag_area_ft2;
      m_a = cl.added_mass_slug;
      a = (cl.force - Vec3(0.0, m_RC * g_ft_s2, 0.0)) / (m_RC + m_a);
    }
    particle_rate(dy + layout_.chute, c.v, a);
    if (d) {
      d->chute_r = c.r;
      d->chute_v_E = c.v;
      d->chute_airspeed = V_A.norm();
      d->chute_tau = tau;
      d->chute_drag_area_ft2 = drag_area;
      d->chute_alpha_rad = parachute::canopy_alpha_rad(V_A, r_RRC);
      d->chute_added_mass_slug = m_a;
    }
  }

  // --- Seat alone (sec. III.I) ---------------------------------------------------------
  if (phase.seat_alone_active) {
    const double* b = y + layout_.seat_alone;
    const Mat3 A = dcm_from_quaternion(Quat4(b[6], b[7], b[8], b[9]));
    const AirState air_sa = atmosphere(atm, b[11]);  // the seat alone falls away: its own air
    const auto& sa = sys_.seat_alone;
    Wrench w = body_aero_wrench(sa.aero, sa.aero.r_ref, A, b, wind, air_sa, 1.0, p_[Param::CF_SA_scale],
                                p_[Param::CM_SA_scale]);
    w.moment += rate_damping_moment(sa.aero, A, b, wind, air_sa.density_slug_ft3, p_[Param::damp_SA_scale]);
    rigid_body_derivative(sa.mass, b, A, w.force, w.moment, g_ft_s2, dy + layout_.seat_alone);
    if (d) {
      d->sa_r = Vec3(b[10], b[11], b[12]);
      d->A_SAE = A;
      d->sa_v_E = A.transpose() * Vec3(b[0], b[1], b[2]);
      d->sa_accel_g = w.force / (sa.mass.mass_slug * g_ft_s2);
    }
  }
}

}  // namespace icarus
