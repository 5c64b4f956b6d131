#pragma once
// Writing a folder of outputs all at once: a record from `icarus synth`, a fit's DIR.
#include <string>
#include <utility>
#include <vector>

namespace icarus::fit {

// Writes files (relative path -> content) into a temporary folder next to dir, then
// renames it into place (replacing dir): an interrupted or failed run leaves dir as it
// was. Throws std::runtime_error or std::filesystem::filesystem_error.
void write_folder_atomic(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace icarus::fit
