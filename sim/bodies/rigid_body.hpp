#pragma once
// Rigid bodies (13 states) and point masses (6 states), TR-3098 sec. III.B
// (seat/man; the man-alone and seat-alone bodies of III.H-I have the same form).
#include "sim/core/frames.hpp"

namespace icarus {

// Inertia tensor with the report's sign convention:
// [ Ixx -Ixy -Ixz; -Ixy Iyy -Iyz; -Ixz -Iyz Izz ] (eq. 12), slug ft^2.
struct InertiaProducts {
  double Ixx, Iyy, Izz, Ixy, Ixz, Iyz;
};
Mat3 inertia_tensor(const InertiaProducts& i);

struct MassProperties {
  double mass_slug = 0.0;
  Mat3 inertia = Mat3::Identity();
  Mat3 inertia_inv = Mat3::Identity();  // precomputed with an LLT solve (erratum 1)
  static MassProperties make(double mass_slug, const Mat3& inertia);
};

// State slice of a rigid body: u v w (ft/s, body) p q r (rad/s, body)
// lambda0..3 (quaternion of A_BE) x y z (ft, EFCS).
struct RigidBodyState {
  static constexpr int size = 13;
  static constexpr int u = 0, p = 3, lambda = 6, pos = 10;
  const double* s;
  Vec3 velocity() const { return {s[0], s[1], s[2]}; }
  Vec3 omega() const { return {s[3], s[4], s[5]}; }
  Quat4 quaternion() const { return {s[6], s[7], s[8], s[9]}; }
  Vec3 position() const { return {s[10], s[11], s[12]}; }
};

// Renormalises a rigid body's quaternion (its lambda0..3 states) when its norm has
// drifted more than 1e-10 from one (sec. III.B: A_BE is built from lambda/|lambda|, so
// this is rare). Returns whether it changed the state (the integrator then restarts).
bool normalise_quaternion(double* rigid_state13);

// No escape-system body is faster than this (Mach 18: an ejected seat reaches a few
// hundred ft/s, a WORD rocket or a canopy snatched on its lines a few thousand): a body
// past it means the run diverged.
inline constexpr double max_body_speed_ft_s = 2e4;

// Angular acceleration from Euler's equation (8)/(12): I wdot = -w x (I w) + M,
// solved with the precomputed inverse instead of Cramer's rule (13)-(15).
Vec3 angular_acceleration(const MassProperties& mp, const Vec3& omega, const Vec3& moment);

// Derivative of the 13 states given the external non-gravitational force and moment
// in body axes (eq. 9-11, 12, quaternion rate, position rate). Gravity enters as
// -g (a12, a22, a32): the EFCS y axis is up. A_BE is passed in so callers that
// already built it do not build it twice.
void rigid_body_derivative(const MassProperties& mp, const double* state, const Mat3& A_BE,
                           const Vec3& force_body, const Vec3& moment_body, double g,
                           double* dstate);

// A rigid body released upright in straight flight (a drop or drogue test): body x
// along the flight path, z down (rot_x(90 deg) of the wind axes), at rest in rotation,
// at (0, altitude, 0). Writes its 13 states; returns A_BE, and v_E the release velocity.
Mat3 release_upright(double true_airspeed_ft_s, double altitude_ft, double flight_path_rad, double heading_rad,
                     double* state13, Vec3& v_E);

// Turns a released body (its 13 states, velocity v_E unchanged in EFCS) by the least
// rotation that points its body-axis direction point_B along dir_E: a body at line
// stretch trails its lines (docs/formulation.md P-9). Returns the new A_BE; a zero
// point_B or dir_E leaves the body as it was.
Mat3 turn_point_toward(double* state13, const Vec3& point_B, const Vec3& dir_E);

// Point mass: x y z xdot ydot zdot in EFCS.
struct PointMassState {
  static constexpr int size = 6;
};
void point_mass_derivative(double mass_slug, const double* state, const Vec3& force_efcs,
                           double g, double* dstate);

}  // namespace icarus
