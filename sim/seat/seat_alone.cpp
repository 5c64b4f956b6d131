#include "sim/seat/seat_alone.hpp"

#include "sim/bodies/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"
#include "sim/forces/seat_forces.hpp"

namespace icarus {

SeatAloneDynamics::SeatAloneDynamics(const SeatAlone& spec, const ParameterSet& p, const Vec3& wind_efcs,
                                     AtmosphereModel atmosphere, int slice)
    : sa_(spec), p_(p), wind_(wind_efcs), atmosphere_(atmosphere), slice_(slice) {}

void SeatAloneDynamics::separate(double* y, const double* st, const Mat3& A) {
  const Vec3 V(st[0], st[1], st[2]), w(st[3], st[4], st[5]), r(st[10], st[11], st[12]);
  const Vec3& rho = sa_.r_SSA;
  double* b = y + slice_;
  const Vec3 Vb = V + w.cross(rho), rb = r + A.transpose() * rho;
  for (int i = 0; i < 3; ++i) {
    b[i] = Vb[i];
    b[3 + i] = w[i];
    b[10 + i] = rb[i];
  }
  for (int i = 0; i < 4; ++i) b[6 + i] = st[6 + i];
  stage_ = Stage::free;
}

void SeatAloneDynamics::forces(const double* y, double* dy, Outputs* d) const {
  const double* b = y + slice_;
  const Mat3 A = dcm_from_quaternion(Quat4(b[6], b[7], b[8], b[9]));
  const AirState air_sa = atmosphere(atmosphere_, b[11]);  // the seat alone falls away: its own air
  const auto& sa = sa_;
  Wrench w = body_aero_wrench(sa.aero, sa.aero.r_ref, A, b, wind_, air_sa, 1.0, p_[Param::CF_SA_scale],
                              p_[Param::CM_SA_scale]);
  w.moment += rate_damping_moment(sa.aero, A, b, wind_, air_sa.density_slug_ft3, p_[Param::damp_SA_scale]);
  rigid_body_derivative(sa.mass, b, A, w.force, w.moment, units::g0_ft_s2, dy + slice_);
  if (d) {
    d->sa_r = Vec3(b[10], b[11], b[12]);
    d->A_SAE = A;
    d->sa_v_E = A.transpose() * Vec3(b[0], b[1], b[2]);
    d->sa_accel_g = w.force / (sa.mass.mass_slug * units::g0_ft_s2);
  }
}

}  // namespace icarus
