#pragma once
// `icarus sim --report` (issue 34): one offline HTML page of a run, in the fit report's
// style: the summary an engineer reads first, the event timeline, and per body its
// height, trajectory, accelerations, total and axis rates and attitude, the lines' loads
// and the canopies' drag areas, each a vector figure (reports/svg) with the main events
// marked. No script, no network: it opens from a mail attachment.
#include <string>

#include <nlohmann/json.hpp>

#include "sim/trajectory.hpp"

namespace icarus::app {

// summary: summary.json's content (the same numbers the page shows in its tables).
// max_points: the points drawn per curve (longer channels are drawn from the minimum and
// maximum of each bucket, so peaks stay).
std::string sim_report_html(const Trajectory& t, const nlohmann::json& summary, int max_points = 1500);

}  // namespace icarus::app
