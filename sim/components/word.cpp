#include "sim/components/word.hpp"

#include "sim/components/assembly.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

void WordComponent::ignite(const Word& wd, const Vec3& sustainer_axes, RunState& s, double t, double* word,
                           const double* st, const Mat3& A, const std::optional<Vec3>& drogue_r) {
  const Vec3 V(st[0], st[1], st[2]), w(st[3], st[4], st[5]), r(st[10], st[11], st[12]);
  Vec3 u;
  if (drogue_r) {
    // Drogue-WORD: along the line to the drogue chute
    u = (*drogue_r - r - A.transpose() * wd.r_SWRDR).normalized();
    s.drogue_mode = true;
  } else {
    // Inertia-WORD: opposite the sustainer thrust, u_WRD = -A^T (u_RR + u_LR)/|..|
    // as printed (F-1), or along the configured axis (docs P-5)
    u = wd.inertia_axis_smcs ? Vec3(A.transpose() * *wd.inertia_axis_smcs)
                             : Vec3(-(A.transpose() * sustainer_axes).normalized());
    s.u_inertia = u;  // the drogue stays on its line to the WORD (docs E-3)
  }
  const Vec3 rw = r + A.transpose() * wd.r_SWRDA + wd.d_cg_ft * u;
  const Vec3 vw = A.transpose() * (V + w.cross(wd.r_SWRDA));
  for (int i = 0; i < 3; ++i) {
    word[i] = rw[i];
    word[3 + i] = vw[i];
  }
  s.stage = Stage::burning;
  s.t_ignition_s = t;
}

void WordComponent::rocket_forces(const Word& wd, const Vec3& wind, const RunState& s, double t, const double* wdst,
                                  double* dwd, const Vec3& F_word, const std::optional<Vec3>& drogue_r,
                                  const AirState& air, WordOutputs* d) {
  const seat::Point word = seat::particle(wdst);
  const Vec3 V_A = word.v - wind;
  const double V = V_A.norm();
  const double E = 0.5 * air.density_slug_ft3 * wd.cd.eval1(V / air.speed_of_sound_ft_s) * wd.area_ft2 * V;
  Vec3 u = s.u_inertia;
  if (s.drogue_mode && drogue_r) {
    const Vec3 r = *drogue_r - word.r;  // r_WRDDC
    if (r.norm() > 1e-9) u = r.normalized();
  }
  const double T = wd.thrust_lbf.eval1(t - s.t_ignition_s);
  const Vec3 a = (-E * V_A + T * u + F_word) / wd.mass_slug - Vec3(0.0, units::g0_ft_s2, 0.0);
  seat::particle_rate(dwd, word.v, a);
  if (d) {
    d->r_E = word.r;
    d->v_E = word.v;
    d->thrust_lbf = T;
  }
}

WordComponent::WordComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      sys_(seat.model().system),
      p_(seat.params()) {
  state_ = declare_state("WORD rocket (x y z xdot ydot zdot)", state_size);
  declare_parameters_as_own(seat.owns_parameters());  // issue 31: NAME.ID
  declare_parameter(Param::dt_WRDI);  // its ignition after release (docs F-2); k_SWRD is its lanyard's
  ignition_event_ = declare_event("word_ignition");
  release_event_ = event_name("word_release");  // its seat's sequencer's
  const std::string pre = seat.name().empty() ? std::string() : seat.name() + ".";
  const std::string n = pre + body_name + ".";
  const WordOutputs& o = out_;
  declare_channel3(n, "x", "y", "z", "ft", [&o] { return o.r_E; });
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", [&o] { return o.v_E; });
  declare_channel(n + "thrust", "lbf", [&o] { return o.thrust_lbf; });
  body_ = seat_point_mass(pre + body_name);
}

LineSpec WordComponent::lanyard_spec(const EjectionSeatComponent& seat) {
  const SeatSystem& sys = seat.model().system;
  LineSpec l = LineSpec::of_seat(seat.name(), lanyard_name);  // summary.json: peak_line_tension_lbf.word_lanyard
  const std::string pre = l.prefix();
  l.enters_on = {pre + "word_ignition"};
  l.from = pre + "seat.head_box";  // r_SRCC: F_WRDS = -A_SE F_SWRD on the seat/man
  l.to = pre + body_name;
  // the container open: loose until the canopy leaves it on the lanyard (F_WRC = -F_RCW)
  l.later_ends = {{{pre + "recovery_container_open"}, "", ""},
                  {{pre + "recovery_line_stretch"}, pre + RecoveryChuteComponent::body_name, pre + body_name}};
  // docs F-4, P-7, P-15: where the recovery chute lets its extractor go
  l.cut_on = RecoveryChuteComponent::extractor_cut_on(sys, pre);
  l.free_length_ft = sys.word.l_WRDL_ft;
  l.stiffness_param = seat.parameter(Param::k_SWRD);
  l.hysteresis_param = seat.parameter(Param::eta_WRD);  // docs E-3, P-1 (0: the printed spring)
  l.hysteresis_velocity_ft_s = sys.word.lanyard_hysteresis_velocity_ft_s;
  return l;
}

void WordComponent::connect(Assembly& assembly) {
  const std::string lanyard = (name().empty() ? std::string() : name() + ".") + lanyard_name;
  const std::string who = "WORD of '" + name() + "'";
  drogue_ = assembly.part<const DrogueComponent>(name());  // its seat's, under its name (none: always the Inertia-WORD)
  if (!drogue_ && sys_.has_drogue) throw std::logic_error(who + ": the assembly has no drogue");
  lanyard_ = &assembly.required_part<const LineComponent>(lanyard, who);
  reads_in_the_same_pass(seat_, "the WORD: the air its seat computed (derivatives pass)");
}

void WordComponent::kinematics(double, const double* y) {
  body_.active = burning();
  if (body_.active && body_.referenced) body_.set_point_state(state(y));
}

// The sequencer releases it (sec. II: the decision table's delay after SBR ignition);
// it ignites dt_WRDI later.
void WordComponent::on_event(const std::string& name, double*, EventControl& ctl) {
  if (name == release_event_ && s_.stage == Stage::stowed) {
    s_.stage = Stage::released;
    schedule(ctl, ctl.t_s() + p_[Param::dt_WRDI], timed_ignition, ignition_event_);
  }
}

// Ignition (sec. III.F): Drogue-WORD when the drogue's line has stretched.
void WordComponent::on_timed(int id, double* y, EventControl& ctl) {
  if (id != timed_ignition) return;
  const double* s = seat_.seat_man_state(y);
  ignite(sys_.word, sys_.u_RR + sys_.u_LR, s_, ctl.t_s(), state(y), s, seat::attitude(s), (drogue_ ? drogue_->on_its_line(y) : std::nullopt));
}

void WordComponent::evaluate(double t, const double* y, double* dy, WordOutputs* d) {
  if (!burning()) return;
  // the lines on the WORD (their forces pass): the drogue's bridle (F_DCW = -F_WDC, sec.
  // III.E), then the lanyard; in the air its seat evaluated for this instant (docs G-3)
  rocket_forces(sys_.word, seat_.model().settings.wind_efcs_ft_s, s_, t, state(y), slice(dy, state_), body_.force_E,
                (drogue_ ? drogue_->on_its_line(y) : std::nullopt), seat_.dynamics().principal_air(), d);
}

void WordComponent::derivatives(double t, const double* y, double* dy) { evaluate(t, y, dy, nullptr); }

void WordComponent::output_derivatives(double t, const double* y, double* dy) {
  out_ = WordOutputs{};
  evaluate(t, y, dy, &out_);
}

bool WordComponent::after_step(double, double* y) {
  settle_point_mass_step(name(), "WORD rocket", state(y), burning());
  return false;
}

}  // namespace icarus
