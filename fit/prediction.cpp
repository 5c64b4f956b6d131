#include "fit/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace icarus::fit {

RecordPredictor::RecordPredictor(const TestRecord& record, const Model& model) : record_(&record), model_(&model) {
  for (const auto& c : record.channels) {
    try {
      sensors_.emplace_back(c.sensor, trajectory_channels());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("channel " + c.name + ": " + e.what());
    }
  }
}

Prediction RecordPredictor::predict(const ParameterSet& p, double time_offset_s, const SimOptions& base) const {
  const TestRecord& rec = *record_;
  SimOptions o = base;
  o.record = true;
  o.sample_times.resize(rec.t_s.size());
  for (std::size_t i = 0; i < rec.t_s.size(); ++i)
    o.sample_times[i] = std::max(0.0, rec.t_s[i] - rec.time_zero_s - time_offset_s);
  Prediction out;
  out.trajectory = simulate(*model_, p, o);
  const Trajectory& t = out.trajectory;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.value.assign(rec.channels.size(), std::vector<double>(rec.t_s.size(), nan));
  const std::size_t rows = t.rows();
  for (std::size_t c = 0; c < rec.channels.size(); ++c) {
    const double to_channel = 1.0 / rec.channels[c].to_model;
    for (std::size_t i = 0; i < rows; ++i) out.value[c][i] = sensors_[c].value(t, i) * to_channel;
  }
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
