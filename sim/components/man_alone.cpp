#include "sim/components/man_alone.hpp"

#include <cmath>
#include <fmt/format.h>

#include "sim/bodies/rigid_body.hpp"
#include "sim/components/assembly.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/harness.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"

namespace icarus {

ManAloneComponent::ManAloneComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      prefix_(seat.name().empty() ? std::string() : seat.name() + "."),
      unit_(seat.model().system.man, seat.params(), seat.model().settings.wind_efcs_ft_s),
      atmosphere_(seat.model().settings.atmosphere),
      terrain_ft_(seat.model().settings.terrain_elevation_ft),
      starts_free_(seat.model().settings.start == StartStage::man_chute) {
  state_ = declare_state("man alone (u v w p q r lambda0-3 x y z)", ManAloneDynamics::state_size);
  // his aerodynamics' scales and his rate damping's (sec. III.H, docs P-3)
  declare_parameters({Param::CF_M_scale, Param::CM_M_scale, Param::damp_M_scale});
  // his landing ends the run, as the seat/man's does (one event name: listed once)
  ground_ = declare_witness("ground_impact", Crossing::falling, true);
  body_.name = prefix_ + "man";
  body_.rigid = true;
  const ManAlone& man = seat.model().system.man;
  body_.points_ft = {{"riser_right", man.r_MRR}, {"riser_left", man.r_MLR}};
  // his channels (sensors find "man.ax" as before), NaN while he is in the seat
  const std::string n = prefix_ + "man.";
  const ManAloneOutputs& o = out_;
  declare_channel3(n, "x", "y", "z", "ft", [&o] { return o.r_E; });
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", [&o] { return o.v_E; });
  declare_channel3(n, "u", "v", "w", "ft/s", [&o] { return o.V_B; });
  declare_channel3(n, "p", "q", "r", "deg/s", [&o] { return Vec3(o.w_B / units::deg); });
  declare_channel3(n, "psi", "theta", "phi", "deg", [&o] { return euler_output_deg(o.A_ME); });
  declare_channel3(n, "ax", "ay", "az", "g", [&o] { return o.accel_g; });
  declare_channel3(n, "pdot", "qdot", "rdot", "deg/s^2", [&o] { return Vec3(o.w_dot / units::deg); });
  declare_channel(n + "airspeed", "ft/s", [&o] { return o.aero.airspeed_ft_s; });
  declare_channel(n + "alpha", "deg", [&o] { return o.aero.alpha_rad / units::deg; });
  declare_channel(n + "beta", "deg", [&o] { return o.aero.beta_rad / units::deg; });
  declare_channel3(prefix_ + "force.man_aero.", "x", "y", "z", "lbf", [&o] { return o.aero_w.force; });
  declare_channel3(prefix_ + "force.risers.", "x", "y", "z", "lbf", [&o] { return o.risers.force; });
}

void ManAloneComponent::connect(Assembly& assembly) {
  for (const auto& c : assembly.components())
    if (auto* h = dynamic_cast<const HarnessComponent*>(c.get()); h && &h->seat() == &seat_) harness_ = h;
}

// A man_chute start: free from the start (his seat's sequence placed him, released
// before him, with the canopy on his risers).
void ManAloneComponent::release(const Release&, double*) {
  if (starts_free_) unit_.start_free();
}

// His pose for force elements tied to him.
void ManAloneComponent::kinematics(double, const double* y) {
  body_.active = unit_.free();
  if (body_.active && body_.referenced) body_.set_rigid_state(slice(y, state_), atmosphere_);
}

// Sec. III.H: his aerodynamics and rate damping in the air at his C.G. (his seat
// system's one atmosphere after separation, docs G-3: his published body's when tied to
// something), the risers' wrench his seat's recovery chute computed for this instant, and
// what lines of other components put on him.
void ManAloneComponent::evaluate(const double* y, double* dy, ManAloneOutputs* d) {
  static const Wrench none{Vec3::Zero(), Vec3::Zero()};
  const double* m = slice(y, state_);
  OutsideLoad outside;
  const bool loaded = body_.referenced && !(body_.force_E.isZero(0.0) && body_.moment_B.isZero(0.0));
  if (loaded) outside = {body_.force_E, body_.moment_B, body_.force_B};
  // (the risers' and harness's share of it: his outputs' only)
  unit_.forces(m, slice(dy, state_), ManAloneDynamics::A_ME(m), d && harness_ ? harness_->risers_on_man() : none,
               body_.referenced ? body_.air : atmosphere(atmosphere_, m[11]), d, loaded ? &outside : nullptr);
}

void ManAloneComponent::derivatives(double, const double* y, double* dy) {
  if (unit_.free()) evaluate(y, dy, nullptr);
}

void ManAloneComponent::output_derivatives(double, const double* y, double* dy) {
  if (unit_.free()) evaluate(y, dy, &out_);
  else out_ = ManAloneOutputs::inactive();
}

void ManAloneComponent::witness_values(double, const double* y, double* g) const {
  if (unit_.free()) g[ground_] = ManAloneDynamics::height_above_ft(slice(y, state_), terrain_ft_);
}

void ManAloneComponent::on_witness(int i, double*, EventControl& ctl) {
  if (i == ground_) ctl.stop("ground_impact");  // the run's end reason, as the seat/man's
}

// One body becomes two: at his seat's separation he takes the seat/man's state.
void ManAloneComponent::on_event(const std::string& name, double* y, EventControl&) {
  if (unit_.free() || name != prefix_ + "seat_man_separation") return;
  const double* st = seat_.seat_man_state(y);
  unit_.separate(slice(y, state_), st, dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9])));
}

// Quaternion normalisation (sec. III.B) and the divergence check.
bool ManAloneComponent::after_step(double, double* y) {
  return settle_rigid_body_step(name(), "man alone", slice(y, state_), unit_.free());
}

}  // namespace icarus
