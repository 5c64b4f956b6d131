#pragma once
// The SEU-3/A drogue (TR-3098 sec. III.D-E: sim/seat/drogue.*) as a component of its own
// (issue 9), the fourth unit moved out of the escape sequence. Built beside its seat
// (after it) and named like it, so its channels ("drogue.x", "line.drogue_bridle.
// tension") and events ("drogue_projection", "drogue_line_stretch",
// "drogue_full_inflation") keep their names.
//
// It owns its 6 states (a point mass, EFCS: its body "drogue", which its bridle is tied
// to; with the fill by distance, docs P-11, its tau after them), its stage, its
// line-stretch witness, its timed events (its projection t_DP after handle pull, its full
// inflation t_fDC after line stretch, or tau's witness) and their reactions, its
// channels and its divergence check. Its bridle is a line of its own (LineComponent,
// built beside it: bridle_spec) from the seat's WORD-drogue attach point r_SWRDR, and
// from the WORD once it ignites (a seat without a WORD, docs P-8: from the container's
// opening the recovery canopy's pack, in the container at r_SRC and then the canopy,
// which it extracts, until the spreader gun or a bag's line stretch cuts it and the
// drogue leaves the run). In the derivatives pass (after the seat's) it integrates
// itself with what its lines put on its body in the forces pass, its canopy along its
// bridle, in the air its seat evaluated for the instant (docs G-3: one atmosphere for
// the seat/man and the bodies deployed from it). Its seat reads whether it is out (the
// principal body's air), the WORD its stage and position for the Drogue-WORD (ignition
// mode and aim: on_its_line).
#include <optional>
#include <string>

#include "sim/components/component.hpp"
#include "sim/components/line.hpp"
#include "sim/seat/drogue.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

class EjectionSeatComponent;

class DrogueComponent : public Component {
 public:
  static constexpr const char* body_name = "drogue";
  static constexpr const char* bridle_name = "drogue_bridle";
  static constexpr const char* lower_bridle_name = "drogue_bridle_lower";  // docs P-12

  // `seat`: the ejection seat it is projected from (its system, parameters and case).
  explicit DrogueComponent(const EjectionSeatComponent& seat);
  // Its bridle (sec. III.E: F_SDC = -k_SDC (|r_WRDDC| - l_DCL - l_SLDC) r/|r| when
  // taut), its ends and the events that change them, for `seat`.
  static LineSpec bridle_spec(const EjectionSeatComponent& seat);
  // docs P-12: the bridle's second leg, from low on the seat back (the seat point
  // "drogue_bridle_lower") to the drogue, of the same webbing and length as the first,
  // cut when the WORD is released (without a WORD: when the recovery container opens);
  // none when the seat file gives no drogue.lower_bridle_attach_ccs_ft.
  static std::optional<LineSpec> lower_bridle_spec(const EjectionSeatComponent& seat);

  const EjectionSeatComponent& seat() const { return seat_; }
  const DrogueDynamics& unit() const { return unit_; }
  DrogueDynamics& unit() { return unit_; }  // (a test or benchmark setting its stage)
  const double* state(const double* y) const { return slice(y, state_); }
  double* state(double* y) const { return slice(y, state_); }
  const DrogueOutputs& outputs() const { return out_; }
  const LineComponent& bridle() const { return *bridle_; }
  // The drogue chute's position when its line has stretched (the Drogue-WORD's aim).
  std::optional<Vec3> on_its_line(const double* y) const {
    if (!unit_.line_stretched()) return std::nullopt;
    return unit_.position(state(y));
  }

  std::vector<Body*> bodies() override { return {&body_}; }
  void connect(Assembly& assembly) override;
  void kinematics(double t, const double* y) override;
  void release(const Release& r, double* y) override;
  void on_start(double t0, double* y, EventControl& ctl) override;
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
  bool seat_moving() const;
  void line_stretch(double t, const double* y, EventControl& ctl);
  void evaluate(double t, const double* y, double* dy, DrogueOutputs* d);

  const EjectionSeatComponent& seat_;
  const SeatSystem& sys_;
  Vec3 wind_;
  DrogueDynamics unit_;
  StartStage start_;
  double t_projection_s_;  // handle pull + t_DP
  int state_ = -1, line_stretch_w_ = -1, full_w_ = -1;  // full_w_: docs P-11, the fill by distance
  std::string projection_event_, line_stretch_event_, full_inflation_event_, not_deployed_event_;
  std::string spreader_gun_event_, separation_event_, container_open_event_, word_ignition_event_;  // its seat's
  Body body_;  // the drogue (a point mass), as published for its bridle
  const LineComponent* bridle_ = nullptr;
  const LineComponent* lower_bridle_ = nullptr;  // its second leg (docs P-12), if the seat has one
  DrogueOutputs out_ = DrogueOutputs::inactive();
};

}  // namespace icarus
