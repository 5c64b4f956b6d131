#pragma once
// The fit as a residual function: tests (record + case model), the free parameters
// (shared or per test), and the whitened residual vector of every used sample and
// event marker. One simulation per test per parameter point; the numeric Jacobian's
// columns are computed in parallel threads, bitwise equal to the serial result.
#include <atomic>
#include <functional>
#include <mutex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fit/prediction.hpp"
#include "fit/record.hpp"
#include "fit/spec.hpp"
#include "sim/model.hpp"

namespace icarus::fit {

// One optimizer variable: a spec parameter, for one test (per_test) or all (test -1).
struct FreeParam {
  int spec_index = 0;
  int test = -1;
  std::string label;  // "k_RC", "time_offset[sled-300kt-synth]"
  double initial = 0.0, lower = 0.0, upper = 0.0, scale = 1.0;
};

// Where a residual comes from (for reports).
struct ResidualInfo {
  static constexpr int event = -1, observation = -2;
  int test = 0;
  int channel = event;  // a channel index, or event (a marker), or observation
  int row = 0;          // telemetry row, or the event's or observation's index in the record
};

struct Test {
  TestRecord record;
  Model model;
  std::unique_ptr<RecordPredictor> predictor;
  std::size_t offset = 0, count = 0;  // slice of the residual vector
};

class FitProblem {
 public:
  // fixed: model parameters held at a value for this problem (a discrete n, a profile point).
  FitProblem(const FitSpec& spec, std::vector<std::pair<TestRecord, Model>> tests,
             std::vector<std::pair<std::string, double>> fixed = {});

  int num_params() const { return static_cast<int>(free_.size()); }
  int num_residuals() const { return static_cast<int>(info_.size()); }
  const std::vector<FreeParam>& free_params() const { return free_; }
  const std::vector<ResidualInfo>& residual_info() const { return info_; }
  const std::vector<Test>& tests() const { return tests_; }
  const FitSpec& spec() const { return *spec_; }

  // Optimizer variables z = x / scale.
  std::vector<double> initial_z() const;
  std::vector<double> to_x(const double* z) const;
  // Free parameter a's nominal value: the case's (with --set applied) for a model
  // parameter, the record's mounting for a box angle, else 0 (offset, bias) or 1 (scale).
  double nominal(int a) const;

  // Residuals at z; false when a simulation fails (the caller treats it as an
  // infinite cost). With threads > 1 the tests run in parallel.
  bool residuals(const double* z, double* r, int threads = 1) const;
  // Jacobian dr/dz at z (row-major N x p) given r(z); numeric differences per the spec,
  // task-parallel over (column, test, step); identical bytes for any thread count.
  bool jacobian(const double* z, const double* r, double* J, int threads) const;

  // Everything a report needs at z: per-test predictions and the model parameter sets.
  struct Detail {
    std::vector<Prediction> predictions;
    std::vector<ParameterSet> params;
    std::vector<double> time_offset;
  };
  // How much of each record a Detail predicts: `fitted`, exactly the rows and run length
  // the residuals read (a rerun's checks); `report`, every row through the report's end
  // (report_end_record_s); `whole`, the whole record.
  enum class Span { fitted, report, whole };
  Detail detail(const double* z, Span span = Span::report) const;
  // The record time through which a fit's outputs show test k (its residuals.csv, its
  // trajectory.csv, the report): the end of what its residuals read (the last used
  // sample, the run-on past its event markers and observations) plus a quarter of that
  // span for context, at least 0.5 s; +inf when a residual needs the run to its end.
  // Issue 31: a fit of a 0-1 s window wrote 40 s trajectories.
  double report_end_record_s(int k) const;

  long simulations() const { return sims_.load(); }
  // Why the last failed evaluation failed (a simulation's error, or the residual of which
  // test and which channel, event or observation had no value); empty when none failed.
  std::string last_failure() const;
  long failed_simulations() const { return failed_.load(); }
  // CPU seconds spent inside the simulations and their sensor models (all threads).
  double simulation_seconds() const { return static_cast<double>(sim_ns_.load()) * 1e-9; }

  // The tests with pseudo-measurements for a residual bootstrap: each used sample and
  // event marker moved so that its residual at the same point becomes r_star[i] instead
  // of r[i] (meas* = meas + sigma (r - r*) / sqrt(weight)). Throws std::invalid_argument
  // for a channel with a robust loss (the bootstrap resamples plain residuals).
  std::vector<std::pair<TestRecord, Model>> pseudo_tests(const std::vector<double>& r,
                                                         const std::vector<double>& r_star) const;

  // Test k's parameter set, time offset and channel bias / scale at x; with
  // mounting_deg, each channel's box mounting when the fit frees one (else left empty);
  // with static_error, each channel's static-pressure error when freed (else NaN); with
  // start, the case's start with the freed start.* numbers (else left empty); with
  // location_ft, each channel's point when the fit frees its box's lever (else left empty).
  void test_inputs(int k, const std::vector<double>& x, ParameterSet& p, double& offset, std::vector<double>& bias,
                   std::vector<double>& scale, std::vector<Vec3>* mounting_deg = nullptr,
                   std::vector<double>* static_error = nullptr, std::optional<DropStart>* start = nullptr,
                   std::vector<Vec3>* location_ft = nullptr) const;

 private:
  double nominal_of(int spec_index, int test) const;
  bool test_residuals(int k, const std::vector<double>& x, double* r) const;
  bool affects(int j, int k) const { return free_[j].test < 0 || free_[j].test == k; }

  const FitSpec* spec_;
  std::vector<Test> tests_;
  std::vector<std::pair<std::string, double>> fixed_;
  std::vector<FreeParam> free_;
  std::vector<ResidualInfo> info_;
  // per test, per channel: settings resolved (weight, loss), and used rows
  struct ChannelUse {
    ChannelSettings settings;
    std::vector<int> rows;
  };
  std::vector<std::vector<ChannelUse>> use_;
  std::vector<std::vector<int>> events_used_;  // per test: marker indices in the residuals
  std::vector<std::vector<std::pair<int, double>>> observations_used_;  // per test: (index, sqrt weight)
  std::vector<std::vector<char>> needed_;      // per test: record rows any residual reads
  std::vector<double> stop_record_s_;          // per test: run at least to this record time
  mutable std::atomic<long> sims_{0}, failed_{0};
  mutable std::mutex failure_mutex_;
  mutable std::string last_failure_;
  void note_failure(std::string why) const;
  mutable std::atomic<long long> sim_ns_{0};
};

// A model parameter the spec fits that the test's system of components does not bind
// (fitting it would move nothing: a singular Jacobian column): the message naming it
// and the system's parameters, or empty when every fitted parameter acts.
std::string unbound_parameter_error(const FitSpec& spec, const TestRecord& record, const Model& model);

// The records of a spec with their case models (throws config::ConfigException on the
// first bad record; `icarus fit` collects every record's errors itself).
std::vector<std::pair<TestRecord, Model>> load_tests(const FitSpec& spec);

// Runs f(i) for i in [0, n) on up to `threads` threads (1: inline). Each index runs once.
void parallel_for(int n, int threads, const std::function<void(int)>& f);
int resolve_threads(int requested);

// The robust loss as a residual transform: r' = sign(r) sqrt(rho(r^2)), so that
// 1/2 sum r'^2 = 1/2 sum rho(r^2) (Ceres' convention), per sample.
double robust_residual(Loss loss, double scale, double r);

}  // namespace icarus::fit
