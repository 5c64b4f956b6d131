#pragma once
// What a fit folder holds, read back for a report: fit.json, each test's residuals.csv
// (every sample: measured, the model at the initial and at the fitted point, the
// whitened residual, used or outside the windows) and events.csv (the fitted run's
// events), and spec.yaml (the spec as run). A report is made from these alone, so it
// can be regenerated from an archived folder on another machine (docs/fitting.md,
// "Reports").
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace icarus::reports {

// A fit folder that cannot be read or makes no sense; the message names the file and
// the line or key.
class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a file of the folder by its relative path ("fit.json", "sled-150kt/events.csv");
// nothing when it is absent.
using FileReader = std::function<std::optional<std::string>(const std::string& relative_path)>;
FileReader folder_reader(const std::string& dir);
// Files in memory (the outputs `icarus fit` is about to publish). The list must outlive the reader.
FileReader list_reader(const std::vector<std::pair<std::string, std::string>>& files);

struct ChannelData {
  std::string name, unit;
  double sigma = 0.0;
  // every sample in time order; NaN where the column is empty
  std::vector<double> t_s, measured, model_initial, model, residual;
  std::vector<char> used;  // 0: outside the channel's windows
};

struct SimEvent {
  std::string name;
  double t_s = 0.0;
};

struct TestData {
  std::string id;
  std::vector<ChannelData> channels;  // in fit.json's order
  std::vector<SimEvent> sim_events;   // the fitted run's events (record time = sim time + offset is not applied)
};

struct FitFolder {
  nlohmann::json fit;        // fit.json as written
  std::vector<TestData> tests;
  std::string spec_text;     // spec.yaml; empty for a folder written before it existed
  std::string where;         // how the folder is named in messages
};

// Throws ReportError.
FitFolder load_fit_folder(const FileReader& read, const std::string& where);

}  // namespace icarus::reports
