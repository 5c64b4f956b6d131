#pragma once
// The contents of simulation outputs; `icarus sim` publishes them as one folder
// through fit::OutputTarget (fit/files.hpp).
#include <nlohmann/json.hpp>
#include <string>

#include "sim/model.hpp"
#include "sim/trajectory.hpp"

namespace icarus::io {

std::string trajectory_csv(const Trajectory& t);
std::string events_csv(const Trajectory& t);
nlohmann::json summary_json(const Model& m, const ParameterSet& p, const Trajectory& t);

// The fixed-width event table printed by `icarus sim`.
std::string event_table(const Trajectory& t);

const char* version();
const char* git_revision();

}  // namespace icarus::io
