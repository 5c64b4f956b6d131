#include "sim/bodies/rigid_body.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/core/units.hpp"

namespace icarus {

Mat3 inertia_tensor(const InertiaProducts& i) {
  Mat3 m;
  m << i.Ixx, -i.Ixy, -i.Ixz, -i.Ixy, i.Iyy, -i.Iyz, -i.Ixz, -i.Iyz, i.Izz;
  return m;
}

MassProperties MassProperties::make(double mass_slug, const Mat3& inertia) {
  MassProperties mp;
  mp.mass_slug = mass_slug;
  mp.inertia = inertia;
  Eigen::LLT<Mat3> llt(inertia);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("inertia tensor is not positive definite");
  mp.inertia_inv = llt.solve(Mat3::Identity());
  return mp;
}

Vec3 angular_acceleration(const MassProperties& mp, const Vec3& w, const Vec3& m) {
  return mp.inertia_inv * (m - w.cross(mp.inertia * w));
}

void rigid_body_derivative(const MassProperties& mp, const double* s, const Mat3& A_BE,
                           const Vec3& F, const Vec3& M, double g, double* ds) {
  const Vec3 V(s[0], s[1], s[2]);
  const Vec3 w(s[3], s[4], s[5]);
  // eq. (9)-(11): Vdot = -w x V - g A_BE e_y + F/m
  const Vec3 Vdot = -w.cross(V) - g * A_BE.col(1) + F / mp.mass_slug;
  const Vec3 wdot = angular_acceleration(mp, w, M);
  const Quat4 q(s[6], s[7], s[8], s[9]);
  const Quat4 qdot = quaternion_rate(q, w);
  const Vec3 rdot = A_BE.transpose() * V;  // [xdot ydot zdot] = A^T [u v w]
  ds[0] = Vdot.x(); ds[1] = Vdot.y(); ds[2] = Vdot.z();
  ds[3] = wdot.x(); ds[4] = wdot.y(); ds[5] = wdot.z();
  ds[6] = qdot[0]; ds[7] = qdot[1]; ds[8] = qdot[2]; ds[9] = qdot[3];
  ds[10] = rdot.x(); ds[11] = rdot.y(); ds[12] = rdot.z();
}

void point_mass_derivative(double m, const double* s, const Vec3& F, double g, double* ds) {
  ds[0] = s[3]; ds[1] = s[4]; ds[2] = s[5];
  ds[3] = F.x() / m;
  ds[4] = F.y() / m - g;
  ds[5] = F.z() / m;
}

Mat3 release_upright(double true_airspeed_ft_s, double altitude_ft, double flight_path_rad, double heading_rad,
                     double* b, Vec3& v_E) {
  const Mat3 A_WE = modified_euler_dcm(heading_rad, flight_path_rad, 0.0);
  const Mat3 A_BE = rot_x(90.0 * units::deg) * A_WE;
  v_E = A_WE.transpose() * Vec3(true_airspeed_ft_s, 0.0, 0.0);
  const Vec3 V = A_BE * v_E;
  const Quat4 q = quaternion_from_dcm(A_BE);
  b[0] = V.x(); b[1] = V.y(); b[2] = V.z();
  b[3] = b[4] = b[5] = 0.0;
  b[6] = q[0]; b[7] = q[1]; b[8] = q[2]; b[9] = q[3];
  b[10] = 0.0; b[11] = altitude_ft; b[12] = 0.0;
  return A_BE;
}

Mat3 turn_point_toward(double* b, const Vec3& point_B, const Vec3& dir_E) {
  const Quat4 q0(b[6], b[7], b[8], b[9]);
  const Mat3 A_BE = dcm_from_quaternion(q0);
  if (point_B.norm() <= 1e-12 || dir_E.norm() <= 1e-12) return A_BE;
  const Vec3 v_E = A_BE.transpose() * Vec3(b[0], b[1], b[2]);
  // R (EFCS) takes the point's present direction onto dir_E; the new body axes are
  // A_BE R^T, so that (A_BE R^T)^T point_B = R A_BE^T point_B lies along dir_E
  const Mat3 R =
      Eigen::Quaterniond::FromTwoVectors(A_BE.transpose() * point_B, dir_E).toRotationMatrix();
  const Mat3 A_new = A_BE * R.transpose();
  const Quat4 q = quaternion_from_dcm(A_new);
  const Vec3 V = A_new * v_E;
  b[0] = V.x(); b[1] = V.y(); b[2] = V.z();
  b[6] = q[0]; b[7] = q[1]; b[8] = q[2]; b[9] = q[3];
  return A_new;
}

bool normalise_quaternion(double* s) {
  double* q = s + RigidBodyState::lambda;
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(qn > 0.0) || std::abs(qn - 1.0) <= 1e-10) return false;
  for (int i = 0; i < 4; ++i) q[i] /= qn;
  return true;
}

}  // namespace icarus
