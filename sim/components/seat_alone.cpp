#include "sim/components/seat_alone.hpp"

#include <cmath>
#include <fmt/format.h>

#include "sim/bodies/rigid_body.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

namespace {
Vec3 nan3() { return Vec3::Constant(std::numeric_limits<double>::quiet_NaN()); }
}  // namespace

SeatAloneComponent::SeatAloneComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      prefix_(seat.name().empty() ? std::string() : seat.name() + "."),
      spec_(seat.model().system.seat_alone),
      terrain_ft_(seat.model().settings.terrain_elevation_ft) {
  state_ = declare_state("seat alone (u v w p q r lambda0-3 x y z)", state_size);
  // its aerodynamics' scales and its rate damping's (sec. III.I, docs P-3)
  declare_parameters_as_own(seat.owns_parameters());  // issue 31: NAME.ID
  declare_parameters({Param::CF_SA_scale, Param::CM_SA_scale, Param::damp_SA_scale});
  ground_ = declare_witness(ground_event, Crossing::falling, true);
  body_.name = prefix_ + body_name;
  body_.rigid = true;
  out_.r_E = out_.v_E = out_.accel_g = w_dot_ = nan3();
  out_.A_SAE = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
  // its channels, after its seat's (where every record has had them)
  const std::string n = prefix_ + "seat_alone.";
  const Body& b = body_;
  declare_channel3(n, "x", "y", "z", "ft", [this] { return out_.r_E; });
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", [this] { return out_.v_E; });
  declare_channel3(n, "p", "q", "r", "deg/s", [this, &b] { return free() ? Vec3(b.w_B / units::deg) : nan3(); });
  declare_channel3(n, "psi", "theta", "phi", "deg", [this] { return euler_output_deg(out_.A_SAE); });
  declare_channel3(n, "ax", "ay", "az", "g", [this] { return out_.accel_g; });
  declare_channel3(n, "pdot", "qdot", "rdot", "deg/s^2", [this] { return Vec3(w_dot_ / units::deg); });
}

void SeatAloneComponent::separate(const SeatAlone& spec, double* b, const double* st, const Mat3& A) {
  seat::rigid_body_from(b, st, A, spec.r_SSA);
}

void SeatAloneComponent::derivative(const SeatAlone& sa, const ParameterSet& p, const Vec3& wind, AtmosphereModel atm,
                                    const double* b, double* db, Outputs* d, const OutsideLoad* outside) {
  const Mat3 A = dcm_from_quaternion(Quat4(b[6], b[7], b[8], b[9]));
  const AirState air_sa = atmosphere(atm, b[11]);  // the seat alone falls away: its own air
  Wrench w = body_aero_wrench(sa.aero, sa.aero.r_ref, A, b, wind, air_sa, 1.0, p[Param::CF_SA_scale],
                              p[Param::CM_SA_scale]);
  w.moment += rate_damping_moment(sa.aero, A, b, wind, air_sa.density_slug_ft3, p[Param::damp_SA_scale]);
  if (outside) w += Wrench{A * outside->force_E, outside->moment_B};
  rigid_body_derivative(sa.mass, b, A, w.force, w.moment, units::g0_ft_s2, db);
  if (d) {
    d->r_E = Vec3(b[10], b[11], b[12]);
    d->A_SAE = A;
    d->v_E = A.transpose() * Vec3(b[0], b[1], b[2]);
    d->accel_g = w.force / (sa.mass.mass_slug * units::g0_ft_s2);
  }
}

// Its pose for its rates channel and for force elements tied to it.
void SeatAloneComponent::kinematics(double, const double* y) {
  body_.active = free();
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
  if (!free()) {
    out_.r_E = out_.v_E = out_.accel_g = w_dot_ = nan3();
    out_.A_SAE = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  OutsideLoad outside;
  const bool loaded = body_.referenced && !(body_.force_E.isZero(0.0) && body_.moment_B.isZero(0.0));
  if (loaded) outside = {body_.force_E, body_.moment_B, body_.force_B};
  double* ds = slice(dy, state_);
  const Model& m = seat_.model();
  derivative(spec_, seat_.params(), m.settings.wind_efcs_ft_s, m.settings.atmosphere, slice(y, state_), ds, &out_,
             loaded ? &outside : nullptr);
  w_dot_ = Vec3(ds[3], ds[4], ds[5]);
}

void SeatAloneComponent::witness_values(double, const double* y, double* g) const {
  if (free()) g[ground_] = slice(y, state_)[11] - terrain_ft_;  // its C.G. above the terrain
}

void SeatAloneComponent::on_witness(int i, double*, EventControl&) {
  if (i == ground_) stage_ = Stage::landed;  // it stops; the run goes on
}

// One body becomes two: at its seat's separation it takes the seat/man's state.
void SeatAloneComponent::on_event(const std::string& name, double* y, EventControl&) {
  if (stage_ != Stage::attached || name != prefix_ + "seat_man_separation") return;
  const double* st = seat_.seat_man_state(y);
  separate(spec_, slice(y, state_), st, dcm_from_quaternion(Quat4(st[6], st[7], st[8], st[9])));
  stage_ = Stage::free;
}

// Quaternion normalisation (sec. III.B) and the divergence check.
bool SeatAloneComponent::after_step(double, double* y) {
  return settle_rigid_body_step(name(), "seat alone", slice(y, state_), free());
}

}  // namespace icarus
