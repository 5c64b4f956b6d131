#pragma once
// The SEU-3/A drogue (TR-3098 sec. III.D-E: sim/seat/drogue.*) as a component of its own
// (issue 9), the fourth unit moved out of the escape sequence. Built beside its seat
// (after it) and named like it, so its channels ("drogue.x", "line.drogue_bridle.
// tension") and events ("drogue_projection", "drogue_line_stretch",
// "drogue_full_inflation") keep their names.
//
// It owns its 6 states (a point mass, EFCS), its stage, its witnesses (line stretch, its
// bridle taut or slack), its timed events (its projection t_DP after handle pull, its
// full inflation t_fDC after line stretch) and their reactions, its channels and its
// divergence check. Its bridle runs to the seat's WORD-drogue attach point r_SWRDR
// before WORD ignition and to the WORD after it (a seat without a WORD, docs P-8: from
// the container's opening to the recovery canopy's pack, which it extracts, until the
// spreader gun or a bag's line stretch cuts it and it leaves the run):
// - forces pass (the state alone): the bridle's pull on its anchor, on the seat/man's
//   published body, or kept for the WORD (bridle_on_word, which the WORD's component adds
//   to the rocket's lines);
// - derivatives pass (after the seat's): its own derivative, in the air the sequence
//   evaluated for the instant (docs G-3: one atmosphere for the seat/man and the bodies
//   deployed from it).
// The sequence reads whether it is out (the principal body's air), the WORD its stage
// and position for the Drogue-WORD (ignition mode and aim: on_its_line).
#include <optional>
#include <string>

#include "sim/components/component.hpp"
#include "sim/seat/drogue.hpp"
#include "sim/simulate.hpp"

namespace icarus {

class EjectionSeatComponent;
class WordComponent;
class RecoveryChuteComponent;
class SequencerComponent;

class DrogueComponent : public Component {
 public:
  static constexpr const char* body_name = "drogue";
  static constexpr const char* bridle_name = "drogue_bridle";

  // `seat`: the ejection seat it is projected from (its system, parameters and case).
  explicit DrogueComponent(const EjectionSeatComponent& seat);

  const EjectionSeatComponent& seat() const { return seat_; }
  const DrogueDynamics& unit() const { return unit_; }
  DrogueDynamics& unit() { return unit_; }  // (a test or benchmark setting its stage)
  const double* state(const double* y) const { return slice(y, state_); }
  double* state(double* y) const { return slice(y, state_); }
  const DrogueOutputs& outputs() const { return out_; }
  // The bridle's pull on the WORD (EFCS) of this evaluation's forces pass (zero while it
  // is tied to the seat or slack); a fixed address, read by the sequence.
  const Vec3& bridle_on_word() const { return bridle_on_word_; }
  // A seat without a WORD (docs P-8): the bridle's pull on the recovery canopy (EFCS) of
  // this evaluation's forces pass (zero unless it holds the canopy); a fixed address,
  // read by the recovery chute in phases 1-2.
  const Vec3& bridle_on_chute() const { return bridle_on_chute_; }
  // The drogue chute's position when its line has stretched (the Drogue-WORD's aim).
  std::optional<Vec3> on_its_line(const double* y) const {
    if (!unit_.line_stretched()) return std::nullopt;
    return unit_.position(state(y));
  }

  void connect(Assembly& assembly) override;
  void release(const Release& r, double* y) override;
  void on_start(double t0, double* y, EventControl& ctl) override;
  void forces(double t, const double* y) override;
  void derivatives(double t, const double* y, double* dy) override;
  void output_derivatives(double t, const double* y, double* dy) override;
  void witness_values(double t, const double* y, double* g) const override;
  bool witness_active(int i) const override;
  void on_witness(int i, double* y, EventControl& ctl) override;
  void on_timed(int id, double* y, EventControl& ctl) override;
  void on_event(const std::string& name, double* y, EventControl& ctl) override;
  bool slice_active(int) const override { return unit_.out(); }
  bool after_step(double t, double* y) override;

  void take_stage_of(const Component& other) override { unit_.restore(same_kind<DrogueComponent>(other).unit_.state()); }

 private:
  enum Timed : int { timed_projection = 0, timed_full_inflation = 1 };
  bool word_burning() const;
  bool seat_moving() const;
  // Who holds the bridle's other end: the seat at r_SWRDR, the WORD once it burns; with
  // no WORD (docs P-8), from the container's opening the canopy's pack (in the
  // container: the seat at r_SRC; out: the canopy, while it hangs on its extractor)
  enum class BridleEnd { seat_attach, word, seat_container, chute };
  BridleEnd bridle_end() const;
  seat::Point anchor(const double* y) const;
  void line_stretch(double t, const double* y, EventControl& ctl);
  void evaluate(double t, const double* y, double* dy, DrogueOutputs* d);

  const EjectionSeatComponent& seat_;
  const SeatSystem& sys_;
  Vec3 wind_;
  DrogueDynamics unit_;
  StartStage start_;
  double t_projection_s_;  // handle pull + t_DP
  int state_ = -1, line_stretch_w_ = -1, bridle_w_ = -1;
  std::string projection_event_, line_stretch_event_, full_inflation_event_, spreader_gun_event_, separation_event_;
  Body* seat_body_ = nullptr;  // "<seat>.seat": the seat/man, its anchor before WORD ignition
  const WordComponent* word_ = nullptr;  // its anchor after (null: a seat without a WORD)
  const RecoveryChuteComponent* chute_ = nullptr;  // without a WORD: what it extracts
  const SequencerComponent* sequencer_ = nullptr;  // without a WORD: the container's opening
  Vec3 bridle_on_word_ = Vec3::Zero(), bridle_on_chute_ = Vec3::Zero();
  DrogueOutputs out_ = DrogueOutputs::inactive();
};

}  // namespace icarus
