#pragma once
// The man alone (TR-3098 sec. III.H) as a unit of its own: from seat/man separation (or
// from the start of a drop test of the recovery subsystem) a rigid body of its own
// (MACS = SMCS at separation) under the recovery chute's risers, until he reaches the
// terrain, which ends the run. It owns its stage and its 13-state slice; the risers'
// wrench on him is the recovery chute's (sim/seat/recovery_chute.*).
#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"
#include "sim/seat/witnesses.hpp"

namespace icarus {

class SeatChannelTable;

struct Outputs;
struct OutsideLoad;

class ManAloneDynamics {
 public:
  enum class Stage : int { in_seat = 0, free = 1 };
  // Its slice of the seat system's state: a rigid body (u v w p q r lambda0-3 x y z).
  static constexpr int state_size = 13;
  static constexpr const char* body_name = "man alone";
  // its output channels, declared once (sim/seat/channels.hpp)
  static void declare_channels(SeatChannelTable& table);
  struct Witnesses {
    int ground = -1;  // his C.G. reaches the terrain
  };
  void declare_witnesses(SeatWitnessTable& table) { table.event(&w_.ground, "ground_impact", Crossing::falling); }
  const Witnesses& witnesses() const { return w_; }

  ManAloneDynamics(const ManAlone& spec, const ParameterSet& p, const Vec3& wind_efcs, int slice);

  int slice() const { return slice_; }
  Stage stage() const { return stage_; }
  void restore(Stage s) { stage_ = s; }
  bool free() const { return stage_ == Stage::free; }  // its slice is integrated
  Mat3 A_ME(const double* y) const {
    const double* m = y + slice_;
    return dcm_from_quaternion(Quat4(m[6], m[7], m[8], m[9]));
  }

  // --- reactions -------------------------------------------------------------------------
  // Seat/man separation (sec. III.H): V_M = V_S + w x r_SM, w_M = w_S, the seat's
  // quaternion, r_M = r_S + A^T r_SM (seat: the seat/man's 13 states).
  void separate(double* y, const double* seat, const Mat3& A_SE);
  // A drop or sled test of the recovery subsystem: free from the start (the caller
  // places him).
  void start_free() { stage_ = Stage::free; }

  // --- forces and guards -------------------------------------------------------------------
  // Writes his derivative: aerodynamics (erratum 2, 9), rate damping and the risers'
  // wrench (MACS), in the air given (the seat system's one atmosphere, docs G-3).
  // `outside`: a load from a component outside the seat system (null: none).
  void forces(const double* y, double* dy, const Mat3& A_ME, const Wrench& risers, const AirState& air,
              Outputs* d, const OutsideLoad* outside = nullptr) const;
  // His C.G. above the terrain, ft.
  double height_above_ft(const double* y, double terrain_ft) const { return y[slice_ + 11] - terrain_ft; }

 private:
  const ManAlone& man_;
  const ParameterSet& p_;
  Vec3 wind_;
  int slice_;
  Stage stage_ = Stage::in_seat;
  Witnesses w_;
};

}  // namespace icarus
