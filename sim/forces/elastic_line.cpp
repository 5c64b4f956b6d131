#include "sim/forces/elastic_line.hpp"

#include <algorithm>
#include <cmath>

namespace icarus {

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
