#pragma once
// The SEU-3/A sequencer (TR-3098 sec. II, docs S-1: sim/seat/sequencer.*) as a component
// of its own (issue 9), the sixth unit moved out of the escape sequence. Built beside
// its seat (right after it) and named like it, so its events ("word_release",
// "recovery_container_open") keep their names. It has no state of its own and no
// channels; its row and what it sensed go into its seat's summary (mode, mode_keas,
// mode_pressure_altitude_ft).
//
// Its reactions, by events:
// - its seat's `sbr_ignition` (the seat/man's own timed event): it senses the seat's
//   equivalent airspeed and pressure altitude from the seat/man's state, takes its
//   decision-table row, and schedules its timed `word_release` the row's delay later
//   (the WORD's component reacts to that event: released, it ignites dt_WRDI later);
// - `word_release`: below the row's opening altitude Y_RCO the container opens at once;
// - its witness, the seat/man descending through Y_RCO after WORD release (silent: the
//   reaction logs `recovery_container_open`, which the release may log first).
// The WORD and the recovery chute read whether the container is open.
#include <string>

#include "sim/components/component.hpp"
#include "sim/seat/sequencer.hpp"

namespace icarus {

class EjectionSeatComponent;

class SequencerComponent : public Component {
 public:
  // `seat`: the ejection seat whose sequence it times (its system, parameters and case).
  explicit SequencerComponent(const EjectionSeatComponent& seat);

  const EjectionSeatComponent& seat() const { return seat_; }
  const SequencerDynamics& unit() const { return unit_; }
  SequencerDynamics& unit() { return unit_; }  // (a test setting its stage)

  void on_event(const std::string& name, double* y, EventControl& ctl) override;
  void on_timed(int id, double* y, EventControl& ctl) override;
  void witness_values(double t, const double* y, double* g) const override;
  bool witness_active(int i) const override;
  void on_witness(int i, double* y, EventControl& ctl) override;
  void take_stage_of(const Component& other) override {
    unit_.restore(same_kind<SequencerComponent>(other).unit_.state());
  }

 private:
  enum Timed : int { timed_word_release = 0 };
  void open_container(EventControl& ctl);

  const EjectionSeatComponent& seat_;
  SequencerDynamics unit_;
  int container_w_ = -1;
  std::string sbr_ignition_event_, word_release_event_, container_open_event_;
};

}  // namespace icarus
