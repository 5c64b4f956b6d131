#include "sim/seat/seat_man_body.hpp"
#include "sim/seat/channels.hpp"

#include <fmt/format.h>
#include <limits>

#include "sim/core/units.hpp"
#include "sim/seat/outputs.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

Outputs Outputs::inactive() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 v = Vec3::Constant(nan);
  Outputs o;
  o.r_S = o.v_E = o.V_S = o.w_S = o.accel_g = v;
  o.w_dot_S = v;
  o.A_SE = Mat3::Constant(nan);
  o.aero = AeroState{nan, nan, nan, nan, nan, nan};
  o.rail_travel = nan;
  for (Wrench* w : {&o.catapult, &o.sbr, &o.slider, &o.aero_w, &o.dart, &o.aps, &o.total})
    *w = Wrench{v, v};
  return o;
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
}  // namespace

SeatManBodyDynamics::SeatManBodyDynamics(const Model& m, const ParameterSet& p, int slice)
    : model_(m), sys_(m.system), p_(p), slice_(slice) {}

void SeatManBodyDynamics::declare_witnesses(SeatWitnessTable& table) {
  table.event(&w_.catapult_separation, "catapult_separation", Crossing::rising);
  for (int i = 0; i < 6; ++i) table.event(&w_.block_exit[i], fmt::format("slider_block_{}_exit", i + 1), Crossing::rising);
  table.event(&w_.dart_start, "dart_start", Crossing::rising);
  table.event(&w_.dart_end, "dart_end", Crossing::rising);
  table.event(&w_.ground, "ground_impact", Crossing::falling);
}

int SeatManBodyDynamics::block_of(int i) const {
  for (int b = 0; b < 6; ++b)
    if (w_.block_exit[b] == i) return b;
  return -1;
}

void SeatManBodyDynamics::start_absent() {
  s_.stage = Stage::absent;
  s_.engaged = 0u;
}

void SeatManBodyDynamics::start_free() {
  s_.stage = Stage::free;
  s_.engaged = 0u;
  s_.dart_started = true;
}

void SeatManBodyDynamics::unlock(const CarrierKinematics& kin, double* seat) {
  s_.stage = Stage::on_rails;
  s_.catapult_on = true;
  locked_seat_state(sys_, kin, seat);
}

bool SeatManBodyDynamics::block_exit(int i) {
  s_.engaged &= ~(1u << i);
  if (s_.engaged != 0u) return false;
  s_.stage = Stage::free;
  return true;
}

void SeatManBodyDynamics::forces(double t, const CarrierInstant& carrier, const double* y, double* dy, Outputs* d,
                                 const Vec3& extra_F_E, const Vec3& extra_M, const AirState& air) const {
  const double* s = y + slice_;
  double* ds = dy + slice_;
  if (locked()) {
    if (d) locked_outputs(carrier.kinematics(), d);
    return;
  }
  // The carrier and the rails' geometry while the seat is on them or its DART pulls
  // (and for the outputs: rail travel, the carrier as the seat sees it); off them the
  // right-hand side needs only the seat's attitude.
  const bool rails = !rail_exit() || s_.dart_on || d;
  static const CarrierKinematics unused{};
  const CarrierKinematics& kin = rails ? carrier.kinematics() : unused;
  SeatPose pose;
  if (rails) pose = seat_pose(sys_, kin, s);
  else pose.A_SE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  Wrench cat, sbr, slide, aero, dart;
  if (s_.catapult_on) {  // sec. III.B: T_C(t - t_CI), each tube
    const double tc = t - (sys_.t_handle_pull_s + sys_.t_CI_s), k = p_[Param::T_C_scale];
    cat = catapult_wrench(sys_, k * sys_.catapult_right_lbf.eval1(tc), k * sys_.catapult_left_lbf.eval1(tc));
  }
  if (s_.sbr_on) {  // the sustainer rocket from t_RI
    const double tr = t - (sys_.t_handle_pull_s + p_[Param::t_RI]), k = p_[Param::T_R_scale];
    sbr = sbr_wrench(sys_, k * sys_.sbr_right_lbf.eval1(tr), k * sys_.sbr_left_lbf.eval1(tr));
  }
  if (s_.engaged)
    slide = slider_wrench(sys_, pose, kin, s, p_[Param::k_x], p_[Param::k_z], p_[Param::mu_f], p_[Param::c_SB],
                          s_.engaged);
  const double f = rail_exit() ? 1.0 : exposure_fraction(sys_, pose);
  AeroState ast;
  aero = seat_aero_wrench(sys_, pose.A_SE, s, model_.settings.wind_efcs_ft_s, air, f, p_[Param::CF_S_scale],
                          p_[Param::CM_S_scale], d ? &ast : nullptr);
  // docs P-3: its rate damping, on the part of it out in the air (f)
  aero.moment += f * rate_damping_moment(sys_.seat_man_aero, pose.A_SE, s, model_.settings.wind_efcs_ft_s,
                                         air.density_slug_ft3, p_[Param::damp_S_scale]);
  if (s_.dart_on) dart = dart_wrench(sys_, pose, p_[Param::F_ADART]);
  Wrench total = cat;
  total += sbr;
  total += slide;
  total += aero;
  total += dart;
  total += Wrench{pose.A_SE * extra_F_E, extra_M};  // drogue bridle, WORD lanyard, strip-out
  rigid_body_derivative(sys_.seat_man, s, pose.A_SE, total.force, total.moment, g, ds);
  if (d) {
    d->kin = kin;
    d->A_SE = pose.A_SE;
    d->r_S = Vec3(s[10], s[11], s[12]);
    d->V_S = Vec3(s[0], s[1], s[2]);
    d->w_S = Vec3(s[3], s[4], s[5]);
    d->v_E = pose.A_SE.transpose() * d->V_S;
    d->accel_g = total.force / (sys_.seat_man.mass_slug * g);
    d->aero = ast;
    d->rail_travel = rail_travel_ft(sys_, pose);
    d->catapult = cat; d->sbr = sbr; d->slider = slide; d->aero_w = aero; d->dart = dart;
    d->aps = Wrench{};
    d->total = total;
    d->carrier_speed = kin.V_A.norm();
  }
}

void SeatManBodyDynamics::guards(double, const double* y, const CarrierKinematics* kin, double* gv) const {
  if (!moving()) return;
  const double* s = y + slice_;
  gv[w_.ground] = s[11] - model_.settings.terrain_elevation_ft;
  if (!guards_need_carrier()) return;  // off the rails, the DART done: the ground alone
  const SeatPose pose = seat_pose(sys_, *kin, s);
  if (s_.catapult_on) gv[w_.catapult_separation] = rail_travel_ft(sys_, pose) - sys_.catapult_stroke_ft;
  for (int i = 0; i < 6; ++i)
    if (s_.engaged & (1u << i)) {
      const auto& b = sys_.slider_blocks[i];
      gv[w_.block_exit[i]] = pose.rail_end[b.rail].y() - b.r_CSB_ft.y();
    }
  const bool need_dart = !s_.dart_started || s_.dart_on;
  if (need_dart) {
    const double len = dart_line_length_ft(sys_, pose);
    gv[w_.dart_start] = len - sys_.dart_l_DLO_ft;
    gv[w_.dart_end] = len - sys_.dart_l_DLI_ft;
  }
}

bool SeatManBodyDynamics::guard_active(int i) const {
  if (!moving()) return false;
  if (i == w_.catapult_separation) return s_.catapult_on;
  if (const int b = block_of(i); b >= 0) return s_.engaged & (1u << b);
  if (i == w_.dart_start) return !s_.dart_started;
  if (i == w_.dart_end) return s_.dart_on;
  return i == w_.ground;
}

void SeatManBodyDynamics::locked_outputs(const CarrierKinematics& k, Outputs* d) const {
  double s[13];
  locked_seat_state(sys_, k, s);
  const Mat3 D_AS = sys_.D_CA.transpose() * sys_.D_SC0.transpose();
  const Vec3 r_AS = sys_.r_AC_ft + sys_.D_CA.transpose() * sys_.r_CS0_ft;
  // Specific force at the seat point: f = a_A + w x (w x r_AS) - gravity, APCS
  // (w_dot x r_AS neglected as in the report); F_APS = m_S D_AS^T f. The report's
  // sign of the centripetal term is inconsistent with its own n (docs A-3).
  const Vec3 f = k.accel_A + k.omega_A.cross(k.omega_A.cross(r_AS)) - k.A_AE * Vec3(0.0, -g, 0.0);
  const Vec3 f_S = D_AS.transpose() * f;
  d->kin = k;
  d->A_SE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  d->r_S = Vec3(s[10], s[11], s[12]);
  d->V_S = Vec3(s[0], s[1], s[2]);
  d->w_S = Vec3(s[3], s[4], s[5]);
  d->v_E = d->A_SE.transpose() * d->V_S;
  d->accel_g = f_S / g;
  d->aero = AeroState{};
  d->aero.exposure = 0.0;
  d->rail_travel = 0.0;
  d->catapult = d->sbr = d->slider = d->aero_w = d->dart = Wrench{};
  d->aps = Wrench{sys_.seat_man.mass_slug * f_S, Vec3::Zero()};
  d->total = d->aps;
  d->carrier_speed = k.V_A.norm();
}

// Its channels (sim/seat/channels.hpp): the seat/man's state, aerodynamics and rail
// travel; the carrier as the seat sees it (where every record has had its columns);
// the force elements acting on it and their total moment.
void SeatManBodyDynamics::declare_channels(SeatChannelTable& table) {
  using D = const Outputs&;
  table.body("seat", true);
  table.add3("seat.", "x", "y", "z", "ft", [](D d, double* o) { put3(o, d.r_S); });
  table.add3("seat.", "xdot", "ydot", "zdot", "ft/s", [](D d, double* o) { put3(o, d.v_E); });
  table.add3("seat.", "u", "v", "w", "ft/s", [](D d, double* o) { put3(o, d.V_S); });
  table.add3("seat.", "p", "q", "r", "deg/s", [](D d, double* o) { put3(o, d.w_S / units::deg); });
  table.add3("seat.", "psi", "theta", "phi", "deg", [](D d, double* o) { put3(o, euler_output_deg(d.A_SE)); });
  table.add3("seat.", "ax", "ay", "az", "g", [](D d, double* o) { put3(o, d.accel_g); });
  table.add3("seat.", "pdot", "qdot", "rdot", "deg/s^2", [](D d, double* o) { put3(o, d.w_dot_S / units::deg); });
  table.add("seat.airspeed", "ft/s", [](D d, double* o) { *o = d.aero.airspeed_ft_s; });
  table.add("seat.mach", "-", [](D d, double* o) { *o = d.aero.mach; });
  table.add("seat.qbar", "psf", [](D d, double* o) { *o = d.aero.qbar_psf; });
  table.add("seat.alpha", "deg", [](D d, double* o) { *o = d.aero.alpha_rad / units::deg; });
  table.add("seat.beta", "deg", [](D d, double* o) { *o = d.aero.beta_rad / units::deg; });
  table.add("seat.exposure", "-", [](D d, double* o) { *o = d.aero.exposure; });
  table.add("seat.rail_travel", "ft", [](D d, double* o) { *o = d.rail_travel; });
  table.add3("carrier.", "x", "y", "z", "ft", [](D d, double* o) { put3(o, d.kin.r_A); });
  table.add("carrier.speed", "ft/s", [](D d, double* o) { *o = d.carrier_speed; });
  // APCS attitude (A_AE)
  table.add3("carrier.", "psi", "theta", "phi", "deg", [](D d, double* o) { put3(o, euler_output_deg(d.kin.A_AE)); });
  table.add3("force.catapult.", "x", "y", "z", "lbf", [](D d, double* o) { put3(o, d.catapult.force); });
  table.add3("force.sbr.", "x", "y", "z", "lbf", [](D d, double* o) { put3(o, d.sbr.force); });
  table.add3("force.slider.", "x", "y", "z", "lbf", [](D d, double* o) { put3(o, d.slider.force); });
  table.add3("force.aero.", "x", "y", "z", "lbf", [](D d, double* o) { put3(o, d.aero_w.force); });
  table.add3("force.dart.", "x", "y", "z", "lbf", [](D d, double* o) { put3(o, d.dart.force); });
  table.add3("force.aps.", "x", "y", "z", "lbf", [](D d, double* o) { put3(o, d.aps.force); });
  table.add3("moment.total.", "l", "m", "n", "ft*lbf", [](D d, double* o) { put3(o, d.total.moment); });
}

}  // namespace icarus
