#include "sim/core/ode.hpp"

#include <algorithm>

namespace icarus {

void DormandPrince::set_active(std::vector<std::pair<int, int>> ranges) {
  active_ = std::move(ranges);
  n_active_ = 0;
  for (const auto& r : active_) n_active_ += r.second - r.first;
}

void DormandPrince::resize(int n) {
  n_ = n;
  active_ = {{0, n}};
  n_active_ = n;
  for (auto& k : k_) k.assign(n, 0.0);
  y0_.assign(n, 0.0);
  ynew_.assign(n, 0.0);
  tmp_.assign(n, 0.0);
}

void DormandPrince::dense(double theta, double* out) const {
  // Shampine's 4th-order continuous extension of DOPRI5 (the P matrix of scipy's
  // RK45): y(t0 + theta h) = y0 + h * sum_j k_j * (P_j1 th + P_j2 th^2 + P_j3 th^3 +
  // P_j4 th^4). At theta = 1 the row sums equal the 5th-order weights b (tested).
  static constexpr double P[7][4] = {
      {1.0, -8048581381.0 / 2820520608.0, 8663915743.0 / 2820520608.0,
       -12715105075.0 / 11282082432.0},
      {0, 0, 0, 0},
      {0, 131558114200.0 / 32700410799.0, -68118460800.0 / 10900136933.0,
       87487479700.0 / 32700410799.0},
      {0, -1754552775.0 / 470086768.0, 14199869525.0 / 1410260304.0,
       -10690763975.0 / 1880347072.0},
      {0, 127303824393.0 / 49829197408.0, -318862633887.0 / 49829197408.0,
       701980252875.0 / 199316789632.0},
      {0, -282668133.0 / 205662961.0, 2019193451.0 / 616988883.0,
       -1453857185.0 / 822651844.0},
      {0, 40617522.0 / 29380423.0, -110615467.0 / 29380423.0, 69997945.0 / 29380423.0}};
  double q[7];
  const double t1 = theta, t2 = t1 * theta, t3 = t2 * theta, t4 = t3 * theta;
  for (int j = 0; j < 7; ++j) q[j] = h_ * (P[j][0] * t1 + P[j][1] * t2 + P[j][2] * t3 + P[j][3] * t4);
  std::copy(y0_.begin(), y0_.end(), out);
  for (const auto& r : active_)
    for (int i = r.first; i < r.second; ++i) {
      double s = y0_[i];
      for (int j = 0; j < 7; ++j) s += q[j] * k_[j][i];
      out[i] = s;
    }
}

}  // namespace icarus
