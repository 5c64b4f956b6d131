#include "sim/components/rigid_body.hpp"

#include <algorithm>
#include <cmath>

#include <cmath>
#include <fmt/format.h>

#include "sim/core/units.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

std::unique_ptr<Component> RigidBodySpec::make(const ParameterSet& p, const Environment& env) const {
  return std::make_unique<RigidBodyComponent>(*this, p, env);
}

RigidBodyComponent::RigidBodyComponent(const RigidBodySpec& spec, const ParameterSet& p, const Environment& env)
    : Component(spec.name), spec_(spec), env_(env) {
  for (const auto& q : {spec.force_scale, spec.moment_scale, spec.damping_scale, spec.mass_scale})
    if (q) declare_parameter(*q);
  if (spec.force_scale) kF_ = p[*spec.force_scale];
  if (spec.moment_scale) kM_ = p[*spec.moment_scale];
  if (spec.damping_scale) kD_ = p[*spec.damping_scale];
  mass_ = spec.mass;
  if (spec.mass_scale) {  // mass and inertia together (a denser payload of the same shape)
    const double k = p[*spec.mass_scale];
    mass_ = MassProperties::make(k * spec.mass.mass_slug, k * spec.mass.inertia);
  }
  body_.name = spec.name;
  body_.rigid = true;
  body_.points_ft = spec.points_ft;
  state_ = declare_state("rigid body (u v w p q r lambda0-3 x y z)", RigidBodyState::size);
  ground_ = declare_witness("ground_impact", Crossing::falling, true);
  // channels: the names the sensors look up (fit/measurement.cpp), NaN while absent
  const Body& b = body_;
  auto on = [&b](auto f) { return [&b, f] { return b.active ? f() : Vec3::Constant(nan()); }; };
  auto on1 = [&b](auto f) { return [&b, f] { return b.active ? f() : nan(); }; };
  const std::string n = spec.name + ".";
  declare_channel3(n, "x", "y", "z", "ft", on([&b] { return b.r_E; }));
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", on([&b] { return b.v_E; }));
  declare_channel3(n, "u", "v", "w", "ft/s", on([&b] { return b.V_B; }));
  declare_channel3(n, "p", "q", "r", "deg/s", on([&b] { return Vec3(b.w_B / units::deg); }));
  declare_channel3(n, "psi", "theta", "phi", "deg", on([&b] { return euler_output_deg(b.A_BE); }));
  declare_channel3(n, "ax", "ay", "az", "g", on([this] { return accel_g_; }));
  declare_channel3(n, "pdot", "qdot", "rdot", "deg/s^2", on([this] { return Vec3(w_dot_ / units::deg); }));
  declare_channel(n + "airspeed", "ft/s", on1([this] { return aero_state_.airspeed_ft_s; }));
  declare_channel(n + "alpha", "deg", on1([this] { return alpha_rad() / units::deg; }));
  declare_channel(n + "beta", "deg", on1([this] { return beta_rad() / units::deg; }));
}

double RigidBodyComponent::weight_lbf() const { return mass_.mass_slug * units::g0_ft_s2; }

// (as body_aero_wrench: 0 <= alpha < 2 pi, beta from the side component; 0 at rest)
double RigidBodyComponent::alpha_rad() const {
  if (!angles_from_velocity_) return aero_state_.alpha_rad;
  if (!(v_air_body_.norm() > 1e-9)) return 0.0;
  const double alpha = std::atan2(v_air_body_.z(), v_air_body_.x());
  return alpha < 0 ? alpha + 2.0 * units::pi : alpha;
}
double RigidBodyComponent::beta_rad() const {
  if (!angles_from_velocity_) return aero_state_.beta_rad;
  const double V = v_air_body_.norm();
  return V > 1e-9 ? std::asin(std::clamp(v_air_body_.y() / V, -1.0, 1.0)) : 0.0;
}

// Released upright in straight flight at the release point (sim/bodies/rigid_body.hpp).
// At line stretch it trails the lines of the canopies tied to it (docs P-9): the lines
// that paid out behind it have turned it, so the mean of their points faces back along
// the flight path, where the canopy trails (CanopyComponent::release); packed, it
// leaves the aircraft upright.
void RigidBodyComponent::release(const Release& r, double* y) {
  Vec3 v_E;
  double* s = slice(y, state_);
  release_upright(r.true_airspeed_ft_s, r.altitude_ft, r.flight_path_rad, r.heading_rad, s, v_E);
  if (!r.packed && !body_.canopy_points_ft.empty() && spec_.trail_lines_at_line_stretch) {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& q : body_.canopy_points_ft) mean += q;
    mean /= static_cast<double>(body_.canopy_points_ft.size());
    if (v_E.norm() > 1e-9) turn_point_toward(s, mean, -v_E.normalized());
  }
  body_.active = true;
}

void RigidBodyComponent::kinematics(double, const double* y) {
  if (body_.active) body_.set_rigid_state(slice(y, state_), env_.atmosphere);
}

void RigidBodyComponent::derivatives(double, const double* y, double* dy) {
  if (!body_.active) return;
  const double* s = slice(y, state_);
  // sec. III.H: static aerodynamics from the table (force and moment scaled by the fit
  // parameters), or a payload's drag area along the relative wind
  Wrench total;
  if (spec_.aero.coefficients.empty()) {
    // a drag area alone reads no table: its angles of attack and sideslip are channels
    // only, computed when a row is sampled (angles()) rather than in every evaluation
    // (issue 30's cost per evaluation; the same expressions as body_aero_wrench's)
    v_air_body_ = Vec3(s[0], s[1], s[2]) - body_.A_BE * env_.wind_efcs_ft_s;
    const double V = v_air_body_.norm();
    aero_state_ = AeroState{};
    aero_state_.airspeed_ft_s = V;
    aero_state_.mach = V / body_.air.speed_of_sound_ft_s;
    aero_state_.qbar_psf = 0.5 * body_.air.density_slug_ft3 * V * V;
    angles_from_velocity_ = true;
  } else {
    total = body_aero_wrench(spec_.aero, spec_.aero.r_ref, body_.A_BE, s, env_.wind_efcs_ft_s, body_.air, 1.0, kF_,
                             kM_, &aero_state_);
    angles_from_velocity_ = false;
  }
  if (spec_.drag_area_ft2 > 0.0 && aero_state_.airspeed_ft_s > 1e-9) {
    const Vec3 V_air = body_.V_B - body_.A_BE * env_.wind_efcs_ft_s;
    total.force -= aero_state_.qbar_psf * spec_.drag_area_ft2 * V_air / aero_state_.airspeed_ft_s;
  }
  total.moment += rate_damping_moment(spec_.aero, body_.A_BE, s, env_.wind_efcs_ft_s, body_.air.density_slug_ft3, kD_);
  total.force += body_.A_BE * body_.force_E;  // the lines, at their attachment points
  total.moment += body_.moment_B;
  double* d = slice(dy, state_);
  // eq. 9-12 with gravity -g (a12, a22, a32) (erratum 2 for the man alone)
  rigid_body_derivative(mass_, s, body_.A_BE, total.force, total.moment, units::g0_ft_s2, d);
  accel_g_ = total.force / (mass_.mass_slug * units::g0_ft_s2);
  w_dot_ = Vec3(d[3], d[4], d[5]);
}

void RigidBodyComponent::witness_values(double, const double* y, double* g) const {
  g[ground_] = slice(y, state_)[11] - env_.terrain_elevation_ft;
}

void RigidBodyComponent::on_witness(int i, double*, EventControl& ctl) {
  if (i == ground_) ctl.stop("ground_impact");
}

bool settle_rigid_body_step(const std::string& component, const char* body, double* s, bool moving) {
  const bool renormalised = normalise_quaternion(s);
  auto who = [&] { return component.empty() ? std::string() : component + ": "; };
  for (int i = 0; i < RigidBodyState::size; ++i)
    if (!std::isfinite(s[i]))
      throw SimulationError(
          fmt::format("{}the state {} [{}] became {} (first non-finite quantity)", who(), body, i, s[i]));
  if (moving) {
    const double speed = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);  // |(u, v, w)|
    if (speed > max_body_speed_ft_s)
      throw SimulationError(fmt::format("{}the {} reached {:.4g} ft/s (more than {:g} ft/s): the run diverged", who(),
                                        body, speed, max_body_speed_ft_s));
  }
  return renormalised;
}

void settle_point_mass_step(const std::string& component, const char* body, const double* s, bool moving) {
  if (!moving) return;
  auto who = [&] { return component.empty() ? std::string() : component + ": "; };
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(s[i]))
      throw SimulationError(
          fmt::format("{}the state {} [{}] became {} (first non-finite quantity)", who(), body, i, s[i]));
  const double speed = std::sqrt(s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  if (speed > max_body_speed_ft_s)
    throw SimulationError(fmt::format("{}the {} reached {:.4g} ft/s (more than {:g} ft/s): the run diverged", who(),
                                      body, speed, max_body_speed_ft_s));
}

bool RigidBodyComponent::after_step(double, double* y) {
  return settle_rigid_body_step(name(), "rigid body", slice(y, state_), body_.active);
}

}  // namespace icarus
