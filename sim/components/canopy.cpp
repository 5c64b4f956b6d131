#include "sim/components/canopy.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <set>
#include <stdexcept>

#include "sim/components/assembly.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/core/units.hpp"
#include "sim/forces/elastic_line.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

std::unique_ptr<Component> CanopySpec::make(const ParameterSet& p, const Environment& env) const {
  return std::make_unique<CanopyComponent>(*this, p, env);
}

namespace {
constexpr int timed_full_inflation = 0;
constexpr int timed_pack_opening = 1;
constexpr int timed_disreef = 2;  // + the cutter's index (docs P-14)
}  // namespace

CanopyComponent::CanopyComponent(const CanopySpec& spec, const ParameterSet& p, const Environment& env)
    : Component(spec.name), spec_(spec), env_(env), k_fill_ft_(p[spec.fill_distance]), n_fill_(p[spec.fill_exponent]),
      area_scale_(p[spec.drag_area_scale]), mass_slug_(p[spec.mass_scale] * spec.mass_slug),
      // (its deployment delay only where it has a pilot chute's: an own parameter has a
      // value only where its component binds it)
      t_deploy_s_(spec.deployment && spec.deployment->method == CanopyDeployment::Method::pilot_chute
                      ? p[spec.deploy_delay]
                      : 0.0) {
  declare_parameters({spec.fill_distance, spec.fill_exponent, spec.drag_area_scale, spec.mass_scale});
  if (spec.overinflates) {  // docs P-13
    declare_parameters({spec.overinflation, spec.overinflation_ramp});
    Cx_ = p[spec.overinflation];
    t_Cx_s_ = p[spec.overinflation_ramp];
  }
  // docs P-14: its reefed stages' drag-area ratios, cutter times and fill distances
  for (std::size_t i = 0; i < spec.reefing.size(); ++i) {
    const ReefStage& r = spec.reefing[i];
    declare_parameters({r.ratio, r.disreef, r.fill_distance});
    reef_ratio_[i] = p[r.ratio];
    reef_t_s_[i] = p[r.disreef];
    reef_k_ft_[i] = p[r.fill_distance];
    const std::string k = std::to_string(i + 1);
    reef_cut_[i] = declare_event("disreef_" + k);         // stage i+1's cutter fires
    reef_full_[i] = declare_event("reefed_full_" + k);    // stage i+1 at its steady drag area
    reef_skipped_[i] = declare_event("reef_skipped_" + k);  // its cutter fired before the stage began
  }
  // its deployment delay: a pilot chute's pack opening after release (a static line
  // deploys by its own length)
  if (spec.deployment && spec.deployment->method == CanopyDeployment::Method::pilot_chute)
    declare_parameter(spec.deploy_delay);
  body_.name = spec.name;
  body_.rigid = false;
  state_ = declare_state("point mass (x y z xdot ydot zdot)", 6);
  fill_.law = spec.fill_law;
  fill_.k_ft = k_fill_ft_;
  if (fill_.law == parachute::FillLaw::distance) tau_state_ = declare_state("fill (tau)", 1);
  if (spec.deployment) {
    deployment_ = declare_event("deployment");  // the pack opens / the static line stretches
    if (static_line()) w_static_line_ = declare_witness("static_line_stretch", Crossing::rising, false);
    w_line_stretch_ = declare_witness("line_stretch", Crossing::rising, true);
  }
  fill_start_ = declare_event("fill_start");
  full_inflation_ = declare_event("full_inflation");
  // docs P-11: filling by distance, full when its tau reaches 1 (the clock: a timed event)
  // (reefed, docs P-14: its stages' steady states cross it too, so it logs full inflation
  // itself, at the last)
  if (tau_state_ >= 0) w_full_ = declare_witness("full_inflation", Crossing::rising, spec.reefing.empty());
  const Body& b = body_;
  auto on = [&b](auto f) { return [&b, f] { return b.active ? f() : Vec3::Constant(nan()); }; };
  auto on1 = [&b](auto f) { return [&b, f] { return b.active ? f() : nan(); }; };
  const std::string n = spec.name + ".";
  declare_channel3(n, "x", "y", "z", "ft", on([&b] { return b.r_E; }));
  declare_channel3(n, "xdot", "ydot", "zdot", "ft/s", on([&b] { return b.v_E; }));
  declare_channel(n + "airspeed", "ft/s", on1([this] { return airspeed_; }));
  declare_channel(n + "tau", "-", on1([this] { return tau_; }));
  declare_channel(n + "drag_area", "ft^2", on1([this] { return drag_area_ft2_; }));
  declare_channel(n + "alpha", "deg", on1([this] { return alpha_rad_ / units::deg; }));
  declare_channel(n + "added_mass", "slug", on1([this] { return added_mass_slug_; }));
  if (reefed()) {  // docs P-14: the stage it fills in (1, 2; the full canopy's fill after them)
    declare_channel(n + "reef_stage", "-", on1([this] { return static_cast<double>(reef_.stage + 1); }));
    declare_channel(n + "open_fraction", "-", on1([this] { return reef_fraction_; }));
  }
}

void CanopyComponent::tie(Body* other, const Vec3& other_point_ft, double free_length_ft) {
  // it flies in the air at the body its pack is on (docs G-3)
  if (ties_.empty() && !other->publishes_air)
    throw std::invalid_argument(fmt::format(
        "canopy '{}' cannot hang on '{}': that body flies in its ejection seat's air, which it does not publish",
        name(), other->name));
  ties_.push_back({other, other_point_ft, free_length_ft});
  other->canopy_points_ft.push_back(other_point_ft);
  // the pack sits at the mean of the tie points on the first body tied to it
  carrier_ = ties_.front().other;
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (const Tie& t : ties_)
    if (t.other == carrier_) {
      sum += t.point_ft;
      ++n;
    }
  pack_ft_ = sum / n;
}

double CanopyComponent::line_stretch_ft() const {
  double worst = -1e300;
  for (const Tie& t : ties_)
    worst = std::max(worst, (body_.r_E - t.other->point_position(t.point_ft)).norm() - t.free_length_ft);
  return worst;
}

void CanopyComponent::release(const Release& r, double* y) {
  if (ties_.empty()) throw std::invalid_argument(fmt::format("canopy '{}' has no lines", name()));
  // (docs R-2: one that waits for an event may hang from a body that enters the run
  // later, a man who leaves his seat; it must be there when the pack opens)
  if (!deploys_on_event())
    for (const Tie& t : ties_)
      if (!t.other->active) throw std::invalid_argument(fmt::format("canopy '{}' hangs from a body not released", name()));
  opening_scheduled_ = false;
  if (r.packed || deploys_on_event()) {
    // (docs R-2: a canopy deployed by another's event stays packed at a line_stretch
    // start too: the start's line stretch is the first canopy's, a drogue's)
    // docs R-1: packed on its carrier until its deployment sequence starts
    if (!spec_.deployment)
      throw std::invalid_argument(fmt::format("canopy '{}' has no deployment: block; a release start needs one", name()));
    stage_ = Stage::packed;
    body_.active = false;
    anchor0_ = carrier_->point_position(pack_ft_);  // the aircraft's door, where the static line is anchored
    v_release_ = carrier_->v_E;
    return;
  }
  // At line stretch: trailing its lines behind the mean of their far ends, at the
  // release velocity, the tightest line exactly at its length and none stretched
  // (docs P-4; as the man_chute start of the SEU-3/A path).
  Vec3 anchor = Vec3::Zero();
  std::vector<Vec3> ends;
  std::vector<double> lengths;
  for (const Tie& t : ties_) {
    ends.push_back(t.other->point_position(t.point_ft));
    lengths.push_back(t.free_length_ft);
    anchor += ends.back();
  }
  anchor /= static_cast<double>(ties_.size());
  const Vec3 v_E = ties_.front().other->v_E;
  const Vec3 u = v_E.normalized();
  const Vec3 pos = anchor - trail_at_line_stretch_ft(anchor, u, ends, lengths) * u;
  double* c = slice(y, state_);
  for (int i = 0; i < 3; ++i) {
    c[i] = pos[i];
    c[3 + i] = v_E[i];
  }
  if (tau_state_ >= 0) *slice(y, tau_state_) = 0.0;
  body_.active = true;
  stage_ = Stage::filling;
}

// The fill starts now: t_f = k / V with the airspeed of the body carrying its lines
// (sec. III.G phase 3: t_fRC = k_RC / V at spreader-gun fire).
void CanopyComponent::start_fill(double t, EventControl& ctl) {
  const Vec3 V_air = carrier_->v_E - env_.wind_efcs_ft_s;
  stage_ = Stage::filling;
  if (reefed()) {
    // docs P-14: the first reefed stage fills over its own distance; the cutters start
    // at line stretch (the fill's start) and fire their delays after it
    reef_ = ReefState{};
    fill_.k_ft = reef_k_ft_[0];
    fill_.start(t, V_air.norm());
    ctl.log(fill_start_);
    for (std::size_t i = 0; i < spec_.reefing.size(); ++i)
      schedule(ctl, t + reef_t_s_[i], timed_disreef + static_cast<int>(i), reef_cut_[i]);
    return;
  }
  const double t_fill_s = fill_.start(t, V_air.norm());
  ctl.log(fill_start_);
  if (tau_state_ < 0) schedule(ctl, t + t_fill_s, timed_full_inflation, full_inflation_);
}

// docs P-14: f = f_0 + (f_i - f_0) tau^n_i in stage i (f_0 the fraction it started from,
// f_i its steady one; the full canopy's fill: Cx, which the overinflation's ramp then
// brings back to 1), so the drag area is continuous through every cut.
double CanopyComponent::reef_fraction(double tau) const {
  const double x = std::clamp(tau, 0.0, 1.0);
  const double g = x == 1.0 ? 1.0 : std::pow(x, reef_exponent(reef_.stage));
  return reef_.f_start + (reef_target(reef_.stage) - reef_.f_start) * g;
}

// A cutter fires (docs P-14): the stage it holds ends and the next one whose cutter has
// not fired starts from the drag area reached (a stage whose cutter fired first is
// skipped); after the last, the full canopy's fill over its own distance.
void CanopyComponent::disreef(int cutter, double* y, EventControl& ctl) {
  reef_.cut[cutter] = true;
  if (stage_ != Stage::filling || reef_.stage != cutter) return;  // skipped when its stage comes
  const double tau = fill_.tau(ctl.t_s(), tau_state_ >= 0 ? *slice(y, tau_state_) : 0.0);
  reef_.f_start = reef_fraction(tau);
  const int stages = static_cast<int>(spec_.reefing.size());
  int next = cutter + 1;
  while (next < stages && reef_.cut[next]) ctl.log(reef_skipped_[next++]);
  reef_.stage = next;
  reef_.holding = false;
  fill_.k_ft = next < stages ? reef_k_ft_[next] : k_fill_ft_;
  const double t_fill_s = fill_.start(ctl.t_s(), (carrier_->v_E - env_.wind_efcs_ft_s).norm());
  if (tau_state_ >= 0) *slice(y, tau_state_) = 0.0;
  else if (next == stages) schedule(ctl, ctl.t_s() + t_fill_s, timed_full_inflation, full_inflation_);
}

void CanopyComponent::on_start(double t0, double*, EventControl& ctl) {
  t_release_s_ = t0;
  if (stage_ == Stage::filling) start_fill(t0, ctl);
  else if (stage_ == Stage::packed && !static_line() && !deploys_on_event())
    schedule(ctl, t0 + t_deploy_s_, timed_pack_opening, deployment_);
}

// docs R-2: the first of its `on` events starts its deployment clock (later ones and a
// repeat change nothing)
void CanopyComponent::on_event(const std::string& event, double*, EventControl& ctl) {
  if (!deploys_on_event() || opening_scheduled_ || stage_ != Stage::packed) return;
  const auto& on = spec_.deployment->on;
  if (std::find(on.begin(), on.end(), event) == on.end()) return;
  opening_scheduled_ = true;
  schedule(ctl, ctl.t_s() + t_deploy_s_, timed_pack_opening, deployment_);
}

bool CanopyComponent::logs(const std::string& event) const {
  // (a component's name has no '.': its events are NAME.event)
  return event.size() > name().size() && event.compare(0, name().size(), name()) == 0 && event[name().size()] == '.';
}

const CanopyComponent* CanopyComponent::owner_of(const std::string& event,
                                                 const std::vector<const CanopyComponent*>& canopies) {
  for (const CanopyComponent* c : canopies)
    if (c->logs(event)) return c;
  return nullptr;
}

bool CanopyComponent::waits_for(const CanopyComponent& other) const {
  return std::any_of(deployment_on().begin(), deployment_on().end(), [&](const std::string& e) { return other.logs(e); });
}

void CanopyComponent::connect(Assembly& a) {
  // the events that open its pack are events of the assembly
  if (!deploys_on_event()) return;
  a.require_events(name(), "deployment.on", spec_.deployment->on, fmt::format("canopy '{}'", name()));
  // It opens if one of its events can come: another component's (a seat's, a switch's),
  // or a canopy's that opens itself; its own come only after it opens. A fixed point
  // over the assembly's canopies: canopies that wait only for one another never open,
  // at any start.
  const auto canopies = a.parts<const CanopyComponent>();
  std::set<std::string> opens;
  for (bool grew = true; grew;) {
    grew = false;
    for (const CanopyComponent* c : canopies) {
      if (opens.count(c->name())) continue;
      bool can = c->deployment_on().empty();
      for (const std::string& e : c->deployment_on()) {
        const CanopyComponent* owner = owner_of(e, canopies);
        can = can || !owner || (owner != c && opens.count(owner->name()) > 0);
      }
      if (can) grew = opens.insert(c->name()).second || grew;
    }
  }
  if (!opens.count(name())) {
    std::string list;
    for (const std::string& e : spec_.deployment->on) list += (list.empty() ? "'" : ", '") + e + "'";
    throw ConnectionError(name(), "deployment.on",
                          fmt::format("canopy '{}' never opens: it waits for {}, events of itself or of canopies "
                                      "that wait in turn for it (a canopy's own events come only after it opens); "
                                      "wait for an event of a canopy that opens, a seat's or an altitude switch's",
                                      name(), list));
  }
}

void CanopyComponent::on_timed(int id, double* y, EventControl& ctl) {
  if (id >= timed_disreef) disreef(id - timed_disreef, y, ctl);
  if (id == timed_full_inflation) {
    stage_ = Stage::inflated;
    t_full_s_ = ctl.t_s();
  }
  if (id == timed_pack_opening && stage_ == Stage::packed) {
    for (const Tie& t : ties_)
      if (!t.other->active)
        throw SimulationError(fmt::format(
            "canopy '{}': its pack opened at {:.4f} s while '{}', which its lines are tied to, is not in the run "
            "(deployment.on: an event after that body enters the run)",
            name(), ctl.t_s(), t.other->name));
    // docs R-1: the pilot chute and the canopy in its bag leave the pack along the
    // pack's axis (C.G. to pack point) at the launch speed relative to the carrier
    const Vec3 r = carrier_->point_position(pack_ft_);
    Vec3 axis_E = carrier_->rigid && pack_ft_.norm() > 1e-9 ? Vec3(carrier_->A_BE.transpose() * pack_ft_.normalized())
                                                            : Vec3(0.0, 1.0, 0.0);
    const Vec3 v = carrier_->point_velocity(pack_ft_) + spec_.deployment->launch_speed_ft_s * axis_E;
    double* c = slice(y, state_);
    for (int i = 0; i < 3; ++i) {
      c[i] = r[i];
      c[3 + i] = v[i];
    }
    body_.active = true;
    stage_ = Stage::deploying;
  }
}

void CanopyComponent::witness_values(double t, const double* y, double* g) const {
  if (w_static_line_ >= 0 && stage_ == Stage::packed)
    g[w_static_line_] = (carrier_->point_position(pack_ft_) - static_line_anchor(t)).norm() -
                        spec_.deployment->static_line_length_ft;
  if (w_line_stretch_ >= 0 && stage_ == Stage::deploying) g[w_line_stretch_] = line_stretch_ft();
  if (w_full_ >= 0 && witness_active(w_full_)) g[w_full_] = *slice(y, tau_state_) - 1.0;
}

bool CanopyComponent::witness_active(int i) const {
  if (i == w_static_line_) return stage_ == Stage::packed;
  if (i == w_line_stretch_) return stage_ == Stage::deploying;
  if (i == w_full_) return stage_ == Stage::filling && !reef_.holding;
  return false;
}

void CanopyComponent::on_witness(int i, double* y, EventControl& ctl) {
  if (i == w_full_ && reefed() && reef_.stage < static_cast<int>(spec_.reefing.size())) {
    // docs P-14: a reefed stage at its steady drag area until its cutter fires
    reef_.holding = true;
    *slice(y, tau_state_) = 1.0;
    ctl.log(reef_full_[reef_.stage]);
  } else if (i == w_full_) {
    stage_ = Stage::inflated;
    t_full_s_ = ctl.t_s();
    *slice(y, tau_state_) = 1.0;  // held at 1 from now (docs P-11)
    if (reefed()) ctl.log(full_inflation_);
  } else if (i == w_static_line_) {
    // the static line pulls the bag off the pack: held at the line's end from now on
    stage_ = Stage::deploying;
    body_.active = true;
    ctl.log(deployment_);
  } else if (i == w_line_stretch_) {
    if (held_in_bag()) {
      // the canopy leaves the bag at the static line end's velocity (kinematics of now)
      double* c = slice(y, state_);
      for (int k = 0; k < 3; ++k) {
        c[k] = body_.r_E[k];
        c[3 + k] = body_.v_E[k];
      }
    }
    start_fill(ctl.t_s(), ctl);
  }
}

void CanopyComponent::kinematics(double t, const double* y) {
  if (stage_ == Stage::packed) return;
  if (held_in_bag()) {
    // at the static line's end, on the line from the aircraft's anchor to the pack:
    // r = a + L u, u = (p - a)/|p - a|, rdot = adot + L (I - u u^T)(pdot - adot)/|p - a|
    const Vec3 a = static_line_anchor(t), p = carrier_->point_position(pack_ft_);
    const Vec3 d = p - a;
    const double dn = std::max(d.norm(), 1e-9);
    const Vec3 u = d / dn;
    const Vec3 dv = carrier_->point_velocity(pack_ft_) - v_release_;
    const double L = spec_.deployment->static_line_length_ft;
    body_.r_E = a + L * u;
    body_.v_E = v_release_ + L * (dv - u * u.dot(dv)) / dn;
  } else {
    const double* c = slice(y, state_);
    body_.r_E = Vec3(c[0], c[1], c[2]);
    body_.v_E = Vec3(c[3], c[4], c[5]);
  }
  // one atmosphere for a body and what it deploys, at the body's altitude (docs G-3)
  body_.air = carrier_->air;
}

void CanopyComponent::forces(double, const double*) {
  strip_force_E_ = Vec3::Zero();
  if (stage_ != Stage::deploying) return;
  // docs R-1: the strip-out force opposes the bag's motion away from the pack (as F_OSO,
  // sec. III.G phase 1, smoothed through zero relative speed), reacted on the carrier
  const Vec3 dv = body_.v_E - carrier_->point_velocity(pack_ft_);
  if (dv.norm() > 1e-9)
    strip_force_E_ = -spec_.deployment->strip_force_lbf * std::tanh(dv.norm() / 0.1) * dv.normalized();
  carrier_->add_force_at(pack_ft_, -strip_force_E_);
}

void CanopyComponent::derivatives(double t, const double* y, double* dy) {
  if (!body_.active) return;
  const Vec3 V_A = body_.v_E - env_.wind_efcs_ft_s;  // V_ARC = rdot_RC - W
  airspeed_ = V_A.norm();
  const Vec3 weight(0.0, mass_slug_ * units::g0_ft_s2, 0.0);
  double* d = slice(dy, state_);
  if (stage_ == Stage::deploying) {
    tau_ = 0.0;
    alpha_rad_ = 0.0;
    added_mass_slug_ = 0.0;
    if (held_in_bag()) {  // moved by the static line: not integrated
      drag_area_ft2_ = 0.0;
      return;
    }
    // the pilot chute drags the canopy in its bag out along its lines
    drag_area_ft2_ = spec_.deployment->pilot_drag_area_ft2;
    const Vec3 drag = -0.5 * body_.air.density_slug_ft3 * drag_area_ft2_ * airspeed_ * V_A;
    const Vec3 a = (drag + strip_force_E_ + body_.force_E - weight) / mass_slug_;
    for (int i = 0; i < 3; ++i) {
      d[i] = body_.v_E[i];
      d[3 + i] = a[i];
    }
    return;
  }
  // r_RRC: from the suspension point (the mean of the lines' far ends) to the canopy
  const Vec3 r_line =
      body_.line_anchors > 0 ? Vec3(body_.r_E - body_.line_anchor_sum / body_.line_anchors) : Vec3(-V_A);
  const bool full = stage_ == Stage::inflated;
  const double tau_state = tau_state_ >= 0 ? *slice(y, tau_state_) : 0.0;
  tau_ = full ? 1.0 : fill_.tau(t, tau_state);
  double t_fill_s = fill_.rate_time_s(airspeed_);
  double area_factor = parachute::overinflation_factor(Cx_, full, t - t_full_s_, t_Cx_s_);
  if (reefed() && !full) {
    // docs P-14: the drag-area fraction f of the stage; the canopy law is given the tau
    // of the one-stage fill with that drag area, tau_e = f^(1/n) (its included and
    // apparent air mass follow the open canopy, not the stage's clock), and the t_f of
    // its rate, 1 / (dtau_e/dt) = 1 / ((1/n) f^(1/n - 1) df/dtau dtau/dt); beyond f = 1
    // (the overinflation of the last fill) tau_e is 1 and f scales the area
    const double f = reef_fraction(tau_);
    reef_fraction_ = f;
    const double n_i = reef_exponent(reef_.stage);
    const double df_dtau = (reef_target(reef_.stage) - reef_.f_start) * n_i *
                           (tau_ <= 0.0 ? (n_i == 1.0 ? 1.0 : 0.0) : std::pow(std::min(tau_, 1.0), n_i - 1.0));
    const bool moving = !reef_.holding && tau_ < 1.0 && df_dtau > 0.0 && f > 0.0;
    const double f_open = std::min(f, 1.0);
    const double dtaue_dt = moving && f < 1.0 ? std::pow(f_open, 1.0 / n_fill_ - 1.0) / n_fill_ * df_dtau / t_fill_s : 0.0;
    t_fill_s = dtaue_dt > 0.0 ? 1.0 / dtaue_dt : std::numeric_limits<double>::infinity();
    tau_ = f_open <= 0.0 ? 0.0 : std::pow(f_open, 1.0 / n_fill_);
    area_factor = std::max(f, 1.0);
  } else if (reefed()) {
    reef_fraction_ = area_factor;  // full: the overinflation's ramp
  }
  const parachute::CanopyLoad cl =
      parachute::canopy_load(spec_.D0_ft, spec_.k_SQ, spec_.coefficients, n_fill_, tau_, full, t_fill_s,
                             body_.air.density_slug_ft3, V_A, r_line, area_scale_ * area_factor);
  if (tau_state_ >= 0 && !full && !reef_.holding) *slice(dy, tau_state_) = fill_.tau_rate(airspeed_, tau_state);
  const Vec3 a = (cl.force + body_.force_E - weight) / (mass_slug_ + cl.added_mass_slug);
  for (int i = 0; i < 3; ++i) {
    d[i] = body_.v_E[i];
    d[3 + i] = a[i];
  }
  drag_area_ft2_ = cl.drag_area_ft2;
  alpha_rad_ = cl.alpha_rad;
  added_mass_slug_ = cl.added_mass_slug;
}

bool CanopyComponent::after_step(double, double* y) {
  settle_point_mass_step(name(), "canopy", slice(y, state_), slice_active(0));
  return false;
}

}  // namespace icarus
