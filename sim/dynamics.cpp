#include "sim/dynamics.hpp"

#include <algorithm>

#include "sim/core/units.hpp"
#include "sim/simulate.hpp"

namespace icarus {

namespace {
constexpr double g = units::g0_ft_s2;
}  // namespace

const char* guard_event_name(int i) {
  static const char* names[n_guards] = {
      "catapult_separation", "slider_block_1_exit", "slider_block_2_exit", "slider_block_3_exit",
      "slider_block_4_exit", "slider_block_5_exit", "slider_block_6_exit", "dart_start",
      "dart_end", "ground_impact"};
  return names[i];
}

const std::vector<std::string>& known_event_names() {
  static const std::vector<std::string> names = {
      "catapult_ignition",   "catapult_unlock",     "sbr_ignition",        "catapult_separation",
      "slider_block_1_exit", "slider_block_2_exit", "slider_block_3_exit", "slider_block_4_exit",
      "slider_block_5_exit", "slider_block_6_exit", "rail_exit",           "dart_start",
      "sbr_burnout",         "dart_end",            "ground_impact"};
  return names;
}

SeatManDynamics::SeatManDynamics(const Model& m, const ParameterSet& p)
    : model_(m), sys_(m.system), p_(p), nc_(m.carrier.state_size()), n_(nc_ + 13) {}

void SeatManDynamics::evaluate(double t, const double* y, double* dy, Outputs* d) {
  ++evaluations;
  const CarrierKinematics kin = model_.carrier.evaluate(t, y, dy);
  const double* s = y + nc_;
  double* ds = dy + nc_;
  if (phase.locked) {
    std::fill(ds, ds + 13, 0.0);
    if (d) locked_outputs(kin, d);
    return;
  }
  const SeatPose pose = seat_pose(sys_, kin, s);
  const AirState air = atmosphere(model_.settings.atmosphere, s[11]);
  Wrench cat, sbr, slide, aero, dart;
  if (phase.catapult_on) {
    const double tc = t - sys_.t_CI_s, k = p_[Param::T_C_scale];
    cat = catapult_wrench(sys_, k * sys_.catapult_right_lbf.eval1(tc),
                          k * sys_.catapult_left_lbf.eval1(tc));
  }
  if (phase.sbr_on) {
    const double tr = t - p_[Param::t_RI], k = p_[Param::T_R_scale];
    sbr = sbr_wrench(sys_, k * sys_.sbr_right_lbf.eval1(tr), k * sys_.sbr_left_lbf.eval1(tr));
  }
  if (phase.engaged)
    slide = slider_wrench(sys_, pose, kin, s, p_[Param::k_x], p_[Param::k_z], p_[Param::mu_f],
                          phase.engaged);
  const double f = phase.rail_exit ? 1.0 : exposure_fraction(sys_, pose);
  AeroState ast;
  aero = seat_aero_wrench(sys_, pose.A_SE, s, model_.settings.wind_efcs_ft_s, air, f,
                          p_[Param::CF_S_scale], p_[Param::CM_S_scale], d ? &ast : nullptr);
  if (phase.dart_on) dart = dart_wrench(sys_, pose, p_[Param::F_ADART]);
  Wrench total = cat;
  total += sbr;
  total += slide;
  total += aero;
  total += dart;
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

// Guard functions of the state events; inactive guards are left untouched.

void SeatManDynamics::guards(double t, const double* y, double* gv) const {
  const CarrierKinematics kin = model_.carrier.kinematics(t, y);
  const double* s = y + nc_;
  if (phase.locked) return;
  const SeatPose pose = seat_pose(sys_, kin, s);
  if (phase.catapult_on) gv[g_catapult_separation] = rail_travel_ft(sys_, pose) - sys_.catapult_stroke_ft;
  for (int i = 0; i < 6; ++i)
    if (phase.engaged & (1u << i)) {
      const auto& b = sys_.slider_blocks[i];
      gv[g_block_first + i] = pose.rail_end[b.rail].y() - b.r_CSB_ft.y();
    }
  const bool need_dart = !phase.dart_started || phase.dart_on;
  if (need_dart) {
    const double len = dart_line_length_ft(sys_, pose);
    gv[g_dart_start] = len - sys_.dart_l_DLO_ft;
    gv[g_dart_end] = len - sys_.dart_l_DLI_ft;
  }
  gv[g_ground] = s[11] - model_.settings.terrain_elevation_ft;
}


bool SeatManDynamics::guard_active(int i) const {
  if (phase.locked) return false;
  if (i == g_catapult_separation) return phase.catapult_on;
  if (i >= g_block_first && i < g_block_first + 6) return phase.engaged & (1u << (i - g_block_first));
  if (i == g_dart_start) return !phase.dart_started;
  if (i == g_dart_end) return phase.dart_on;
  return true;  // ground
}
// Rising guards fire on - to +, the ground guard on + to -.

void SeatManDynamics::locked_outputs(const CarrierKinematics& k, Outputs* d) const {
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


}  // namespace icarus
