#pragma once
// fit.json and the per-test files of `icarus fit` (docs/fitting.md, "Outputs").
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fit/adequacy.hpp"
#include "fit/files.hpp"
#include "fit/solve.hpp"
#include "fit/uncertainty.hpp"

namespace icarus::app {

using fit::Profile;

struct FitOutputs {
  nlohmann::json fit_json;
  // per test: relative path -> content
  std::vector<std::pair<std::string, std::string>> files;
};

FitOutputs build_fit_outputs(const fit::FitRun& run, const fit::Uncertainty& u, const std::vector<double>& r,
                             const std::vector<Profile>& profiles, double wall_s, const std::string& command_line,
                             const std::vector<std::string>& input_files, int threads);

// fit.json's "adequacy": the chi-square test and each channel's whiteness tests.
nlohmann::json adequacy_json(const fit::Adequacy& a, const fit::FitProblem& p);

// FNV-1a 64 of a file's bytes, hex; "missing" when it cannot be read.
std::string file_hash(const std::string& path);

}  // namespace icarus::app
