#pragma once
// The SEU-3/A WORD rocket (TR-3098 sec. III.F: sim/seat/word.*) as a component of its
// own (issue 9), the fifth unit moved out of the escape sequence. Built beside its seat
// (after its drogue, before its recovery chute) and named like it, so its channels
// ("word.x", "word.thrust", "line.word_lanyard.tension") and its event
// ("word_ignition") keep their names.
//
// It owns its 6 states (a point mass, EFCS), its stage, its lanyard's witness (taut or
// slack), its timed ignition dt_WRDI after the sequencer releases it (its sequencer's
// component's `word_release`, to which it reacts) and its divergence check. Its lanyard runs from
// the seat's head box r_SRCC while the container is shut, and from the canopy in the
// recovery chute's phases 1-2, until the spreader gun (or a bag's line stretch, docs
// P-7) cuts it:
// - forces pass (the state alone): the lanyard; its pull on the head box into the
//   seat/man's published body, its pull on the canopy kept for the recovery chute
//   (lanyard_on_chute, which the chute reads in its derivatives pass);
// - derivatives pass (after the seat's): its own derivative, with the drogue's bridle
//   (its forces pass: bridle_on_word) and the lanyard, in the air the sequence
//   evaluated for the instant (docs G-3), aimed at the drogue chute once its line has
//   stretched (Drogue-WORD).
// The sequence reads its stage (burning: the principal body's air), the drogue its stage
// and position (the bridle's anchor); it reads its sequencer's container (shut: the
// lanyard holds the head box).
#include <string>

#include "sim/components/component.hpp"
#include "sim/seat/word.hpp"
#include "sim/simulate.hpp"

namespace icarus {

class EjectionSeatComponent;
class DrogueComponent;
class RecoveryChuteComponent;
class SequencerComponent;

class WordComponent : public Component {
 public:
  static constexpr const char* body_name = "word";
  static constexpr const char* lanyard_name = "word_lanyard";

  // `seat`: the ejection seat it is mounted on (its system, parameters and case).
  explicit WordComponent(const EjectionSeatComponent& seat);

  const EjectionSeatComponent& seat() const { return seat_; }
  const WordDynamics& unit() const { return unit_; }
  WordDynamics& unit() { return unit_; }  // (a test setting its stage)
  const double* state(const double* y) const { return slice(y, state_); }
  double* state(double* y) const { return slice(y, state_); }
  // What its last recorded evaluation gave (its channels, its seat's summary).
  const WordOutputs& outputs() const { return out_; }
  // The lanyard's pull on the canopy (F_WRC, EFCS) of this evaluation's forces pass (zero
  // when the canopy is not on it): a fixed address, read by the recovery chute.
  const Vec3& lanyard_on_chute() const { return lanyard_on_chute_; }
  void connect(Assembly& assembly) override;
  void on_event(const std::string& name, double* y, EventControl& ctl) override;
  void on_timed(int id, double* y, EventControl& ctl) override;
  void forces(double t, const double* y) override;
  void derivatives(double t, const double* y, double* dy) override;
  void output_derivatives(double t, const double* y, double* dy) override;
  void witness_values(double t, const double* y, double* g) const override;
  bool witness_active(int i) const override;
  bool slice_active(int) const override { return unit_.burning(); }
  bool after_step(double t, double* y) override;
  void take_stage_of(const Component& other) override { unit_.restore(same_kind<WordComponent>(other).unit_.state()); }

 private:
  enum Timed : int { timed_ignition = 0 };
  // the lanyard's other end: the head box while the container is shut and the seat/man
  // flies, the canopy while it hangs on it (phases 1-2; a bag's 3), else none
  enum class LanyardEnd { none, head_box, canopy };
  LanyardEnd lanyard_end() const;
  seat::Point head_box(const double* y) const;
  void evaluate(double t, const double* y, double* dy, WordOutputs* d);

  const EjectionSeatComponent& seat_;
  const SeatSystem& sys_;
  const ParameterSet& p_;
  WordDynamics unit_;
  int state_ = -1, lanyard_w_ = -1;
  std::string release_event_, ignition_event_, spreader_gun_event_, separation_event_;
  Body* seat_body_ = nullptr;  // "<seat>.seat": the head box's body
  const DrogueComponent* drogue_ = nullptr;
  const RecoveryChuteComponent* chute_ = nullptr;
  const SequencerComponent* sequencer_ = nullptr;  // the container shut: the lanyard on the head box
  // the lanyard of this evaluation's forces pass
  Vec3 lanyard_on_word_ = Vec3::Zero(), lanyard_on_chute_ = Vec3::Zero();
  double lanyard_tension_lbf_ = 0.0;
  WordOutputs out_ = WordOutputs::inactive();
};

}  // namespace icarus
