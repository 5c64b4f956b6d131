// Deployment bodies of TR-3098 sec. III.D-G and III.I, before seat/man separation:
// the drogue container / drogue chute, the WORD rocket and its lanyard, and the seat
// alone. The recovery chute's phases 1-5 are sim/seat/recovery_chute.cpp, called here
// (phases 1-3, on the seat) and from the man alone (phases 3-5, on his risers).
#include <algorithm>
#include <cmath>

#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"
#include "sim/forces/elastic_line.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

namespace {
constexpr double g_ft_s2 = units::g0_ft_s2;
using seat::body_point;
using seat::particle;
using seat::particle_rate;
using seat::Point;
}  // namespace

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
    } else if (chute_.on_lanyard()) {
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

  // --- Recovery chute before separation (sec. III.G phases 1-3: sim/seat/recovery_chute.cpp)
  if (chute_.out() && chute_.before_separation() && seat)
    chute_.before_separation_forces(t, y, dy, s, A_SE, F_chute, air, seat_F_E, seat_M, d);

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
