#pragma once
// A parachute canopy as a point mass with included and apparent air mass (TR-3098 sec.
// III.G phases 3-5 after Heinrich, ref. 8): the fill starts at line stretch (here: at
// the release; a deployment sequence can start it by its own event later), lasts
// t_f = k/V with V the airspeed of the body it hangs from, the drag area grows as
// S_p tau^n C_D, and the `full_inflation` event ends the fill. Its lines (Line
// components) carry it; its angle of attack is taken from the mean of their far ends
// (the suspension point) to the canopy, the r_RRC of the report.
#include "sim/components/component.hpp"
#include "sim/core/table.hpp"

namespace icarus {

struct CanopySpec : ComponentSpec {
  using ComponentSpec::ComponentSpec;
  double D0_ft = 0.0;           // nominal diameter D_0
  double weight_lbf = 0.0, mass_slug = 0.0;
  double k_SQ = 16.0;           // collapsed-canopy factor k_SQ
  Table coefficients;           // C_TP, C_NP on the projected area vs alpha [deg]
  // fit parameters of the fill: t_f = k / V and S C_D ~ tau^n (the recovery chute's
  // k_RC and n_RC)
  Param fill_distance = Param::k_RC, fill_exponent = Param::n_RC, drag_area_scale = Param::CDS_RC_scale;
  std::unique_ptr<Component> make(const ParameterSet& p, const Environment& env) const override;
};

class CanopyComponent : public Component {
 public:
  enum class Stage { packed, filling, inflated };  // changed only by its own reactions

  CanopyComponent(const CanopySpec& spec, const ParameterSet& p, const Environment& env);
  std::vector<Body*> bodies() override { return {&body_}; }
  void release(const Release& r, double* y) override;
  void on_start(double t0, double* y, EventControl& ctl) override;
  void kinematics(double t, const double* y) override;
  void derivatives(double t, const double* y, double* dy) override;
  void on_timed(int id, double* y, EventControl& ctl) override;
  bool slice_active(int) const override { return body_.active; }
  Stage stage() const { return stage_; }
  // where the lines tied to it run and how long they are: set by the lines at connect
  void tie(const Body* other, const Vec3& other_point_ft, double free_length_ft);

 private:
  const CanopySpec& spec_;
  const Environment& env_;
  double k_fill_ft_, n_fill_, area_scale_;
  Body body_;
  int state_ = 0;
  Stage stage_ = Stage::packed;
  double t_fill_start_s_ = 0.0, t_fill_s_ = 1.0;
  struct Tie {
    const Body* other;
    Vec3 point_ft;
    double free_length_ft;
  };
  std::vector<Tie> ties_;
  std::string full_inflation_, fill_start_;
  // outputs of the last evaluation
  double tau_ = 0.0, drag_area_ft2_ = 0.0, alpha_rad_ = 0.0, added_mass_slug_ = 0.0, airspeed_ = 0.0;
};

}  // namespace icarus
