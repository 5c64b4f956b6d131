#pragma once
// An ejection seat's own ODE system (EjectionSeatComponent holds it): carrier states
// followed by the seat/man's 13 states (sim/seat/: the body owns its stage), the
// right-hand side and the guard functions of the state events. Tests and benchmarks
// may call it directly.
// Its drogue, WORD, recovery chute, man alone and seat alone are components of their own
// beside it (sim/components/), which it reads where it needs them.
#include <optional>
#include <string>
#include <vector>

#include "sim/forces/seat_forces.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"
#include "sim/seat/channels.hpp"
#include "sim/seat/outputs.hpp"
#include "sim/seat/seat_man_body.hpp"

namespace icarus {

class ManAloneComponent;  // sim/components/man_alone.hpp: the man after separation
class WordComponent;      // sim/components/word.hpp: the WORD rocket
class DrogueComponent;    // sim/components/drogue.hpp: the drogue

// Offsets of each unit's slice in the flat state vector: the carrier's states, then
// each unit's own (its state_size), in this order.
struct StateLayout {
  int carrier = 0, seat = 0, size = 0;
  explicit StateLayout(int nc);
};
// A unit's slice: its body's name, offset and size (13: a rigid body, 6: a point mass).
struct SeatSlice {
  const char* body;
  int offset, size;
};

// Every event name a run of an SEU-3/A seat system file can log, for checking a record's
// events before its case is read (fit/record.cpp). A case's own list is
// model_event_names(), its components' declarations; the test
// SeatEvents.TheKnownNamesAreWhatTheSeatSystemsComponentsDeclare keeps the two equal.
const std::vector<std::string>& known_event_names();

class SeatManDynamics {
 public:
  SeatManDynamics(const Model& m, const ParameterSet& p);

  int size() const { return layout_.size; }
  int carrier_size() const { return nc_; }
  const StateLayout& layout() const { return layout_; }
  // The units' slices in layout order (the seat/man).
  std::vector<SeatSlice> slices() const;
  // Every output channel its units declare (sim/seat/channels.hpp): the seat/man body's.
  static const SeatChannelTable& channel_table();
  const Model& model() const { return model_; }

  long evaluations = 0;
  // Where the carrier's kinematics come from. By default from y[0, carrier_size()) of
  // the state this dynamics is given (a seat system run on its own, the carrier's
  // derivative written here too); an ejection seat of an assembly whose carrier is a
  // component shared by its seats points it, before every call, at the kinematics that
  // component published for the instant, and then y[0, carrier_size()) is never read
  // or written (the carrier's state and derivative are its component's).
  void read_carrier_from(const CarrierInstant* published) { shared_carrier_ = published; }
  bool carrier_shared() const { return shared_carrier_ != nullptr; }
  CarrierKinematics carrier_kinematics(double t, const double* y) const {
    return shared_carrier_ ? shared_carrier_->kinematics() : model_.carrier.kinematics(t, y);
  }
  // Loads from outside the seat system for the next evaluations (an ejection seat of an
  // assembly sets them from its published bodies before each, and clears them after).
  void take_outside_loads(const OutsideLoads& loads) { outside_ = loads; }

  // The seat/man body: riding the carrier, on the rails, free (sim/seat/seat_man_body.*).
  SeatManBodyDynamics& seat_man_body() { return body_; }
  const SeatManBodyDynamics& seat_man_body() const { return body_; }
  // The man alone after separation: a component of his own (sim/components/man_alone.*).
  // It reads his state where his component keeps it (`man_at`: its offset from the y
  // this dynamics is given, set when the assembly connects them) for the principal
  // body's air after separation (docs G-3). Not connected (a dynamics evaluated on its
  // own): he never leaves the seat.
  void connect_man(const ManAloneComponent* man, int man_at) {
    man_ = man;
    man_at_ = man_at;
  }
  bool man_free() const;
  const double* man_state(const double* y) const { return y + man_at_; }
  // The drogue and the WORD: components of their own (sim/components/drogue.*, word.*).
  // The sequence reads whether the drogue is out or the WORD burning (the principal
  // body's air, which they share). Not connected: never projected, never released.
  void connect_drogue(const DrogueComponent* drogue) { drogue_ = drogue; }
  void connect_word(const WordComponent* word) { word_ = word; }
  bool drogue_out() const;
  bool word_burning() const;
  // The air of the last evaluation at the seat/man (the man after separation) that its
  // deployed bodies share (docs G-3); not set while the seat rides its carrier.
  const AirState& principal_air() const { return air_; }

  void operator()(double t, const double* y, double* dy) { evaluate(t, y, dy, nullptr); }
  // Right-hand side; fills out when non-null (not in the integrator's hot path).
  void evaluate(double t, const double* y, double* dy, Outputs* out);
  // The state events its unit declared (sim/seat/witnesses.hpp), by id: the seat/man's
  // phase boundaries.
  const std::vector<Witness>& witnesses() const { return witnesses_; }
  // Every unit's stage as another dynamics of the same system has it (a run's as it
  // ended, SimOptions::at_end): a benchmark or test evaluating mid-run from its state.
  void restore_stages(const SeatManDynamics& from) { body_.restore(from.body_.state()); }
  // Guard values of the active state events (inactive entries are left untouched).
  void guards(double t, const double* y, double* g) const;
  bool guard_active(int i) const;

 private:
  const Model& model_;
  int nc_;
  StateLayout layout_;
  SeatManBodyDynamics body_;
  const ManAloneComponent* man_ = nullptr;
  int man_at_ = 0;
  AirState air_{};
  const DrogueComponent* drogue_ = nullptr;
  const WordComponent* word_ = nullptr;
  std::vector<Witness> witnesses_;
  const CarrierInstant* shared_carrier_ = nullptr;
  CarrierInstant own_carrier_;  // the instant of a carrier whose state is this dynamics' own
  OutsideLoads outside_;
};

}  // namespace icarus
