#pragma once
// Fuzz harnesses (issue 8): each takes one input and drives a loader or the command
// line the way a user's file or argument does. Bad input must end in a collected error
// (ConfigException, exit status 2), never in a crash, a hang or a sanitizer report.
// Built twice: under libFuzzer with clang (tests/fuzz/fuzz_main.cpp, one binary per
// harness; scripts/fuzz.sh), and into the GoogleTest suite, which replays the
// regression inputs of tests/fuzz/regressions/HARNESS/ (every crash the fuzzers found).
#include <cstddef>
#include <cstdint>
#include <string>

namespace icarus::fuzz {

// A system or case file (icarus-system/1, icarus-case/1): config::check_file.
void config_file(const std::uint8_t* data, std::size_t size);
// A fit specification (icarus-fit/1): fit::load_fit_spec.
void fit_spec(const std::uint8_t* data, std::size_t size);
// A test record: with a NUL byte, record.yaml before it and telemetry.csv after;
// without, telemetry.csv under the bundled sled-300kt record.yaml.
void record(const std::uint8_t* data, std::size_t size);
// The command line: words separated by NUL bytes, parsed by run_cli(parse_only) with
// every --set checked; the folder after -o is claimed and released in a sandbox.
void cli(const std::uint8_t* data, std::size_t size);

// An import map (icarus-import/1) over the first rows of the bundled box logger's file:
// fit::import_log (issue 33).
void import_map(const std::uint8_t* data, std::size_t size);
// A fit folder's fit.json (beside a small residuals.csv and events.csv): the report's
// loader and builder, as `icarus report FITDIR` (issue 33).
void fit_folder(const std::uint8_t* data, std::size_t size);
// A validated case's validated.yaml (beside a bundled spec.yaml): fit::load_validated.
void validated(const std::uint8_t* data, std::size_t size);

// A scratch folder of this process for the files a harness writes.
const std::string& scratch_dir();

}  // namespace icarus::fuzz
