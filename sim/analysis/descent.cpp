#include "sim/analysis/descent.hpp"

#include <cmath>

#include "sim/trajectory.hpp"

namespace icarus {

void DescentWatch::update(const DescentRow& r, Summary& sm) {
  const bool above = r.canopy_altitude_ft > r.body_altitude_ft;
  if (above && r.line_tension_lbf >= r.body_weight_lbf && !sm.canopy_carrying) {
    sm.canopy_carrying = true;
    sm.canopy_carrying_t_s = r.t_s;
    sm.canopy_carrying_altitude_ft = r.body_altitude_ft;
  }
  const double V_e =
      r.drag_area_ft2 > 0.0 ? std::sqrt(2.0 * r.system_weight_lbf / (r.density_slug_ft3 * r.drag_area_ft2)) : 0.0;
  // in a steady descent the lines hold the body's weight less its own drag, swinging
  // about it: taut and below the canopy is the condition there, not a full weight
  const bool steady = above && r.line_tension_lbf > 0.0 && V_e > 0.0 &&
                      std::abs(r.descent_rate_ft_s - V_e) <= 0.1 * V_e;
  if (!steady) {
    since_t_s_ = std::numeric_limits<double>::quiet_NaN();
  } else if (std::isnan(since_t_s_)) {
    since_t_s_ = r.t_s;
    since_altitude_ft_ = r.body_altitude_ft;
    since_rate_ft_s_ = r.descent_rate_ft_s;
  }
}

void DescentWatch::finish(double t_end_s, Summary& sm) const {
  if (!std::isnan(since_t_s_) && t_end_s - since_t_s_ >= steady_descent_min_s) {
    sm.steady_descent = true;
    sm.steady_descent_t_s = since_t_s_;
    sm.steady_descent_altitude_ft = since_altitude_ft_;
    sm.steady_descent_rate_ft_s = since_rate_ft_s_;
  }
}

}  // namespace icarus
