#pragma once
// The seat system's output channels, each declared once, by the unit whose physics
// computes it (issue 9): a channel's name, unit and the writer that takes its value
// from the instant's Outputs are one entry, so the channel list (trajectory_channels),
// the CSV columns, the row (SeatRecorder::fill_row) and the sensors' body and line
// names (fit::seat_system_names) cannot drift apart. The units declare in a fixed order
// (SeatManDynamics::channel_table), the column order of every record written so far.
#include <string>
#include <utility>
#include <vector>

#include "sim/core/frames.hpp"

namespace icarus {

struct Outputs;

class SeatChannelTable {
 public:
  // Writes the group's 1 or 3 values from one instant (a captureless lambda).
  using Write = void (*)(const Outputs& d, double* out);

  // A body the unit owns, under the name its channels carry ("man": man.ax ...); rigid
  // bodies have attitude, rates and body-axis accelerations, point masses do not.
  void body(std::string name, bool rigid) { bodies_.push_back({std::move(name), rigid}); }
  // A tension-only line: its channel "line.<name>.tension" [lbf].
  void line(const std::string& name, Write w) {
    lines_.push_back(name);
    add("line." + name + ".tension", "lbf", w);
  }
  void add(std::string name, std::string unit, Write w) {
    columns_.push_back({std::move(name), std::move(unit)});
    groups_.push_back({w, 1});
  }
  // base+a, base+b, base+c from one writer of three values
  void add3(const std::string& base, const char* a, const char* b, const char* c, const std::string& unit, Write w) {
    for (const char* s : {a, b, c}) columns_.push_back({base + s, unit});
    groups_.push_back({w, 3});
  }

  // (name, unit) of every column, in declaration order (no time column)
  const std::vector<std::pair<std::string, std::string>>& columns() const { return columns_; }
  const std::vector<std::pair<std::string, bool>>& bodies() const { return bodies_; }  // (name, rigid)
  const std::vector<std::string>& lines() const { return lines_; }
  // The row of one instant: t, then every column.
  void fill(double t, const Outputs& d, std::vector<double>& row) const {
    row.resize(columns_.size() + 1);
    row[0] = t;
    double* out = row.data() + 1;
    for (const Group& g : groups_) {
      g.write(d, out);
      out += g.width;
    }
  }

 private:
  struct Group {
    Write write;
    int width;
  };
  std::vector<std::pair<std::string, std::string>> columns_;
  std::vector<Group> groups_;
  std::vector<std::pair<std::string, bool>> bodies_;
  std::vector<std::string> lines_;
};

// Three values of a vector into a row.
inline void put3(double* out, double x, double y, double z) {
  out[0] = x;
  out[1] = y;
  out[2] = z;
}

inline void put3(double* out, const Vec3& v) { put3(out, v.x(), v.y(), v.z()); }

}  // namespace icarus
