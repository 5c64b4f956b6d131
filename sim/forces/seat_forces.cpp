#include "sim/forces/seat_forces.hpp"

#include <algorithm>
#include <cmath>

#include "sim/core/units.hpp"

namespace icarus {

SeatPose seat_pose(const SeatSystem& sys, const CarrierKinematics& k, const double* s) {
  SeatPose p;
  p.A_SE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  p.D_CE = sys.D_CA * k.A_AE;
  p.D_SC = p.A_SE * p.D_CE.transpose();
  // r_CS = r_CA - D_CE (r_A - r_S)
  p.r_CS = sys.r_CA_ft - p.D_CE * (k.r_A - Vec3(s[10], s[11], s[12]));
  // r_CRRE = r_CS + D_SC^T r_SRRE
  p.rail_end[0] = p.r_CS + p.D_SC.transpose() * sys.r_SRRE;
  p.rail_end[1] = p.r_CS + p.D_SC.transpose() * sys.r_SLRE;
  p.rail_dir = -p.D_SC.row(2).transpose();  // -z_S in CCS
  return p;
}

double rail_travel_ft(const SeatSystem& sys, const SeatPose& pose) {
  return 0.5 * ((pose.rail_end[0].y() - sys.y_CRREO) + (pose.rail_end[1].y() - sys.y_CLREO));
}

Wrench catapult_wrench(const SeatSystem& sys, double TR, double TL) {
  const Vec3 FR(0.0, 0.0, -TR), FL(0.0, 0.0, -TL);
  return {FR + FL, sys.r_SRCMA.cross(FR) + sys.r_SLCMA.cross(FL)};
}

Wrench sbr_wrench(const SeatSystem& sys, double TR, double TL) {
  const Vec3 FR = TR * sys.u_RR, FL = TL * sys.u_LR;
  return {FR + FL, sys.r_SRSBR.cross(FR) + sys.r_SLSBR.cross(FL)};
}

Wrench slider_wrench(const SeatSystem& sys, const SeatPose& pose, const CarrierKinematics& k,
                     const double* s, double k_x, double k_z, double mu_f, double c_SB, unsigned engaged,
                     Vec3* block_force_C) {
  Vec3 F_C = Vec3::Zero(), M_C = Vec3::Zero();
  // For friction: the sliding velocity of the rail past each block along y_C is the
  // seat contact point velocity minus the block velocity. In CCS components:
  // v_rel = (V_S - V_A) + w_S x (P - r_CS) - w_A x (P - r_CA), with the C.G.
  // velocities and rates rotated into CCS once per evaluation.
  Vec3 dV_C = Vec3::Zero(), wS_C = Vec3::Zero(), wA_C = Vec3::Zero();
  if (mu_f > 0.0 || c_SB > 0.0) {
    const Vec3 V_S(s[0], s[1], s[2]), w_S(s[3], s[4], s[5]);
    dV_C = pose.D_SC.transpose() * V_S - sys.D_CA * k.V_A;
    wS_C = pose.D_SC.transpose() * w_S;
    wA_C = sys.D_CA * k.omega_A;
  }
  for (int i = 0; i < 6; ++i) {
    if (block_force_C) block_force_C[i].setZero();
    if (!(engaged & (1u << i))) continue;
    const SliderBlock& b = sys.slider_blocks[i];
    const Vec3& re = pose.rail_end[b.rail];
    // Contact point: the point of the rail line at the block's height y_CSBi
    // (eq. 16 with z_REi = (y_CRRE - y_CSBi)/d_SC32 written along the rail direction).
    const double along = (b.r_CSB_ft.y() - re.y()) / pose.rail_dir.y();
    const Vec3 contact = re + along * pose.rail_dir;
    const Vec3 d = contact - b.r_CSB_ft;  // Delta r_SBi = (dx, 0, dz)
    double Fx = -k_x * d.x(), Fz = -k_z * d.z();
    double fr = 0.0;
    if (mu_f > 0.0 || c_SB > 0.0) {
      // velocity of the seat's contact point relative to the block (CCS):
      // (V_S - V_A) + w_S x (P - r_CS) - w_A x (P - r_CA)
      const Vec3 rS = contact - pose.r_CS, rA = contact - sys.r_CA_ft;
      const Vec3 v_rel = dV_C + wS_C.cross(rS) - wA_C.cross(rA);
      if (c_SB > 0.0) {
        // docs P-2 (not in TR-3098): a dashpot beside each block's springs, so the
        // seat does not ring on its rails at the blocks' natural frequency
        Fx -= c_SB * v_rel.x();
        Fz -= c_SB * v_rel.z();
      }
      // The report's fr = -mu sqrt(Fx^2 + Fz^2) assumes upward sliding; tanh keeps
      // its sign right at rest and the right-hand side smooth (docs C-4).
      if (mu_f > 0.0) fr = -mu_f * std::sqrt(Fx * Fx + Fz * Fz) * std::tanh(v_rel.y() / sys.friction_velocity_ft_s);
    }
    const Vec3 Fi(Fx, fr, Fz);
    if (block_force_C) block_force_C[i] = Fi;
    F_C += Fi;
    M_C += (contact - pose.r_CS).cross(Fi);  // r_SSBi x F_SBi, in CCS
  }
  return {pose.D_SC * F_C, pose.D_SC * M_C};
}

double exposure_fraction(const SeatSystem& sys, const SeatPose& pose) {
  const double y_top = sys.slider_blocks[2].r_CSB_ft.y();  // y_CSB3
  const double f = (pose.rail_end[0].y() - sys.y_CRREO) / (y_top - sys.y_CRREO);
  return std::clamp(f, 0.0, 1.0);
}

Wrench body_aero_wrench(const BodyAero& aero, const Vec3& r_first_exposure, const Mat3& A_BE,
                        const double* s, const Vec3& wind, const AirState& air, double f, double kF,
                        double kM, AeroState* out) {
  // (u_A, v_A, w_A) = (u, v, w) - A_BE (w_x, 0, w_z)
  const Vec3 Vrel = Vec3(s[0], s[1], s[2]) - A_BE * wind;
  const double V = Vrel.norm();
  AeroState st;
  st.exposure = f;
  st.airspeed_ft_s = V;
  st.mach = V / air.speed_of_sound_ft_s;
  st.qbar_psf = 0.5 * air.density_slug_ft3 * V * V;
  Wrench w;
  if (V > 1e-9) {
    double alpha = std::atan2(Vrel.z(), Vrel.x());  // 0 <= alpha < 2 pi
    if (alpha < 0) alpha += 2.0 * units::pi;
    const double beta = std::asin(std::clamp(Vrel.y() / V, -1.0, 1.0));
    st.alpha_rad = alpha;
    st.beta_rad = beta;
    if (f > 0.0 && !aero.coefficients.empty()) {
      const double x[3] = {alpha / units::deg, beta / units::deg, st.mach};
      double c[6];
      aero.coefficients.eval(x, c);
      const Vec3 CF = kF * Vec3(c[0], c[1], c[2]);
      const Vec3 CM = kM * Vec3(c[3], c[4], c[5]);
      const double qS = st.qbar_psf * f * aero.area_ft2;  // S scaled by exposure
      const double b = f * aero.length_ft;                // b scaled by exposure
      // Centre of pressure moves from the first-exposed point to its full-out
      // position (docs/formulation.md C-5b on the printed shift term).
      const Vec3 r_cp = f * aero.r_ref + (1.0 - f) * r_first_exposure;
      w.force = qS * CF;
      w.moment = qS * (r_cp.cross(CF) + b * CM);
    }
  }
  if (out) *out = st;
  return w;
}

Vec3 rate_damping_moment(const BodyAero& aero, const Mat3& A_BE, const double* s, const Vec3& wind, double rho,
                         double scale) {
  if (scale == 0.0 || aero.rate_damping.isZero()) return Vec3::Zero();
  // M_i = -qbar S b (b / 2V) C_i w_i = -(rho / 4) V S b^2 C_i w_i (docs P-3)
  const double V = (Vec3(s[0], s[1], s[2]) - A_BE * wind).norm();
  const Vec3 w(s[3], s[4], s[5]);
  return -0.25 * rho * V * aero.area_ft2 * aero.length_ft * aero.length_ft * scale *
         aero.rate_damping.cwiseProduct(w);
}

Wrench seat_aero_wrench(const SeatSystem& sys, const Mat3& A_SE, const double* s, const Vec3& wind,
                        const AirState& air, double f, double kF, double kM, AeroState* out) {
  return body_aero_wrench(sys.seat_man_aero, sys.r_SRC, A_SE, s, wind, air, f, kF, kM, out);
}

double dart_line_length_ft(const SeatSystem& sys, const SeatPose& pose) {
  const Vec3 r = pose.D_SC * (sys.r_CRDL_ft - pose.r_CS) - sys.r_SRCP;
  const Vec3 l = pose.D_SC * (sys.r_CLDL_ft - pose.r_CS) - sys.r_SLCP;
  return 0.5 * (r.norm() + l.norm());
}

Wrench dart_wrench(const SeatSystem& sys, const SeatPose& pose, double F) {
  // r_RCPC = D_SC (r_CRDL - r_CS) - r_SRCP; F_RD = F_ADART/2 r_RCPC/|r_RCPC|
  const Vec3 r = pose.D_SC * (sys.r_CRDL_ft - pose.r_CS) - sys.r_SRCP;
  const Vec3 l = pose.D_SC * (sys.r_CLDL_ft - pose.r_CS) - sys.r_SLCP;
  const Vec3 FR = 0.5 * F * r.normalized();
  const Vec3 FL = 0.5 * F * l.normalized();
  return {FR + FL, sys.r_SRCP.cross(FR) + sys.r_SLCP.cross(FL)};
}

}  // namespace icarus
