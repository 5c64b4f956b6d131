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
  bool locked = true;         // handle pull .. catapult_unlock: the seat rides the carrier
  bool catapult_on = false;   // catapult_unlock .. catapult_separation
  bool sbr_on = false;        // sbr_ignition .. sbr_burnout
  bool dart_started = false;
  bool dart_on = false;       // dart_start .. dart_end
  bool rail_exit = false;     // every slider block has released its rail
  unsigned engaged = 0x3Fu;   // bit i: slider block i+1 still holds its rail
};

enum GuardId : int {
  g_catapult_separation = 0,  // rail travel reaches the catapult stroke
  g_block_first = 1,          // 1..6: slider block i leaves its rail
  g_dart_start = 7,           // DART lines stretch (l_DLO)
  g_dart_end = 8,             // DART lines break (l_DLI)
  g_ground = 9,               // seat/man C.G. reaches the terrain
  n_guards = 10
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
};

class SeatManDynamics {
 public:
  SeatManDynamics(const Model& m, const ParameterSet& p);

  int size() const { return n_; }
  int carrier_size() const { return nc_; }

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
  const Model& model_;
  const SeatSystem& sys_;
  const ParameterSet& p_;
  int nc_, n_;
};

}  // namespace icarus
