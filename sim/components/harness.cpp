#include "sim/components/harness.hpp"

#include "sim/components/assembly.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/line.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/twist.hpp"
#include "sim/core/units.hpp"

namespace icarus {

HarnessComponent::HarnessComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      c_H_(seat.params()[Param::c_H]),
      reference_tension_lbf_(seat.model().system.man.weight_lbf),
      r_MRR_(seat.model().system.man.r_MRR),
      r_MLR_(seat.model().system.man.r_MLR) {
  declare_parameters_as_own(seat.owns_parameters());  // issue 31: NAME.ID
  declare_parameter(Param::c_H);  // docs P-6
  const RecoveryChute& rc = seat.model().system.recovery_chute;
  if (rc.line_twist) {  // docs P-10
    twist_on_ = true;
    twist_state_ = declare_state("riser twist (theta)", 1);
    // the twist held in the risers (deg), while they are in the run (held while slack)
    const std::string pre = seat.name().empty() ? std::string() : seat.name() + ".";
    declare_channel(pre + "chute.twist", "deg", [this] { return risers_in_ ? twist_rad_ / units::deg : nan(); });
    skirt_radius_ft_ = rc.skirt_radius_ft;
    eta_ = seat.params()[Param::eta_RC];
    v_h_ft_s_ = rc.riser_hysteresis_velocity_ft_s;
  }
}

void HarnessComponent::connect(Assembly& assembly) {
  const std::string pre = name().empty() ? std::string() : name() + ".";
  man_ = assembly.find_body(pre + "man");
  chute_ = assembly.find_body(pre + RecoveryChuteComponent::body_name);
  if (!man_ || !chute_) throw std::logic_error("harness of '" + name() + "': no man or recovery canopy body");
  for (int side = 0; side < 2; ++side) {
    riser_[side] = &assembly.required_part<const LineComponent>(pre + RecoveryChuteComponent::riser_names[side],
                                                               "harness of '" + name() + "'");
    reads_in_the_same_pass(*riser_[side], "the harness: its riser's pull and tension (forces pass)");
  }
}

void HarnessComponent::forces(double, const double* y) {
  damper_on_man_ = Wrench{Vec3::Zero(), Vec3::Zero()};
  if (twist_on_) twist_forces(y);
  if (c_H_ <= 0.0 || !riser_[0]->present() || !riser_[1]->present()) return;
  // the damper about the riser midpoint (docs P-6), reacted by the canopy; the risers'
  // attach points as their lines took them in this pass
  const Mat3& A_ME = man_->A_BE;
  const Vec3 conf_B = 0.5 * (r_MRR_ + r_MLR_);
  const HarnessLoad h = harness_load(c_H_, A_ME.transpose() * man_->w_B, 0.5 * (riser_[0]->from_r() + riser_[1]->from_r()),
                                     0.5 * (riser_[0]->from_v() + riser_[1]->from_v()), chute_->r_E, chute_->v_E,
                                     riser_[0]->tension_lbf() + riser_[1]->tension_lbf(), reference_tension_lbf_);
  chute_->force_E += h.force_on_canopy_E;
  const Vec3 F_B = -(A_ME * h.force_on_canopy_E);
  const Wrench damper{F_B, A_ME * h.moment_E + conf_B.cross(F_B)};
  damper_on_man_.force += damper.force;  // (after the twist's moment, docs P-10)
  damper_on_man_.moment += damper.moment;
  man_->add_body_wrench(damper.force, damper.moment);
}

// docs P-10: the risers twist when he yaws about them under the canopy (the law of
// sim/components/twist.hpp: k_t = T r_a R_s / L with the risers' hysteresis eta_RC, the
// canopy's yaw relaxing it), a moment about their axis on him alone.
void HarnessComponent::twist_forces(const double* y) {
  twist_ = LineTwist{};
  twist_rad_ = y[slices()[static_cast<std::size_t>(twist_state_)].offset];
  risers_in_ = riser_[0]->present() && riser_[1]->present();
  if (!risers_in_) return;
  const Vec3 at[2] = {riser_[0]->from_r(), riser_[1]->from_r()};
  twist_ = line_twist(at, 2, riser_[0]->tension_lbf() + riser_[1]->tension_lbf(), chute_->r_E,
                      (chute_->v_E - seat_.model().settings.wind_efcs_ft_s).norm(), man_->air.density_slug_ft3, *man_,
                      twist_rad_, skirt_radius_ft_, eta_, v_h_ft_s_);
  if (!twist_.carrying) return;
  const Vec3 M_B = twist_.moment_B(*man_);
  damper_on_man_.moment += M_B;  // his force.risers channels carry it with the damper's
  man_->add_body_moment(M_B);
}

void HarnessComponent::derivatives(double, const double*, double* dy) {
  if (twist_on_) dy[slices()[static_cast<std::size_t>(twist_state_)].offset] = twist_.theta_dot_rad_s();
}

Wrench HarnessComponent::risers_on_man() const {
  if (!riser_[0]->present() || !riser_[1]->present()) return Wrench{Vec3::Zero(), Vec3::Zero()};
  // the risers' pull on the man in his axes, each turned on its own (F_RCRR = -A_ME
  // F_MRR), as his body summed them, then the damper's
  const Mat3& A_ME = man_->A_BE;
  const Vec3 F_RCRR = -(A_ME * riser_[0]->force_on_to()), F_RCLR = -(A_ME * riser_[1]->force_on_to());
  Wrench w{F_RCRR + F_RCLR, r_MRR_.cross(F_RCRR) + r_MLR_.cross(F_RCLR)};
  w.force += damper_on_man_.force;
  w.moment += damper_on_man_.moment;
  return w;
}

}  // namespace icarus
