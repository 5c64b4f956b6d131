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
    axes_[d].uniform_step = 0.0;
    if (bp.size() >= 3) {
      const double step = (bp.back() - bp.front()) / static_cast<double>(bp.size() - 1);
      bool uniform = true;
      for (std::size_t i = 1; i < bp.size() && uniform; ++i)
        uniform = std::abs((bp[i] - bp[i - 1]) - step) <= 1e-12 * std::abs(step);
      if (uniform) axes_[d].uniform_step = step;
    }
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
[[noreturn]] __attribute__((noinline, cold)) void out_of_range(const TableAxis& axis, const std::string& table, double x) {
  const auto& bp = axis.breakpoints;
  std::ostringstream os;
  os << "table " << table << ": " << axis.name << " = " << x << " is outside [" << bp.front() << ", " << bp.back() << "]";
  throw TableRangeError(os.str());
}

// Locates x on one axis: lower index i and weight w of node i+1. Returns false when
// the policy says the table is zero here.
inline bool locate(const TableAxis& axis, const std::string& table, double x, int& i, double& w) {
  const auto& bp = axis.breakpoints;
  const int n = static_cast<int>(bp.size());
  if (n == 1) {
    i = 0;
    w = 0.0;
    return true;
  }
  if (axis.extrapolation == Extrapolation::periodic) {
    if (x < bp.front() || x >= bp.back()) {
      const double period = bp.back() - bp.front();
      x = bp.front() + std::fmod(x - bp.front(), period);
      if (x < bp.front()) x += period;
    }
  } else if (x < bp.front() || x > bp.back()) {
    switch (axis.extrapolation) {
      case Extrapolation::zero: return false;
      case Extrapolation::clamp:
        if (x < bp.front()) { i = 0; w = 0.0; } else { i = n - 2; w = 1.0; }
        return true;
      case Extrapolation::error: out_of_range(axis, table, x);
      case Extrapolation::periodic: break;
    }
  }
  if (axis.uniform_step > 0.0) {
    i = std::clamp(static_cast<int>((x - bp.front()) / axis.uniform_step), 0, n - 2);
  } else {
    // upper_bound finds the first breakpoint > x; the interval starts one before.
    const auto it = std::upper_bound(bp.begin(), bp.end(), x);
    i = std::clamp(static_cast<int>(it - bp.begin()) - 1, 0, n - 2);
  }
  w = (x - bp[i]) / (bp[i + 1] - bp[i]);
  w = std::clamp(w, 0.0, 1.0);
  return true;
}
}  // namespace

void Table::eval(const double* x, double* out) const {
  const int nd = dims();
  int idx[max_dims] = {0, 0, 0};
  double wt[max_dims] = {0.0, 0.0, 0.0};
  for (int d = 0; d < nd; ++d) {
    if (!locate(axes_[d], name_, x[d], idx[d], wt[d])) {
      for (int c = 0; c < ncols_; ++c) out[c] = 0.0;
      return;
    }
  }
  // Multilinear blend of the 2^nd corners: each column is the first corner's weighted
  // value plus those of the others in order, a corner of zero weight skipped (so a
  // single-breakpoint axis's absent upper node is never read). The corners' weights
  // and offsets are listed first and the columns summed over them in one loop (the
  // same sums, term for term, as corner by corner: issue 31's speed).
  double w[8];
  int off[8];
  int m = 0;
  auto corner = [&](double weight, int offset) {
    if (m == 0 || weight != 0.0) {
      w[m] = weight;
      off[m++] = offset;
    }
  };
  const int o0 = idx[0] * stride_[0];
  const double a1 = wt[0], a0 = 1.0 - a1;
  const int s0 = stride_[0];
  if (nd == 1) {
    corner(a0, o0);
    corner(a1, o0 + s0);
  } else {
    const int o1 = idx[1] * stride_[1], s1 = stride_[1];
    const double b1 = wt[1], b0 = 1.0 - b1;
    if (nd == 2) {
      corner(a0 * b0, o0 + o1);
      corner(a0 * b1, o0 + o1 + s1);
      corner(a1 * b0, o0 + s0 + o1);
      corner(a1 * b1, o0 + s0 + o1 + s1);
    } else {
      const int o2 = idx[2] * stride_[2], s2 = stride_[2];
      const double c1 = wt[2], c0 = 1.0 - c1;
      const int base = o0 + o1 + o2;
      corner(a0 * b0 * c0, base);
      corner(a0 * b0 * c1, base + s2);
      corner(a0 * b1 * c0, base + s1);
      corner(a0 * b1 * c1, base + s1 + s2);
      corner(a1 * b0 * c0, base + s0);
      corner(a1 * b0 * c1, base + s0 + s2);
      corner(a1 * b1 * c0, base + s0 + s1);
      corner(a1 * b1 * c1, base + s0 + s1 + s2);
    }
  }
  const double* v = values_.data();
  for (int c = 0; c < ncols_; ++c) {
    double acc = w[0] * v[off[0] + c];
    for (int k = 1; k < m; ++k) acc += w[k] * v[off[k] + c];
    out[c] = acc;
  }
}

double Table::eval1(double x) const {
  const auto& bp = axes_[0].breakpoints;
  if (bp.size() == 1 && dims() == 1) return values_[0];
  double out[max_columns];
  eval(&x, out);
  return out[0];
}

}  // namespace icarus
