#pragma once
// The SEU-3/A drogue (TR-3098 sec. III.D-E) as a unit of its own: the container
// projected from the seat, flying as a point mass until its line stretches, then the
// drogue chute filling on its bridle (to the seat's WORD-drogue attach point before
// WORD ignition, to the WORD after it: the bridle is a line of its own, sim/components/
// line.*, built beside its component). Its physics; its component (sim/components/
// drogue.*) owns it for a run and declares its state, witnesses, events and channels.
#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"
#include "sim/forces/elastic_line.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

// What one evaluation of the drogue gives its channels and its seat's summary (NaN while
// stowed).
struct DrogueOutputs {
  Vec3 r_E, v_E;  // EFCS
  double tau = 0.0;
  static DrogueOutputs inactive();
};

class DrogueDynamics {
 public:
  // released: a seat without a WORD cuts its bridle once it has extracted the recovery
  // canopy (docs P-8); it leaves the run (nothing the model follows is tied to it)
  enum class Stage : int { stowed = 0, container = 1, chute = 2, released = 3 };
  // Its state: a point mass (x y z xdot ydot zdot, EFCS), and with the fill by distance
  // (docs P-11) its fill's progress tau after them.
  static constexpr int point_states = 6;
  int state_size() const { return point_states + (distance_fill() ? 1 : 0); }
  bool distance_fill() const { return dr_.fill_law == parachute::FillLaw::distance; }
  struct RunState {
    Stage stage = Stage::stowed;
    parachute::FillProgress fill;  // from t_LSDC, t_fDC = k_DC / V_AS at line stretch
    bool full = false;             // docs P-11: the fill by distance's tau reached 1
    // docs E-3: its seat's recovery container has opened (a WORD ignited before the
    // drogue's line stretch then leaves the drogue unopened)
    bool recovery_container_open = false;
  };

  // `slice`: offset of the drogue's 6 states (x y z, xdot ydot zdot; EFCS) in the `y`
  // its functions are given (0: y is its own state).
  DrogueDynamics(const Drogue& spec, const ParameterSet& p, const Vec3& wind_efcs, int slice);

  int slice() const { return slice_; }
  const RunState& state() const { return s_; }
  void restore(const RunState& s) { s_ = s; }
  Stage stage() const { return s_.stage; }
  bool out() const { return s_.stage == Stage::container || s_.stage == Stage::chute; }  // its slice is integrated
  bool line_stretched() const { return s_.stage == Stage::chute; }  // a drogue chute on its bridle
  Vec3 position(const double* y) const { return Vec3(y[slice_], y[slice_ + 1], y[slice_ + 2]); }

  // --- reactions -------------------------------------------------------------------------
  // Drogue projection (sec. III.D): the container leaves the seat with the state given
  // (EFCS position and velocity, 6 values).
  void project(double* y, const double* state6);
  // A drogue test: out from the start, trailing at line stretch (the caller places it;
  // line_stretch follows at once).
  void start_trailing() { s_.stage = Stage::container; }
  // Line stretch (sec. III.E): the drogue chute fills, t_fDC = k_DC / V_AS with V_AS the
  // seat's airspeed now. Returns t_fDC; the caller schedules drogue_full_inflation.
  double line_stretch(double t, double seat_airspeed_ft_s);
  // docs P-11: tau reached 1 (the fill by distance); tau is held at 1 from now.
  void full_inflation(double* y) {
    s_.full = true;
    y[slice_ + point_states] = 1.0;
  }
  bool full() const { return s_.full; }
  // docs P-8: its bridle cut (a seat without a WORD, the recovery canopy extracted);
  // docs E-3: not deployed (the Inertia-WORD with the recovery container open).
  void release() { s_.stage = Stage::released; }
  void recovery_container_opened() { s_.recovery_container_open = true; }
  bool recovery_container_open() const { return s_.recovery_container_open; }

  // --- forces ------------------------------------------------------------------------------
  // Writes the drogue's derivative. After line stretch: bridle, the bridle's pull on the
  // drogue chute (EFCS, F_SDC's reaction on it); anchor_r, the bridle's other end (the
  // WORD, or the seat's attach point r_SWRDR), along which its canopy lies. Before line
  // stretch both are ignored (the container flies free).
  void forces(double t, const double* y, double* dy, const Vec3& bridle, const Vec3& anchor_r, const AirState& air,
              DrogueOutputs* d) const;

  // --- guards ------------------------------------------------------------------------------
  // docs P-11, the fill by distance: tau - 1 after line stretch (full inflation)
  double full_inflation_guard(const double* y) const { return y[slice_ + point_states] - 1.0; }
  // |r_WRDDC| - l_DCL: the drogue line stretches (before line stretch).
  double line_stretch_guard_ft(const double* y, const Vec3& anchor_r) const;
  // |r_WRDDC| - (l_DCL + l_SLDC): the bridle taut (> 0) or slack, after line stretch.
  double bridle_stretch_ft(const double* y, const Vec3& anchor_r) const;

 private:
  const Drogue& dr_;
  const ParameterSet& p_;
  Vec3 wind_;
  int slice_;
  RunState s_;
};

}  // namespace icarus
