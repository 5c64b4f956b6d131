#include "sim/components/word.hpp"

#include "sim/components/assembly.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/components/sequencer.hpp"

namespace icarus {

namespace {
Mat3 seat_attitude(const double* b) { return dcm_from_quaternion(Quat4(b[6], b[7], b[8], b[9])); }
}  // namespace

WordComponent::WordComponent(const EjectionSeatComponent& seat)
    : Component(seat.name()),
      seat_(seat),
      sys_(seat.model().system),
      p_(seat.params()),
      unit_(sys_.word, sys_.u_RR + sys_.u_LR, seat.params(), seat.model().settings.wind_efcs_ft_s) {
  state_ = declare_state("WORD rocket (x y z xdot ydot zdot)", WordDynamics::state_size);
  // its lanyard taut or slack (a restart only)
  lanyard_w_ = declare_witness(std::string(lanyard_name) + "_taut_or_slack", Crossing::either, false);
  ignition_event_ = declare_event("word_ignition");
  // what its seat's sequencer and recovery chute log that it reacts to
  release_event_ = event_name("word_release");
  spreader_gun_event_ = event_name("spreader_gun_fire");
  separation_event_ = event_name("seat_man_separation");
  const std::string pre = seat.name().empty() ? std::string() : seat.name() + ".";
  const std::string n = pre + body_name + ".";
  const WordOutputs& o = out_;
  declare_channel3(n, "x", "y", "z", "ft", [&o] { return o.r_E; });
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", [&o] { return o.v_E; });
  declare_channel(n + "thrust", "lbf", [&o] { return o.thrust_lbf; });
  declare_channel(pre + "line." + lanyard_name + ".tension", "lbf", [&o] { return o.lanyard_tension_lbf; });
}

void WordComponent::connect(Assembly& assembly) {
  const std::string pre = name().empty() ? std::string() : name() + ".";
  seat_body_ = assembly.find_body(pre + "seat");
  if (!seat_body_) throw std::logic_error("WORD of '" + name() + "': its seat publishes no seat/man body");
  for (const auto& c : assembly.components()) {
    if (auto* d = dynamic_cast<const DrogueComponent*>(c.get()); d && &d->seat() == &seat_) drogue_ = d;
    if (auto* r = dynamic_cast<const RecoveryChuteComponent*>(c.get()); r && &r->seat() == &seat_) chute_ = r;
    if (auto* q = dynamic_cast<const SequencerComponent*>(c.get()); q && &q->seat() == &seat_) sequencer_ = q;
  }
  if (!drogue_) throw std::logic_error("WORD of '" + name() + "': the assembly has no drogue beside it");
  if (!chute_) throw std::logic_error("WORD of '" + name() + "': the assembly has no recovery chute beside it");
  if (!sequencer_) throw std::logic_error("WORD of '" + name() + "': the assembly has no sequencer beside it");
  reads_in_the_same_pass(seat_, "the WORD: the air its seat's sequence computed (derivatives pass)");
}

WordComponent::LanyardEnd WordComponent::lanyard_end() const {
  if (!unit_.burning() || unit_.lanyard_cut()) return LanyardEnd::none;
  if (!sequencer_->unit().container_open() && seat_.seat_man_body().moving())
    return LanyardEnd::head_box;
  if (chute_->unit().out() && chute_->unit().on_lanyard()) return LanyardEnd::canopy;
  return LanyardEnd::none;
}

seat::Point WordComponent::head_box(const double* y) const {
  const double* s = seat_.seat_man_state(y);
  return seat::body_point(s, seat_attitude(s), sys_.word.r_SRCC);
}

// The sequencer releases it (sec. II: the decision table's delay after SBR ignition);
// it ignites dt_WRDI later. The spreader gun (docs F-4), or a bag's line stretch at
// seat/man separation (docs P-7), cuts its lanyard.
void WordComponent::on_event(const std::string& name, double*, EventControl& ctl) {
  if (name == release_event_ && unit_.stage() == WordDynamics::Stage::stowed) {
    unit_.release();
    schedule(ctl, ctl.t_s() + p_[Param::dt_WRDI], timed_ignition, ignition_event_);
  } else if (name == spreader_gun_event_ || name == separation_event_) {
    unit_.cut_lanyard();
  }
}

// Ignition (sec. III.F): Drogue-WORD when the drogue's line has stretched.
void WordComponent::on_timed(int id, double* y, EventControl& ctl) {
  if (id != timed_ignition) return;
  const double* s = seat_.seat_man_state(y);
  unit_.ignite(ctl.t_s(), state(y), s, seat_attitude(s), drogue_->on_its_line(y));
}

// The lanyard (sec. III.F, III.G phases 1-2): its pull on the head box into the
// seat/man's published body (F_WRDS = -A_SE F_SWRD, at r_SRCC), its pull on the canopy
// kept for the recovery chute (F_WRC = -F_RCW).
void WordComponent::forces(double, const double* y) {
  lanyard_on_word_.setZero();
  lanyard_on_chute_.setZero();
  lanyard_tension_lbf_ = unit_.burning() && !unit_.lanyard_cut() ? 0.0 : nan();
  switch (lanyard_end()) {
    case LanyardEnd::none: return;
    case LanyardEnd::head_box: {
      const double* s = seat_.seat_man_state(y);
      const LineState ls = unit_.lanyard(head_box(y), state(y));
      lanyard_on_word_ = ls.force_on_B;  // F_SWRD
      seat_body_->force_E += -ls.force_on_B;
      seat_body_->moment_B += sys_.word.r_SRCC.cross(seat_attitude(s) * (-ls.force_on_B));
      lanyard_tension_lbf_ = ls.tension_lbf;
      return;
    }
    case LanyardEnd::canopy: {
      const LineState ls = unit_.lanyard(seat::particle(chute_->state(y)), state(y));
      lanyard_on_word_ = ls.force_on_B;     // F_RCW
      lanyard_on_chute_ = -ls.force_on_B;  // F_WRC
      lanyard_tension_lbf_ = ls.tension_lbf;
      return;
    }
  }
}

void WordComponent::evaluate(double t, const double* y, double* dy, WordOutputs* d) {
  if (!unit_.burning()) return;
  // the lines on the WORD: the drogue's bridle (its forces pass, sec. III.E), then the lanyard
  Vec3 F_lines = Vec3::Zero();
  F_lines += drogue_->bridle_on_word();  // F_DCW = -F_WDC
  F_lines += lanyard_on_word_;
  // in the air its seat evaluated for this instant (docs G-3)
  unit_.rocket_forces(t, state(y), slice(dy, state_), F_lines, drogue_->on_its_line(y),
                      seat_.dynamics().principal_air(), d);
}

void WordComponent::derivatives(double t, const double* y, double* dy) { evaluate(t, y, dy, nullptr); }

void WordComponent::output_derivatives(double t, const double* y, double* dy) {
  out_ = WordOutputs::inactive();
  evaluate(t, y, dy, &out_);
  out_.lanyard_tension_lbf = lanyard_tension_lbf_;
}

bool WordComponent::witness_active(int i) const {
  if (i != lanyard_w_ || !unit_.burning() || unit_.lanyard_cut()) return false;
  const bool chute_on_lanyard = chute_->unit().out() && chute_->unit().on_lanyard();
  return (!sequencer_->unit().container_open() && seat_.seat_man_body().active()) ||
         chute_on_lanyard;
}

void WordComponent::witness_values(double, const double* y, double* g) const {
  if (!witness_active(lanyard_w_)) return;
  // to the canopy once it hangs on it, to the head box before
  const bool chute_on_lanyard = chute_->unit().out() && chute_->unit().on_lanyard();
  const Vec3 other = chute_on_lanyard ? seat::particle(chute_->state(y)).r : head_box(y).r;
  g[lanyard_w_] = (seat::particle(state(y)).r - other).norm() - sys_.word.l_WRDL_ft;
}

bool WordComponent::after_step(double, double* y) {
  settle_point_mass_step(name(), "WORD rocket", state(y), unit_.burning());
  return false;
}

}  // namespace icarus
