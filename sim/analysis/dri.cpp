#include "sim/analysis/dri.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace icarus {

DriResult dynamic_response_index(const std::vector<double>& t, const std::vector<double>& a, double h_max) {
  if (t.size() != a.size()) throw std::invalid_argument("DRI: time and acceleration sizes differ");
  DriResult r;
  if (t.size() < 2) return r;
  constexpr double w = dri_omega_rad_s, z = dri_zeta;
  // Work in units of g: d in g/w^2 units would also do; keep d in "g s^2" so that
  // DRI = w^2 max(d). The spine starts in equilibrium under the first sample: a seated
  // occupant carries his 1 g before the handle pull (from rest, a 1 g input alone rings
  // to a DRI of 1.5 and adds that ringing to the catapult's; docs/formulation.md).
  double d = a[0] / (w * w), v = 0.0;
  double dmax = d;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double t0 = t[i], t1 = t[i + 1];
    const double dt = t1 - t0;
    if (dt < 0) throw std::invalid_argument("DRI: times must not decrease");
    if (dt == 0) continue;  // a jump in the input
    const int n = std::max(1, static_cast<int>(std::ceil(dt / h_max)));
    const double h = dt / n;
    const double a0 = a[i], slope = (a[i + 1] - a[i]) / dt;
    auto f = [&](double s, double dd, double vv, double& ddot, double& vdot) {
      ddot = vv;
      vdot = (a0 + slope * s) - 2.0 * z * w * vv - w * w * dd;
    };
    for (int k = 0; k < n; ++k) {
      const double s = k * h;
      double k1d, k1v, k2d, k2v, k3d, k3v, k4d, k4v;
      f(s, d, v, k1d, k1v);
      f(s + 0.5 * h, d + 0.5 * h * k1d, v + 0.5 * h * k1v, k2d, k2v);
      f(s + 0.5 * h, d + 0.5 * h * k2d, v + 0.5 * h * k2v, k3d, k3v);
      f(s + h, d + h * k3d, v + h * k3v, k4d, k4v);
      d += h / 6.0 * (k1d + 2 * k2d + 2 * k3d + k4d);
      v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
      if (d > dmax) {
        dmax = d;
        r.t_peak_s = t0 + s + h;
      }
    }
  }
  r.dri = w * w * dmax;
  return r;
}

}  // namespace icarus
