#include "sim/escape_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <fmt/format.h>

#include "sim/forces/elastic_line.hpp"
#include "sim/simulate.hpp"

namespace icarus {

namespace {

// The timed events of the sequence (their ids in the integrator's queue).
// (the sequencer's word_release is its component's: sim/components/sequencer.*)
enum class Timed : int { catapult_ignition, catapult_unlock, sbr_ignition, sbr_burnout };

constexpr int timed_event_count = static_cast<int>(Timed::sbr_burnout) + 1;

// What reactions log besides their witnesses' names and the timed events (one name per
// constant, so the sequence's event list cannot miss one).
constexpr const char* rail_exit_event = "rail_exit";  // the last slider block's exit
// What its recovery chute (a component of its own) logs that the sequence reacts to.
constexpr const char* separation_event = "seat_man_separation";

const char* timed_event_name(Timed w) {
  switch (w) {
    case Timed::catapult_ignition: return "catapult_ignition";
    case Timed::catapult_unlock: return "catapult_unlock";
    case Timed::sbr_ignition: return "sbr_ignition";
    case Timed::sbr_burnout: return "sbr_burnout";
  }
  return "?";
}

TimedEventSpec timed(double t, Timed w) { return {t, static_cast<int>(w), timed_event_name(w)}; }

Mat3 release_upright(const DropStart& d, double* b, Vec3& v_E) {
  return icarus::release_upright(d.true_airspeed_ft_s, d.altitude_ft, d.flight_path_rad, d.heading_rad, b, v_E);
}

// The name of state y[i] for messages: the unit's body and the component.
std::string state_name(const SeatManDynamics& dyn, int i) {
  static const char* rigid[13] = {"u (body x velocity)", "v (body y velocity)", "w (body z velocity)", "p (roll rate)",
                                  "q (pitch rate)", "r (yaw rate)", "lambda0", "lambda1", "lambda2", "lambda3",
                                  "x (EFCS)", "y (EFCS, altitude)", "z (EFCS)"};
  static const char* point[6] = {"x", "y (altitude)", "z", "x velocity", "y velocity", "z velocity"};
  for (const SeatSlice& sl : dyn.slices())
    if (i >= sl.offset && i < sl.offset + sl.size)
      return fmt::format("{} {}", sl.body, sl.size == 13 ? rigid[i - sl.offset] : point[i - sl.offset]);
  return fmt::format("carrier state {}", i);
}

}  // namespace

EscapeSequence::EscapeSequence(const Model& m, const ParameterSet& p)
    : model_(m), sys_(m.system), p_(p), ode_(m, p), L_(ode_.layout()), witnesses_(ode_.witnesses()) {}

std::vector<double> EscapeSequence::initial_state(double* man) {
  std::vector<double> y(static_cast<std::size_t>(ode_.size()), 0.0);
  model_.carrier.initial_state(y.data());
  const DropStart& d = model_.settings.drop;
  switch (model_.settings.start) {
    case StartStage::handle_pull:
      locked_seat_state(sys_, model_.carrier.kinematics(0.0, y.data()), y.data() + L_.seat);
      if (p_[Param::t_CU] < sys_.t_CI_s)
        throw SimulationError(fmt::format("t_CU = {} s is before catapult ignition t_CI = {} s", p_[Param::t_CU],
                                          sys_.t_CI_s));
      break;
    case StartStage::man_chute: {
      // a drop or sled test of the recovery subsystem: the man upright at the start
      // velocity (his recovery chute's component trails the canopy behind him)
      if (!man) throw std::logic_error("a man_chute start without the seat's man alone component");
      ode_.seat_man_body().start_absent();
      Vec3 v_E;
      release_upright(d, man, v_E);
      break;
    }
    case StartStage::line_stretch:
    case StartStage::release:
      throw std::logic_error("a seat system does not start at line_stretch or release (the loader refuses it)");
    case StartStage::seat_drogue: {
      // a drogue test: the seat/man in free flight, out of the cockpit (its drogue's
      // component trails the drogue behind it at line stretch)
      ode_.seat_man_body().start_free();
      Vec3 v_E;
      release_upright(d, y.data() + L_.seat, v_E);
      break;
    }
  }
  return y;
}

std::vector<TimedEventSpec> EscapeSequence::initial_timed_events() const {
  if (model_.settings.start != StartStage::handle_pull) return {};
  const double t0 = sys_.t_handle_pull_s;  // 0 alone; a sequenced ejection's delay
  return {timed(t0 + sys_.t_CI_s, Timed::catapult_ignition), timed(t0 + p_[Param::t_CU], Timed::catapult_unlock),
          timed(t0 + p_[Param::t_RI], Timed::sbr_ignition),
          timed(t0 + (p_[Param::t_RI] + sys_.sbr_burn_time_s), Timed::sbr_burnout)};
}

std::vector<std::string> EscapeSequence::event_names() const {
  std::vector<std::string> out;
  auto add = [&out](const std::string& n) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  };
  // the phase boundaries (logged by the integrator, or by their reactions under the
  // witness's name)
  for (const Witness& w : witnesses_) add(w.name);
  for (int k = 0; k < timed_event_count; ++k) add(timed_event_name(static_cast<Timed>(k)));
  add(rail_exit_event);
  return out;
}

void EscapeSequence::on_chute_event(const std::string& what) {
  // (the lanyard's cut at spreader-gun fire and at a bag's line stretch is the WORD's
  // component's reaction to the same events)
  // Seat/man separation at riser stretch (sec. III.H-I): the man alone and the seat
  // alone (components of their own) take the seat/man's state on this event, before the
  // integrator restarts; the seat/man leaves the sequence.
  if (what == separation_event) ode_.seat_man_body().separate();
}

void EscapeSequence::on_witness(int i, double*, EventControl& ctl) {
  SeatManBodyDynamics& body = ode_.seat_man_body();
  const SeatManBodyDynamics::Witnesses& wb = body.witnesses();
  if (i == wb.catapult_separation) {
    body.catapult_separation();
  } else if (const int b = body.block_of(i); b >= 0) {
    if (body.block_exit(b)) ctl.log(rail_exit_event);
  } else if (i == wb.dart_start) {
    body.dart_start();
  } else if (i == wb.dart_end) {
    body.dart_end();
  } else if (i == wb.ground) {
    ctl.stop("ground_impact");
  }
}

void EscapeSequence::on_timed(int id, double* y, EventControl& ctl) {
  const double t = ctl.t_s();
  switch (static_cast<Timed>(id)) {
    case Timed::catapult_ignition: break;  // thrust builds against the lock
    case Timed::catapult_unlock:
      ode_.seat_man_body().unlock(ode_.carrier_kinematics(t, y), y + L_.seat);
      break;
    case Timed::sbr_ignition:
      // (its sequencer's component senses the seat now and takes its decision-table
      // row: sim/components/sequencer.*)
      ode_.seat_man_body().sbr_ignition();
      break;
    case Timed::sbr_burnout: ode_.seat_man_body().sbr_burnout(); break;
  }
}

bool EscapeSequence::after_step(double, double* y) {
  // Quaternion normalisation (sec. III.B); rare, since A_SE is built from lambda/|lambda|.
  bool renormalised = false;
  renormalised |= normalise_quaternion(y + L_.seat);  // (the man's is his component's)
  // (a shared carrier's state is its component's: not this sequence's to check)
  const int n = ode_.size();
  for (int i = ode_.carrier_shared() ? ode_.carrier_size() : 0; i < n; ++i)
    if (!std::isfinite(y[i]))
      throw SimulationError(fmt::format("the state {} became {} (first non-finite quantity)", state_name(ode_, i), y[i]));
  auto check = [&](bool active, int at, bool rigid, const char* body) {
    if (!active) return;
    // rigid body: u v w in body axes (a rotation keeps the norm); point mass: xdot ydot zdot
    const double* v = y + at + (rigid ? 0 : 3);
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (speed > max_body_speed_ft_s)
      throw SimulationError(fmt::format("the {} reached {:.4g} ft/s (more than {:g} ft/s): the run diverged", body,
                                        speed, max_body_speed_ft_s));
  };
  check(ode_.seat_man_body().active(), L_.seat, true, "seat/man");
  return renormalised;
}

}  // namespace icarus
