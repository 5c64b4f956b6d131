#pragma once
// Writers for simulation outputs. Each file is written to a temporary name in the
// target folder and renamed into place, so an interrupted run leaves no half file.
#include <nlohmann/json.hpp>
#include <string>

#include "sim/model.hpp"
#include "sim/simulate.hpp"

namespace icarus::io {

// Writes content to path atomically (temporary file + rename). Throws on failure.
void write_file_atomic(const std::string& path, const std::string& content);

std::string trajectory_csv(const Trajectory& t);
std::string events_csv(const Trajectory& t);
nlohmann::json summary_json(const Model& m, const ParameterSet& p, const Trajectory& t);

// The fixed-width event table printed by `icarus sim`.
std::string event_table(const Trajectory& t);

const char* version();
const char* git_revision();

}  // namespace icarus::io
