#pragma once
// The SEU-3/A WORD rocket (TR-3098 sec. III.F: the "withdrawal of recovery device") as
// a unit of its own: released by the sequencer, ignited dt_WRDI later as a point mass
// thrusting along its line to the drogue chute (Drogue-WORD) or along a fixed axis
// (Inertia-WORD), its lanyard to the head box (container shut) or to the canopy
// (phases 1-2 of the recovery chute) until the spreader gun cuts it. It owns its stage
// (changed only by its own reactions) and its slice; the seat system calls it where the
// report's order of computation puts it.
#include <optional>

#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/forces/elastic_line.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"
#include "sim/seat/witnesses.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

class SeatChannelTable;

struct Outputs;

class WordDynamics {
 public:
  enum class Stage : int { stowed = 0, released = 1, burning = 2 };
  // Its slice of the seat system's state: a point mass (x y z xdot ydot zdot, EFCS).
  static constexpr int state_size = 6;
  static constexpr const char* body_name = "WORD rocket";
  // its output channels, declared once (sim/seat/channels.hpp)
  static void declare_channels(SeatChannelTable& table);
  // Its witness: its lanyard taut or slack.
  struct Witnesses {
    int lanyard = -1;
  };
  void declare_witnesses(SeatWitnessTable& table) { table.line_kink(&w_.lanyard, "word_lanyard"); }
  const Witnesses& witnesses() const { return w_; }
  struct RunState {
    Stage stage = Stage::stowed;
    bool drogue_mode = false;          // Drogue-WORD: thrust along r_WRDDC
    double t_ignition_s = 0.0;         // t_WRDI
    Vec3 u_inertia = Vec3::Zero();     // EFCS, fixed at ignition (Inertia-WORD)
    bool lanyard_cut = false;          // at spreader-gun fire (docs F-4)
  };

  // sustainer_axes_sum_smcs: u_RR + u_LR, the seat rockets' thrust lines (eq. 6); the
  // printed Inertia-WORD fires opposite them (F-1).
  WordDynamics(const Word& spec, const Vec3& sustainer_axes_sum_smcs, const ParameterSet& p, const Vec3& wind_efcs,
               int slice);

  int slice() const { return slice_; }
  const RunState& state() const { return s_; }
  void restore(const RunState& s) { s_ = s; }
  Stage stage() const { return s_.stage; }
  bool released() const { return s_.stage != Stage::stowed; }
  bool burning() const { return s_.stage == Stage::burning; }  // its slice is integrated
  bool lanyard_cut() const { return s_.lanyard_cut; }
  bool drogue_mode() const { return s_.drogue_mode; }
  seat::Point point(const double* y) const { return seat::particle(y + slice_); }

  // --- reactions -------------------------------------------------------------------------
  void release() { s_.stage = Stage::released; }
  // Ignition (sec. III.F): r_WRD = r_S + A^T r_SWRDA + d_WRDCG u_WRD,
  // rdot_WRD = A^T (V_S + w x r_SWRDA); u_WRD along the line to the drogue chute when
  // its line has stretched (drogue_r), else the Inertia-WORD axis.
  void ignite(double t, double* y, const double* seat, const Mat3& A_SE, const std::optional<Vec3>& drogue_r);
  void cut_lanyard() { s_.lanyard_cut = true; }

  // --- forces ------------------------------------------------------------------------------
  // The lanyard between `other` (the head box or the canopy) and the WORD; force_on_B is
  // its pull on the WORD (EFCS).
  LineState lanyard(const seat::Point& other, const double* y) const;
  // Writes the rocket's derivative: drag, thrust, the lines' forces F_lines (EFCS) and
  // weight. drogue_r: the drogue chute when its line has stretched (Drogue-WORD's aim).
  void rocket_forces(double t, const double* y, double* dy, const Vec3& F_lines, const std::optional<Vec3>& drogue_r,
                     const AirState& air, Outputs* d) const;

 private:
  const Word& wd_;
  Vec3 sustainer_axes_;
  const ParameterSet& p_;
  Vec3 wind_;
  int slice_;
  RunState s_;
  Witnesses w_;
};

}  // namespace icarus
