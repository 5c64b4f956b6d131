#pragma once
// The seat alone (TR-3098 sec. III.I) as a component of its own (issue 9): the first
// unit of the SEU-3/A moved out of the escape sequence. At its seat's event
// `seat_man_separation` one body becomes two: it takes the seat/man's state (SACS =
// SMCS there: V_SA = V_S + w x r_SSA, w_SA = w_S, the seat's quaternion, r_SA = r_S +
// A^T r_SSA; sim/seat/seat_alone.*), then falls away in its own air until it lands,
// where it stops while the run goes on. It is named like its seat, so its channels
// and events keep the names every record has had ("seat_alone.ax",
// "seat_alone_ground_impact"; "pilot.seat_alone.ax" in a system of seats), and it
// publishes its body (`NAME.seat_alone`) for lines of other components.
#include <string>

#include "sim/components/component.hpp"
#include "sim/seat/seat_alone.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

class EjectionSeatComponent;

class SeatAloneComponent : public Component {
 public:
  static constexpr const char* body_name = "seat_alone";
  // `seat`: the ejection seat it leaves (its system, its parameters, its case).
  explicit SeatAloneComponent(const EjectionSeatComponent& seat);

  const EjectionSeatComponent& seat() const { return seat_; }
  SeatAloneDynamics::Stage stage() const { return unit_.stage(); }
  bool free() const { return unit_.free(); }
  // Specific force at its C.G. (SACS, g) of the last evaluation (its seat's peaks).
  const Vec3& specific_force_g() const { return out_.accel_g; }

  std::vector<Body*> bodies() override { return {&body_}; }
  void kinematics(double t, const double* y) override;
  void derivatives(double t, const double* y, double* dy) override;
  void witness_values(double t, const double* y, double* g) const override;
  bool witness_active(int) const override { return unit_.free(); }
  void on_witness(int i, double* y, EventControl& ctl) override;
  void on_event(const std::string& name, double* y, EventControl& ctl) override;
  bool slice_active(int) const override { return unit_.free(); }
  bool after_step(double t, double* y) override;

  void take_stage_of(const Component& other) override { unit_.restore(same_kind<SeatAloneComponent>(other).unit_.stage()); }

 private:
  const EjectionSeatComponent& seat_;
  std::string prefix_;  // its seat's ("" alone, "pilot.")
  SeatAloneDynamics unit_;
  double terrain_ft_;
  int state_ = -1, ground_ = -1;
  Body body_;
  // the last evaluation (its channels; NaN while not free)
  SeatAloneOutputs out_;
  Vec3 w_dot_ = Vec3::Zero();
};

}  // namespace icarus
