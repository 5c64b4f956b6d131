#pragma once
// The SEU-3/A recovery chute (TR-3098 sec. III.G, its five phases: sim/seat/
// recovery_chute.*) as a component of its own (issue 9), the third unit moved out of
// the escape sequence. Built beside its seat (after it, before the man alone) and named
// like it, so its channels ("chute.x", "line.riser_right.tension") and events
// ("recovery_line_stretch", "seat_man_separation", "full_inflation") keep their names.
//
// It owns its 6 states (a point mass, EFCS; with the fill by distance, docs P-11, its
// tau after them), its stage, its witnesses (recovery line
// stretch, the ends of phases 1-3, each riser taut or slack), its timed events (full
// inflation, a bagged canopy's canopy stretch) and their reactions, its channels and
// its divergence check. It is tied to its seat's bodies:
// - phases 1-3, on the seat/man ("<seat>.seat", read from its seat's state: it needs
//   the pose only then): in the forces pass it puts the reaction of its strip-out
//   (phase 1) or line-stow force (a bag's phase 3) on the seat/man's published body,
//   which the seat adds to its total; in the derivatives pass, after the seat's, it
//   integrates itself with what the WORD's lanyard put on its body ("<seat>.chute", a
//   point mass) in the forces pass, in the seat's air (principal_air, docs G-3);
// - phases 3-5, on the man alone's risers ("<seat>.man", whose pose and air his
//   component publishes for it): the risers are line components of their own
//   (riser_spec, built right after it, then his harness: sim/components/harness.*),
//   from his attach points to its body; in the derivatives pass it integrates itself
//   with what they and the harness damper's reaction put on its body, along the line
//   from their attach midpoint, in his air.
// What its events change elsewhere is the others' own reactions: `spreader_gun_fire` and
// `seat_man_separation` cut the WORD's lanyard (the lanyard's own cut_on), and the separation
// leaves the seat/man to the man alone and the seat alone (the seat's). It reacts to its
// sequencer's `recovery_container_open` (a WORD lanyard already taut pulls it out at
// once). A seat without a WORD (docs P-8): its drogue's bridle extracts it instead
// (tied to its body from its line stretch), from the opening, once taut.
#include <string>

#include "sim/components/component.hpp"
#include "sim/components/line.hpp"
#include "sim/seat/recovery_chute.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

class EjectionSeatComponent;
class ManAloneComponent;
class WordComponent;
class SequencerComponent;
class DrogueComponent;

class RecoveryChuteComponent : public Component, public LinePayout {
 public:
  // Its body and line names under its seat's name (the sensors' lookup, fit/measurement.cpp).
  static constexpr const char* body_name = "chute";
  static constexpr const char* riser_names[2] = {"riser_right", "riser_left"};

  // `seat`: the ejection seat it is packed in (its system, parameters and case).
  explicit RecoveryChuteComponent(const EjectionSeatComponent& seat);

  const EjectionSeatComponent& seat() const { return seat_; }
  const RecoveryChuteDynamics& unit() const { return unit_; }
  RecoveryChuteDynamics& unit() { return unit_; }  // (a test setting its stage)
  // Its 6 states within the assembly's state y.
  const double* state(const double* y) const { return slice(y, state_); }
  double* state(double* y) const { return slice(y, state_); }
  // What its last recorded evaluation gave (its channels, its seat's summary).
  const RecoveryChuteOutputs& outputs() const { return out_; }
  // Its riser `side` (0 right, 1 left: sec. III.G, F_MRR = -k_SRC (|r_RRRC| - l_SLRC -
  // l_RISER) r/|r|, with the hysteresis of docs P-1) from the man's attach point to the
  // canopy, in the run from seat/man separation (a man_chute start: from the start).
  static LineSpec riser_spec(const EjectionSeatComponent& seat, int side);
  // The events that cut its extractor's line (the WORD's lanyard; docs P-8 the drogue's
  // bridle) from it: the spreader gun (docs F-4), and with a bag its line stretch, seat/man
  // separation (P-7); with the progressive strip (P-15) the extractor pulls the bag on to
  // canopy stretch, where the spreader gun fires. `pre`: its seat's event prefix.
  static std::vector<std::string> extractor_cut_on(const SeatSystem& sys, const std::string& pre);

  std::vector<Body*> bodies() override { return {&body_}; }
  void connect(Assembly& assembly) override;
  void kinematics(double t, const double* y) override;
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

  void take_stage_of(const Component& other) override { unit_.restore(same_kind<RecoveryChuteComponent>(other).unit_.state()); }
  // docs P-15: its risers, lengthened by the canopy stripped out of its bag
  bool pays_out(const std::string& line_name) const override;
  double payout_ft(const double* y) const override { return unit_.payout_ft(state(y)); }

 private:
  double drogue_bridle_to_pack_ft(const double* y) const;
  enum Timed : int { timed_full_inflation = 0, timed_canopy_stretch = 1 };
  bool seat_moving() const;
  bool on_man() const;  // phases 3-5 on the man alone's risers (he is free)
  void evaluate(double t, const double* y, double* dy, RecoveryChuteOutputs* d);
  void leave_container(double* y, EventControl& ctl);
  void fire_spreader_gun(double speed_ft_s, EventControl& ctl);
  double airspeed_of(const double* body13) const;  // the V of t_fRC = k_RC / V
  static Mat3 seat_A(const double* body13);          // its A (EFCS -> body axes)

  const EjectionSeatComponent& seat_;
  const SeatSystem& sys_;
  Vec3 wind_;
  RecoveryChuteDynamics unit_;
  bool starts_on_risers_;  // a man_chute start (a drop test of the recovery subsystem)
  int state_ = -1;
  // its witnesses (local ids)
  int line_stretch_ = -1, canopy_extracted_ = -1, firing_lanyard_ = -1, riser_stretch_ = -1;
  int full_w_ = -1;  // docs P-11: tau reaches 1 (the fill by distance)
  int canopy_stretch_w_ = -1;  // docs P-15: the progressive strip reaches l_RECOV
  Vec3 riser_midpoint(const double* y) const;  // on the man, from his state
  std::string line_stretch_event_, spreader_gun_event_, firing_lanyard_stretch_event_, full_inflation_event_,
      canopy_stretch_event_, container_open_event_;
  Body* seat_body_ = nullptr;  // "<seat>.seat": the seat/man, published by its seat
  Body* man_body_ = nullptr;   // "<seat>.man": the man alone, published by his component
  const ManAloneComponent* man_ = nullptr;
  const WordComponent* word_ = nullptr;  // its extractor (null: none, docs P-8)
  const LineComponent* lanyard_ = nullptr;  // the WORD's lanyard (in the run: ignited, not cut)
  Body body_;  // the canopy (a point mass), as published for the lines that extract it
  const DrogueComponent* drogue_ = nullptr;  // without a WORD, its extractor (docs P-8)
  const SequencerComponent* sequencer_ = nullptr;  // the container open: line stretch may come
  const LineComponent* riser_[2] = {nullptr, nullptr};
  Mat3 seat_A_ = Mat3::Identity();  // the seat/man's A_SE of this evaluation (phases 1-3: its forces pass)
  RecoveryChuteOutputs out_ = RecoveryChuteOutputs::inactive();
  double strip_ft_ = 0.0;  // docs P-15, of the last recorded evaluation
};

}  // namespace icarus
