#pragma once
// Direction cosine matrices, modified Euler angles and quaternions of TR-3098.
// See docs/frames.md for every coordinate system and docs/formulation.md for the
// equations. All matrices map components from the "from" frame into the "to" frame
// (A_SE maps EFCS components to SMCS components).
#include <Eigen/Dense>

namespace icarus {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat4 = Eigen::Vector4d;  // (lambda0, lambda1, lambda2, lambda3), scalar first

// Modified Euler angles (TR-3098 sec. III.A, matrices A_WE, D_CA, D_SC):
// psi = a NEGATIVE rotation about y, then theta about the new z, then phi about
// the new x. Returns the matrix mapping parent components to child components.
Mat3 modified_euler_dcm(double psi, double theta, double phi);

struct ModifiedEuler {
  double psi;    // rad, [0, 2pi)
  double theta;  // rad, [-pi/2, pi/2]
  double phi;    // rad, [0, 2pi)
};
// Inverse of modified_euler_dcm (sec. III.B, corrected copy: theta = asin(a12),
// phi = atan2(-a32, a22), psi = atan2(a13, a11)).
ModifiedEuler modified_euler_angles(const Mat3& a);
// The output channels' convention (psi, theta, phi in deg): psi and phi in (-180, 180],
// so a body at zero heading does not jump between 0 and 360 (the report's [0, 360)
// range is kept internally).
Vec3 euler_output_deg(const Mat3& a);

// A_SE(lambda) of sec. III.B. The quaternion need not be unit: the matrix is built
// from lambda/|lambda| so a drifting norm never scales vectors.
Mat3 dcm_from_quaternion(const Quat4& q);
// Quaternion (lambda0 >= 0) whose dcm_from_quaternion equals the rotation a.
Quat4 quaternion_from_dcm(const Mat3& a);
// lambda_dot = -1/2 * Omega(p, q, r) * lambda (sec. III.B), omega in body axes.
Quat4 quaternion_rate(const Quat4& q, const Vec3& omega_body);

// Elementary passive rotations (components in the rotated frame).
Mat3 rot_x(double a);
Mat3 rot_y(double a);
Mat3 rot_z(double a);

inline Mat3 skew(const Vec3& w) {
  Mat3 s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

}  // namespace icarus
