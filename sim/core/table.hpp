#pragma once
// Gridded tables with multilinear interpolation in 1, 2 or 3 dimensions and an
// explicit extrapolation policy per axis (aero coefficients against alpha, beta,
// Mach; thrust against time). A table may carry several output columns sharing one
// grid (the six seat/man coefficients), so the index search is done once.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace icarus {

enum class Extrapolation {
  clamp,     // hold the end value
  zero,      // the table is zero outside its range (thrust after burnout)
  error,     // evaluating outside the range is a simulation error
  periodic,  // the axis wraps (0-360 deg); breakpoints must span exactly one period
};

const char* to_string(Extrapolation e);
// Parses "clamp", "zero", "error", "periodic"; returns false on anything else.
bool parse_extrapolation(const std::string& s, Extrapolation& out);

// Thrown when a table with policy `error` is evaluated outside its range.
class TableRangeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TableAxis {
  std::string name;  // for messages, e.g. "alpha[deg]"
  std::vector<double> breakpoints;  // strictly increasing; a single point is allowed
  Extrapolation extrapolation = Extrapolation::clamp;
  double uniform_step = 0.0;  // set by Table when the breakpoints are evenly spaced (O(1) lookup)
};

class Table {
 public:
  static constexpr int max_dims = 3;
  static constexpr int max_columns = 8;

  Table() = default;
  // values: row-major over the axes (last axis fastest), columns innermost:
  // values[((i0 * n1 + i1) * n2 + i2) * ncols + c]. Throws std::invalid_argument on a
  // malformed grid (the config loader validates first and reports file:line).
  Table(std::string name, std::vector<TableAxis> axes, std::vector<std::string> columns,
        std::vector<double> values);

  int dims() const { return static_cast<int>(axes_.size()); }
  int columns() const { return ncols_; }
  const std::string& name() const { return name_; }
  const std::vector<TableAxis>& axes() const { return axes_; }
  const std::vector<std::string>& column_names() const { return column_names_; }
  const std::vector<double>& values() const { return values_; }
  bool empty() const { return axes_.empty(); }

  // Interpolates all columns at x (dims() coordinates) into out (columns() values).
  void eval(const double* x, double* out) const;
  // First column of a one-axis table (thrust vs time, a control schedule).
  double eval1(double x) const;
  // Last breakpoint of the first axis (e.g. burn time of a thrust table).
  double first_axis_end() const { return axes_.front().breakpoints.back(); }
  double first_axis_begin() const { return axes_.front().breakpoints.front(); }

 private:
  std::string name_;
  std::vector<TableAxis> axes_;
  std::vector<std::string> column_names_;
  std::vector<double> values_;
  int ncols_ = 0;
  std::array<int, max_dims> stride_{};
};

}  // namespace icarus
