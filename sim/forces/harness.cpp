#include "sim/forces/harness.hpp"

namespace icarus {

HarnessLoad harness_load(double c, const Vec3& w_body_E, const Vec3& p_conf_E, const Vec3& v_conf_E,
                         const Vec3& r_canopy_E, const Vec3& v_canopy_E, double tension_lbf, double T_ref) {
  HarnessLoad h;
  const Vec3 r = r_canopy_E - p_conf_E;
  const double r2 = r.squaredNorm();
  if (c <= 0.0 || tension_lbf <= 0.0 || !(r2 > 1e-12)) return h;
  const double s = tension_lbf / (tension_lbf + T_ref);
  const Vec3 w_line = r.cross(v_canopy_E - v_conf_E) / r2;
  const Vec3 rel = w_body_E - w_line;
  const Vec3 rel_perp = rel - r * (r.dot(rel) / r2);
  h.moment_E = -c * s * rel_perp;
  h.force_on_canopy_E = -h.moment_E.cross(r) / r2;
  h.power_ftlbf_s = h.moment_E.dot(rel);
  return h;
}

}  // namespace icarus
