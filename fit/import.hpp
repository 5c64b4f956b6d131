#pragma once
// `icarus import LOGFILE --map MAP.yaml -o RECORD_DIR`: a test record from a data
// logger's own file (issue "Real test articles and real telemetry"). The map (schema
// icarus-import/1, docs/fitting.md "Importing a logger file") says how the file is laid
// out (separator, decimal mark, header lines with the names and a units line, its
// encoding), how its time is kept (seconds; epoch seconds plus a sample counter; clock
// time with or without a date), which columns become which channels (with the record's
// channel keys, a scale and an offset), a window to cut, and optionally how to find the
// release (time_zero_s) from the free-fall drop of |specific force|. Every problem is
// reported as file:line:column: key: message.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fit/record.hpp"

namespace icarus::fit {

struct ImportResult {
  TestRecord record;        // spec, telemetry and time_zero_s; case_path absolute
  std::size_t rows_read = 0, rows_kept = 0;
  // the detected release, when asked for, in the log's time (from its first row); the
  // record's time then counts from it (its time_zero_s 0)
  std::optional<double> release_s;
  std::optional<std::pair<double, double>> window_s;  // the rows kept, the log's time (the map's window_s resolved)
  // rows that could not be read and lay outside the window: "file:line:column: key: message"
  std::vector<std::string> dropped;
  std::vector<std::string> joined;  // the map's `join:` files, as read (their paths)
};

// Throws config::ConfigException with every problem found (map or log file). The map's
// `join:` files (relative to the map) are read beside log_path, on its clock.
// The map alone, as `icarus check` reads it: its layout, channels, observations, window,
// release block and the case they name, every problem with file:line:column (throws
// config::ConfigException); no log is read.
void check_import_map(const std::string& map_path);
ImportResult import_log(const std::string& log_path, const std::string& map_path);

}  // namespace icarus::fit
