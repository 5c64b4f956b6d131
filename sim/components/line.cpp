#include "sim/components/line.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include "sim/components/assembly.hpp"
#include "sim/components/canopy.hpp"

namespace icarus {

std::unique_ptr<Component> LineSpec::make(const ParameterSet& p, const Environment&) const {
  return std::make_unique<LineComponent>(*this, p);
}

LineComponent::LineComponent(const LineSpec& spec, const ParameterSet& p)
    : Component(spec.name), spec_(spec),
      line_{spec.stiffness_param ? p[*spec.stiffness_param] : spec.stiffness_lbf_ft, spec.free_length_ft, 0.0,
            spec.hysteresis_param ? p[*spec.hysteresis_param] : spec.hysteresis, spec.hysteresis_velocity_ft_s} {
  declare_witness("taut", Crossing::either, false);
  // a load cell on a line reads zero while the line is packed (a canopy not yet out of
  // its pack: one end absent), and nothing only when neither end exists
  declare_channel("line." + spec.name + ".tension", "lbf", [this] {
    return (a_ && a_->active) || (b_ && b_->active) ? tension_lbf_ : nan();
  });
}

void LineComponent::connect(Assembly& a) {
  auto end = [&](const std::string& ref, const char* key) {
    try {
      return a.attachment(ref);
    } catch (const std::invalid_argument& e) {
      throw ConnectionError(name(), key, fmt::format("line '{}': {}", name(), e.what()));
    }
  };
  std::tie(a_, rho_a_) = end(spec_.from, "from");
  std::tie(b_, rho_b_) = end(spec_.to, "to");
  // a canopy learns which way its lines run (its suspension point) and how long they are
  for (const auto& c : a.components()) {
    auto* canopy = dynamic_cast<CanopyComponent*>(c.get());
    if (!canopy) continue;
    if (canopy->name() == b_->name) canopy->tie(a_, rho_a_, spec_.free_length_ft);
    if (canopy->name() == a_->name) canopy->tie(b_, rho_b_, spec_.free_length_ft);
  }
}

void LineComponent::forces(double, const double*) {
  if (!present()) {
    tension_lbf_ = 0.0;
    return;
  }
  const Vec3 pA = a_->point_position(rho_a_), pB = b_->point_position(rho_b_);
  const LineState s = evaluate_line(line_, pA, pB, a_->point_velocity(rho_a_), b_->point_velocity(rho_b_));
  tension_lbf_ = s.tension_lbf;
  // F on B along the line; A is pulled the other way at its point (F_RCRR = -A F_MRR)
  b_->add_force_at(rho_b_, s.force_on_B);
  a_->add_force_at(rho_a_, -s.force_on_B);
  a_->line_anchor_sum += pB;
  ++a_->line_anchors;
  b_->line_anchor_sum += pA;
  ++b_->line_anchors;
}

void LineComponent::witness_values(double, const double*, double* g) const {
  if (!present()) return;
  g[0] = (b_->point_position(rho_b_) - a_->point_position(rho_a_)).norm() - spec_.free_length_ft;
}

}  // namespace icarus
