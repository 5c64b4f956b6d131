#pragma once
// What a run gives (issue 31, "leaf headers"): the trajectory's channels and rows, its
// event log, its summary and statistics, and the error a run that cannot continue
// throws. A leaf: it needs only the frames' vector type, so the sensors, residuals and
// reports that read a trajectory do not pull in the model's components
// (sim/simulate.hpp, which makes one, includes this).
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/core/frames.hpp"

namespace icarus {

// A simulation that cannot continue (a table evaluated outside an `error` range, a
// step size collapse, a non-finite state). The fit treats it as an infinite cost.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EventRecord {
  std::string name;
  double t_s;
};

struct Channel {
  std::string name;  // e.g. "seat.az"
  std::string unit;  // e.g. "g"
  std::string header() const { return name + "[" + unit + "]"; }
};

struct PeakValue {
  double value = 0.0;
  double t_s = 0.0;
};

struct StateSnapshot {
  bool valid = false;
  double t_s = 0.0;
  Vec3 position_ft = Vec3::Zero();        // EFCS
  Vec3 velocity_efcs_ft_s = Vec3::Zero();
  Vec3 velocity_rel_carrier_ft_s = Vec3::Zero();  // EFCS components, minus the carrier point velocity
  Vec3 body_velocity_ft_s = Vec3::Zero();  // u, v, w
  Vec3 rates_deg_s = Vec3::Zero();         // p, q, r
  Vec3 euler_deg = Vec3::Zero();           // psi, theta, phi (modified Euler)
  double airspeed_ft_s = 0.0, alpha_deg = 0.0, beta_deg = 0.0, mach = 0.0;
};

struct RunStats {
  long steps_accepted = 0;
  long steps_rejected = 0;
  long rhs_evaluations = 0;
  long events = 0;
};

// Specific force at a body's C.G., body axes, g: max and min per axis and the largest
// magnitude (sampled at every output row and at both sides of every event).
struct PeakSet {
  bool seen = false;
  PeakValue max[3], min[3], magnitude;
  void update(double t, const Vec3& a);
};

struct Summary {
  std::string component;   // in Summary::seats: the ejection-seat component it describes
  std::string end_reason;  // "end_time", "end_event" or "ground_impact"
  double t_end_s = 0.0;
  PeakSet seat_man, man_alone;
  PeakValue riser_tension_lbf[2];  // right, left
  double dri = 0.0, dri_t_s = 0.0; // seat/man spinal DRI (from -az at the output rows)
  bool full_inflation = false;
  double full_inflation_t_s = 0.0, full_inflation_altitude_ft = 0.0;
  double final_descent_rate_ft_s = 0.0;  // of the man (seat/man before separation)
  // The canopy as a test engineer reads it (not in TR-3098, whose full_inflation is the
  // end of the fill time k_RC / V): after full_inflation, the first output row at which
  // the canopy is above the man and the two risers carry at least his weight W_M.
  bool canopy_carrying = false;
  double canopy_carrying_t_s = 0.0, canopy_carrying_altitude_ft = 0.0;  // man C.G.
  // Steady descent: from this output row to the end of the run (at least
  // steady_descent_min_s), the man's descent rate within 10 % of the equilibrium rate
  // V_e = sqrt(2 (W_M + W_RC) / (rho (C_T S)_RC)) of the canopy at its drag area there,
  // the canopy above him on taut risers; false when the run ends first.
  bool steady_descent = false;
  double steady_descent_t_s = 0.0, steady_descent_altitude_ft = 0.0, steady_descent_rate_ft_s = 0.0;
  std::string mode;                // decision-table row taken at sbr_ignition
  double mode_keas = 0.0, mode_pressure_altitude_ft = 0.0;
  std::string word_mode;           // "inertia-word" or "drogue-word"
  StateSnapshot separation_state;  // seat/man at seat_man_separation
  double apex_altitude_ft = -1e300;  // highest seat/man or man C.G.
  PeakSet seat_alone;
  PeakValue bridle_tension_lbf, lanyard_tension_lbf;
  bool has_word = true;  // false: a seat without a WORD (docs P-8): no lanyard, no word_mode
  bool has_drogue = true;  // false: a seat without a drogue (issue 31): no bridle
  StateSnapshot rail_exit;
  StateSnapshot final_state;
  // A system of components: the peaks of each body and line under its own name (the
  // fixed fields above stay empty).
  std::vector<std::pair<std::string, PeakSet>> body_peaks;
  std::vector<std::pair<std::string, PeakValue>> line_peaks;
  // A system of components: each canopy component's milestones under its name, in the
  // order of the system file (the fields full_inflation_* above are the first's): when it
  // filled, where its canopy was then, and its largest drag area (an overinflation's
  // peak, docs P-13), sampled as the body peaks are.
  struct CanopyMilestones {
    std::string name;
    bool full_inflation = false;
    double full_inflation_t_s = 0.0, full_inflation_altitude_ft = 0.0;  // the canopy's C.G.
    PeakValue drag_area_ft2;
  };
  std::vector<CanopyMilestones> canopies;
  // A system of components with ejection seats: each seat's own summary (the fields
  // above, for that seat), in the order of the system file.
  std::vector<Summary> seats;
};

struct Trajectory {
  std::vector<Channel> channels;  // channels[0] is t[s]
  std::vector<double> data;       // row-major: rows() x channels.size()
  std::vector<EventRecord> events;
  std::vector<char> event_row;  // with SimOptions::rows_at_events: 1 for an event-side row
  Summary summary;
  RunStats stats;
  // the assembly's state at t_end (its components' slices; a seat system file run alone:
  // its carrier's, its sequence's in StateLayout, its drogue's, its WORD's, its
  // recovery chute's, its man alone's, its seat alone's)
  std::vector<double> state_at_end;

  std::size_t rows() const { return channels.empty() ? 0 : data.size() / channels.size(); }
  int column(const std::string& name) const;  // -1 when absent
  double at(std::size_t row, int col) const { return data[row * channels.size() + col]; }
  std::optional<double> event_time(const std::string& name) const;
};

}  // namespace icarus
