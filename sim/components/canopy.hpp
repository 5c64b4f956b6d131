#pragma once
// A parachute canopy as a point mass with included and apparent air mass (TR-3098 sec.
// III.G phases 3-5 after Heinrich, ref. 8): the fill starts at line stretch, lasts
// t_f = k/V with V the airspeed of the body it hangs from, the drag area grows as
// S_p tau^n C_D, and the `full_inflation` event ends the fill. Its lines (Line
// components) carry it; its angle of attack is taken from the mean of their far ends
// (the suspension point) to the canopy, the r_RRC of the report.
//
// A run may start at line stretch (the case's `line_stretch` stage), or at the release
// of the packed test article (`release`), the canopy then deploying by its own
// `deployment:` sequence (docs/formulation.md R-1): a pilot chute launched from the
// pack a delay after release, or a static line from the aircraft, then the lines
// paying out of the bag against a strip-out force until line stretch.
#include <optional>
#include <vector>

#include "sim/components/component.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/core/table.hpp"
#include "sim/core/units.hpp"

namespace icarus {

// How a canopy leaves its pack when a run starts at release (docs/formulation.md R-1).
struct CanopyDeployment {
  enum class Method { pilot_chute, static_line };
  Method method = Method::pilot_chute;
  // pilot chute: the pack opens t_deploy after release (a ripcord pull, a timer), and
  // the pilot chute with the canopy in its bag leaves the pack at this speed (relative,
  // along the pack's axis: from the carrying body's C.G. to the pack point)
  double launch_speed_ft_s = 0.0;
  double pilot_drag_area_ft2 = 0.0;  // C_D S of the pilot chute while the lines pay out
  // static line: from an anchor in the aircraft, which flies on at the release velocity,
  // to the bag; the bag is held at its end while the lines pay out
  double static_line_length_ft = 0.0;
  // the lines and canopy stripping out of the bag resist the separation with this force
  // (as F_OSO of sec. III.G phase 1), reacted at the pack point of the carrying body
  double strip_force_lbf = 0.0;
  // pilot chute: the pack opens t_deploy after the first of these events (full names,
  // "drogue.full_inflation"), at any start, packed until then: a main after its drogue,
  // a reserve; empty: t_deploy after release, a release start only (docs R-2)
  std::vector<std::string> on;
};

// docs P-14 (not in TR-3098): a reefed stage of a canopy (CPAS: each stage its steady
// CdS, fill distance and exponent; a reefing-line cutter, started at line stretch, ends
// it). Its parameters are bound to the stage's ids (reef1_*, reef2_*).
struct ReefStage {
  ParamId ratio = Param::reef1_ratio;           // its steady drag area over the full canopy's
  ParamId disreef = Param::t_disreef1;          // its cutter fires this long after line stretch
  ParamId fill_distance = Param::k_reef1;       // it fills over this distance to its drag area
  double exponent = 2.0;                      // its drag area grows as tau^exponent
};

struct CanopySpec : ComponentSpec {
  using ComponentSpec::ComponentSpec;
  double D0_ft = 0.0;           // nominal diameter D_0
  double weight_lbf = 0.0, mass_slug = 0.0;
  double k_SQ = 16.0;           // collapsed-canopy factor k_SQ
  Table coefficients;           // C_TP, C_NP on the projected area vs alpha [deg]
  // fit parameters of the fill: t_f = k / V and S C_D ~ tau^n (the recovery chute's
  // k_RC and n_RC), its drag-area and mass scales, and its deployment delay
  ParamId fill_distance = Param::k_RC, fill_exponent = Param::n_RC, drag_area_scale = Param::CDS_RC_scale,
        mass_scale = Param::m_RC_scale, deploy_delay = Param::t_deploy;
  // docs P-13: its overinflation factor and ramp-down time (bound only when the file
  // gives overinflation_factor: without it the printed drag area)
  bool overinflates = false;
  bool own_parameters = false;  // issue 31: NAME.k_RC, ... (the file's `parameters: own`)
  ParamId overinflation = Param::Cx, overinflation_ramp = Param::t_Cx;
  std::optional<CanopyDeployment> deployment;
  // docs P-14: its reefed stages in order (empty: it fills to full in one stage)
  std::vector<ReefStage> reefing;
  // docs P-10: its lines twist when the body under it yaws (a twist element after them),
  // from a skirt of this radius (default the projected radius D0 / pi); false: yaw free
  bool line_twist = true;
  double skirt_radius_ft = 0.0;
  // docs P-6: a harness damper on the rigid body its lines carry (HarnessDamperComponent),
  // bound to c_H (NAME.c_H with `parameters: own`); none when the block has no
  // harness_damping_ftlbf_s
  bool harness_damper = false;
  ParamId harness_damping{Param::c_H};
  // docs P-11: its tau by the distance it moves through the air (clock: t_f = k / V at
  // the fill's start, as printed)
  parachute::FillLaw fill_law = parachute::FillLaw::distance;
  std::unique_ptr<Component> make(const ParameterSet& p, const Environment& env) const override;
};

class CanopyComponent : public Component {
 public:
  static constexpr const char* role_name = "canopy";
  const char* role() const override { return role_name; }
  // changed only by its own reactions
  enum class Stage { packed, deploying, filling, inflated };

  CanopyComponent(const CanopySpec& spec, const ParameterSet& p, const Environment& env);
  std::vector<Body*> bodies() override { return {&body_}; }
  void release(const Release& r, double* y) override;
  void on_start(double t0, double* y, EventControl& ctl) override;
  void kinematics(double t, const double* y) override;
  void forces(double t, const double* y) override;
  void derivatives(double t, const double* y, double* dy) override;
  void witness_values(double t, const double* y, double* g) const override;
  bool witness_active(int i) const override;
  void on_witness(int i, double* y, EventControl& ctl) override;
  void on_timed(int id, double* y, EventControl& ctl) override;
  // docs R-2: its pack opens t_deploy after the first of its deployment's `on` events
  void on_event(const std::string& name, double* y, EventControl& ctl) override;
  // checks that its deployment's `on` events are the assembly's
  void connect(Assembly& assembly) override;
  bool slice_active(int) const override { return body_.active && !held_in_bag(); }
  // Its divergence check while integrated: finite, no faster than any escape-system body
  // (settle_point_mass_step, as the drogue's and the recovery chute's).
  bool after_step(double t, double* y) override;
  Stage stage() const { return stage_; }
  // docs R-2: the events its pack waits for (empty: it opens on its own timer)
  const std::vector<std::string>& deployment_on() const {
    static const std::vector<std::string> none;
    return spec_.deployment ? spec_.deployment->on : none;
  }
  // The canopy among `canopies` whose event `event` is ("main.full_inflation": main's),
  // or null (a seat's, a switch's): the one reading of "A waits for B" that the
  // never-opens check and the summary's main canopies share.
  static const CanopyComponent* owner_of(const std::string& event, const std::vector<const CanopyComponent*>& canopies);
  // Whether `event` is one of this canopy's (NAME.event).
  bool logs(const std::string& event) const;
  // Whether one of its deployment's events is `other`'s.
  bool waits_for(const CanopyComponent& other) const;
  const Body& body() const { return body_; }
  const Body* carrier() const { return carrier_; }  // the body its pack and lines are on
  double drag_area_ft2() const { return drag_area_ft2_; }  // last evaluation
  double weight_lbf() const { return mass_slug_ * units::g0_ft_s2; }  // this run's (after its mass scale)
  // where the lines tied to it run and how long they are: set by the lines at connect
  void tie(Body* other, const Vec3& other_point_ft, double free_length_ft);
  // the longest stretch of its lines (length minus free length, ft; < 0: all slack)
  double line_stretch_ft() const;

  void take_stage_of(const Component& other) override {
    const auto& o = same_kind<CanopyComponent>(other);
    stage_ = o.stage_;
    body_.active = o.body_.active;
    fill_ = o.fill_;
    anchor0_ = o.anchor0_;
    v_release_ = o.v_release_;
    t_release_s_ = o.t_release_s_;
    t_full_s_ = o.t_full_s_;
    reef_ = o.reef_;
    opening_scheduled_ = o.opening_scheduled_;
  }

 private:
  bool static_line() const {
    return spec_.deployment && spec_.deployment->method == CanopyDeployment::Method::static_line;
  }
  // on a static line, the canopy is in its bag at the line's end until line stretch
  bool held_in_bag() const { return stage_ == Stage::deploying && static_line(); }
  // docs R-2: packed until one of its deployment's events (at any start)
  bool deploys_on_event() const { return spec_.deployment && !spec_.deployment->on.empty(); }
  Vec3 static_line_anchor(double t) const { return anchor0_ + v_release_ * (t - t_release_s_); }
  void start_fill(double t, EventControl& ctl);
  // docs P-14: reefed, the stage the canopy fills in now (reefing.size(): the full
  // canopy's fill), where its drag-area fraction started, its cutters fired
  bool reefed() const { return !spec_.reefing.empty(); }
  struct ReefState {
    int stage = 0;
    double f_start = 0.0;
    bool holding = false;  // a reefed stage at its steady drag area (its tau held at 1)
    bool cut[2] = {false, false};
  };
  // the drag-area fraction of the full canopy's steady one at the stage's tau, its time
  // rate at dtau/dt, and the stage's target and exponent
  double reef_target(int stage) const { return stage < static_cast<int>(spec_.reefing.size()) ? reef_ratio_[stage] : Cx_; }
  double reef_exponent(int stage) const {
    return stage < static_cast<int>(spec_.reefing.size()) ? spec_.reefing[stage].exponent : n_fill_;
  }
  double reef_fraction(double tau) const;
  void disreef(int cutter, double* y, EventControl& ctl);

  const CanopySpec& spec_;
  const Environment& env_;
  double k_fill_ft_, n_fill_, area_scale_, mass_slug_, t_deploy_s_;
  double Cx_ = 1.0, t_Cx_s_ = 0.0;  // docs P-13
  double reef_ratio_[2] = {1.0, 1.0}, reef_t_s_[2] = {0.0, 0.0}, reef_k_ft_[2] = {1.0, 1.0};  // docs P-14
  ReefState reef_;
  std::string reef_cut_[2], reef_full_[2], reef_skipped_[2];
  double reef_fraction_ = 0.0;  // output of the last evaluation
  double t_full_s_ = 0.0;           // its full inflation (run state: the overinflation's ramp starts there)
  Body body_;
  int state_ = 0, tau_state_ = -1;  // tau_state_: docs P-11, the fill by distance
  Stage stage_ = Stage::packed;
  bool opening_scheduled_ = false;  // docs R-2: one of its `on` events came (run state)
  parachute::FillProgress fill_;
  struct Tie {
    Body* other;
    Vec3 point_ft;
    double free_length_ft;
  };
  std::vector<Tie> ties_;
  // the pack: on the first tie's body, at the mean of that body's tie points
  Body* carrier_ = nullptr;
  Vec3 pack_ft_ = Vec3::Zero();
  // a release start: where and how fast the aircraft flew at release (static line anchor)
  Vec3 anchor0_ = Vec3::Zero(), v_release_ = Vec3::Zero();
  double t_release_s_ = 0.0;
  int w_static_line_ = -1, w_line_stretch_ = -1, w_full_ = -1;
  std::string full_inflation_, fill_start_, deployment_, line_stretch_;
  // outputs of the last evaluation
  double tau_ = 0.0, drag_area_ft2_ = 0.0, alpha_rad_ = 0.0, added_mass_slug_ = 0.0, airspeed_ = 0.0;
  Vec3 strip_force_E_ = Vec3::Zero();  // on the canopy while its lines pay out
};

}  // namespace icarus
