#pragma once
// The seat alone (TR-3098 sec. III.I) as a unit of its own: from seat/man separation a
// rigid body of its own (SACS = SMCS there), falling away in its own air until it lands,
// where it stops while the run goes on. It owns its stage (changed only by its own
// reactions) and its 13-state slice.
#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"

namespace icarus {

struct OutsideLoad;

// What an evaluation gives of it (its component's channels).
struct SeatAloneOutputs {
  Vec3 r_E = Vec3::Zero(), v_E = Vec3::Zero();
  Mat3 A_SAE = Mat3::Identity();
  Vec3 accel_g = Vec3::Zero();  // specific force at its C.G., SACS, g
};

class SeatAloneDynamics {
 public:
  enum class Stage : int { attached = 0, free = 1, landed = 2 };
  // Its slice of the seat system's state: a rigid body (u v w p q r lambda0-3 x y z).
  static constexpr int state_size = 13;
  static constexpr const char* body_name = "seat alone";
  // the event of its landing (its component's witness)
  static constexpr const char* ground_event = "seat_alone_ground_impact";

  SeatAloneDynamics(const SeatAlone& spec, const ParameterSet& p, const Vec3& wind_efcs, AtmosphereModel atmosphere,
                    int slice);

  int slice() const { return slice_; }
  Stage stage() const { return stage_; }
  void restore(Stage s) { stage_ = s; }
  bool free() const { return stage_ == Stage::free; }  // its slice is integrated

  // --- reactions -------------------------------------------------------------------------
  // Seat/man separation (sec. III.I): V_SA = V_S + w x r_SSA, w_SA = w_S, the seat's
  // quaternion, r_SA = r_S + A^T r_SSA (seat: the seat/man's 13 states).
  void separate(double* y, const double* seat, const Mat3& A_SE);
  void land() { stage_ = Stage::landed; }

  // --- forces and guards -------------------------------------------------------------------
  // Writes its derivative: aerodynamics with rate damping in the air at its own altitude.
  // `outside`: a load from a component outside the seat system (null: none).
  void forces(const double* y, double* dy, SeatAloneOutputs* d, const OutsideLoad* outside = nullptr) const;
  // Its C.G. above the terrain, ft.
  double height_above_ft(const double* y, double terrain_ft) const { return y[slice_ + 11] - terrain_ft; }

 private:
  const SeatAlone& sa_;
  const ParameterSet& p_;
  Vec3 wind_;
  AtmosphereModel atmosphere_;
  int slice_;
  Stage stage_ = Stage::attached;
};

}  // namespace icarus
