#pragma once
// What a run records of one SEU-3/A ejection seat (sim/components/ejection_seat.hpp; its
// seat/man's dynamics, sim/components/seat_man_dynamics.hpp, and the units beside it):
// its outputs at an instant (one evaluation with the angular accelerations from the
// derivative), the channel row of them (trajectory_channels() lists its columns), and
// the summary's peaks, DRI and snapshots at named events. simulate()'s recorder of a
// seat system and an ejection-seat component of an assembly both use it.
#include <limits>
#include <string>
#include <vector>

#include "sim/analysis/descent.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/components/line.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

class SequencerComponent;
class ManAloneComponent;
class WordComponent;
class DrogueComponent;
class RecoveryChuteComponent;
struct RecoveryChuteOutputs;
struct DrogueOutputs;
struct WordOutputs;
struct ManAloneOutputs;

// The channels of a seat system's escape sequence in column order: t, then those its
// units declare (sim/seat/channels.hpp). A run of a seat system adds its drogue's, its
// recovery chute's, its man alone's and its seat alone's after them (components of
// their own: model_channels has the run's whole list).
const std::vector<Channel>& trajectory_channels();

class SeatRecorder {
 public:
  // `event_prefix`: how the seat's events are named in the run ("" alone, or "pilot." as
  // a component of an assembly).
  SeatRecorder(SeatManDynamics& dynamics, Summary& summary, std::string event_prefix = {});

  // The outputs at t under the phase in force now (the seat's own state y), with the
  // angular accelerations from the derivative. Each call below reads the last one.
  void evaluate(double t, const double* y);
  // An instant of the output grid: peaks, the DRI's sample.
  void sample(double t);
  // The two sides of one event time (the state just before; just after, with the
  // events logged there).
  void before_events(double t);
  void after_events(double t, const std::vector<HybridEvent>& now);
  // The end of the run: the summary's last fields.
  void finish(double t, const std::string& end_reason);

  const Outputs& outputs() const { return diag_; }
  // Its man alone, a component of his own (sim/components/man_alone.*): his stage and the
  // outputs of his evaluation of the same instant (the assembly evaluates him after the
  // seat, before these watchers read them).
  void read_man_from(const ManAloneComponent* man, const ManAloneOutputs* outputs) {
    man_ = man;
    man_out_ = outputs;
  }
  // Its recovery chute, a component of its own (sim/components/recovery_chute.*): its
  // stage and the outputs of its evaluation of the same instant (after the seat's).
  // (and its risers: their peak tensions are the seat's)
  void read_chute_from(const RecoveryChuteComponent* chute, const RecoveryChuteOutputs* outputs,
                       const LineComponent* riser_right, const LineComponent* riser_left) {
    chute_ = chute;
    chute_out_ = outputs;
    risers_[0] = riser_right;
    risers_[1] = riser_left;
  }
  // Its drogue, a component of its own (sim/components/drogue.*), as its chute.
  // (and its bridle: its peak tension is the seat's)
  void read_drogue_from(const DrogueComponent* drogue, const DrogueOutputs* outputs, const LineComponent* bridle) {
    drogue_ = drogue;
    drogue_out_ = outputs;
    bridle_ = bridle;
  }
  // Its WORD, a component of its own (sim/components/word.*), as its chute.
  // (and its lanyard: its peak tension is the seat's)
  void read_word_from(const WordComponent* word, const WordOutputs* outputs, const LineComponent* lanyard) {
    word_ = word;
    word_out_ = outputs;
    lanyard_ = lanyard;
  }
  // Its sequencer, a component of its own (sim/components/sequencer.*): the row it took
  // and what it sensed, for the summary.
  void read_sequencer_from(const SequencerComponent* sequencer) { sequencer_ = sequencer; }
  // The row of the last evaluated instant, in trajectory_channels() order.
  void fill_row(double t, std::vector<double>& row) const;

 private:
  // Canopy carrying the man and steady descent (Summary) from one output row.
  void track_descent(double t);

  SeatManDynamics& ode_;
  const StateLayout L_;
  Summary& sm_;
  std::string prefix_;
  bool man_free() const;
  std::vector<double> dy_;
  Outputs diag_, before_;
  const ManAloneComponent* man_ = nullptr;
  const ManAloneOutputs* man_out_ = nullptr;
  const RecoveryChuteComponent* chute_ = nullptr;
  const RecoveryChuteOutputs* chute_out_ = nullptr;
  const DrogueComponent* drogue_ = nullptr;
  const DrogueOutputs* drogue_out_ = nullptr;
  const WordComponent* word_ = nullptr;
  const WordOutputs* word_out_ = nullptr;
  const LineComponent* risers_[2] = {nullptr, nullptr};
  const LineComponent* bridle_ = nullptr;
  const LineComponent* lanyard_ = nullptr;
  const SequencerComponent* sequencer_ = nullptr;
  std::vector<double> dri_t_, dri_a_;  // headward acceleration of the seat/man for the DRI
  DescentWatch descent_;
};

}  // namespace icarus
