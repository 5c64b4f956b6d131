#include "sim/forces/elastic_line.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace icarus {

double trail_at_line_stretch_ft(const Vec3& m, const Vec3& u, const std::vector<Vec3>& a, const std::vector<double>& L) {
  // |d_i - s u|^2 = L_i^2 with d_i = m - a_i: s_i = d_i.u + sqrt((d_i.u)^2 - |d_i|^2 + L_i^2)
  double s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec3 d = m - a[i];
    const double du = d.dot(u), disc = du * du - d.squaredNorm() + L[i] * L[i];
    if (disc < 0.0)
      throw std::invalid_argument("a line's attachment point is farther than its length from the trailing line");
    s = std::min(s, du + std::sqrt(disc));
  }
  return s;
}

LineState evaluate_line(const ElasticLine& line, const Vec3& pA, const Vec3& pB, const Vec3& vA, const Vec3& vB) {
  LineState s;
  const Vec3 d = pB - pA;
  s.length_ft = d.norm();
  const double stretch = s.length_ft - line.free_length_ft;
  if (stretch <= 0.0 || s.length_ft == 0.0) return s;
  const Vec3 u = d / s.length_ft;
  const double rate = u.dot(vB - vA);
  double elastic = line.stiffness_lbf_ft * stretch;
  if (line.hysteresis > 0.0) elastic *= 1.0 + line.hysteresis * std::tanh(rate / line.hysteresis_velocity_ft_s);
  s.tension_lbf = std::max(0.0, elastic + line.damping_lbf_s_ft * rate);
  s.force_on_B = -s.tension_lbf * u;
  s.stored_energy_ftlbf = 0.5 * line.stiffness_lbf_ft * stretch * stretch;
  s.power_ftlbf_s = s.force_on_B.dot(vB) - s.force_on_B.dot(vA);
  return s;
}

}  // namespace icarus
