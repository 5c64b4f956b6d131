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
  for (const auto& o : record.observations) {
    try {
      observation_sensors_.emplace_back(o.sensor.sensor, channels, model.settings.atmosphere);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("observation " + o.name + ": " + e.what());
    }
  }
  if (model.settings.start == StartStage::release) {
    // the bodies that hang under the aircraft until release (predict): every rigid body
    auto col = [&](const std::string& n) {
      for (std::size_t i = 0; i < channels.size(); ++i)
        if (channels[i].name == n) return static_cast<int>(i);  // (the trajectory's columns: t is the first of both)
      return -1;
    };
    for (const auto& c : channels) {
      const std::string& n = c.name;
      if (n.size() < 4 || n.compare(n.size() - 3, 3, ".ax") != 0) continue;
      const std::string b = n.substr(0, n.size() - 3);
      CarriedBody k{col(b + ".x"), col(b + ".xdot"), col(b + ".psi"), col(b + ".p"), col(b + ".pdot"), col(n)};
      if (k.x >= 0 && k.xdot >= 0 && k.psi >= 0) carried_.push_back(k);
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

namespace {
// An observation's value from its samples (channel units), as record.hpp defines it.
double reduce_observation(const Observation& ob, const std::vector<double>& v, double at_event_value) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (ob.kind == ObservationKind::at_event) return at_event_value;
  if (ob.kind == ObservationKind::mean) {
    // trapezoids over consecutive finite samples (equally spaced), over their span
    double area = 0.0;
    std::size_t spans = 0;
    for (std::size_t k = 0; k + 1 < v.size(); ++k)
      if (std::isfinite(v[k]) && std::isfinite(v[k + 1])) {
        area += 0.5 * (v[k] + v[k + 1]);
        ++spans;
      }
    if (spans == 0) {
      for (double x : v)
        if (std::isfinite(x)) return x;  // a single sample
      return nan;
    }
    return area / static_cast<double>(spans);
  }
  const double sign = ob.kind == ObservationKind::peak ? 1.0 : -1.0;
  std::size_t best = v.size();
  for (std::size_t k = 0; k < v.size(); ++k)
    if (std::isfinite(v[k]) && (best == v.size() || sign * v[k] > sign * v[best])) best = k;
  if (best == v.size()) return nan;
  double x = v[best];
  // continuous: the vertex of the parabola through the extreme and its two neighbours
  if (!(ob.rate_hz > 0.0) && best > 0 && best + 1 < v.size() && std::isfinite(v[best - 1]) &&
      std::isfinite(v[best + 1])) {
    const double a = v[best - 1], c = v[best + 1];
    const double curv = a - 2.0 * x + c;
    if (sign * curv < 0.0) {
      const double d = 0.5 * (a - c) / curv;  // vertex offset in samples, |d| <= 1/2
      if (std::abs(d) <= 1.0) x -= 0.25 * (a - c) * d;
    }
  }
  return x;
}
}  // namespace

Prediction RecordPredictor::predict(const ParameterSet& p, double time_offset_s, const SimOptions& base,
                                     const std::vector<char>& needed, double stop_record_s,
                                     const std::vector<Vec3>& mounting_deg,
                                     const std::vector<double>& static_error, const DropStart* start,
                                     const std::vector<Vec3>& location_ft) const {
  const TestRecord& rec = *record_;
  const std::size_t nch = rec.channels.size();
  if (!location_ft.empty() && location_ft.size() != nch) throw std::invalid_argument("predict: one location per channel");
  auto at = [&](std::size_t c) { return location_ft.empty() ? nullptr : &location_ft[c]; };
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
  // Observations: their sample times in simulation time (record time - time zero -
  // offset), at their rate or every continuous_dt_s over their window; a filtered one
  // widens the fine grid like a filtered channel.
  const std::size_t nob = rec.observations.size();
  constexpr double continuous_dt_s = 5e-4;
  std::vector<std::vector<double>> ob_t(nob);
  bool ob_at_event = false;
  for (std::size_t j = 0; j < nob; ++j) {
    const Observation& ob = rec.observations[j];
    if (ob.kind == ObservationKind::at_event) {
      ob_at_event = true;
    } else if (ob.window_s) {
      const double shift = rec.time_zero_s + time_offset_s;
      const double a = ob.window_s->first - shift, b = ob.window_s->second - shift;
      const double dt = ob.rate_hz > 0.0 ? 1.0 / ob.rate_hz : continuous_dt_s;
      const double n = std::floor((b - a) / dt + 1e-9);
      if (n > max_filter_nodes)
        throw std::invalid_argument(fmt::format("record {}: observation {} needs {:.3g} samples over its window; the "
                                                "limit is {:g}: shorten the window or give a lower rate_hz",
                                                rec.id, ob.name, n, max_filter_nodes));
      for (long k = 0; k <= static_cast<long>(n); ++k) {
        const double ts = a + static_cast<double>(k) * dt;
        if (ts >= 0.0) ob_t[j].push_back(ts);  // before handle pull there is no model
      }
    }
    if (ob.sensor.lowpass_hz > 0.0 && !ob_t[j].empty()) {
      const double tau = 1.0 / (2.0 * 3.14159265358979323846 * ob.sensor.lowpass_hz);
      tau_min = tau_min > 0.0 ? std::min(tau_min, tau) : tau;
      span_lo = std::min(span_lo, ob_t[j].front());
      span_hi = std::max(span_hi, ob_t[j].back());
    }
  }
  std::vector<double> times;
  // the record row of each requested time, -1 for a fine-grid time, -2 - k for the k-th
  // observation sample (ob_sample[k])
  std::vector<long> rec_row;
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
  // observation samples merged in time order (after record and grid rows at equal times)
  std::vector<std::pair<std::size_t, std::size_t>> ob_sample;  // (observation, sample)
  for (std::size_t j = 0; j < nob; ++j)
    for (std::size_t k = 0; k < ob_t[j].size(); ++k) {
      times.push_back(ob_t[j][k]);
      rec_row.push_back(-2 - static_cast<long>(ob_sample.size()));
      ob_sample.push_back({j, k});
    }
  if (!ob_sample.empty()) {
    std::vector<std::size_t> order(times.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
    std::vector<double> t2;
    std::vector<long> r2;
    for (std::size_t i : order) {
      t2.push_back(times[i]);
      r2.push_back(rec_row[i]);
    }
    times = std::move(t2);
    rec_row = std::move(r2);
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
  // rows on both sides of each event: for the filters, and for a value just after an event
  const bool event_rows = filtered || ob_at_event;
  o.rows_at_events = event_rows;
  Prediction out;
  if (start) {  // a fit's start: the case with it (a copy: the predictor is shared by threads)
    Model m = *model_;
    m.settings.drop = *start;
    out.trajectory = simulate(m, p, o);
  } else {
    out.trajectory = simulate(*model_, p, o);
  }
  const Trajectory& t = out.trajectory;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.value.assign(nch, std::vector<double>(rec.t_s.size(), nan));
  std::vector<LowPass> filters(nch);
  for (std::size_t c = 0; c < nch; ++c)
    if (rec.channels[c].lowpass_hz > 0.0) filters[c].tau = 1.0 / (2.0 * 3.14159265358979323846 * rec.channels[c].lowpass_hz);
  std::vector<LowPass> ob_filters(nob);
  for (std::size_t j = 0; j < nob; ++j)
    if (rec.observations[j].sensor.lowpass_hz > 0.0)
      ob_filters[j].tau = 1.0 / (2.0 * 3.14159265358979323846 * rec.observations[j].sensor.lowpass_hz);
  std::vector<std::vector<double>> ob_v(nob);
  for (std::size_t j = 0; j < nob; ++j) ob_v[j].assign(ob_t[j].size(), nan);
  std::vector<double> ob_event_value(nob, nan);
  std::vector<std::optional<double>> ob_event_t(nob);
  for (std::size_t j = 0; j < nob; ++j)
    if (rec.observations[j].kind == ObservationKind::at_event) ob_event_t[j] = t.event_time(rec.observations[j].event);
  // record rows of filtered channels waiting for the next filter node: (row, time)
  std::vector<std::pair<long, double>> pending;
  std::size_t g = 0;  // index into the requested times
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const bool ev = event_rows && t.event_row[r];
    const double tr = t.at(r, 0);
    const long rr = ev ? -1 : rec_row[g++];
    const bool node = ev || rr == -1;  // a fine-grid or event row
    // observations: their filters step at every node and at their own samples
    for (std::size_t j = 0; j < nob && (node || rr <= -2); ++j) {
      const bool own = rr <= -2 && ob_sample[static_cast<std::size_t>(-2 - rr)].first == j;
      const bool at_ev = ev && ob_event_t[j] && std::abs(tr - *ob_event_t[j]) <= 1e-12 * (1.0 + std::abs(tr));
      const bool f = ob_filters[j].tau > 0.0;
      if (!own && !at_ev && !(f && node)) continue;
      const double u = observation_sensors_[j].value(t, r, nullptr);
      double v = u;
      if (f) {
        ob_filters[j].node(tr, u);
        v = ob_filters[j].started ? ob_filters[j].y : nan;
      }
      const double to_model = rec.observations[j].sensor.to_model;
      if (own) ob_v[j][ob_sample[static_cast<std::size_t>(-2 - rr)].second] = v / to_model;
      if (at_ev) ob_event_value[j] = v / to_model;  // the last row at the event: just after it
    }
    if (rr <= -2) continue;  // an observation's own sample: no channel reads it
    for (std::size_t c = 0; c < nch; ++c) {
      const bool f = filters[c].tau > 0.0;
      if (f && !node) continue;  // resolved at the next node
      if (!f && rr < 0) continue;
      const double* k_ps = c < static_error.size() && !std::isnan(static_error[c]) ? &static_error[c] : nullptr;
      const double u = sensors_[c].value(t, r, mounts.empty() ? nullptr : &mounts[c], k_ps, at(c));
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
  // Before a release the test article hangs under its aircraft (docs/fitting.md, "Before
  // the release"): carried in level flight at the release velocity, at rest relative to
  // the aircraft, so each rigid body reads 1 g up and no rotation, and moves on at its
  // release velocity; the model's own t = 0 state (already falling) is not what a box
  // logging in the aircraft sees.
  std::vector<std::size_t> rows_before;
  if (model_->settings.start == StartStage::release && t.rows() > 0)
    for (std::size_t i = 0; i < nrec; ++i)
      if (rec.t_s[rows_used[i]] - rec.time_zero_s - time_offset_s < 0.0) rows_before.push_back(i);
  if (!rows_before.empty()) {
    const std::size_t nc = t.channels.size();
    Trajectory carried;
    carried.channels = t.channels;
    carried.data.reserve(rows_before.size() * nc);
    for (std::size_t& i : rows_before) {
      const double dt = rec.t_s[rows_used[i]] - rec.time_zero_s - time_offset_s;  // < 0: before release
      carried.data.insert(carried.data.end(), t.data.begin(), t.data.begin() + static_cast<long>(nc));  // the release state
      double* row = carried.data.data() + carried.data.size() - nc;
      row[0] = dt;
      for (const CarriedBody& k : carried_) {
        for (int a = 0; a < 3; ++a) row[static_cast<std::size_t>(k.x + a)] += dt * row[static_cast<std::size_t>(k.xdot + a)];
        const Mat3 A = modified_euler_dcm(row[static_cast<std::size_t>(k.psi)] * units::deg,
                                          row[static_cast<std::size_t>(k.psi + 1)] * units::deg,
                                          row[static_cast<std::size_t>(k.psi + 2)] * units::deg);
        const Vec3 f = A * Vec3(0.0, 1.0, 0.0);  // g: the aircraft holds it against gravity (EFCS y up)
        for (int a = 0; a < 3; ++a) {
          row[static_cast<std::size_t>(k.ax + a)] = f[a];
          if (k.p >= 0) row[static_cast<std::size_t>(k.p + a)] = 0.0;
          if (k.pdot >= 0) row[static_cast<std::size_t>(k.pdot + a)] = 0.0;
        }
      }
      i = rows_used[i];  // from now: the record row
    }
    for (std::size_t k = 0; k < rows_before.size(); ++k)
      for (std::size_t c = 0; c < nch; ++c) {
        const double* k_ps = c < static_error.size() && !std::isnan(static_error[c]) ? &static_error[c] : nullptr;
        out.value[c][rows_before[k]] =
            sensors_[c].value(carried, k, mounts.empty() ? nullptr : &mounts[c], k_ps, at(c)) / rec.channels[c].to_model;
      }
  }
  for (const auto& e : rec.events) {
    const auto ts = t.event_time(e.name);
    out.event_t_s.push_back(ts ? std::optional<double>(*ts + rec.time_zero_s + time_offset_s) : std::nullopt);
  }
  for (std::size_t j = 0; j < nob; ++j) out.observation.push_back(reduce_observation(rec.observations[j], ob_v[j],
                                                                                      ob_event_value[j]));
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
