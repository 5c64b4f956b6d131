#include "sim/seat/sequencer.hpp"

#include <fmt/format.h>

#include "sim/core/atmosphere.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

const SequencerRow& SequencerDynamics::sense(double t, double keas, double alt_p) {
  int row = -1;
  for (std::size_t i = 0; i < spec_.rows.size(); ++i) {
    const auto& r = spec_.rows[i];
    if (keas >= r.keas_lo && keas < r.keas_hi && alt_p >= r.alt_lo_ft && alt_p < r.alt_hi_ft) {
      row = static_cast<int>(i);
      break;
    }
  }
  if (row < 0)
    throw SimulationError(fmt::format("no sequencer row covers {:.1f} KEAS at {:.0f} ft pressure altitude "
                                      "(sbr_ignition, t = {:.4f} s)", keas, alt_p, t));
  const auto& r = spec_.rows[row];
  s_.row = row;
  s_.keas = keas;
  s_.pressure_altitude_ft = alt_p;
  s_.Y_RCO_psf = atmosphere(AtmosphereModel::us1976, r.Y_RCO_ft).pressure_psf;
  return r;
}

const std::string& SequencerDynamics::mode() const {
  static const std::string none;
  return s_.row < 0 ? none : spec_.rows[static_cast<std::size_t>(s_.row)].name;
}

Param SequencerDynamics::delay_parameter_of(int delay) {
  const Param delays[3] = {Param::delay_short, Param::delay_intermediate, Param::delay_long};
  return delays[delay];
}

Param SequencerDynamics::delay_parameter() const { return delay_parameter_of(spec_.rows.at(s_.row).delay); }

}  // namespace icarus
