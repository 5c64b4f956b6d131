#pragma once
// A line (riser, suspension lines, bridle, lanyard) between two named attachment
// points of two named bodies ("man.riser_right" to "chute"): a tension-only spring
// (TR-3098 sec. III.E-G, erratum 6) acting while both bodies are present; a silent
// witness marks it going taut or slack (a kink in the force: the integrator restarts
// there instead of stepping across it).
#include <optional>

#include "sim/components/component.hpp"
#include "sim/forces/elastic_line.hpp"

namespace icarus {

struct LineSpec : ComponentSpec {
  using ComponentSpec::ComponentSpec;
  std::string from, to;  // "body" or "body.point"
  double free_length_ft = 0.0;
  double stiffness_lbf_ft = 0.0;           // used when no parameter is bound
  std::optional<Param> stiffness_param;    // a fit parameter (the risers' k_SRC)
  double hysteresis = 0.0;                 // eta (docs P-1; 0: the printed spring)
  std::optional<Param> hysteresis_param;   // a fit parameter (the risers' eta_RC)
  double hysteresis_velocity_ft_s = 1.0;   // v_h
  std::unique_ptr<Component> make(const ParameterSet& p, const Environment& env) const override;
};

class LineComponent : public Component {
 public:
  LineComponent(const LineSpec& spec, const ParameterSet& p);
  void connect(Assembly& a) override;
  void forces(double t, const double* y) override;
  void witness_values(double t, const double* y, double* g) const override;
  bool witness_active(int) const override { return present(); }
  double tension_lbf() const { return tension_lbf_; }
  bool ties(const Body* b) const { return a_ == b || b_ == b; }  // one of its two ends

 private:
  bool present() const { return a_ && b_ && a_->active && b_->active; }
  const LineSpec& spec_;
  ElasticLine line_;
  Body *a_ = nullptr, *b_ = nullptr;
  Vec3 rho_a_ = Vec3::Zero(), rho_b_ = Vec3::Zero();
  double tension_lbf_ = 0.0;
};

}  // namespace icarus
