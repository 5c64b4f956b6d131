#include "sim/components/sequencer.hpp"

#include <cmath>

#include "sim/components/ejection_seat.hpp"
#include "sim/core/units.hpp"

namespace icarus {

SequencerComponent::SequencerComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()), seat_(seat), unit_(seat.model().system.sequencer) {
  // the WORD release delays its decision table's rows name (sec. II)
  for (const SequencerRow& r : seat.model().system.sequencer.rows)
    declare_parameter(SequencerDynamics::delay_parameter_of(r.delay));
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
  unit_.open_container();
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
  unit_.sense(t, keas, pressure_altitude_ft(air.pressure_psf));
  schedule(ctl, t + seat_.params()[unit_.delay_parameter()], timed_word_release, word_release_event_);
}

// WORD release (the WORD's component reacts to the same event): below Y_RCO the
// container opens now.
void SequencerComponent::on_timed(int id, double* y, EventControl& ctl) {
  if (id != timed_word_release) return;
  unit_.release_word();
  const double p_seat = atmosphere(seat_.model().settings.atmosphere, seat_.seat_man_state(y)[11]).pressure_psf;
  if (p_seat >= unit_.container_opening_pressure_psf()) open_container(ctl);
}

bool SequencerComponent::witness_active(int i) const {
  return i == container_w_ && seat_.seat_man_body().moving() && unit_.word_released() &&
         !unit_.container_open();
}

void SequencerComponent::witness_values(double, const double* y, double* g) const {
  if (!witness_active(container_w_)) return;
  g[container_w_] =
      unit_.container_guard_psf(atmosphere(seat_.model().settings.atmosphere, seat_.seat_man_state(y)[11]).pressure_psf);
}

void SequencerComponent::on_witness(int i, double*, EventControl& ctl) {
  if (i == container_w_) open_container(ctl);
}

}  // namespace icarus
