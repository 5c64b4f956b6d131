#include "sim/seat/man_alone.hpp"

#include <limits>

#include "sim/bodies/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"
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

ManAloneDynamics::ManAloneDynamics(const ManAlone& spec, const ParameterSet& p, const Vec3& wind_efcs)
    : man_(spec), p_(p), wind_(wind_efcs) {}

void ManAloneDynamics::separate(double* m, const double* st, const Mat3& A) {
  seat::rigid_body_from(m, st, A, man_.r_SM);
  stage_ = Stage::free;
}

void ManAloneDynamics::forces(const double* m, double* dm, const Mat3& A_ME, const Wrench& risers,
                              const AirState& air, ManAloneOutputs* d, const OutsideLoad* outside) const {
  const ManAlone& man = man_;
  const Vec3 V_M(m[0], m[1], m[2]), w_M(m[3], m[4], m[5]), r_M(m[10], m[11], m[12]);
  // erratum 2 (gravity -g a_ME12.., every force over m_M)
  AeroState ast;
  const Wrench aero = body_aero_wrench(man.aero, man.aero.r_ref, A_ME, m, wind_, air, 1.0, p_[Param::CF_M_scale],
                                       p_[Param::CM_M_scale], d ? &ast : nullptr);
  Wrench total = aero;
  // in his axes as each load was turned (the risers' F_RCRR = -A_ME F_MRR, sec. III.G)
  if (outside) total += Wrench{outside->force_B, outside->moment_B};
  total.moment += rate_damping_moment(man.aero, A_ME, m, wind_, air.density_slug_ft3, p_[Param::damp_M_scale]);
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

}  // namespace icarus
