#pragma once
// Subcommands of `icarus` beyond check, params and sim, each in its own file.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <cmath>
#include <functional>
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "fit/files.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"

namespace icarus::app {

// -o: a folder name; an empty one is bad input (it names no folder: the current one,
// or an abort in a filesystem call)
// a number option: NaN and infinities are refused (CLI::Range lets NaN through: every
// comparison with it is false)
inline const CLI::Validator finite_number(
    [](std::string& s) {
      try {
        std::size_t used = 0;
        const double v = std::stod(s, &used);
        if (used == s.size() && std::isfinite(v)) return std::string();
      } catch (const std::exception&) {
      }
      return std::string("'") + s + "' is not a finite number";
    },
    "NUMBER");
// a seed: a whole number from 0 to 2^64 - 1, digits only (CLI11 reads "-1" into an
// unsigned as 2^64 - 1, and 2^64 as ... whatever strtoull clamps it to)
inline const CLI::Validator seed_number(
    [](std::string& s) {
      const bool digits = !s.empty() && s.size() <= 20 && s.find_first_not_of("0123456789") == std::string::npos;
      if (digits && (s.size() < 20 || s <= "18446744073709551615")) return std::string();
      return std::string("'") + s + "' is not a seed: a whole number from 0 to 18446744073709551615";
    },
    "SEED");
// Whether text can go into a JSON output (nlohmann's own rule: valid UTF-8). A folder or
// file name that cannot failed a fit only when fit.json was written, after all its work
// (issue 33).
inline bool json_text(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}
inline const CLI::Validator output_folder(
    [](std::string& s) {
      if (s.empty()) return std::string("an empty folder name: give the folder to write");
      if (!json_text(s)) return std::string("the folder's name is not UTF-8 text (the outputs' JSON records it): rename it");
      return std::string();
    },
    "FOLDER");

constexpr int exit_ok = 0;
constexpr int exit_check_failed = 1;
constexpr int exit_bad_input = 2;
constexpr int exit_internal_error = 3;  // an exception no command expected: a bug to report (issue 33)

// Loads a case and applies --set overrides; prints errors and returns false on failure.
// validated_dir: a validated case (configs/validated/NAME) whose accepted set applies first.
bool load_with_overrides(const std::string& path, const std::vector<std::string>& sets, Model& model,
                         ParameterSet& params, const std::string& validated_dir = "");

// Claims an output folder before any work (fit/files.hpp); prints why and returns
// nothing when it may not be written.
std::optional<fit::OutputTarget> claim_output(const std::string& dir, std::string_view command);

// The whole command line: parses argv and runs the subcommand; parse_only stops after
// parsing (and the --set syntax checks) for the fuzz harness. Returns the exit status.
int run_cli(int argc, char** argv, bool parse_only);

// The report's files in a fit folder: report.html, report.md, PLOTS_DIR/NAME.svg.
}  // namespace icarus::app
namespace icarus::reports { struct Report; }
namespace icarus::app {
fit::FileList report_files(const reports::Report& r, const std::string& plots_dir);

// What `icarus check SPEC` runs for a fit spec beyond its own keys: every check `icarus
// fit` makes before it simulates (its records, their cases and systems, the channel
// settings against the records, the windows); false with the problems on stderr.
bool check_fit_inputs(const std::string& spec_path);

// Each add_* registers a subcommand and returns the function that runs it once parsed.
using Runner = std::function<int()>;
Runner add_synth(CLI::App& app);
Runner add_fit(CLI::App& app);
Runner add_jaccheck(CLI::App& app);
Runner add_report(CLI::App& app);
Runner add_import(CLI::App& app);
Runner add_accept(CLI::App& app);
Runner add_rerun(CLI::App& app);
Runner add_sweep(CLI::App& app);
Runner add_sweep_merge(CLI::App& app);

}  // namespace icarus::app
