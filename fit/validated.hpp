#pragma once
// Validated cases (issue "Validated cases"; docs/fitting.md "Validated cases"): a fit a
// reviewer accepted, kept as plain YAML in configs/validated/NAME/: validated.yaml (the
// accepted parameter set with units, standard errors and covariance, the values held,
// the acceptance criteria, who accepted it, when, from which fit folder and program
// revision) and spec.yaml (the fit spec it came from, its record paths relative to the
// folder). `icarus rerun` re-simulates every record with the accepted parameters and
// scores each channel, marker and observation against the criteria; `icarus sim
// --params` runs any case with the accepted set.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fit/problem.hpp"
#include "fit/spec.hpp"
#include "sim/params.hpp"

namespace icarus::fit {

// Acceptance limits (defaults an expert accepts; per channel overridable).
struct Criteria {
  double rms_over_sigma = 1.5;   // every fitted channel
  // Theil U <= theil_u where the channel carries signal: range / sigma >= theil_u_min_snr
  // (a channel of noise about zero has U near 1 however good the model)
  double theil_u = 0.1;
  double theil_u_min_snr = 20.0;
  double event_dt_sigma = 3.0;    // |t_model - t_record| / sigma of each fitted marker
  double observation_z = 3.0;     // |model - value| / sigma of each observation
  struct Channel {
    std::optional<double> rms_over_sigma, theil_u;
  };
  std::map<std::string, Channel> channels;  // by channel name
};

struct AcceptedParameter {
  std::string label;      // as the fit names it: "k_RC", "time_offset[sled-300kt-synth]"
  std::string unit;
  double value = 0.0, std_error = 0.0;
  std::string test;       // a per-test parameter's record id; empty when shared
};

struct ValidatedCase {
  std::string name, dir;
  std::vector<AcceptedParameter> parameters;
  std::vector<std::pair<std::string, double>> held;  // discrete values chosen, held in every rerun
  std::vector<std::vector<double>> covariance;       // of parameters, in their units
  // the fit's bootstrap refits when its intervals are the bootstrap's: [refit][parameter]
  // in the order of parameters (empty: none); a sweep's Monte Carlo resamples them
  std::vector<std::vector<double>> bootstrap;
  Criteria criteria;
  std::string accepted_by, accepted_at, from_fit, program, forced;  // provenance; forced: why, or empty
  std::string spec_path;  // DIR/spec.yaml
  // per test id: the residuals its record gave the accepted fit (the samples in the
  // windows, the events, the observations); a rerun whose record gives another count
  // fails (issue 33). Empty for a case accepted before: not compared.
  std::vector<std::pair<std::string, long>> residuals_per_test;
};

// Reads DIR/validated.yaml (and checks DIR/spec.yaml is there). Throws
// config::ConfigException naming file, line, key.
ValidatedCase load_validated(const std::string& dir);
// Reads criteria from a YAML file (`icarus accept --criteria`); throws ConfigException.
Criteria load_criteria(const std::string& path);

// A fit folder's result as a parameter set (what accept reads from fit.json): every
// fitted parameter with its standard error, the covariance (correlation times standard
// errors), the values held, the bootstrap's refits, each test's residual count. Throws
// (nlohmann::json::exception, std::runtime_error) on a file icarus fit did not write.
void read_fit_result(const nlohmann::json& fit_json, ValidatedCase& v);
// A parameter set for --params and a sweep's params: DIR/validated.yaml (a validated
// case) or, without one, DIR/fit.json (a fit folder, not reviewed: its estimates as
// fitted). Throws config::ConfigException naming the file.
ValidatedCase load_parameter_set(const std::string& dir);
// The file load_parameter_set reads in DIR (validated.yaml, else fit.json; empty: neither).
std::string parameter_set_file(const std::string& dir);

// validated.yaml's text.
std::string validated_yaml(const ValidatedCase& v);

// A case's parameters with an accepted set applied: every shared model parameter and
// every held value (a per-test one belongs to its test and is not applied). Returns the
// ids applied; unknown: labels that are no model parameter (nuisances), skipped.
std::vector<std::string> apply_validated(const ValidatedCase& v, ParameterSet& p);

struct RerunRow {
  std::string test, item, metric;  // item: a channel, "event NAME" or "observation NAME"
  double limit = 0.0, value = 0.0;
  bool pass = false;
  std::string note;                 // why a row fails without a value (event not reached)
};

struct RerunResult {
  std::vector<RerunRow> rows;
  bool simulated = true;  // false: a simulation failed (every row fails)
  std::string error;
  bool pass() const;
};

// Re-simulates every record of the case with its accepted parameters (one run per
// test, in turn: callers run cases in parallel) and scores it. Throws config::ConfigException on a folder that does
// not load, std::invalid_argument when the accepted set does not match the spec.
RerunResult rerun(const ValidatedCase& v);

}  // namespace icarus::fit
