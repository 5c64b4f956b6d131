#include "sim/components/sequencer.hpp"

#include <cmath>

#include <fmt/format.h>

#include "sim/components/ejection_seat.hpp"
#include "sim/core/atmosphere.hpp"
#include "sim/core/units.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

SequencerComponent::RunState SequencerComponent::sense(const Sequencer& spec, double t, double keas, double alt_p) {
  int row = -1;
  for (std::size_t i = 0; i < spec.rows.size(); ++i) {
    const auto& r = spec.rows[i];
    if (keas >= r.keas_lo && keas < r.keas_hi && alt_p >= r.alt_lo_ft && alt_p < r.alt_hi_ft) {
      row = static_cast<int>(i);
      break;
    }
  }
  if (row < 0)
    throw SimulationError(fmt::format("no sequencer row covers {:.1f} KEAS at {:.0f} ft pressure altitude "
                                      "(sbr_ignition, t = {:.4f} s)", keas, alt_p, t));
  RunState s;
  s.row = row;
  s.keas = keas;
  s.pressure_altitude_ft = alt_p;
  s.Y_RCO_psf = atmosphere(AtmosphereModel::us1976, spec.rows[static_cast<std::size_t>(row)].Y_RCO_ft).pressure_psf;
  return s;
}

const std::string& SequencerComponent::mode() const {
  static const std::string none;
  return s_.row < 0 ? none : spec_.rows[static_cast<std::size_t>(s_.row)].name;
}

Param SequencerComponent::delay_parameter_of(int delay) {
  const Param delays[3] = {Param::delay_short, Param::delay_intermediate, Param::delay_long};
  return delays[delay];
}

SequencerComponent::SequencerComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()), seat_(seat), spec_(seat.model().system.sequencer) {
  declare_parameters_as_own(seat.owns_parameters());  // issue 31: NAME.ID
  // the WORD release delays its decision table's rows name (sec. II)
  for (const SequencerRow& r : seat.model().system.sequencer.rows)
    declare_parameter(delay_parameter_of(r.delay));
  // the seat descends through the row's container-opening altitude (silent: the reaction
  // logs recovery_container_open, which WORD release may reach first)
  container_w_ = declare_witness("recovery_container_open", Crossing::rising, false);
  container_open_event_ = declare_event("recovery_container_open");
  word_release_event_ = declare_event("word_release");
  sbr_ignition_event_ = event_name("sbr_ignition");  // its seat/man's
}

// The container opens (its recovery chute's component reacts: a WORD lanyard already
// taut pulls the canopy out at once).
void SequencerComponent::open_container(EventControl& ctl) {
  s_.container_open = true;
  ctl.log(container_open_event_);
}

// SBR ignition (sec. II): the sequencer senses the seat's equivalent airspeed and
// pressure altitude now and takes its decision-table row; the WORD is released the row's
// delay later.
void SequencerComponent::on_event(const std::string& name, double* y, EventControl& ctl) {
  if (name != sbr_ignition_event_) return;
  const double t = ctl.t_s();
  const Model& m = seat_.model();
  const double* st = seat_.seat_man_state(y);
  const Mat3 A_SE = dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9]));
  const Vec3 V_air = Vec3(st[0], st[1], st[2]) - A_SE * m.settings.wind_efcs_ft_s;
  const AirState air = atmosphere(m.settings.atmosphere, st[11]);
  const double rho0 = atmosphere(AtmosphereModel::us1976, 0.0).density_slug_ft3;
  const double keas = units::ft_s_to_kt(V_air.norm() * std::sqrt(air.density_slug_ft3 / rho0));
  const RunState sensed = sense(spec_, t, keas, pressure_altitude_ft(air.pressure_psf));
  s_.row = sensed.row, s_.keas = sensed.keas, s_.pressure_altitude_ft = sensed.pressure_altitude_ft;
  s_.Y_RCO_psf = sensed.Y_RCO_psf;
  const Param delay = delay_parameter_of(spec_.rows.at(static_cast<std::size_t>(s_.row)).delay);
  schedule(ctl, t + seat_.params()[delay], timed_word_release, word_release_event_);
}

// WORD release (the WORD's component reacts to the same event): below Y_RCO the
// container opens now.
void SequencerComponent::on_timed(int id, double* y, EventControl& ctl) {
  if (id != timed_word_release) return;
  s_.word_released = true;
  const double p_seat = atmosphere(seat_.model().settings.atmosphere, seat_.seat_man_state(y)[11]).pressure_psf;
  if (p_seat >= s_.Y_RCO_psf) open_container(ctl);
}

bool SequencerComponent::witness_active(int i) const {
  return i == container_w_ && seat_.seat_man_body().moving() && s_.word_released && !s_.container_open;
}

void SequencerComponent::witness_values(double, const double* y, double* g) const {
  if (!witness_active(container_w_)) return;
  // pressure minus the opening pressure: rises through 0 as the seat descends through the
  // row's opening altitude
  g[container_w_] = atmosphere(seat_.model().settings.atmosphere, seat_.seat_man_state(y)[11]).pressure_psf - s_.Y_RCO_psf;
}

void SequencerComponent::on_witness(int i, double*, EventControl& ctl) {
  if (i == container_w_) open_container(ctl);
}

}  // namespace icarus
