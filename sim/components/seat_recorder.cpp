#include "sim/components/seat_recorder.hpp"

#include <algorithm>
#include <cmath>

#include "sim/analysis/dri.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/man_alone.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/sequencer.hpp"
#include "sim/components/word.hpp"
#include "sim/core/atmosphere.hpp"
#include "sim/core/units.hpp"

namespace icarus {

bool SeatRecorder::man_free() const { return man_ && man_->free(); }

namespace {

// t, then the channels the units declare (SeatManDynamics::channel_table)
std::vector<Channel> make_channels_impl() {
  std::vector<Channel> c = {{"t", "s"}};
  for (const auto& [name, unit] : SeatManDynamics::channel_table().columns()) c.push_back({name, unit});
  return c;
}

StateSnapshot snapshot(double t, const Outputs& d) {
  StateSnapshot s;
  s.valid = true;
  s.t_s = t;
  s.position_ft = d.r_S;
  s.velocity_efcs_ft_s = d.v_E;
  // velocity of the carrier point coincident with the seat/man C.G.
  const Vec3 r_AS = d.kin.A_AE * (d.r_S - d.kin.r_A);
  const Vec3 v_point = d.kin.A_AE.transpose() * (d.kin.V_A + d.kin.omega_A.cross(r_AS));
  s.velocity_rel_carrier_ft_s = d.v_E - v_point;
  s.body_velocity_ft_s = d.V_S;
  s.rates_deg_s = d.w_S / units::deg;
  s.euler_deg = euler_output_deg(d.A_SE);
  s.airspeed_ft_s = d.aero.airspeed_ft_s;
  s.alpha_deg = d.aero.alpha_rad / units::deg;
  s.beta_deg = d.aero.beta_rad / units::deg;
  s.mach = d.aero.mach;
  return s;
}

// Peaks of every active body and line from one evaluated instant.
// man: his outputs while he is free (null: in the seat); chute: its outputs (null: none)
// drogue: its unit (null: none); bridle, lanyard: the drogue's and the WORD's lines (null: none)
void update_peaks(Summary& sm, double t, const Outputs& d, const SeatManDynamics& dyn, const ManAloneOutputs* man,
                  const LineComponent* const* risers, const DrogueComponent* drogue, const LineComponent* bridle,
                  const LineComponent* lanyard) {
  if (dyn.seat_man_body().active()) {
    sm.seat_man.update(t, d.accel_g);
    sm.apex_altitude_ft = std::max(sm.apex_altitude_ft, d.r_S.y());
  }
  if (man) sm.apex_altitude_ft = std::max(sm.apex_altitude_ft, man->r_E.y());
  if (drogue && bridle && drogue->line_stretched() && bridle->tension_lbf() > sm.bridle_tension_lbf.value)
    sm.bridle_tension_lbf = {bridle->tension_lbf(), t};
  if (lanyard && lanyard->stage() == LineComponent::Stage::in && lanyard->tension_lbf() > sm.lanyard_tension_lbf.value)
    sm.lanyard_tension_lbf = {lanyard->tension_lbf(), t};
  if (man) {
    sm.man_alone.update(t, man->accel_g);
    if (risers[0])
      for (int i = 0; i < 2; ++i)
        if (risers[i]->present() && risers[i]->tension_lbf() > sm.riser_tension_lbf[i].value)
          sm.riser_tension_lbf[i] = {risers[i]->tension_lbf(), t};
  }
}


}  // namespace

const std::vector<Channel>& trajectory_channels() {
  static const std::vector<Channel> c = make_channels_impl();
  return c;
}

SeatRecorder::SeatRecorder(SeatManDynamics& dynamics, Summary& summary, std::string event_prefix)
    : ode_(dynamics), L_(dynamics.layout()), sm_(summary), prefix_(std::move(event_prefix)),
      dy_(static_cast<std::size_t>(ode_.size())) {}

// The outputs at t under the phase in force now, with the angular accelerations from
// the derivative (zero for the seat while locked to the carrier).
void SeatRecorder::evaluate(double t, const double* y) {
  ode_.evaluate(t, y, dy_.data(), &diag_);
  const SeatManBodyDynamics& body = ode_.seat_man_body();
  auto rates = [&](const double* v, int body) { return Vec3(v[body + 3], v[body + 4], v[body + 5]); };
  if (body.active()) diag_.w_dot_S = body.locked() ? Vec3::Zero() : rates(dy_.data(), L_.seat);
}

void SeatRecorder::track_descent(double t) {
  if (!man_free() || !chute_ || !chute_->full()) return;
  const Model& m = ode_.model();
  DescentRow r;
  r.t_s = t;
  r.canopy_altitude_ft = chute_out_->r_E.y();
  r.body_altitude_ft = man_out_->r_E.y();
  r.line_tension_lbf = risers_[0]->tension_lbf() + risers_[1]->tension_lbf();
  r.body_weight_lbf = m.system.man.weight_lbf;
  r.system_weight_lbf = m.system.man.weight_lbf + m.system.recovery_chute.weight_lbf;
  r.drag_area_ft2 = chute_out_->drag_area_ft2;
  r.density_slug_ft3 = atmosphere(m.settings.atmosphere, man_out_->r_E.y()).density_slug_ft3;
  r.descent_rate_ft_s = -man_out_->v_E.y();
  descent_.update(r, sm_);
}

void SeatRecorder::sample(double t) {
  update_peaks(sm_, t, diag_, ode_, man_free() ? man_out_ : nullptr, risers_, drogue_, bridle_, lanyard_);
  track_descent(t);
  if (ode_.seat_man_body().active()) {
    dri_t_.push_back(t);
    dri_a_.push_back(-diag_.accel_g.z());
  }
}

void SeatRecorder::before_events(double t) {
  update_peaks(sm_, t, diag_, ode_, man_free() ? man_out_ : nullptr, risers_, drogue_, bridle_, lanyard_);
  before_ = diag_;
}

void SeatRecorder::after_events(double t, const std::vector<HybridEvent>& now) {
  update_peaks(sm_, t, diag_, ode_, man_free() ? man_out_ : nullptr, risers_, drogue_, bridle_, lanyard_);
  for (const auto& e : now) {
    if (e.name.size() <= prefix_.size() || e.name.compare(0, prefix_.size(), prefix_) != 0) continue;
    const std::string what = e.name.substr(prefix_.size());
    if (what == "rail_exit") sm_.rail_exit = snapshot(t, diag_);
    if (what == "seat_man_separation") sm_.separation_state = snapshot(t, before_);  // the seat/man as it separates
    if (what == "full_inflation") {
      sm_.full_inflation = true;
      sm_.full_inflation_t_s = t;
      // at the man (NaN: not free, as before)
      sm_.full_inflation_altitude_ft = man_out_ ? man_out_->r_E.y() : std::numeric_limits<double>::quiet_NaN();
    }
  }
}

void SeatRecorder::finish(double t, const std::string& end_reason) {
  if (ode_.seat_man_body().active()) sm_.final_state = snapshot(t, diag_);
  sm_.final_descent_rate_ft_s = man_free() ? -man_out_->v_E.y() : -diag_.v_E.y();
  descent_.finish(t, sm_);
  if (dri_t_.size() >= 2) {
    const DriResult dri = dynamic_response_index(dri_t_, dri_a_);
    sm_.dri = dri.dri;
    sm_.dri_t_s = dri.t_peak_s;
  }
  if (sequencer_) {
    sm_.mode = sequencer_->mode();
    sm_.mode_keas = sequencer_->sensed_keas();
    sm_.mode_pressure_altitude_ft = sequencer_->sensed_pressure_altitude_ft();
  }
  sm_.word_mode = word_ ? word_->mode() : "";
  sm_.has_word = word_ != nullptr;
  sm_.has_drogue = drogue_ != nullptr;
  sm_.t_end_s = t;
  sm_.end_reason = end_reason;
}

void SeatRecorder::fill_row(double t, std::vector<double>& row) const {
  SeatManDynamics::channel_table().fill(t, diag_, row);
}

}  // namespace icarus
