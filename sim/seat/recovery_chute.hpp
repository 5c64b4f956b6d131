#pragma once
// The SEU-3/A recovery chute (TR-3098 sec. III.G), its five phases in one place: its
// stage (changed only by its own reactions), its point-mass slice of the seat system's
// state, the forces of each phase, the guard values that end phases 1-3, the riser
// witnesses of phases 4-5, and what it publishes to the outputs.
//   phase 1, extraction: the canopy unfurls from its container on the WORD lanyard
//   phase 2, firing lanyard: collapsed, on the lanyard until the spreader gun fires
//   phase 3, lines and risers: filling from spreader-gun fire, free of the seat until
//            riser stretch (seat/man separation)
//   phases 4-5: on the risers of the man alone, filling to full inflation (phase 5)
// With a deployment bag (docs P-7) phases 1-3 carry the canopy in its bag, lines first,
// and the fill starts at riser stretch.
// The seat system (sim/dynamics.*, sim/escape_sequence.*) calls it where the report's
// order of computation puts it, so a run is the same to the bit as before it moved here.
#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"
#include "sim/seat/witnesses.hpp"

namespace icarus {

class SeatChannelTable;

struct Outputs;

class RecoveryChuteDynamics {
 public:
  enum class Stage : int { packed = 0, extraction = 1, firing_lanyard = 2, lines_and_risers = 3, on_risers = 4 };
  // Its slice of the seat system's state: a point mass (x y z xdot ydot zdot, EFCS).
  static constexpr int state_size = 6;
  static constexpr const char* body_name = "recovery chute";
  // its output channels, declared once (sim/seat/channels.hpp)
  static void declare_channels(SeatChannelTable& table);
  // Everything of the chute that changes during a run (a copy restores a phase in a
  // benchmark or a test).
  struct RunState {
    Stage stage = Stage::packed;
    bool out = false;             // out of its container: its slice is integrated (chute_active)
    bool full = false;            // after full_inflation (phase 5)
    double t_fill_start_s = 0.0;  // t_SG (= t_LSRC): spreader-gun fire, start of filling
    double t_fill_s = 1.0;        // t_fRC = k_RC / V at spreader-gun fire
    bool filling = false;         // from spreader-gun fire (with a bag, docs P-7: canopy stretch)
  };

  // `slice`: offset of the chute's 6 states (x y z, xdot ydot zdot; EFCS) in the state.
  RecoveryChuteDynamics(const RecoveryChute& spec, const ManAlone& man, const ParameterSet& p, const Vec3& wind_efcs,
                        int slice);

  // Its witnesses: recovery line stretch (the WORD lanyard taut with the container
  // open; its reaction logs it, as container opening may), the ends of phases 1, 2
  // (spreader-gun fire, logged by its reaction) and 3 (riser stretch: seat/man
  // separation), and each riser taut or slack in phases 4-5.
  struct Witnesses {
    int line_stretch = -1, canopy_extracted = -1, firing_lanyard = -1, riser_stretch = -1, riser[2] = {-1, -1};
  };
  void declare_witnesses(SeatWitnessTable& table) {
    table.event(&w_.line_stretch, "recovery_line_stretch", Crossing::rising, false);
    table.event(&w_.canopy_extracted, "recovery_canopy_extracted", Crossing::rising);
    table.event(&w_.firing_lanyard, "spreader_gun_fire", Crossing::rising, false);
    table.event(&w_.riser_stretch, "seat_man_separation", Crossing::rising);
    table.line_kink(&w_.riser[0], "riser_right");
    table.line_kink(&w_.riser[1], "riser_left");
  }
  const Witnesses& witnesses() const { return w_; }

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
  void full_inflation() { s_.full = true; }

  // --- forces ------------------------------------------------------------------------------
  // Phases 1-3, on the free seat/man (state s, A_SE): writes the chute's derivative,
  // adds the strip-out reaction to the seat's force (EFCS) and moment (SMCS). F_lanyard:
  // the WORD lanyard's pull on the canopy (phases 1-2), EFCS.
  void before_separation_forces(double t, const double* y, double* dy, const double* seat, const Mat3& A_SE,
                                const Vec3& F_lanyard, const AirState& air, Vec3& seat_F_E, Vec3& seat_M,
                                Outputs* d) const;
  // Phases 3-5 on the man alone (state m, A_ME): writes the chute's derivative and
  // returns the risers' (and harness damper's) wrench on the man, MACS.
  Wrench on_risers_forces(double t, const double* y, double* dy, const double* man_state, const Mat3& A_ME,
                          const AirState& air, Outputs* d) const;

  // --- guards ------------------------------------------------------------------------------
  // |r_RRC|: the seat's riser midpoint r_SR to the canopy, ft.
  double riser_gap_ft(const double* y, const double* seat, const Mat3& A_SE) const;
  // The guard ending the current phase 1-3 (gap minus the length that ends it).
  double phase_end_guard_ft(const double* y, const double* seat, const Mat3& A_SE) const;
  // Riser `side` (0 right, 1 left) length minus free length (> 0: taut), phases 4-5.
  double riser_stretch_ft(int side, const double* y, const double* man_state) const;

 private:
  const RecoveryChute& rc_;
  const ManAlone& man_;
  const ParameterSet& p_;
  Vec3 wind_;
  int slice_;
  RunState s_;
  Witnesses w_;
};

}  // namespace icarus
