#include "sim/seat/seat_alone.hpp"

#include "sim/bodies/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"
#include "sim/seat/points.hpp"
#include "sim/forces/seat_forces.hpp"

namespace icarus {

SeatAloneDynamics::SeatAloneDynamics(const SeatAlone& spec, const ParameterSet& p, const Vec3& wind_efcs,
                                     AtmosphereModel atmosphere, int slice)
    : sa_(spec), p_(p), wind_(wind_efcs), atmosphere_(atmosphere), slice_(slice) {}

void SeatAloneDynamics::separate(double* y, const double* st, const Mat3& A) {
  seat::rigid_body_from(y + slice_, st, A, sa_.r_SSA);
  stage_ = Stage::free;
}

void SeatAloneDynamics::forces(const double* y, double* dy, SeatAloneOutputs* d, const OutsideLoad* outside) const {
  const double* b = y + slice_;
  const Mat3 A = dcm_from_quaternion(Quat4(b[6], b[7], b[8], b[9]));
  const AirState air_sa = atmosphere(atmosphere_, b[11]);  // the seat alone falls away: its own air
  const auto& sa = sa_;
  Wrench w = body_aero_wrench(sa.aero, sa.aero.r_ref, A, b, wind_, air_sa, 1.0, p_[Param::CF_SA_scale],
                              p_[Param::CM_SA_scale]);
  w.moment += rate_damping_moment(sa.aero, A, b, wind_, air_sa.density_slug_ft3, p_[Param::damp_SA_scale]);
  if (outside) w += Wrench{A * outside->force_E, outside->moment_B};
  rigid_body_derivative(sa.mass, b, A, w.force, w.moment, units::g0_ft_s2, dy + slice_);
  if (d) {
    d->r_E = Vec3(b[10], b[11], b[12]);
    d->A_SAE = A;
    d->v_E = A.transpose() * Vec3(b[0], b[1], b[2]);
    d->accel_g = w.force / (sa.mass.mass_slug * units::g0_ft_s2);
  }
}

}  // namespace icarus
