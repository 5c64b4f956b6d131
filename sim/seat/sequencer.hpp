#pragma once
// The SEU-3/A sequencer (TR-3098 sec. II, docs S-1) as a unit of its own: at SBR
// ignition it senses the seat's equivalent airspeed and pressure altitude and takes the
// first row of its decision table that holds them (the WORD release delay and the
// recovery container's opening altitude); the container opens below that altitude. It
// owns its row, what it sensed and the container's state, changed only by its own
// reactions; its component (sim/components/sequencer.*) schedules what a row sets.
#include <string>

#include "sim/model.hpp"
#include "sim/params.hpp"

namespace icarus {

class SequencerDynamics {
 public:
  struct RunState {
    int row = -1;              // decision-table row taken at SBR ignition
    double keas = 0.0, pressure_altitude_ft = 0.0;  // what it sensed then
    double Y_RCO_psf = 0.0;    // pressure at which the recovery container opens
    bool word_released = false;  // the row's delay after SBR ignition has run out
    bool container_open = false;
  };

  explicit SequencerDynamics(const Sequencer& spec) : spec_(spec) {}

  const RunState& state() const { return s_; }
  void restore(const RunState& s) { s_ = s; }
  int row() const { return s_.row; }
  // The row's name ("" before SBR ignition) and what it sensed.
  const std::string& mode() const;
  double sensed_keas() const { return s_.keas; }
  double sensed_pressure_altitude_ft() const { return s_.pressure_altitude_ft; }
  bool word_released() const { return s_.word_released; }
  bool container_open() const { return s_.container_open; }
  double container_opening_pressure_psf() const { return s_.Y_RCO_psf; }

  // SBR ignition at t: the row holding (keas, pressure altitude), kept with what it
  // sensed; throws SimulationError naming both when no row covers them. Returns the row;
  // its delay parameter is delay_parameter().
  const SequencerRow& sense(double t, double keas, double pressure_altitude_ft);
  // The WORD release delay of the row taken (delay_short, _intermediate or _long).
  Param delay_parameter() const;
  static Param delay_parameter_of(int delay);  // a row's delay: 0 short, 1 intermediate, 2 long
  void release_word() { s_.word_released = true; }
  void open_container() { s_.container_open = true; }
  // Pressure minus the opening pressure (rises through 0 as the seat descends through
  // the row's opening altitude).
  double container_guard_psf(double pressure_psf) const { return pressure_psf - s_.Y_RCO_psf; }

 private:
  const Sequencer& spec_;
  RunState s_;
};

}  // namespace icarus
