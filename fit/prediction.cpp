#include "fit/prediction.hpp"

#include "sim/core/units.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <stdexcept>

namespace icarus::fit {

RecordPredictor::RecordPredictor(const TestRecord& record, const Model& model) : record_(&record), model_(&model) {
  const std::vector<Channel> channels = model_channels(model);
  for (const auto& c : record.channels) {
    try {
      sensors_.emplace_back(c.sensor, channels, model.settings.atmosphere);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("channel " + c.name + ": " + e.what());
    }
  }
}

namespace {
// Resource guard: model rows the filter grid may ask for (20 million rows of ~150
// channels is ~24 GB; 2 million, the limit, ~2.4 GB). A 100 Hz filter over 60 s takes
// ~150,000.
constexpr double max_filter_nodes = 2e6;

// First-order low-pass y' = (u - y) / tau, exact for u linear between its nodes (the
// fine grid and the event rows); a jump (two nodes at one time) leaves y continuous.
// A record sample between two nodes takes the exact solution there for the input
// interpolated between them, so the filter's path does not depend on which record rows
// are asked for (a fit asks only for the rows it needs).
struct LowPass {
  double tau = 0.0, y = 0.0, u_prev = 0.0, t_prev = 0.0;
  bool started = false;
  // y at t in [t_prev, t_b] for the input linear from (t_prev, u_prev) to (t_b, u_b)
  double between(double t, double t_b, double u_b) const {
    if (std::isnan(u_b)) return u_b;
    if (!started) return u_b;  // at rest on its input from the first node on
    const double hb = t_b - t_prev, h = t - t_prev;
    if (!(hb > 0.0)) return y;
    const double s = (u_b - u_prev) / hb, u = u_prev + s * h;
    return u - s * tau + (y - u_prev + s * tau) * std::exp(-h / tau);
  }
  void node(double t, double u) {
    if (std::isnan(u)) {  // the body is absent: start afresh when it appears
      started = false;
      return;
    }
    if (!started) {
      started = true;
      y = u;  // at rest on its input (the pre-trigger steady state)
    } else {
      y = between(t, t, u);
    }
    u_prev = u;
    t_prev = t;
  }
};
}  // namespace

Prediction RecordPredictor::predict(const ParameterSet& p, double time_offset_s, const SimOptions& base,
                                     const std::vector<char>& needed, double stop_record_s,
                                     const std::vector<Vec3>& mounting_deg) const {
  const TestRecord& rec = *record_;
  const std::size_t nch = rec.channels.size();
  // the boxes' rotations, once per prediction, when a fit frees a mounting
  std::vector<Mat3> mounts;
  if (!mounting_deg.empty()) {
    if (mounting_deg.size() != nch) throw std::invalid_argument("predict: one mounting per channel");
    for (const Vec3& m : mounting_deg)
      mounts.push_back(modified_euler_dcm(m.x() * units::deg, m.y() * units::deg, m.z() * units::deg));
  }
  // record sample times in simulation time (before handle pull: the t = 0 state)
  std::vector<std::size_t> rows_used;
  for (std::size_t i = 0; i < rec.t_s.size(); ++i)
    if (needed.empty() || needed[i]) rows_used.push_back(i);
  const std::size_t nrec = rows_used.size();
  std::vector<double> t_rec(nrec);
  for (std::size_t i = 0; i < nrec; ++i)
    t_rec[i] = std::max(0.0, rec.t_s[rows_used[i]] - rec.time_zero_s - time_offset_s);
  // Filtered channels need the model between samples: a fine grid (tau / 4) over their
  // span, merged with the record times, plus rows on both sides of every event.
  double tau_min = 0.0, span_lo = 1e300, span_hi = -1e300;
  for (std::size_t c = 0; c < nch; ++c) {
    const ChannelSpec& ch = rec.channels[c];
    if (!(ch.lowpass_hz > 0.0)) continue;
    const double tau = 1.0 / (2.0 * 3.14159265358979323846 * ch.lowpass_hz);
    tau_min = tau_min > 0.0 ? std::min(tau_min, tau) : tau;
    for (std::size_t i = 0; i < nrec; ++i)
      if (!std::isnan(rec.values[c][rows_used[i]])) {
        span_lo = std::min(span_lo, t_rec[i]);
        span_hi = std::max(span_hi, t_rec[i]);
      }
  }
  std::vector<double> times;
  std::vector<long> rec_row;  // the record row of each requested time, -1 for a fine-grid time
  times.reserve(nrec);
  const bool filtered = tau_min > 0.0 && span_hi >= span_lo;
  if (filtered) {
    // the filter starts at rest at t = 0; the grid runs from 0 to the last filtered sample
    const double dt = tau_min / 4.0;
    if (span_hi / dt > max_filter_nodes)
      throw std::invalid_argument(fmt::format(
          "record {}: the anti-aliasing filter at {:g} Hz needs {:.3g} model rows over {:g} s (a row every tau/4); "
          "the limit is {:g}: lower lowpass_hz",
          rec.id, 1.0 / (2.0 * 3.14159265358979323846 * tau_min), span_hi / dt, span_hi, max_filter_nodes));
    const long nf = static_cast<long>(std::ceil(span_hi / dt));
    std::size_t i = 0;
    for (long k = 0; k <= nf; ++k) {
      const double tf = static_cast<double>(k) * dt;
      while (i < nrec && t_rec[i] <= tf) { times.push_back(t_rec[i]); rec_row.push_back(static_cast<long>(i++)); }
      times.push_back(tf);
      rec_row.push_back(-1);
    }
    for (; i < nrec; ++i) { times.push_back(t_rec[i]); rec_row.push_back(static_cast<long>(i)); }
  } else {
    times = t_rec;
    for (std::size_t i = 0; i < nrec; ++i) rec_row.push_back(static_cast<long>(i));
  }
  SimOptions o = base;
  // no requested time (a window that holds no sample): events only. An empty
  // sample_times would mean the case's regular grid, whose rows nothing here expects.
  o.record = !times.empty();
  if (!needed.empty()) {
    // through the last requested time: a filter node after the last sample resolves it
    const double last = times.empty() ? 0.0 : times.back();
    const double stop = std::max(last, stop_record_s - rec.time_zero_s - time_offset_s);
    if (stop < model_->settings.end_time_s) o.end_time_s = std::max(stop, 1e-6);
  }
  o.sample_times = std::move(times);
  o.rows_at_events = filtered;
  Prediction out;
  out.trajectory = simulate(*model_, p, o);
  const Trajectory& t = out.trajectory;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.value.assign(nch, std::vector<double>(rec.t_s.size(), nan));
  std::vector<LowPass> filters(nch);
  for (std::size_t c = 0; c < nch; ++c)
    if (rec.channels[c].lowpass_hz > 0.0) filters[c].tau = 1.0 / (2.0 * 3.14159265358979323846 * rec.channels[c].lowpass_hz);
  // record rows of filtered channels waiting for the next filter node: (row, time)
  std::vector<std::pair<long, double>> pending;
  std::size_t g = 0;  // index into the requested times
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const bool ev = filtered && t.event_row[r];
    const double tr = t.at(r, 0);
    const long rr = ev ? -1 : rec_row[g++];
    const bool node = ev || rr < 0;  // a fine-grid or event row
    for (std::size_t c = 0; c < nch; ++c) {
      const bool f = filters[c].tau > 0.0;
      if (f && !node) continue;  // resolved at the next node
      if (!f && rr < 0) continue;
      const double u = sensors_[c].value(t, r, mounts.empty() ? nullptr : &mounts[c]);
      if (!f) {
        out.value[c][rows_used[static_cast<std::size_t>(rr)]] = u / rec.channels[c].to_model;
        continue;
      }
      for (const auto& [prow, pt] : pending)
        out.value[c][rows_used[static_cast<std::size_t>(prow)]] = filters[c].between(pt, tr, u) / rec.channels[c].to_model;
      filters[c].node(tr, u);
    }
    if (node) pending.clear();
    else if (filtered) pending.push_back({rr, tr});
  }
  // record rows after the last node (past the filtered span): the filter held there
  for (const auto& [prow, pt] : pending)
    for (std::size_t c = 0; c < nch; ++c)
      if (filters[c].tau > 0.0 && filters[c].started)
        out.value[c][rows_used[static_cast<std::size_t>(prow)]] = filters[c].y / rec.channels[c].to_model;
  for (const auto& e : rec.events) {
    const auto ts = t.event_time(e.name);
    out.event_t_s.push_back(ts ? std::optional<double>(*ts + rec.time_zero_s + time_offset_s) : std::nullopt);
  }
  return out;
}

void build_time_base(TestRecord& spec) {
  // times on each channel's grid, keyed by a rounded integer nanosecond so that the
  // grids of channels sampled at related rates share rows exactly
  std::map<long long, std::vector<std::size_t>> rows;
  for (std::size_t c = 0; c < spec.channels.size(); ++c) {
    const Sampling& s = spec.channels[c].sampling;
    if (!(s.rate_hz > 0.0))
      throw std::invalid_argument("channel " + spec.channels[c].name +
                                  " has no sampling {rate_hz, t_start_s, t_end_s}, and there is no telemetry to copy");
    const long n = static_cast<long>(std::floor((s.t_end_s - s.t_start_s) * s.rate_hz + 1e-9));
    for (long k = 0; k <= n; ++k) {
      const double t = s.t_start_s + static_cast<double>(k) / s.rate_hz;
      rows[std::llround(t * 1e9)].push_back(c);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  spec.t_s.clear();
  spec.values.assign(spec.channels.size(), {});
  for (const auto& [ns, chans] : rows) {
    spec.t_s.push_back(static_cast<double>(ns) * 1e-9);
    for (auto& v : spec.values) v.push_back(nan);
    // a sampled cell holds 0 until synth fills it; NaN marks "not sampled here"
    for (std::size_t c : chans) spec.values[c].back() = 0.0;
  }
}

}  // namespace icarus::fit
