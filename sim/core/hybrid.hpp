#pragma once
// A general hybrid (event) integrator (issue 9, first step): Dormand-Prince 5(4) with
// dense output (sim/core/ode.hpp) between events; timed events; witness functions with
// a name, a direction and a logged or silent flag, located by Brent's method on the
// dense output; simultaneous events fired together; restarts after any event that
// changes the state or the mode; rejected steps that straddle a witness root aimed just
// past it. It knows nothing about seats: a HybridSystem gives it a state size, a
// right-hand side, witnesses and event reactions (see tests/test_hybrid.cpp for a
// bouncing ball and a relay oscillator).
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "sim/core/ode.hpp"

namespace icarus {

enum class Crossing { rising, falling, either };  // rising: g goes from < 0 to >= 0

struct Witness {
  std::string name;
  Crossing direction = Crossing::either;
  bool logged = true;  // false: a silent witness (a line going slack, a mode switch)
};

struct HybridEvent {
  std::string name;
  double t_s = 0.0;
};

struct TimedEventSpec {
  double t_s = 0.0;
  int id = 0;
  std::string name;  // logged under this name; empty: silent
};

// What a system gives the integrator. Every call is with the system's own state; the
// integrator holds no other.
class HybridSystem {
 public:
  virtual ~HybridSystem() = default;
  virtual int size() const = 0;
  virtual void derivatives(double t, const double* y, double* dy) = 0;
  // Its witnesses, declared once; witness_values fills one value per witness (an
  // inactive witness's value is ignored).
  virtual const std::vector<Witness>& witnesses() const = 0;
  virtual void witness_values(double t, const double* y, double* g) = 0;
  virtual bool witness_active(int /*i*/) const { return true; }
  // Index ranges to integrate (the rest have zero derivative), as DormandPrince takes.
  virtual std::vector<std::pair<int, int>> active_ranges() const { return {{0, size()}}; }
  // Reactions: the state may be changed in place and timed events scheduled (appended
  // to `schedule`, at or after t). Return false to end the run here.
  virtual bool on_witness(int /*i*/, double /*t*/, double* /*y*/, std::vector<TimedEventSpec>& /*schedule*/) {
    return true;
  }
  virtual bool on_timed(int /*id*/, double /*t*/, double* /*y*/, std::vector<TimedEventSpec>& /*schedule*/) {
    return true;
  }
};

struct HybridOptions {
  StepControl step;
  double t_end_s = 1.0;
  // Times (non-decreasing) at which observe() is called with the dense-output state;
  // empty: none. An event time also calls observe() before and after its reaction
  // when observe_events is set.
  std::vector<double> sample_times;
  bool observe_events = false;
  long max_steps = 20'000'000;
  double event_tolerance_s = 1e-12;  // Brent location accuracy
  // How far past a witness root's linear estimate an aimed retry ends. Tiny: the
  // straddled part of a stiff kink is what the error estimate sees (a 1e6 lbf/ft line:
  // 1e-7 s past costs 31 rejected steps, 1e-11 s two; tests/test_hybrid.cpp).
  double aim_past_s = 1e-11;
};

struct HybridStats {
  long steps_accepted = 0, steps_rejected = 0, aimed_retries = 0, restarts = 0;
};

struct HybridResult {
  double t_s = 0.0;
  std::vector<double> y;
  std::vector<HybridEvent> events;  // logged witnesses and named timed events, in time order
  std::string end_reason;           // "end_time", or the name of the event whose reaction ended it
  HybridStats stats;
};

// Integrates sys from (t0, y0) to opt.t_end_s. observe(t, y, after_event) is called at
// each sample time and, with observe_events, on both sides of every event. Throws
// std::runtime_error when the step collapses below step.h_min or max_steps is passed.
HybridResult integrate_hybrid(HybridSystem& sys, double t0, std::vector<double> y0,
                              std::vector<TimedEventSpec> timed, const HybridOptions& opt,
                              const std::function<void(double, const double*, bool)>& observe = {});

}  // namespace icarus
