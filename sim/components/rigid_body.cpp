#include "sim/components/rigid_body.hpp"

#include <cmath>

#include "sim/core/units.hpp"
#include "sim/forces/seat_forces.hpp"

namespace icarus {

std::unique_ptr<Component> RigidBodySpec::make(const ParameterSet& p, const Environment& env) const {
  return std::make_unique<RigidBodyComponent>(*this, p, env);
}

namespace {
// Output convention for psi and phi: (-180, 180] deg (as the seat's channels).
Vec3 euler_out_deg(const Mat3& A) {
  const ModifiedEuler e = modified_euler_angles(A);
  auto wrap = [](double a) { return a > units::pi ? a - 2.0 * units::pi : a; };
  return Vec3(wrap(e.psi), e.theta, wrap(e.phi)) / units::deg;
}
}  // namespace

RigidBodyComponent::RigidBodyComponent(const RigidBodySpec& spec, const ParameterSet& p, const Environment& env)
    : Component(spec.name), spec_(spec), env_(env) {
  if (spec.force_scale) kF_ = p[*spec.force_scale];
  if (spec.moment_scale) kM_ = p[*spec.moment_scale];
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
  declare_channel3(n, "psi", "theta", "phi", "deg", on([&b] { return euler_out_deg(b.A_BE); }));
  declare_channel3(n, "ax", "ay", "az", "g", on([this] { return accel_g_; }));
  declare_channel3(n, "pdot", "qdot", "rdot", "deg/s^2", on([this] { return Vec3(w_dot_ / units::deg); }));
  declare_channel(n + "airspeed", "ft/s", on1([this] { return aero_state_.airspeed_ft_s; }));
  declare_channel(n + "alpha", "deg", on1([this] { return aero_state_.alpha_rad / units::deg; }));
  declare_channel(n + "beta", "deg", on1([this] { return aero_state_.beta_rad / units::deg; }));
}

// Released upright in straight flight: body x along the flight path, z down
// (rot_x(90 deg) of the wind axes), at rest in rotation, at the release point.
void RigidBodyComponent::release(const Release& r, double* y) {
  double* b = slice(y, state_);
  const Mat3 A_WE = modified_euler_dcm(r.heading_rad, r.flight_path_rad, 0.0);
  const Mat3 A_BE = rot_x(90.0 * units::deg) * A_WE;
  const Vec3 v_E = A_WE.transpose() * Vec3(r.true_airspeed_ft_s, 0.0, 0.0);
  const Vec3 V = A_BE * v_E;
  const Quat4 q = quaternion_from_dcm(A_BE);
  b[0] = V.x(); b[1] = V.y(); b[2] = V.z();
  b[3] = b[4] = b[5] = 0.0;
  b[6] = q[0]; b[7] = q[1]; b[8] = q[2]; b[9] = q[3];
  b[10] = 0.0; b[11] = r.altitude_ft; b[12] = 0.0;
  body_.active = true;
}

void RigidBodyComponent::kinematics(double, const double* y) {
  if (!body_.active) return;
  const double* s = slice(y, state_);
  body_.A_BE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  body_.V_B = Vec3(s[0], s[1], s[2]);
  body_.w_B = Vec3(s[3], s[4], s[5]);
  body_.r_E = Vec3(s[10], s[11], s[12]);
  body_.v_E = body_.A_BE.transpose() * body_.V_B;
  body_.air = atmosphere(env_.atmosphere, body_.r_E.y());
}

void RigidBodyComponent::derivatives(double, const double* y, double* dy) {
  if (!body_.active) return;
  const double* s = slice(y, state_);
  // sec. III.H: static aerodynamics from the table (force and moment scaled by the fit
  // parameters), or a payload's drag area along the relative wind
  Wrench total = body_aero_wrench(spec_.aero, spec_.aero.r_ref, body_.A_BE, s, env_.wind_efcs_ft_s, body_.air, 1.0,
                                  kF_, kM_, &aero_state_);
  if (spec_.drag_area_ft2 > 0.0 && aero_state_.airspeed_ft_s > 1e-9) {
    const Vec3 V_air = body_.V_B - body_.A_BE * env_.wind_efcs_ft_s;
    total.force -= aero_state_.qbar_psf * spec_.drag_area_ft2 * V_air / aero_state_.airspeed_ft_s;
  }
  total.force += body_.A_BE * body_.force_E;  // the lines, at their attachment points
  total.moment += body_.moment_B;
  double* d = slice(dy, state_);
  // eq. 9-12 with gravity -g (a12, a22, a32) (erratum 2 for the man alone)
  rigid_body_derivative(spec_.mass, s, body_.A_BE, total.force, total.moment, units::g0_ft_s2, d);
  accel_g_ = total.force / (spec_.mass.mass_slug * units::g0_ft_s2);
  w_dot_ = Vec3(d[3], d[4], d[5]);
}

void RigidBodyComponent::witness_values(double, const double* y, double* g) const {
  g[ground_] = slice(y, state_)[11] - env_.terrain_elevation_ft;
}

void RigidBodyComponent::on_witness(int i, double*, EventControl& ctl) {
  if (i == ground_) ctl.stop("ground_impact");
}

bool RigidBodyComponent::after_step(double, double* y) {
  // quaternion normalisation (sec. III.B)
  double* q = slice(y, state_) + RigidBodyState::lambda;
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(qn > 0.0) || std::abs(qn - 1.0) <= 1e-10) return false;
  for (int i = 0; i < 4; ++i) q[i] /= qn;
  return true;
}

}  // namespace icarus
