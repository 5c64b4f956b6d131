#include "sim/core/frames.hpp"

#include "sim/core/units.hpp"

#include <algorithm>
#include <cmath>

namespace icarus {

Mat3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << 1, 0, 0, 0, c, s, 0, -s, c;
  return m;
}
Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, 0, -s, 0, 1, 0, s, 0, c;
  return m;
}
Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

Mat3 modified_euler_dcm(double psi, double theta, double phi) {
  // Written out as printed for A_WE / D_CA / D_SC (with the OCR typo
  // "S psi S psi" in D_SC's (2,1) element read as "S phi S psi"); equal to
  // rot_x(phi) * rot_z(theta) * rot_y(-psi), which tests/test_frames.cpp checks.
  const double cps = std::cos(psi), sps = std::sin(psi);
  const double cth = std::cos(theta), sth = std::sin(theta);
  const double cph = std::cos(phi), sph = std::sin(phi);
  Mat3 m;
  m << cps * cth, sth, cth * sps,
      -sph * sps - cph * cps * sth, cph * cth, sph * cps - cph * sps * sth,
      -cph * sps + sph * cps * sth, -sph * cth, cph * cps + sph * sps * sth;
  return m;
}

ModifiedEuler modified_euler_angles(const Mat3& a) {
  constexpr double two_pi = 6.283185307179586;
  ModifiedEuler e{};
  e.theta = std::asin(std::clamp(a(0, 1), -1.0, 1.0));
  e.phi = std::atan2(-a(2, 1), a(1, 1));
  e.psi = std::atan2(a(0, 2), a(0, 0));
  if (e.phi < 0) e.phi += two_pi;
  if (e.psi < 0) e.psi += two_pi;
  return e;
}

Mat3 dcm_from_quaternion(const Quat4& qin) {
  const Quat4 q = qin / qin.norm();
  const double l0 = q[0], l1 = q[1], l2 = q[2], l3 = q[3];
  Mat3 a;
  a << 2 * (l0 * l0 + l1 * l1) - 1, 2 * (l1 * l2 + l0 * l3), 2 * (l1 * l3 - l0 * l2),
      2 * (l1 * l2 - l0 * l3), 2 * (l0 * l0 + l2 * l2) - 1, 2 * (l2 * l3 + l0 * l1),
      2 * (l1 * l3 + l0 * l2), 2 * (l2 * l3 - l0 * l1), 2 * (l0 * l0 + l3 * l3) - 1;
  return a;
}

Quat4 quaternion_from_dcm(const Mat3& a) {
  // The report's A_SE equals the transpose of Eigen's active rotation matrix of the
  // quaternion (w, x, y, z) = (l0, l1, l2, l3); let Eigen do the robust extraction
  // (Shepperd's method) instead of the report's half-angle products.
  const Eigen::Matrix3d r = a.transpose();
  Eigen::Quaterniond q(r);
  q.normalize();
  Quat4 out(q.w(), q.x(), q.y(), q.z());
  if (out[0] < 0) out = -out;
  return out;
}

Quat4 quaternion_rate(const Quat4& q, const Vec3& w) {
  const double p = w.x(), qq = w.y(), r = w.z();
  Eigen::Matrix4d omega;
  omega << 0, p, qq, r,
      -p, 0, -r, qq,
      -qq, r, 0, -p,
      -r, -qq, p, 0;
  return -0.5 * omega * q;
}

Vec3 euler_output_deg(const Mat3& a) {
  const ModifiedEuler e = modified_euler_angles(a);
  auto wrap = [](double x) { return x > units::pi ? x - 2.0 * units::pi : x; };
  return Vec3(wrap(e.psi), e.theta, wrap(e.phi)) / units::deg;
}

}  // namespace icarus
