#pragma once
// The model's prediction of a test record: one simulation at the record's own sample
// times (t_sim = t_record - time_zero - time_offset), read through each channel's
// sensor model. Shared by `icarus synth` and every residual of a fit.
#include <optional>
#include <vector>

#include "fit/record.hpp"
#include "sim/model.hpp"
#include "sim/simulate.hpp"

namespace icarus::fit {

struct Prediction {
  Trajectory trajectory;  // rows at the record's sample times (before handle pull: the t = 0 state)
  // value[c][i]: channel c at telemetry row i in channel units; NaN where the model
  // has none (the body is absent, or the run ended before that sample)
  std::vector<std::vector<double>> value;
  // predicted record time of each event marker; nullopt when the run has no such event
  std::vector<std::optional<double>> event_t_s;
  // each observation's model value (channel units); NaN when the run gives none (no
  // sample of the body in its window, its event not reached)
  std::vector<double> observation;
};

class RecordPredictor {
 public:
  // Throws std::invalid_argument when a channel cannot be modelled.
  RecordPredictor(const TestRecord& record, const Model& model);
  // time_offset_s: the record clock's lag (a per-test nuisance parameter).
  // Throws SimulationError when the simulation fails.
  // needed: record rows to predict (empty: all); the run stops after the last needed
  // row or at stop_record_s (record time), whichever is later, when that is before
  // the case's end. Rows not needed stay NaN.
  // mounting_deg: per channel, the mounting of its box (deg) when a fit frees it
  // (empty: each channel's record.yaml mounting). static_error: per channel, a
  // barometer's static-pressure error when a fit frees it (NaN or empty: the record's).
  // start: the case's start in place of its own (a fit's start.* parameters).
  // location_ft: per channel, its point from its body's C.G. (body axes) when a fit frees
  // its box's (lever.BOX.*; empty: each channel's record.yaml location_ft).
  Prediction predict(const ParameterSet& p, double time_offset_s, const SimOptions& base = {},
                     const std::vector<char>& needed = {}, double stop_record_s = -1e300,
                     const std::vector<Vec3>& mounting_deg = {},
                     const std::vector<double>& static_error = {}, const DropStart* start = nullptr,
                     const std::vector<Vec3>& location_ft = {}) const;
  const TestRecord& record() const { return *record_; }
  const Model& model() const { return *model_; }

 private:
  const TestRecord* record_;
  const Model* model_;
  std::vector<SensorModel> sensors_;
  std::vector<SensorModel> observation_sensors_;
  // a release case's rigid bodies, as they hang under the aircraft before release: the
  // first column of each one's x, xdot, psi, p, pdot, ax (-1: it has none)
  struct CarriedBody {
    int x = -1, xdot = -1, psi = -1, p = -1, pdot = -1, ax = -1;
  };
  std::vector<CarriedBody> carried_;
};

// The regular time base of a channel spec without telemetry: the union of every
// channel's sampling grid (record time), and which channels sample at each row.
// Throws std::invalid_argument when a channel has no sampling.
void build_time_base(TestRecord& spec);

}  // namespace icarus::fit
