#pragma once
// The SEU-3/A recovery chute (TR-3098 sec. III.G), its five phases in one place: its
// stage (changed only by its own reactions), its point-mass slice of the seat system's
// state, the forces of each phase, the guard values that end phases 1-3, and what it
// publishes to the outputs (its risers of phases 4-5 are line components of their own,
// sim/components/line.*, and the harness damper a force element: harness.*).
//   phase 1, extraction: the canopy unfurls from its container on the WORD lanyard
//   phase 2, firing lanyard: collapsed, on the lanyard until the spreader gun fires
//   phase 3, lines and risers: filling from spreader-gun fire, free of the seat until
//            riser stretch (seat/man separation)
//   phases 4-5: on the risers of the man alone, filling to full inflation (phase 5)
// With a deployment bag (docs P-7) phases 1-3 carry the canopy in its bag, lines first,
// and the fill starts at riser stretch.
// Its component (sim/components/recovery_chute.*) owns it for a run: the slice, the
// witnesses, the reactions and the channels are declared there; this is its physics.
#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"

namespace icarus {

// What one evaluation of the chute gives its channels and its seat's summary (NaN
// while it is in its container). (Its risers are line components of their own.)
struct RecoveryChuteOutputs {
  Vec3 r_E, v_E;  // EFCS
  double airspeed_ft_s = 0.0, tau = 0.0, drag_area_ft2 = 0.0, alpha_rad = 0.0, added_mass_slug = 0.0;
  static RecoveryChuteOutputs inactive();
};

class RecoveryChuteDynamics {
 public:
  enum class Stage : int { packed = 0, extraction = 1, firing_lanyard = 2, lines_and_risers = 3, on_risers = 4 };
  // Its state: a point mass (x y z xdot ydot zdot, EFCS), with the fill by distance
  // (docs P-11) its fill's progress tau after them, and with the progressive strip (docs
  // P-15) the length of canopy stripped out of its bag after that.
  static constexpr int point_states = 6;
  int state_size() const { return point_states + (distance_fill() ? 1 : 0) + (progressive_strip() ? 1 : 0); }
  bool distance_fill() const { return rc_.fill_law == parachute::FillLaw::distance; }
  bool progressive_strip() const { return rc_.bag && rc_.progressive_strip; }
  // Everything of the chute that changes during a run (a copy restores a phase in a
  // benchmark or a test).
  struct RunState {
    Stage stage = Stage::packed;
    bool out = false;             // out of its container: its slice is integrated (chute_active)
    bool full = false;            // after full_inflation (phase 5)
    double t_full_s = 0.0;        // when (docs P-13: the overinflation's ramp starts there)
    // t_SG (= t_LSRC): spreader-gun fire, start of filling; t_fRC = k_RC / V there
    parachute::FillProgress fill;
    bool filling = false;         // from spreader-gun fire (with a bag, docs P-7: canopy stretch)
    bool stripping = false;       // docs P-15: line stretch to canopy stretch, the strip by tension
  };

  // `slice`: offset of the chute's 6 states (x y z, xdot ydot zdot; EFCS) in the `y`
  // its functions are given (0: y is its own state).
  RecoveryChuteDynamics(const RecoveryChute& spec, const ParameterSet& p, const Vec3& wind_efcs, int slice);

  int slice() const { return slice_; }
  const RunState& state() const { return s_; }
  void restore(const RunState& s) { s_ = s; }
  Stage stage() const { return s_.stage; }
  bool out() const { return s_.out; }
  bool full() const { return s_.full; }
  bool before_separation() const {
    return s_.stage == Stage::extraction || s_.stage == Stage::firing_lanyard || s_.stage == Stage::lines_and_risers;
  }
  // On the WORD lanyard: phases 1-2; with a bag (docs P-7) the rocket pulls it to line
  // stretch, phase 3 too.
  bool on_lanyard() const {
    return s_.stage == Stage::extraction || s_.stage == Stage::firing_lanyard ||
           (rc_.bag && s_.stage == Stage::lines_and_risers);
  }
  double mass_slug() const;  // m_RC (times m_RC_scale)

  // --- reactions -------------------------------------------------------------------------
  // Recovery line stretch: the canopy leaves its container at the seat point r_SRC
  // (position, velocity: EFCS, 6 values) and phase 1 starts.
  void leave_container(double* y, const double* pack_point6);
  // A drop or sled test of the recovery subsystem: already on the man's risers at line
  // stretch (the caller places it).
  void start_on_risers();
  // |r_RRC| = l_RECOV: phase 2 starts.
  void canopy_extracted();
  // Spreader-gun fire (end of phase 2, or at once in a test from line stretch): the
  // fill starts, t_fRC = k_RC / V with V the speed of the body carrying the risers.
  // Returns t_fRC; the caller schedules full inflation at t + t_fRC.
  double fire_spreader_gun(double t, double speed_ft_s);
  // docs P-7, a deployment bag (lines first): the end of phase 2 (the firing lanyard's
  // length) fires nothing; the WORD pulls the bag on while the lines pay out of it
  // (phase 3) and is cut loose at line stretch (riser stretch); there the canopy
  // strips out of it for t_BS, on the risers with the bag's drag, and the fill starts
  // at canopy stretch (the caller fires the spreader gun there).
  bool bagged() const { return rc_.bag; }
  void lines_paying_out() { s_.stage = Stage::lines_and_risers; }
  // Riser stretch, seat/man separation: on the man's risers (phase 4).
  void separate();
  // docs P-15, the progressive strip: from line stretch the canopy pays out of its bag
  // against the hold force F_CH at s_dot = sqrt((T - F_CH) / m'), m' = m_RC / l_RECOV (the
  // cloth picked up from rest in the bag: T = F_CH + m' s_dot^2, inelastic), lengthening
  // its risers by s; canopy stretch at s = l_RECOV. y: as the forces functions get it.
  void start_strip(double* y);
  double payout_ft(const double* y) const { return s_.stripping ? y[slice_ + strip_index()] : 0.0; }
  double canopy_stretch_guard(const double* y) const { return y[slice_ + strip_index()] - rc_.l_RECOV_ft; }
  void write_strip_rate(const double* y, double* dy, double riser_tension_lbf) const;
  // Canopy stretch: the stripped canopy's mass point comes back to the skirt, the end of
  // the risers of their own length (moved toward their attach midpoint by s: their
  // stretch, so their pull, unchanged), its velocity kept (the canopy's momentum).
  void canopy_stretch(double* y, const Vec3& suspension_E);
  void full_inflation(double t) {
    s_.full = true;
    s_.t_full_s = t;
  }
  // docs P-11: tau reached 1 (the fill by distance); tau is held at 1 from now (y: as
  // the forces functions get it).
  void full_inflation(double t, double* y) {
    full_inflation(t);
    y[slice_ + point_states] = 1.0;
  }
  // docs P-13: its drag area over the printed one at t (1 without overinflation)
  double overinflation(double t) const;
  // docs P-11, the fill by distance: tau - 1, the guard of full inflation (y: as the
  // forces functions get it)
  double full_inflation_guard(const double* y) const { return y[slice_ + point_states] - 1.0; }

  // --- forces ------------------------------------------------------------------------------
  // Phases 1-3, on the free seat/man (state s, A_SE): writes the chute's derivative.
  // F_lanyard: the WORD lanyard's pull on the canopy (phases 1-2), EFCS.
  void before_separation_forces(double t, const double* y, double* dy, const double* seat, const Mat3& A_SE,
                                const Vec3& F_lanyard, const AirState& air, RecoveryChuteOutputs* d) const;
  // Phases 1-3: what the chute puts on the seat/man (state s, A_SE), the reaction of the
  // strip-out force (phase 1, at r_SRC) or of the lines paying out of a bag (phase 3, at
  // r_SR): force EFCS, moment about its C.G. in SMCS. A function of the state alone.
  Wrench reaction_on_seat(const double* y, const double* seat, const Mat3& A_SE) const;
  // Phases 3-5 on the man alone's risers: writes the chute's derivative. F_lines: what
  // its risers and the harness damper's reaction put on it (EFCS); suspension_E: the
  // risers' attach midpoint on the man (r_RRC runs from it to the canopy).
  void on_risers_forces(double t, const double* y, double* dy, const Vec3& F_lines, const Vec3& suspension_E,
                        const AirState& air, RecoveryChuteOutputs* d) const;

  // --- guards ------------------------------------------------------------------------------
  // |r_RRC|: the seat's riser midpoint r_SR to the canopy, ft.
  double riser_gap_ft(const double* y, const double* seat, const Mat3& A_SE) const;
  // The guard ending the current phase 1-3 (gap minus the length that ends it).
  double phase_end_guard_ft(const double* y, const double* seat, const Mat3& A_SE) const;

 private:
  const RecoveryChute& rc_;
  const ParameterSet& p_;
  Vec3 wind_;
  int slice_;
  RunState s_;
  // docs G-2 and P-7: the strip-out force opposing dv (its reaction on the seat) and the
  // line-stow force along u at pay-out speed (d|r_RRC|/dt)
  Vec3 strip_out_force(const Vec3& dv) const;
  Vec3 line_stow_force(const Vec3& u, double payout_ft_s) const;
  // tau now (docs P-11: the clock's, or the distance law's state), and that state's rate
  // at the canopy's airspeed (0 outside the fill)
  int strip_index() const { return point_states + (distance_fill() ? 1 : 0); }
  double tau(double t, const double* y) const {
    return s_.fill.tau(t, distance_fill() ? y[slice_ + point_states] : 0.0);
  }
  void write_tau_rate(const double* y, double* dy, double airspeed_ft_s) const {
    if (distance_fill())
      dy[slice_ + point_states] =
          s_.filling && !s_.full ? s_.fill.tau_rate(airspeed_ft_s, y[slice_ + point_states]) : 0.0;
  }
};

}  // namespace icarus
