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
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

ManAloneOutputs ManAloneOutputs::inactive() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 v = Vec3::Constant(nan);
  ManAloneOutputs o;
  o.r_E = o.v_E = o.V_B = o.w_B = o.accel_g = o.w_dot = v;
  o.A_ME = Mat3::Constant(nan);
  o.aero = AeroState{nan, nan, nan, nan, nan, nan};
  o.aero_w = o.risers = Wrench{v, v};
  return o;
}

void ManAloneComponent::separate(const ManAlone& spec, double* m, const double* st, const Mat3& A) {
  seat::rigid_body_from(m, st, A, spec.r_SM);
}

void ManAloneComponent::derivative(const ManAlone& man, const ParameterSet& p, const Vec3& wind, const double* m,
                                   double* dm, const Mat3& A_ME, const Wrench& risers, const AirState& air,
                                   ManAloneOutputs* d, const OutsideLoad* outside) {
  const Vec3 V_M(m[0], m[1], m[2]), w_M(m[3], m[4], m[5]), r_M(m[10], m[11], m[12]);
  // erratum 2 (gravity -g a_ME12.., every force over m_M)
  AeroState ast;
  const Wrench aero = body_aero_wrench(man.aero, man.aero.r_ref, A_ME, m, wind, air, 1.0, p[Param::CF_M_scale],
                                       p[Param::CM_M_scale], d ? &ast : nullptr);
  Wrench total = aero;
  // in his axes as each load was turned (the risers' F_RCRR = -A_ME F_MRR, sec. III.G)
  if (outside) total += Wrench{outside->force_B, outside->moment_B};
  total.moment += rate_damping_moment(man.aero, A_ME, m, wind, air.density_slug_ft3, p[Param::damp_M_scale]);
  rigid_body_derivative(man.mass, m, A_ME, total.force, total.moment, units::g0_ft_s2, dm);
  if (d) {
    d->r_E = r_M;
    d->A_ME = A_ME;
    d->V_B = V_M;
    d->w_B = w_M;
    d->v_E = A_ME.transpose() * V_M;
    d->accel_g = total.force / (man.mass.mass_slug * units::g0_ft_s2);
    d->aero = ast;
    d->aero_w = aero;
    d->risers = risers;
    d->w_dot = Vec3(dm[3], dm[4], dm[5]);
  }
}

ManAloneComponent::ManAloneComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      prefix_(seat.name().empty() ? std::string() : seat.name() + "."),
      spec_(seat.model().system.man),
      atmosphere_(seat.model().settings.atmosphere),
      terrain_ft_(seat.model().settings.terrain_elevation_ft),
      starts_free_(seat.model().settings.start == StartStage::man_chute) {
  state_ = declare_state("man alone (u v w p q r lambda0-3 x y z)", state_size);
  // his aerodynamics' scales and his rate damping's (sec. III.H, docs P-3)
  declare_parameters_as_own(seat.owns_parameters());  // issue 31: NAME.ID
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
  harness_ = assembly.part<const HarnessComponent>(name());  // his seat's harness, under its name (none: none)
}

// A man_chute start: free from the start (his seat's sequence placed him, released
// before him, with the canopy on his risers).
void ManAloneComponent::release(const Release&, double*) {
  if (starts_free_) stage_ = Stage::free;
}

// His pose for force elements tied to him.
void ManAloneComponent::kinematics(double, const double* y) {
  body_.active = free();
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
  derivative(spec_, seat_.params(), seat_.model().settings.wind_efcs_ft_s, m, slice(dy, state_), A_ME(m),
             d && harness_ ? harness_->risers_on_man() : none, body_.referenced ? body_.air : atmosphere(atmosphere_, m[11]),
             d, loaded ? &outside : nullptr);
}

void ManAloneComponent::derivatives(double, const double* y, double* dy) {
  if (free()) evaluate(y, dy, nullptr);
}

void ManAloneComponent::output_derivatives(double, const double* y, double* dy) {
  if (free()) evaluate(y, dy, &out_);
  else out_ = ManAloneOutputs::inactive();
}

void ManAloneComponent::witness_values(double, const double* y, double* g) const {
  if (free()) g[ground_] = slice(y, state_)[11] - terrain_ft_;  // his C.G. above the terrain
}

void ManAloneComponent::on_witness(int i, double*, EventControl& ctl) {
  if (i == ground_) ctl.stop("ground_impact");  // the run's end reason, as the seat/man's
}

// One body becomes two: at his seat's separation he takes the seat/man's state.
void ManAloneComponent::on_event(const std::string& name, double* y, EventControl&) {
  if (free() || name != prefix_ + "seat_man_separation") return;
  const double* st = seat_.seat_man_state(y);
  separate(spec_, slice(y, state_), st, dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9])));
  stage_ = Stage::free;
}

// Quaternion normalisation (sec. III.B) and the divergence check.
bool ManAloneComponent::after_step(double, double* y) {
  return settle_rigid_body_step(name(), "man alone", slice(y, state_), free());
}

}  // namespace icarus
