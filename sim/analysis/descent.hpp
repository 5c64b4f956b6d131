#pragma once
// The descent under a full canopy as a test engineer reads it (docs/formulation.md "The
// descent as an engineer reads it"; not in TR-3098, whose full_inflation is the end of
// the fill time k / V): the first output row after full inflation at which the canopy
// is above the body it carries and its lines hold at least that body's weight
// (Summary::canopy_carrying), and the row from which, to the end of the run (at least
// steady_descent_min_s), the descent rate stays within 10 % of the equilibrium rate
// V_e = sqrt(2 W / (rho (C_T S))) at the canopy's drag area there, canopy above, lines
// taut (Summary::steady_descent). The seat path's man and an assembly's payload use it.
#include <limits>

namespace icarus {

struct Summary;

// Shortest run of steady rows before the end for a steady descent to count, s.
inline constexpr double steady_descent_min_s = 1.0;

// One output row after full inflation.
struct DescentRow {
  double t_s = 0.0;
  double canopy_altitude_ft = 0.0, body_altitude_ft = 0.0;
  double line_tension_lbf = 0.0;    // the lines between them, summed
  double body_weight_lbf = 0.0;     // what the lines must carry (the man, the payload)
  double system_weight_lbf = 0.0;   // body and canopy: what the canopy's drag holds
  double drag_area_ft2 = 0.0;       // the canopy's C_T S now
  double density_slug_ft3 = 0.0;    // at the body
  double descent_rate_ft_s = 0.0;   // of the body, positive down
};

class DescentWatch {
 public:
  void update(const DescentRow& row, Summary& sm);
  // At the end of the run: the steady descent, when the last steady run lasted long enough.
  void finish(double t_end_s, Summary& sm) const;

 private:
  // start of the current run of rows in steady descent (NaN: not in one), and its state
  double since_t_s_ = std::numeric_limits<double>::quiet_NaN();
  double since_altitude_ft_ = 0.0, since_rate_ft_s_ = 0.0;
};

}  // namespace icarus
