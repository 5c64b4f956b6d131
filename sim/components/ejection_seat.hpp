#pragma once
// An ejection seat as one component of an assembly (issue 9): the seat/man of a seat
// system file, riding its carrier, on its rails and free (its unit SeatManDynamics,
// sim/components/seat_man_dynamics.hpp, over SeatManBodyDynamics,
// sim/seat/seat_man_body.hpp: the catapult, the slider blocks, the SBR, the DART), in
// its own state slices, with its own channels ("<name>.seat.ax", ...), witnesses, timed events (its catapult's and rocket's, appendix
// B) and their reactions, events ("<name>.rail_exit", ...) and its own summary. Its
// sequencer, drogue, WORD and recovery chute, and the man alone and the seat alone that
// leave it at separation, are components of their own, built beside it. Two crew members are two of
// them in one system file, each at its own cockpit position in the case's carrier.
// A seat system file run alone is one of them with no name (its channels and events
// are the seat system's own: "seat.ax", "rail_exit"), so every run goes through an
// assembly (simulate()).
//
// Its carrier is the assembly's carrier component, shared by every seat installed in it
// (its dynamics reads the carrier's state from that component's slice); with no
// carrier in the environment (the channel and event lists alone) it keeps its own.
//
// Its rigid body is published to the assembly ("<name>.seat", the seat/man, with the
// riser attach points; "<name>.man" and "<name>.seat_alone" are their components'), so a
// line of another component can be tied to it; what the assembly's force elements put on
// it enters the seat/man's equations (SeatManDynamics::take_outside_loads) and its
// channels (its recovery chute's reaction in phases 1-3, its drogue's bridle before
// WORD ignition and its WORD's lanyard at the head box come this way too). The
// seat/man takes no outside load while locked to the carrier (it is not published
// then).
//
// (The escape sequence that wrapped the seat/man and its units is gone: each unit is a
// component, and this one is the seat/man's; docs/architecture.md.)
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/components/carrier.hpp"
#include "sim/components/component.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/components/seat_recorder.hpp"
#include "sim/model.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

class SeatAloneComponent;
class ManAloneComponent;
class RecoveryChuteComponent;
class DrogueComponent;
class WordComponent;
class SequencerComponent;

struct EjectionSeatSpec : ComponentSpec {
  using ComponentSpec::ComponentSpec;
  SeatSystem system;  // the seat system file, with this seat's installation
  // issue 31: `parameters: own`: its parameters and its units' are its own (pilot.k_RC),
  // so two seats of one system differ (a copilot's catapult, each canopy's fill distance)
  bool own_parameters = false;
  std::unique_ptr<Component> make(const ParameterSet& p, const Environment& env) const override;
  // the seat, its drogue, WORD and recovery chute, then the man alone and the seat alone
  // that leave it at separation (sim/components/drogue.*, word.*, recovery_chute.*,
  // man_alone.*, seat_alone.*)
  void make_into(std::vector<std::unique_ptr<Component>>& out, const ParameterSet& p,
                 const Environment& env) const override;
};

// issue 31: a part an ejection seat is built from (the seat file's `parts:`), a
// component of its own under the seat's name with the lines it owns; `optional`: a
// seat may be built without it (the drogue, the WORD: one of the two extracts the
// recovery canopy). In the order the seat's passes run them.
class EjectionSeatComponent;
struct SeatPartKind {
  const char* name;
  bool optional;
  const char* what;  // for messages and docs
  // builds the part into the assembly's list after its seat (its component, then its lines)
  void (*build)(EjectionSeatComponent& seat, std::vector<std::unique_ptr<Component>>& out);
};
const std::vector<SeatPartKind>& seat_part_kinds();
const SeatPartKind* find_seat_part_kind(const std::string& name);  // null: no such kind

class EjectionSeatComponent : public Component {
 public:
  static constexpr const char* role_name = "ejection_seat";
  const char* role() const override { return role_name; }
  EjectionSeatComponent(const EjectionSeatSpec& spec, const ParameterSet& p, const Environment& env);
  // A seat system's model run alone: no name, the model's carrier and case (not copied:
  // `model` must outlive the component).
  EjectionSeatComponent(const Model& model, const ParameterSet& p);
  // The seat into `out`, then the parts its system file lists (SeatSystem::parts, named
  // like it, each with its lines): its sequencer, drogue, WORD, recovery chute, harness,
  // and the man alone and the seat alone that leave it at separation.
  static void add_with_its_units(std::unique_ptr<EjectionSeatComponent> seat,
                                 std::vector<std::unique_ptr<Component>>& out);

  // Its initial state for the case's start stage (the release of a test article does
  // not apply to it: it starts from handle pull in its carrier, or at the case's stage).
  std::vector<Body*> bodies() override { return {&seat_body_}; }
  std::vector<std::string> line_names() const override;  // its sequence's own (none since the lines moved out)
  void connect(Assembly& assembly) override;
  void kinematics(double t, const double* y) override;
  void release(const Release& r, double* y) override;
  void on_start(double t0, double* y, EventControl& ctl) override;
  void derivatives(double t, const double* y, double* dy) override;
  void witness_values(double t, const double* y, double* g) const override;
  bool witness_active(int i) const override { return ode_.guard_active(i); }
  void on_witness(int i, double* y, EventControl& ctl) override;
  void on_timed(int id, double* y, EventControl& ctl) override;
  // Its recovery chute's seat/man separation (the seat/man leaves the run).
  void on_event(const std::string& name, double* y, EventControl& ctl) override;
  bool slice_active(int slice) const override;
  bool after_step(double t, double* y) override;
  // An instant the run records: its recorder evaluates the seat/man (its outputs, the
  // angular accelerations from its own derivative; dy is left as inactive bodies are).
  void output_derivatives(double t, const double* y, double* dy) override;

  // Watching a run (the assembly's recorder, after it evaluated the instant): its
  // summary's peaks, snapshots and last fields from that evaluation.
  void sample(double t);
  void before_events(double t);
  void after_events(double t, const std::vector<HybridEvent>& now);
  void finish(double t, const std::string& end_reason);
  const Summary& summary() const { return summary_; }
  // The seat/man's dynamics (its stages at the end of a run) and its body unit.
  const SeatManDynamics& dynamics() const { return ode_; }
  SeatManDynamics& dynamics() { return ode_; }  // (a test setting a unit's stage)
  const SeatManBodyDynamics& seat_man_body() const { return ode_.seat_man_body(); }
  // What the seat alone that leaves it reads: its model and parameters, and the
  // seat/man's 13 states within the assembly's state y.
  const Model& model() const { return model_; }
  const ParameterSet& params() const { return params_; }
  // issue 31: whether its parameters are its own (`parameters: own`: NAME.ID, read by its
  // units in the registry's slots of params(), which holds both), and a role's id as
  // it binds it
  bool owns_parameters() const { return owns_parameters_; }
  ParamId parameter(Param role) const { return owns_parameters_ ? ParamId(role, name()) : ParamId(role); }
  const double* seat_man_state(const double* y) const { return own(y) + ode_.layout().seat; }

  // the seat/man's stage and switches (its recorder's summary is the run's own)
  void take_stage_of(const Component& other) override {
    ode_.restore_stages(same_kind<EjectionSeatComponent>(other).ode_);
  }

 private:
  // Its dynamics' state vector: its slices laid out as StateLayout has them. With a
  // shared carrier the first nc entries of that vector are not its own (the dynamics
  // reads the carrier from the carrier component's slice and never touches them), so
  // the vector starts nc before its first slice.
  const double* own(const double* y) const { return y + base_offset(); }
  double* own(double* y) const { return y + base_offset(); }
  int base_offset() const { return slices().front().offset - (carrier_ ? ode_.carrier_size() : 0); }
  // Its timed events (appendix B: the catapult's and the rocket's times from handle pull).
  enum Timed : int { catapult_ignition = 0, catapult_unlock, sbr_ignition, sbr_burnout, timed_count };
  std::vector<double> initial_state(double* man);

  void declare(bool shared_carrier);

  bool owns_parameters_ = false;
  std::unique_ptr<const Model> owned_model_;  // an assembly's seat: its system, the case's carrier and settings
  const Model& model_;
  ParameterSet params_;
  std::string prefix_;  // "pilot." ("" for a seat run alone)
  SeatManDynamics ode_;
  std::string timed_event_[timed_count], rail_exit_event_, separation_event_;
  Summary summary_;
  SeatRecorder recorder_;
  const std::vector<double>& row() const;
  mutable std::vector<double> row_;
  mutable std::optional<double> row_stale_at_;  // the time of an evaluation not yet in row_
  // the loads the assembly's force elements put on its published bodies, into its
  // dynamics for one evaluation (then cleared)
  void take_outside_loads();
  void clear_outside_loads();
  void seat_alone_peaks(double t);
  void publish_bodies(const std::string& prefix);

  Body seat_body_;  // the seat/man, as published (its man alone's is his component's)
  OutsideLoad outside_;
  const SeatAloneComponent* seat_alone_ = nullptr;  // the one that leaves it (its summary's peaks)
  const ManAloneComponent* man_ = nullptr;          // its man alone (his air after separation)
  const RecoveryChuteComponent* chute_ = nullptr;   // its recovery chute (its summary's risers)
  const DrogueComponent* drogue_ = nullptr;         // its drogue (out: the principal air)
  const WordComponent* word_ = nullptr;             // its WORD (burning: the principal air)
  const SequencerComponent* sequencer_ = nullptr;   // its sequencer (its summary's mode)
  const CarrierComponent* carrier_ = nullptr;  // the shared carrier (null: its own)
  bool shared_carrier_ = false;
  std::vector<int> layout_slices_;  // slice id of carrier, seat (-1: none)
};

}  // namespace icarus
