#pragma once
// The man alone (TR-3098 sec. III.H) as a component of his own (issue 9): the second
// unit of the SEU-3/A moved out of the escape sequence. At his seat's event
// `seat_man_separation` he takes the seat/man's state (MACS = SMCS there: V_M = V_S +
// w x r_SM, w_M = w_S, the seat's quaternion, r_M = r_S + A^T r_SM; sim/seat/man_alone.*);
// at a `man_chute` start (a drop test of the recovery subsystem) he is free from the
// start, placed by his seat with the canopy behind him. His derivative is his
// own: his aerodynamics and rate damping in his air, and what the force elements put
// on his published body in the forces pass (his risers, line components of their own,
// his harness's damper, and lines of other components); his `force.risers` channels
// are the risers' and harness's share (HarnessComponent::risers_on_man). He is
// named like his seat, so his channels and events keep their names ("man.ax",
// "ground_impact"; "pilot.man.ax" in a system of seats); his landing ends the run.
#include <string>

#include "sim/components/component.hpp"
#include "sim/seat/man_alone.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

class EjectionSeatComponent;
class HarnessComponent;

class ManAloneComponent : public Component {
 public:
  // `seat`: the ejection seat he leaves (its system, its parameters, its case).
  explicit ManAloneComponent(const EjectionSeatComponent& seat);

  const EjectionSeatComponent& seat() const { return seat_; }
  const ManAloneDynamics& unit() const { return unit_; }
  bool free() const { return unit_.free(); }
  // His 13 states within the assembly's state y.
  double* state(double* y) const { return slice(y, state_); }
  const double* state(const double* y) const { return slice(y, state_); }
  // What his last evaluation gave (his channels, his seat's summary; NaN while not free).
  const ManAloneOutputs& outputs() const { return out_; }

  std::vector<Body*> bodies() override { return {&body_}; }
  void connect(Assembly& assembly) override;
  void release(const Release& r, double* y) override;
  void kinematics(double t, const double* y) override;
  void derivatives(double t, const double* y, double* dy) override;
  void output_derivatives(double t, const double* y, double* dy) override;
  void witness_values(double t, const double* y, double* g) const override;
  bool witness_active(int) const override { return unit_.free(); }
  void on_witness(int i, double* y, EventControl& ctl) override;
  void on_event(const std::string& name, double* y, EventControl& ctl) override;
  bool slice_active(int) const override { return unit_.free(); }
  bool after_step(double t, double* y) override;

  void take_stage_of(const Component& other) override { unit_.restore(same_kind<ManAloneComponent>(other).unit_.stage()); }

 private:
  void evaluate(const double* y, double* dy, ManAloneOutputs* d);

  const EjectionSeatComponent& seat_;
  const HarnessComponent* harness_ = nullptr;  // where his risers meet him
  std::string prefix_;  // its seat's ("" alone, "pilot.")
  ManAloneDynamics unit_;
  AtmosphereModel atmosphere_;
  double terrain_ft_;
  bool starts_free_;  // a man_chute start
  int state_ = -1, ground_ = -1;
  Body body_;
  ManAloneOutputs out_ = ManAloneOutputs::inactive();
};

}  // namespace icarus
