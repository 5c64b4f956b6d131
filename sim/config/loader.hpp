#pragma once
// System and case files -> validated Model. docs/configuration.md documents every key.
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "sim/config/yaml_reader.hpp"
#include "sim/model.hpp"

namespace icarus::config {

inline constexpr const char* system_schema = "icarus-system/1";
inline constexpr const char* case_schema = "icarus-case/1";

// Both throw ConfigException with every error collected.
SeatSystem load_system(const std::string& path);
Model load_case(const std::string& path);
// A case from a YAML tree that stands for the file at `path` (its relative system path
// resolved from path's folder, its errors naming path): a sweep's variant of a case.
// System files read once: each path's system as its reader made it (a seat system, or
// the immutable spec of a system of components), handed out as copies. A sweep's points
// and a Monte Carlo's samples read one system file, and parsing its 89 kB again at each
// point was 42 % of a minimum-safe-altitude search (issue 31). Only a file read without
// errors is kept. Safe to share between threads.
class SystemFileCache {
 public:
  bool find(const std::string& path, SeatSystem& system, std::shared_ptr<const AssemblySpec>& assembly) const;
  void store(const std::string& path, const SeatSystem& system, const std::shared_ptr<const AssemblySpec>& assembly);

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::pair<SeatSystem, std::shared_ptr<const AssemblySpec>>> systems_;
};

// `systems`: the system files read so far (a sweep's, shared by its points), or null.
Model load_case_node(const YAML::Node& node, const std::string& path, SystemFileCache* systems = nullptr);

// Validates a system or a case file (by its schema key) and returns the errors.
ErrorList check_file(const std::string& path, std::string* what = nullptr);

}  // namespace icarus::config
