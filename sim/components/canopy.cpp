#include "sim/components/canopy.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

#include "sim/core/units.hpp"
#include "sim/forces/elastic_line.hpp"
#include "sim/forces/parachute.hpp"

namespace icarus {

std::unique_ptr<Component> CanopySpec::make(const ParameterSet& p, const Environment& env) const {
  return std::make_unique<CanopyComponent>(*this, p, env);
}

namespace {
constexpr int timed_full_inflation = 0;
}

CanopyComponent::CanopyComponent(const CanopySpec& spec, const ParameterSet& p, const Environment& env)
    : Component(spec.name), spec_(spec), env_(env), k_fill_ft_(p[spec.fill_distance]), n_fill_(p[spec.fill_exponent]),
      area_scale_(p[spec.drag_area_scale]) {
  body_.name = spec.name;
  body_.rigid = false;
  state_ = declare_state("point mass (x y z xdot ydot zdot)", 6);
  fill_start_ = declare_event("fill_start");
  full_inflation_ = declare_event("full_inflation");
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
}

void CanopyComponent::tie(const Body* other, const Vec3& other_point_ft, double free_length_ft) {
  ties_.push_back({other, other_point_ft, free_length_ft});
}

// At line stretch: trailing its lines behind the mean of their far ends, at the
// release velocity, the tightest line exactly at its length and none stretched
// (docs P-4; as the man_chute start of the SEU-3/A path).
void CanopyComponent::release(const Release&, double* y) {
  if (ties_.empty()) throw std::invalid_argument(fmt::format("canopy '{}' has no lines", name()));
  Vec3 anchor = Vec3::Zero();
  std::vector<Vec3> ends;
  std::vector<double> lengths;
  for (const Tie& t : ties_) {
    if (!t.other->active) throw std::invalid_argument(fmt::format("canopy '{}' hangs from a body not released", name()));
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
  body_.active = true;
  stage_ = Stage::filling;
}

// The fill starts now: t_f = k / V with the airspeed of the body carrying its lines
// (sec. III.G phase 3: t_fRC = k_RC / V at spreader-gun fire).
void CanopyComponent::on_start(double t0, double*, EventControl& ctl) {
  if (stage_ != Stage::filling) return;
  const Body& carrier = *ties_.front().other;
  const Vec3 V_air = carrier.v_E - env_.wind_efcs_ft_s;
  t_fill_start_s_ = t0;
  t_fill_s_ = parachute::fill_time_s(k_fill_ft_, std::max(V_air.norm(), 1.0));
  ctl.log(fill_start_);
  schedule(ctl, t0 + t_fill_s_, timed_full_inflation, full_inflation_);
}

void CanopyComponent::on_timed(int id, double*, EventControl&) {
  if (id == timed_full_inflation) stage_ = Stage::inflated;
}

void CanopyComponent::kinematics(double, const double* y) {
  if (!body_.active) return;
  const double* c = slice(y, state_);
  body_.r_E = Vec3(c[0], c[1], c[2]);
  body_.v_E = Vec3(c[3], c[4], c[5]);
  // one atmosphere for a body and what it deploys, at the body's altitude (docs G-3)
  body_.air = ties_.front().other->air;
}

void CanopyComponent::derivatives(double t, const double*, double* dy) {
  if (!body_.active) return;
  const Vec3 V_A = body_.v_E - env_.wind_efcs_ft_s;  // V_ARC = rdot_RC - W
  // r_RRC: from the suspension point (the mean of the lines' far ends) to the canopy
  const Vec3 r_line =
      body_.line_anchors > 0 ? Vec3(body_.r_E - body_.line_anchor_sum / body_.line_anchors) : Vec3(-V_A);
  const bool full = stage_ == Stage::inflated;
  tau_ = full ? 1.0 : std::clamp((t - t_fill_start_s_) / t_fill_s_, 0.0, 1.0);
  const parachute::CanopyLoad cl = parachute::canopy_load(spec_.D0_ft, spec_.k_SQ, spec_.coefficients, n_fill_, tau_,
                                                          full, t_fill_s_, body_.air.density_slug_ft3, V_A, r_line,
                                                          area_scale_);
  const Vec3 a = (cl.force + body_.force_E - Vec3(0.0, spec_.mass_slug * units::g0_ft_s2, 0.0)) /
                 (spec_.mass_slug + cl.added_mass_slug);
  double* d = slice(dy, state_);
  for (int i = 0; i < 3; ++i) {
    d[i] = body_.v_E[i];
    d[3 + i] = a[i];
  }
  airspeed_ = V_A.norm();
  drag_area_ft2_ = cl.drag_area_ft2;
  alpha_rad_ = cl.alpha_rad;
  added_mass_slug_ = cl.added_mass_slug;
}

}  // namespace icarus
