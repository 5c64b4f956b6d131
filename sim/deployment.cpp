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

  // --- Drogue container (sec. III.D) / drogue chute (III.E): sim/seat/drogue.cpp -----
  // Its bridle runs to the seat's WORD-drogue attach point before WORD ignition, to the
  // WORD after it.
  if (drogue_.out()) {
    const Point anchor = phase.word_active ? word : body_point(s, A_SE, sys_.word.r_SWRDR);
    const Vec3 on_anchor = drogue_.forces(t, y, dy, anchor, air, d);
    if (drogue_.line_stretched()) {
      if (phase.word_active) F_word += on_anchor;              // F_DCW = -F_WDC
      else if (seat) on_seat(on_anchor, sys_.word.r_SWRDR);    // F_DCS = -A_SE F_SDC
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
    if (phase.word_drogue_mode && drogue_.line_stretched()) {
      const Vec3 r = drogue_.position(y) - word.r;  // r_WRDDC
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
