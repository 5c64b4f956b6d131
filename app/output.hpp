#pragma once
// The contents of simulation outputs; `icarus sim` publishes them as one folder
// through fit::OutputTarget (fit/files.hpp).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "sim/model.hpp"
#include "sim/trajectory.hpp"

namespace icarus::io {

std::string trajectory_csv(const Trajectory& t);
// The same bytes in pieces, each handed to `sink` in order as it is made (`icarus sim`
// writes them to the file as they come, so the text is never held whole: issue 31).
void write_trajectory_csv(const Trajectory& t, const std::function<void(std::string_view)>& sink);
std::string events_csv(const Trajectory& t);
nlohmann::json summary_json(const Model& m, const ParameterSet& p, const Trajectory& t);

// The fixed-width event table printed by `icarus sim`.
std::string event_table(const Trajectory& t);

const char* version();
const char* git_revision();

}  // namespace icarus::io
