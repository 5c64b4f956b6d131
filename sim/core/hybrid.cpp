#include "sim/core/hybrid.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "sim/core/table.hpp"

namespace icarus {

namespace {

bool crosses(Crossing d, double g0, double g1) {
  const bool rising = g0 < 0.0 && g1 >= 0.0, falling = g0 > 0.0 && g1 <= 0.0;
  switch (d) {
    case Crossing::rising: return rising;
    case Crossing::falling: return falling;
    default: return rising || falling;
  }
}

// Timed events in time order; equal times keep their scheduling order.
void insert_timed(std::vector<TimedEventSpec>& queue, std::size_t from, const TimedEventSpec& e) {
  auto it = std::upper_bound(queue.begin() + static_cast<long>(from), queue.end(), e.t_s,
                             [](double t, const TimedEventSpec& x) { return t < x.t_s; });
  queue.insert(it, e);
}

}  // namespace

HybridResult integrate_hybrid(HybridSystem& sys, double t0, std::vector<double> y0, std::vector<TimedEventSpec> timed,
                              const HybridOptions& opt, HybridObserver* observer) {
  const int n = sys.size();
  if (static_cast<int>(y0.size()) != n) throw std::invalid_argument("integrate_hybrid: initial state of the wrong size");
  const std::vector<Witness>& W = sys.witnesses();
  const int nw = static_cast<int>(W.size());
  std::stable_sort(timed.begin(), timed.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });

  HybridResult res;
  double t = t0;
  try {
  double t_end = opt.t_end_s;
  std::vector<double>& y = y0;
  std::vector<double> g0(static_cast<std::size_t>(nw)), g1(g0), gtmp(g0), ytmp(static_cast<std::size_t>(n));
  std::vector<double> roots(static_cast<std::size_t>(nw));
  DormandPrince dp(n);
  auto rhs = [&](double tt, const double* yy, double* dy) { sys.derivatives(tt, yy, dy); };
  auto restart = [&]() {
    dp.set_active(sys.active_ranges());
    sys.derivatives(t, y.data(), dp.k_first());
    std::fill(g0.begin(), g0.end(), 0.0);
    sys.witness_values(t, y.data(), g0.data());
  };
  const bool sides = observer && opt.observe_events;
  std::size_t next_timed = 0;
  long next_sample = 0;
  const long n_listed = static_cast<long>(opt.sample_times.size());
  const bool on_grid = n_listed == 0 && opt.sample_interval_s > 0.0;
  auto sample_time = [&](long k) {
    if (on_grid) return t0 + static_cast<double>(k) * opt.sample_interval_s;
    return k < n_listed ? opt.sample_times[static_cast<std::size_t>(k)] : std::numeric_limits<double>::infinity();
  };
  while (sample_time(next_sample) < t0) ++next_sample;
  // samples in (t_lo, t_hi] from the last attempt's dense output (y_hi: the state at t_hi)
  auto emit_samples = [&](double t_lo, double h, double t_hi, const double* y_hi) {
    while (true) {
      const double ts = sample_time(next_sample);
      if (!(ts <= t_hi)) break;
      if (observer) {
        if (ts == t_hi && y_hi) {
          observer->on_sample(ts, y_hi);
        } else {
          dp.dense(h > 0 ? (ts - t_lo) / h : 0.0, ytmp.data());
          observer->on_sample(ts, ytmp.data());
        }
      }
      ++next_sample;
    }
  };
  bool stop = false;
  int events_at_one_time = 0;
  double last_event_t = -std::numeric_limits<double>::infinity();
  auto note_event_time = [&]() {
    events_at_one_time = t == last_event_t ? events_at_one_time + 1 : 0;
    last_event_t = t;
    if (events_at_one_time > 1000) throw std::runtime_error("more than 1000 events at one time (an event storm)");
  };
  bool ended_by_event = false;
  std::vector<HybridEvent> now;  // the events of the time being processed
  auto log_now = [&](const std::string& name) {
    now.push_back({name, t});
    res.events.push_back({name, t});
    ++res.stats.events;
    if (!opt.end_event.empty() && name == opt.end_event && t + opt.end_delay_s < t_end) {
      t_end = t + opt.end_delay_s;
      ended_by_event = true;
    }
  };
  auto absorb = [&](EventControl& ctl) {
    for (const auto& e : ctl.scheduled_) insert_timed(timed, next_timed, TimedEventSpec{std::max(e.t_s, t), e.id, e.name});
    for (const auto& name : ctl.logged_) log_now(name);
    if (ctl.stopped_ && !stop) {
      stop = true;
      res.end_reason = ctl.reason_;
    }
    if (ctl.end_s_ < t_end) t_end = std::max(ctl.end_s_, t);
  };
  // every timed event due now, in order (a reaction may schedule more at this time)
  auto timed_events_now = [&]() {
    if (sides) observer->on_before_events(t, y.data());
    now.clear();
    while (!stop && next_timed < timed.size() && timed[next_timed].t_s <= t) {
      const TimedEventSpec e = timed[next_timed++];
      note_event_time();
      if (!e.name.empty()) log_now(e.name);
      EventControl ctl(t, e.name);
      sys.on_timed(e.id, y.data(), ctl);
      absorb(ctl);
    }
    if (sides) observer->on_after_events(t, y.data(), now);
    ++res.stats.restarts;
  };

  res.end_reason = "end_time";
  {
    EventControl ctl(t);
    sys.on_start(t, y.data(), ctl);
    absorb(ctl);
  }
  // events due at the start are part of the initial state: then the samples at t0
  if (next_timed < timed.size() && timed[next_timed].t_s <= t0) timed_events_now();
  while (sample_time(next_sample) <= t0) {
    if (observer) observer->on_sample(t0, y.data());
    ++next_sample;
  }
  restart();
  double h = opt.step.h_init;
  bool last_rejected = false;
  int aimed_tries = 0;
  std::string last_trial_failure;
  while (!stop && t < t_end) {
    const double t_target = next_timed < timed.size() ? std::min(timed[next_timed].t_s, t_end) : t_end;
    if (next_timed < timed.size() && timed[next_timed].t_s <= t) {
      timed_events_now();
      restart();
      continue;
    }
    bool snapped = false;
    double hs = std::min(h, opt.step.h_max);
    if (t + hs >= t_target - 1e-13) {
      hs = t_target - t;
      snapped = true;
    }
    // a trial stage far outside the model's range (an extrapolated altitude below the
    // atmosphere table, say) is a rejected step, not the end of the run; the message is
    // kept in case the step collapses
    double err;
    try {
      err = dp.attempt(rhs, t, y.data(), hs, opt.step);
    } catch (const TableRangeError& e) {
      err = std::numeric_limits<double>::infinity();
      last_trial_failure = e.what();
    } catch (const std::domain_error& e) {
      err = std::numeric_limits<double>::infinity();
      last_trial_failure = e.what();
    }
    if (!(err <= 1.0)) {
      ++res.stats.steps_rejected;
      last_rejected = true;
      h = hs * (std::isfinite(err) ? DormandPrince::step_factor(err) : 0.2);
      // a step rejected for the kink at a witness root: aim the retry just past the
      // root's linear estimate (three tries at most, then the plain controller)
      if (std::isfinite(err) && aimed_tries < 3) {
        std::fill(gtmp.begin(), gtmp.end(), 0.0);
        sys.witness_values(t + hs, dp.y_new(), gtmp.data());
        double theta = 2.0;
        for (int i = 0; i < nw; ++i) {
          if (!sys.witness_active(i) || g0[i] == 0.0 || !crosses(W[i].direction, g0[i], gtmp[i])) continue;
          theta = std::min(theta, g0[i] / (g0[i] - gtmp[i]));
        }
        if (theta < 1.0) {
          h = theta * hs + opt.aim_past_s;
          ++aimed_tries;
          ++res.stats.aimed_retries;
        }
      }
      if (h < opt.step.h_min)
        throw std::runtime_error(fmt::format("step size collapsed to {:.3g} s at t = {:.9g} s{}", h, t,
                                             last_trial_failure.empty() ? "" : " (a trial step: " + last_trial_failure + ")"));
      continue;
    }
    aimed_tries = 0;
    if (++res.stats.steps_accepted > opt.max_steps)
      throw std::runtime_error(fmt::format("more than {} steps before t = {:.9g} s", opt.max_steps, t));
    const double t1 = snapped ? t_target : t + hs;
    std::fill(g1.begin(), g1.end(), 0.0);
    sys.witness_values(t1, dp.y_new(), g1.data());

    // the earliest witness root in (t, t1], located on the dense output
    double t_ev = std::numeric_limits<double>::infinity();
    for (int i = 0; i < nw; ++i) {
      roots[i] = std::numeric_limits<double>::infinity();
      if (!sys.witness_active(i) || !crosses(W[i].direction, g0[i], g1[i])) continue;
      auto g_at = [&](double tt) {
        dp.dense((tt - t) / hs, ytmp.data());
        std::fill(gtmp.begin(), gtmp.end(), 0.0);
        sys.witness_values(tt, ytmp.data(), gtmp.data());
        return gtmp[i];
      };
      double root = find_root(g_at, t, t1, g0[i], g1[i], opt.event_tolerance_s);
      // take the event on the far side of the root, so that after the reaction the
      // witness starts from its new sign (or zero) and neither refires nor draws an
      // aimed retry at a root it has just passed
      auto before_root = [&](double tt) {
        const double v = g_at(tt);
        return v != 0.0 && (v < 0.0) == (g0[i] < 0.0);
      };
      for (int k = 0; k < 16 && root < t1 && before_root(root); ++k)
        root = std::min(t1, root + opt.event_tolerance_s * static_cast<double>(1 << k));
      roots[i] = root;
      t_ev = std::min(t_ev, roots[i]);
    }
    if (std::isfinite(t_ev)) {
      emit_samples(t, hs, t_ev, t_ev >= t1 ? dp.y_new() : nullptr);
      if (t_ev >= t1) std::copy(dp.y_new(), dp.y_new() + n, y.begin());
      else dp.dense((t_ev - t) / hs, y.data());
      t = t_ev;
      if (sides) observer->on_before_events(t, y.data());
      now.clear();
      // every witness whose root is at this time (within the location accuracy) fires,
      // in declaration order
      for (int i = 0; i < nw && !stop; ++i) {
        if (!(roots[i] <= t_ev + 4.0 * opt.event_tolerance_s)) continue;
        note_event_time();
        if (W[i].logged) log_now(W[i].name);
        EventControl ctl(t);
        sys.on_witness(i, y.data(), ctl);
        absorb(ctl);
      }
      if (sides) observer->on_after_events(t, y.data(), now);
      ++res.stats.restarts;
      restart();
      // past a discontinuity the step starts afresh: the old one was sized for the
      // other side of it
      h = std::min(h, opt.step.h_init);
      last_rejected = false;
      continue;
    }
    emit_samples(t, hs, t1, dp.y_new());
    std::copy(dp.y_new(), dp.y_new() + n, y.begin());
    t = t1;
    dp.accept_fsal();
    if (sys.after_step(t, y.data())) sys.derivatives(t, y.data(), dp.k_first());
    std::swap(g0, g1);
    // no growth right after a rejection (Hairer, Norsett & Wanner II.4)
    h = hs * (last_rejected ? std::min(1.0, DormandPrince::step_factor(err)) : DormandPrince::step_factor(err));
    last_rejected = false;
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(y[i])) throw std::runtime_error(fmt::format("state {} is not finite", i));
  }
  if (!stop && ended_by_event && t_end < opt.t_end_s) res.end_reason = "end_event";
  res.t_s = t;
  res.y = y;
  } catch (const HybridError&) {
    throw;
  } catch (const std::exception& e) {
    throw HybridError(t, e.what());
  }
  return res;
}

}  // namespace icarus
