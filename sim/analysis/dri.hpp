#pragma once
// Dynamic Response Index (MIL-S-9479 spinal model, ../shared/REFERENCE_DATA.md):
//   d'' + 2 zeta w d' + w^2 d = a_up(t),  w = 52.90 rad/s, zeta = 0.224,
//   DRI = w^2 max(d) / g,
// with a_up the headward (up the spine) acceleration of the seat. For the seat/man
// that is -az of SMCS (z_S points down the spine).
#include <vector>

namespace icarus {

struct DriResult {
  double dri = 0.0;      // dimensionless (g)
  double t_peak_s = 0.0; // time of the maximum compression
};

// Samples (t_s[i], a_up_g[i]) joined linearly; integrated by RK4 with sub-steps of at
// most h_max_s (1e-4 s: (w h)^4 ~ 1e-9, far below the 1% of the check values).
// t_s must be increasing (equal consecutive times mark a jump).
DriResult dynamic_response_index(const std::vector<double>& t_s, const std::vector<double>& a_up_g,
                                  double h_max_s = 1e-4);

inline constexpr double dri_omega_rad_s = 52.90;
inline constexpr double dri_zeta = 0.224;

}  // namespace icarus
