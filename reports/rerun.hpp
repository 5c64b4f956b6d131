#pragma once
// The report of `icarus rerun` (rerun.html, rerun.md): one section per validated case,
// its verdict, and its rows (test, channel / event / observation, metric, limit, value,
// pass), failing rows first; made from rerun.json alone, in the fit report's style.
#include <nlohmann/json.hpp>
#include <string>

namespace icarus::reports {

std::string rerun_html(const nlohmann::json& rerun);
std::string rerun_markdown(const nlohmann::json& rerun);

}  // namespace icarus::reports
