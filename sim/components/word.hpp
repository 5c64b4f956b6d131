#pragma once
// The SEU-3/A WORD rocket (TR-3098 sec. III.F: sim/seat/word.*) as a component of its
// own (issue 9), the fifth unit moved out of the escape sequence. Built beside its seat
// (after its drogue, before its recovery chute) and named like it, so its channels
// ("word.x", "word.thrust", "line.word_lanyard.tension") and its event
// ("word_ignition") keep their names.
//
// It owns its 6 states (a point mass, EFCS: its body "word", which its lanyard and its
// drogue's bridle are tied to), its stage, its timed ignition dt_WRDI after the
// sequencer releases it (its sequencer's `word_release`, to which it reacts) and its
// divergence check. Its lanyard is a line of its own (LineComponent, built beside it:
// lanyard_spec): from the seat's head box r_SRCC while the container is shut, loose once
// it opens, from the canopy in the recovery chute's phases 1-2 (a bag's 3), until the
// spreader gun (or a bag's line stretch, docs P-7) cuts it. In the derivatives pass
// (after the seat's) it integrates itself with what its lines put on its body in the
// forces pass (the drogue's bridle, then the lanyard), in the air its seat evaluated for
// the instant (docs G-3), aimed at the drogue chute once its line has stretched
// (Drogue-WORD). Its seat reads its stage (burning: the principal body's air), the
// drogue its position (the Drogue-WORD's aim).
#include <string>

#include "sim/components/component.hpp"
#include "sim/components/line.hpp"
#include "sim/seat/word.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

class EjectionSeatComponent;
class DrogueComponent;

class WordComponent : public Component {
 public:
  static constexpr const char* body_name = "word";
  static constexpr const char* lanyard_name = "word_lanyard";

  // `seat`: the ejection seat it is mounted on (its system, parameters and case).
  explicit WordComponent(const EjectionSeatComponent& seat);
  // Its lanyard (sec. III.F-G: k_SWRD past l_WRDL), its ends and the events that change
  // them, for `seat`.
  static LineSpec lanyard_spec(const EjectionSeatComponent& seat);

  const EjectionSeatComponent& seat() const { return seat_; }
  const WordDynamics& unit() const { return unit_; }
  WordDynamics& unit() { return unit_; }  // (a test setting its stage)
  const double* state(const double* y) const { return slice(y, state_); }
  double* state(double* y) const { return slice(y, state_); }
  // What its last recorded evaluation gave (its channels, its seat's summary).
  const WordOutputs& outputs() const { return out_; }
  const LineComponent& lanyard() const { return *lanyard_; }
  std::vector<Body*> bodies() override { return {&body_}; }
  void connect(Assembly& assembly) override;
  void kinematics(double t, const double* y) override;
  void on_event(const std::string& name, double* y, EventControl& ctl) override;
  void on_timed(int id, double* y, EventControl& ctl) override;
  void derivatives(double t, const double* y, double* dy) override;
  void output_derivatives(double t, const double* y, double* dy) override;
  bool slice_active(int) const override { return unit_.burning(); }
  bool after_step(double t, double* y) override;
  void take_stage_of(const Component& other) override { unit_.restore(same_kind<WordComponent>(other).unit_.state()); }

 private:
  enum Timed : int { timed_ignition = 0 };
  void evaluate(double t, const double* y, double* dy, WordOutputs* d);

  const EjectionSeatComponent& seat_;
  const SeatSystem& sys_;
  const ParameterSet& p_;
  WordDynamics unit_;
  int state_ = -1;
  std::string release_event_, ignition_event_;
  Body body_;  // the WORD (a point mass), as published for its lines
  const DrogueComponent* drogue_ = nullptr;
  const LineComponent* lanyard_ = nullptr;
  WordOutputs out_ = WordOutputs::inactive();
};

}  // namespace icarus
