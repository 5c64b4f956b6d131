#pragma once
// The man alone (TR-3098 sec. III.H): from seat/man separation (or from the start of a
// drop test of the recovery subsystem) a rigid body of his own (MACS = SMCS at
// separation) under the recovery chute's risers, until he reaches the terrain, which
// ends the run. His component (sim/components/man_alone.*) owns his stage, his 13
// states, his channels and his ground witness; the risers' wrench on him is the
// recovery chute's (sim/seat/recovery_chute.*), computed by his seat's sequence.
#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"

namespace icarus {

struct OutsideLoad;

// What one evaluation of the man alone gives his channels and his seat's summary.
struct ManAloneOutputs {
  Vec3 r_E, v_E, V_B, w_B, accel_g, w_dot;  // EFCS position and velocity; MACS velocity, rates, g, rad/s^2
  Mat3 A_ME;
  AeroState aero;
  Wrench aero_w, risers;  // MACS: his aerodynamic force and moment; the risers' on him
  static ManAloneOutputs inactive();  // NaN: not free
};

class ManAloneDynamics {
 public:
  enum class Stage : int { in_seat = 0, free = 1 };
  // His state: a rigid body (u v w p q r lambda0-3 x y z).
  static constexpr int state_size = 13;
  static constexpr const char* body_name = "man alone";

  ManAloneDynamics(const ManAlone& spec, const ParameterSet& p, const Vec3& wind_efcs);

  Stage stage() const { return stage_; }
  void restore(Stage s) { stage_ = s; }
  bool free() const { return stage_ == Stage::free; }  // his slice is integrated
  // m: his 13 states
  static Mat3 A_ME(const double* m) { return dcm_from_quaternion(Quat4(m[6], m[7], m[8], m[9])); }

  // --- reactions -------------------------------------------------------------------------
  // Seat/man separation (sec. III.H): V_M = V_S + w x r_SM, w_M = w_S, the seat's
  // quaternion, r_M = r_S + A^T r_SM (seat: the seat/man's 13 states).
  void separate(double* m, const double* seat, const Mat3& A_SE);
  // A drop or sled test of the recovery subsystem: free from the start (his seat's
  // sequence places him).
  void start_free() { stage_ = Stage::free; }

  // --- forces ------------------------------------------------------------------------------
  // Writes his derivative dm: aerodynamics (erratum 2, 9), rate damping and the loads
  // the assembly's force elements put on his body (`outside`, null: none: his risers,
  // sec. III.G-H, and his harness, docs P-6, and any other line), in the air given (at
  // his C.G.: his seat system's one atmosphere after separation, docs G-3). `risers`:
  // the risers' and harness's share of them (MACS), for his outputs.
  void forces(const double* m, double* dm, const Mat3& A_ME, const Wrench& risers, const AirState& air,
              ManAloneOutputs* d, const OutsideLoad* outside = nullptr) const;
  // His C.G. above the terrain, ft.
  static double height_above_ft(const double* m, double terrain_ft) { return m[11] - terrain_ft; }

 private:
  const ManAlone& man_;
  const ParameterSet& p_;
  Vec3 wind_;
  Stage stage_ = Stage::in_seat;
};

}  // namespace icarus
