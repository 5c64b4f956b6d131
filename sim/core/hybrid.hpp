#pragma once
// A general hybrid (event) integrator (issue 9, first step): Dormand-Prince 5(4) with
// dense output (sim/core/ode.hpp) between events; timed events; witness functions with
// a name, a direction and a logged or silent flag, located by Brent's method on the
// dense output; simultaneous events fired together; restarts after any event that
// changes the state or the mode; rejected steps that straddle a witness root aimed just
// past it. It knows nothing about seats: a HybridSystem gives it a state size, a
// right-hand side, witnesses and event reactions (see tests/test_hybrid.cpp for a
// bouncing ball and a relay oscillator).
#include <algorithm>
#include <limits>
#include <stdexcept>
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

struct HybridOptions;
struct HybridResult;
class HybridSystem;
class HybridObserver;

struct TimedEventSpec {
  double t_s = 0.0;
  int id = 0;
  std::string name;  // logged under this name; empty: silent
};

// What a reaction may do besides changing the state in place: schedule timed events,
// log events under its own names (a reaction that finds out what happened: the last
// slider block leaving its rail is a rail exit), end the run, or move its end earlier.
class EventControl {
 public:
  // cause: the logged name of the timed event this reaction answers (empty for a witness
  // or the start), so a system of components can hand it to the others.
  explicit EventControl(double t_s, std::string cause = {}) : t_(t_s), cause_(std::move(cause)) {}
  double t_s() const { return t_; }
  const std::string& cause() const { return cause_; }
  void schedule(double t_s, int id, std::string name = {}) { scheduled_.push_back({t_s, id, std::move(name)}); }
  void log(std::string name) { logged_.push_back(std::move(name)); }
  const std::vector<std::string>& logged() const { return logged_; }  // what was logged so far
  void stop(std::string reason) {
    stopped_ = true;
    reason_ = std::move(reason);
  }
  void end_no_later_than(double t_s) { end_s_ = std::min(end_s_, t_s); }
  // Passes what a reaction asked of `inner` on to this control (an assembly's reactions,
  // whose components schedule and log under their full names and ids already).
  void forward(const EventControl& inner) {
    scheduled_.insert(scheduled_.end(), inner.scheduled_.begin(), inner.scheduled_.end());
    logged_.insert(logged_.end(), inner.logged_.begin(), inner.logged_.end());
    if (inner.stopped_ && !stopped_) stop(inner.reason_);
    end_no_later_than(inner.end_s_);
  }

 private:
  friend HybridResult integrate_hybrid(HybridSystem&, double, std::vector<double>, std::vector<TimedEventSpec>,
                                       const HybridOptions&, HybridObserver*);
  double t_;
  std::string cause_;
  std::vector<TimedEventSpec> scheduled_;
  std::vector<std::string> logged_;
  bool stopped_ = false;
  std::string reason_;
  double end_s_ = std::numeric_limits<double>::infinity();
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
  // Called once before anything else: the initial reactions (a run that starts at a
  // later stage logs the event that stage begins with, schedules what follows it).
  virtual void on_start(double /*t0*/, double* /*y*/, EventControl& /*ctl*/) {}
  // Reactions: the state may be changed in place; anything else through ctl.
  virtual void on_witness(int /*i*/, double* /*y*/, EventControl& /*ctl*/) {}
  virtual void on_timed(int /*id*/, double* /*y*/, EventControl& /*ctl*/) {}
  // After every accepted step: may normalise the state in place (return true when it
  // changed it: the first stage is then re-evaluated) or throw to end the run with an
  // error (a diverged state).
  virtual bool after_step(double /*t*/, double* /*y*/) { return false; }
};

// Watches a run without changing it (the trajectory recorder, the summary).
class HybridObserver {
 public:
  virtual ~HybridObserver() = default;
  // At each of HybridOptions::sample_times the run reaches, from the dense output. A
  // sample at an event time sees the state before the event (after it at the start
  // time: events due at t0 are part of the initial state).
  virtual void on_sample(double /*t*/, const double* /*y*/) {}
  // With observe_events: the state just before the events of one time, and just after
  // the reactions of all of them, with the events logged there.
  virtual void on_before_events(double /*t*/, const double* /*y*/) {}
  virtual void on_after_events(double /*t*/, const double* /*y*/, const std::vector<HybridEvent>& /*now*/) {}
};

struct HybridOptions {
  StepControl step;
  double t_end_s = 1.0;
  // Times (non-decreasing) at which the observer's on_sample is called; when empty,
  // the regular grid t0 + k sample_interval_s if that is > 0 (no list to allocate for a
  // long run), else none.
  std::vector<double> sample_times;
  double sample_interval_s = 0.0;
  bool observe_events = false;
  // The run ends end_delay_s after the first logged event of this name (empty: none).
  std::string end_event;
  double end_delay_s = 0.0;
  long max_steps = 20'000'000;
  double event_tolerance_s = 1e-12;  // Brent location accuracy
  // How far past a witness root's linear estimate an aimed retry ends. Tiny: the
  // straddled part of a stiff kink is what the error estimate sees (a 1e6 lbf/ft line:
  // 1e-7 s past costs 31 rejected steps, 1e-11 s two; tests/test_hybrid.cpp).
  double aim_past_s = 1e-11;
};

struct HybridStats {
  long steps_accepted = 0, steps_rejected = 0, aimed_retries = 0, restarts = 0, events = 0;
};

struct HybridResult {
  double t_s = 0.0;
  std::vector<double> y;
  std::vector<HybridEvent> events;  // logged witnesses, named timed events and reactions' logs, in time order
  // "end_time", "end_event" (HybridOptions::end_event), or the reason a reaction gave
  std::string end_reason;
  HybridStats stats;
};

// Anything that ends a run with an error (a step collapse, a system's own exception),
// with the time it happened.
class HybridError : public std::runtime_error {
 public:
  HybridError(double t_s, const std::string& what) : std::runtime_error(what), t_s(t_s) {}
  double t_s;
};

// Integrates sys from (t0, y0) to opt.t_end_s. A trial step whose stages throw
// TableRangeError or std::domain_error (a stage far outside the model's range) is a
// rejected step; every other failure is a HybridError.
HybridResult integrate_hybrid(HybridSystem& sys, double t0, std::vector<double> y0,
                              std::vector<TimedEventSpec> timed, const HybridOptions& opt,
                              HybridObserver* observer = nullptr);

}  // namespace icarus
