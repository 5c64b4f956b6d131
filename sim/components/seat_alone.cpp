#include "sim/components/seat_alone.hpp"

#include <cmath>
#include <fmt/format.h>

#include "sim/components/ejection_seat.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"

namespace icarus {

namespace {
Vec3 nan3() { return Vec3::Constant(std::numeric_limits<double>::quiet_NaN()); }
}  // namespace

SeatAloneComponent::SeatAloneComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      prefix_(seat.name().empty() ? std::string() : seat.name() + "."),
      unit_(seat.model().system.seat_alone, seat.params(), seat.model().settings.wind_efcs_ft_s,
            seat.model().settings.atmosphere, 0),
      terrain_ft_(seat.model().settings.terrain_elevation_ft) {
  state_ = declare_state("seat alone (u v w p q r lambda0-3 x y z)", SeatAloneDynamics::state_size);
  // its aerodynamics' scales and its rate damping's (sec. III.I, docs P-3)
  declare_parameters({Param::CF_SA_scale, Param::CM_SA_scale, Param::damp_SA_scale});
  ground_ = declare_witness(SeatAloneDynamics::ground_event, Crossing::falling, true);
  body_.name = prefix_ + body_name;
  body_.rigid = true;
  out_.r_E = out_.v_E = out_.accel_g = w_dot_ = nan3();
  out_.A_SAE = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
  // its channels, after its seat's (where every record has had them)
  const std::string n = prefix_ + "seat_alone.";
  const Body& b = body_;
  declare_channel3(n, "x", "y", "z", "ft", [this] { return out_.r_E; });
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", [this] { return out_.v_E; });
  declare_channel3(n, "p", "q", "r", "deg/s", [this, &b] { return unit_.free() ? Vec3(b.w_B / units::deg) : nan3(); });
  declare_channel3(n, "psi", "theta", "phi", "deg", [this] { return euler_output_deg(out_.A_SAE); });
  declare_channel3(n, "ax", "ay", "az", "g", [this] { return out_.accel_g; });
  declare_channel3(n, "pdot", "qdot", "rdot", "deg/s^2", [this] { return Vec3(w_dot_ / units::deg); });
}

// Its pose for its rates channel and for force elements tied to it.
void SeatAloneComponent::kinematics(double, const double* y) {
  body_.active = unit_.free();
  if (!body_.active) return;
  const double* s = slice(y, state_);
  if (body_.referenced) {
    body_.set_rigid_state(s, seat_.model().settings.atmosphere);
  } else {
    body_.w_B = Vec3(s[3], s[4], s[5]);  // its rates channel only
  }
}

// Sec. III.I: its aerodynamics and rate damping in its own air, and what lines of other
// components put on it.
void SeatAloneComponent::derivatives(double, const double* y, double* dy) {
  if (!unit_.free()) {
    out_.r_E = out_.v_E = out_.accel_g = w_dot_ = nan3();
    out_.A_SAE = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  OutsideLoad outside;
  const bool loaded = body_.referenced && !(body_.force_E.isZero(0.0) && body_.moment_B.isZero(0.0));
  if (loaded) outside = {body_.force_E, body_.moment_B, body_.force_B};
  double* ds = slice(dy, state_);
  unit_.forces(slice(y, state_), ds, &out_, loaded ? &outside : nullptr);
  w_dot_ = Vec3(ds[3], ds[4], ds[5]);
}

void SeatAloneComponent::witness_values(double, const double* y, double* g) const {
  if (unit_.free()) g[ground_] = unit_.height_above_ft(slice(y, state_), terrain_ft_);
}

void SeatAloneComponent::on_witness(int i, double*, EventControl&) {
  if (i == ground_) unit_.land();  // it stops; the run goes on
}

// One body becomes two: at its seat's separation it takes the seat/man's state.
void SeatAloneComponent::on_event(const std::string& name, double* y, EventControl&) {
  if (unit_.stage() != SeatAloneDynamics::Stage::attached || name != prefix_ + "seat_man_separation") return;
  const double* st = seat_.seat_man_state(y);
  unit_.separate(slice(y, state_), st, dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9])));
}

// Quaternion normalisation (sec. III.B) and the divergence check.
bool SeatAloneComponent::after_step(double, double* y) {
  return settle_rigid_body_step(name(), "seat alone", slice(y, state_), unit_.free());
}

}  // namespace icarus
