#pragma once
// The SEU-3/A escape sequence: the right-hand side and guards of SeatManDynamics, the
// seat/man's event reactions of sec. III.A-C (its catapult's and rocket's timed events,
// the slider blocks, the DART, seat/man separation on its recovery chute's event), and
// the start of a run at a later stage. Its sequencer, drogue, WORD and recovery chute
// are components of their own beside it. An EjectionSeatComponent wraps it for the
// assembly (sim/components/ejection_seat.*), which decides its active state slices.
#include <string>
#include <vector>

#include "sim/core/hybrid.hpp"
#include "sim/dynamics.hpp"

namespace icarus {

class EscapeSequence {
 public:
  EscapeSequence(const Model& m, const ParameterSet& p);

  // The initial state (carrier, then the bodies of the start stage) and, from handle
  // pull, the sequencer's timed events (appendix B times and the fitted delays).
  // `man`: the 13 states of the seat's man alone (his component's slice), which a start
  // at man_chute places (null: there is no man component).
  std::vector<double> initial_state(double* man);
  std::vector<TimedEventSpec> initial_timed_events() const;

  int size() const { return ode_.size(); }
  void derivatives(double t, const double* y, double* dy) { ode_(t, y, dy); }
  const std::vector<Witness>& witnesses() const { return witnesses_; }
  void witness_values(double t, const double* y, double* g) const { ode_.guards(t, y, g); }
  bool witness_active(int i) const { return ode_.guard_active(i); }
  // Every event it can log (its units' phase boundaries, its timed events, what its
  // reactions log besides), each once, in that order.
  std::vector<std::string> event_names() const;
  void on_witness(int i, double* y, EventControl& ctl);
  void on_timed(int id, double* y, EventControl& ctl);
  // An event its recovery chute logged (its name without the component's prefix):
  // spreader-gun fire and seat/man separation.
  void on_chute_event(const std::string& what);
  // Quaternion normalisation (sec. III.B) and the divergence check (finite states, no
  // body faster than any escape-system body can be).
  bool after_step(double t, double* y);

  // Its units' stages as another sequence of the same system has them
  // (Component::take_stage_of).
  void take_stage_of(const EscapeSequence& other) { ode_.restore_stages(other.ode_); }
  SeatManDynamics& dynamics() { return ode_; }
  const SeatManDynamics& dynamics() const { return ode_; }
  const SeatManBodyDynamics& seat_man_body() const { return ode_.seat_man_body(); }
  const StateLayout& layout() const { return L_; }

 private:
  const Model& model_;
  const SeatSystem& sys_;
  const ParameterSet& p_;
  SeatManDynamics ode_;
  StateLayout L_;
  std::vector<Witness> witnesses_;
};

}  // namespace icarus
