#include "sim/core/table.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace icarus {

const char* to_string(Extrapolation e) {
  switch (e) {
    case Extrapolation::clamp: return "clamp";
    case Extrapolation::zero: return "zero";
    case Extrapolation::error: return "error";
    case Extrapolation::periodic: return "periodic";
  }
  return "?";
}

bool parse_extrapolation(const std::string& s, Extrapolation& out) {
  if (s == "clamp") out = Extrapolation::clamp;
  else if (s == "zero") out = Extrapolation::zero;
  else if (s == "error") out = Extrapolation::error;
  else if (s == "periodic") out = Extrapolation::periodic;
  else return false;
  return true;
}

Table::Table(std::string name, std::vector<TableAxis> axes, std::vector<std::string> columns,
             std::vector<double> values)
    : name_(std::move(name)), axes_(std::move(axes)), column_names_(std::move(columns)),
      values_(std::move(values)) {
  if (axes_.empty() || static_cast<int>(axes_.size()) > max_dims)
    throw std::invalid_argument(name_ + ": a table has 1 to 3 axes");
  ncols_ = static_cast<int>(column_names_.size());
  if (ncols_ < 1 || ncols_ > max_columns)
    throw std::invalid_argument(name_ + ": a table has 1 to 8 columns");
  std::size_t n = static_cast<std::size_t>(ncols_);
  for (int d = dims() - 1; d >= 0; --d) {
    const auto& bp = axes_[d].breakpoints;
    if (bp.empty()) throw std::invalid_argument(name_ + ": axis " + axes_[d].name + " is empty");
    for (std::size_t i = 1; i < bp.size(); ++i)
      if (!(bp[i] > bp[i - 1]))
        throw std::invalid_argument(name_ + ": axis " + axes_[d].name +
                                    " breakpoints are not strictly increasing");
    if (axes_[d].extrapolation == Extrapolation::periodic && bp.size() < 2)
      throw std::invalid_argument(name_ + ": periodic axis needs two breakpoints");
    stride_[d] = static_cast<int>(n);
    n *= bp.size();
  }
  if (values_.size() != n) {
    std::ostringstream os;
    os << name_ << ": expected " << n << " values, got " << values_.size();
    throw std::invalid_argument(os.str());
  }
}

namespace {
// Locates x on one axis: lower index i and weight w of node i+1. Returns false when
// the policy says the table is zero here.
bool locate(const TableAxis& axis, const std::string& table, double x, int& i, double& w) {
  const auto& bp = axis.breakpoints;
  const int n = static_cast<int>(bp.size());
  if (n == 1) {
    i = 0;
    w = 0.0;
    return true;
  }
  if (axis.extrapolation == Extrapolation::periodic) {
    const double period = bp.back() - bp.front();
    x = bp.front() + std::fmod(x - bp.front(), period);
    if (x < bp.front()) x += period;
  } else if (x < bp.front() || x > bp.back()) {
    switch (axis.extrapolation) {
      case Extrapolation::zero: return false;
      case Extrapolation::clamp:
        if (x < bp.front()) { i = 0; w = 0.0; } else { i = n - 2; w = 1.0; }
        return true;
      case Extrapolation::error: {
        std::ostringstream os;
        os << "table " << table << ": " << axis.name << " = " << x << " is outside ["
           << bp.front() << ", " << bp.back() << "]";
        throw TableRangeError(os.str());
      }
      case Extrapolation::periodic: break;
    }
  }
  // upper_bound finds the first breakpoint > x; the interval starts one before.
  const auto it = std::upper_bound(bp.begin(), bp.end(), x);
  i = std::clamp(static_cast<int>(it - bp.begin()) - 1, 0, n - 2);
  w = (x - bp[i]) / (bp[i + 1] - bp[i]);
  w = std::clamp(w, 0.0, 1.0);
  return true;
}
}  // namespace

void Table::eval(const double* x, double* out) const {
  const int nd = dims();
  int idx[max_dims];
  double wt[max_dims];
  int span[max_dims];
  for (int d = 0; d < nd; ++d) {
    if (!locate(axes_[d], name_, x[d], idx[d], wt[d])) {
      for (int c = 0; c < ncols_; ++c) out[c] = 0.0;
      return;
    }
    span[d] = axes_[d].breakpoints.size() > 1 ? 1 : 0;
  }
  for (int c = 0; c < ncols_; ++c) out[c] = 0.0;
  const int corners = 1 << nd;
  for (int k = 0; k < corners; ++k) {
    double w = 1.0;
    int offset = 0;
    bool skip = false;
    for (int d = 0; d < nd; ++d) {
      const int bit = (k >> d) & 1;
      if (bit && !span[d]) { skip = true; break; }
      w *= bit ? wt[d] : (1.0 - wt[d]);
      offset += (idx[d] + bit) * stride_[d];
    }
    if (skip || w == 0.0) continue;
    for (int c = 0; c < ncols_; ++c) out[c] += w * values_[offset + c];
  }
}

}  // namespace icarus
