#include "sim/seat/man_alone.hpp"
#include "sim/seat/channels.hpp"

#include "sim/bodies/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

ManAloneDynamics::ManAloneDynamics(const ManAlone& spec, const ParameterSet& p, const Vec3& wind_efcs, int slice)
    : man_(spec), p_(p), wind_(wind_efcs), slice_(slice) {}

void ManAloneDynamics::separate(double* y, const double* st, const Mat3& A) {
  seat::rigid_body_from(y + slice_, st, A, man_.r_SM);
  stage_ = Stage::free;
}

void ManAloneDynamics::forces(const double* y, double* dy, const Mat3& A_ME, const Wrench& risers,
                              const AirState& air, Outputs* d, const OutsideLoad* outside) const {
  const ManAlone& man = man_;
  const double* m = y + slice_;
  const Vec3 V_M(m[0], m[1], m[2]), w_M(m[3], m[4], m[5]), r_M(m[10], m[11], m[12]);
  // erratum 2 (gravity -g a_ME12.., every force over m_M)
  AeroState ast;
  const Wrench aero = body_aero_wrench(man.aero, man.aero.r_ref, A_ME, m, wind_, air, 1.0, p_[Param::CF_M_scale],
                                       p_[Param::CM_M_scale], d ? &ast : nullptr);
  Wrench total = aero;
  total += risers;
  if (outside) total += Wrench{A_ME * outside->force_E, outside->moment_B};
  total.moment += rate_damping_moment(man.aero, A_ME, m, wind_, air.density_slug_ft3, p_[Param::damp_M_scale]);
  rigid_body_derivative(man.mass, m, A_ME, total.force, total.moment, units::g0_ft_s2, dy + slice_);
  if (d) {
    d->man_r = r_M;
    d->A_ME = A_ME;
    d->man_V = V_M;
    d->man_w = w_M;
    d->man_v_E = A_ME.transpose() * V_M;
    d->man_accel_g = total.force / (man.mass.mass_slug * units::g0_ft_s2);
    d->man_aero = ast;
    d->man_aero_w = aero;
    d->man_risers = risers;
  }
}

// Its channels (sim/seat/channels.hpp): his state and aerodynamics, and the two
// loads on him (his aerodynamic force and the risers').
void ManAloneDynamics::declare_channels(SeatChannelTable& table) {
  using D = const Outputs&;
  table.body("man", true);
  table.add3("man.", "x", "y", "z", "ft", [](D d, double* o) { put3(o, d.man_r); });
  table.add3("man.", "xdot", "ydot", "zdot", "ft/s", [](D d, double* o) { put3(o, d.man_v_E); });
  table.add3("man.", "u", "v", "w", "ft/s", [](D d, double* o) { put3(o, d.man_V); });
  table.add3("man.", "p", "q", "r", "deg/s", [](D d, double* o) { put3(o, d.man_w / units::deg); });
  table.add3("man.", "psi", "theta", "phi", "deg", [](D d, double* o) { put3(o, euler_output_deg(d.A_ME)); });
  table.add3("man.", "ax", "ay", "az", "g", [](D d, double* o) { put3(o, d.man_accel_g); });
  table.add3("man.", "pdot", "qdot", "rdot", "deg/s^2", [](D d, double* o) { put3(o, d.man_w_dot / units::deg); });
  table.add("man.airspeed", "ft/s", [](D d, double* o) { *o = d.man_aero.airspeed_ft_s; });
  table.add("man.alpha", "deg", [](D d, double* o) { *o = d.man_aero.alpha_rad / units::deg; });
  table.add("man.beta", "deg", [](D d, double* o) { *o = d.man_aero.beta_rad / units::deg; });
  table.add3("force.man_aero.", "x", "y", "z", "lbf", [](D d, double* o) { put3(o, d.man_aero_w.force); });
  table.add3("force.risers.", "x", "y", "z", "lbf", [](D d, double* o) { put3(o, d.man_risers.force); });
}

}  // namespace icarus
