#pragma once
// The ODE system of a run: carrier states followed by the seat/man's 13 states, the
// phase (which force elements act), the right-hand side and the guard functions of
// the state events. simulate() drives it; tests and benchmarks may call it directly.
#include <string>
#include <vector>

#include "sim/forces/seat_forces.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"

namespace icarus {

// The phase: which bodies move and which force elements act. Changed only by events.
struct Phase {
  bool seat_active = true;    // the seat/man body exists (until separation; not in drops)
  bool locked = true;         // handle pull .. catapult_unlock: the seat rides the carrier
  bool catapult_on = false;   // catapult_unlock .. catapult_separation
  bool sbr_on = false;        // sbr_ignition .. sbr_burnout
  bool dart_started = false;
  bool dart_on = false;       // dart_start .. dart_end
  bool rail_exit = false;     // every slider block has released its rail
  unsigned engaged = 0x3Fu;   // bit i: slider block i+1 still holds its rail
  // Man alone and recovery chute (sec. III.G phases 3-5, III.H).
  bool man_active = false;
  bool chute_active = false;
  bool chute_full = false;    // after full_inflation (phase 5)
  double t_SG_s = 0.0;        // spreader-gun fire: start of filling (t_LSRC)
  double t_fill_s = 1.0;      // t_fRC = k_RC / V at spreader-gun fire
};

// Offsets of each body's slice in the flat state vector.
struct StateLayout {
  int carrier = 0, seat = 0, chute = 0, man = 0, size = 0;
  explicit StateLayout(int nc) : seat(nc), chute(nc + 13), man(nc + 19), size(nc + 32) {}
};

enum GuardId : int {
  g_catapult_separation = 0,  // rail travel reaches the catapult stroke
  g_block_first = 1,          // 1..6: slider block i leaves its rail
  g_dart_start = 7,           // DART lines stretch (l_DLO)
  g_dart_end = 8,             // DART lines break (l_DLI)
  g_ground = 9,               // seat/man C.G. reaches the terrain
  g_ground_man = 10,          // man-alone C.G. reaches the terrain
  n_guards = 11
};
const char* guard_event_name(int guard);
// Every event name a run of this model can log (for validating configs and records).
const std::vector<std::string>& known_event_names();

// Everything an output row or a summary needs at one instant.
struct Outputs {
  Vec3 r_S, v_E, V_S, w_S;
  Vec3 accel_g;  // specific force at the seat/man C.G., body axes, g
  Mat3 A_SE;
  AeroState aero;
  double rail_travel = 0.0;
  Wrench catapult, sbr, slider, aero_w, dart, aps, total;
  CarrierKinematics kin;
  double carrier_speed = 0.0;
  // man alone and recovery chute (NaN-free only when active)
  Vec3 man_r, man_v_E, man_V, man_w, man_accel_g;
  Mat3 A_ME = Mat3::Identity();
  AeroState man_aero;
  Wrench man_aero_w, man_risers;
  Vec3 chute_r, chute_v_E;
  double chute_airspeed = 0.0, chute_tau = 0.0, chute_drag_area_ft2 = 0.0, chute_alpha_rad = 0.0,
         chute_added_mass_slug = 0.0;
  double riser_tension_lbf[2] = {0.0, 0.0};
  // Every body channel NaN (written as an empty cell): the state of an absent body.
  static Outputs inactive();
};

class SeatManDynamics {
 public:
  SeatManDynamics(const Model& m, const ParameterSet& p);

  int size() const { return layout_.size; }
  int carrier_size() const { return nc_; }
  const StateLayout& layout() const { return layout_; }

  Phase phase;
  long evaluations = 0;

  void operator()(double t, const double* y, double* dy) { evaluate(t, y, dy, nullptr); }
  // Right-hand side; fills out when non-null (not in the integrator's hot path).
  void evaluate(double t, const double* y, double* dy, Outputs* out);
  // Guard values of the active state events (inactive entries are left untouched).
  void guards(double t, const double* y, double* g) const;
  bool guard_active(int i) const;
  // Rising guards fire on - to +, the ground guard on + to -.
  static bool rising(int i) { return i != g_ground; }

 private:
  void locked_outputs(const CarrierKinematics& k, Outputs* d) const;
  void seat_man(double t, const CarrierKinematics& kin, const double* y, double* dy, Outputs* d);
  void man_and_chute(double t, const double* y, double* dy, Outputs* d) const;
  const Model& model_;
  const SeatSystem& sys_;
  const ParameterSet& p_;
  int nc_;
  StateLayout layout_;
};

}  // namespace icarus
