#pragma once
// The harness as a rotational damper about the riser confluence (docs P-6, not in
// TR-3098): the man hangs in a harness, so rotating relative to his risers works the
// harness and dissipates. The moment on the body opposes the part of its rotation
// relative to the riser line that is across the line, M = -c s(T) (w_B - w_L)_perp,
// with w_L = r x (v_C - v_P) / |r|^2 the line's own rate (r from the confluence P to
// the canopy C) and s(T) = T / (T + T_ref) so a slack harness couples nothing. The
// canopy takes the reaction F = -(M x r) / |r|^2, the body -F at the confluence: the
// pair leaves the momentum and the angular momentum of the two bodies unchanged, and
// the power is M . (w_B - w_L) <= 0. c = 0 is the printed model.
#include "sim/core/frames.hpp"

namespace icarus {

struct HarnessLoad {
  Vec3 moment_E = Vec3::Zero();          // on the body, EFCS, about its C.G. without the reaction pair
  Vec3 force_on_canopy_E = Vec3::Zero(); // F; the body takes -F at the confluence
  double power_ftlbf_s = 0.0;            // <= 0
};

// w_body_E: the body's rate in EFCS; p/v_conf: the confluence point and its velocity;
// r/v_canopy: the canopy's; tension_lbf: the risers' total, T_ref: its scale.
HarnessLoad harness_load(double damping_ftlbf_s, const Vec3& w_body_E, const Vec3& p_conf_E, const Vec3& v_conf_E,
                         const Vec3& r_canopy_E, const Vec3& v_canopy_E, double tension_lbf, double reference_tension_lbf);

}  // namespace icarus
