#pragma once
// Is the fit adequate? (issue 12, first step; docs/fitting.md "Adequacy"). From the
// whitened residuals at the estimate:
// - the chi-square test of SSR against its degrees of freedom: under the model and its
//   sigmas SSR ~ chi^2(dof), so p = P(chi^2 >= SSR) (and the lower tail, for sigmas
//   set too large);
// - per test and channel, in time order: rms / sigma, the lag-1 autocorrelation rho_1,
//   the Durbin-Watson statistic d = sum (r_i - r_{i-1})^2 / sum r_i^2 (about
//   2 (1 - rho_1)), the Wald-Wolfowitz runs test of the signs (z score), and the
//   effective number of independent samples n (1 - rho_1) / (1 + rho_1) of an AR(1).
// A failed test is flagged in plain words; s^2 (J^T J)^-1 intervals assume neither.
#include <string>
#include <vector>

#include "fit/problem.hpp"

namespace icarus::fit {

struct ChannelAdequacy {
  int test = 0, channel = 0;
  int n = 0;
  double rms_over_sigma = 0.0, lag1_autocorrelation = 0.0, durbin_watson = 2.0, runs_z = 0.0;
  double n_effective = 0.0;
  bool white = true;  // |rho_1| and |runs z| within the 0.1 % two-sided limits
};

struct Adequacy {
  double ssr = 0.0, s2 = 0.0;
  int dof = 0;
  double p_upper = 1.0, p_lower = 1.0;  // P(chi^2 >= SSR), P(chi^2 <= SSR)
  bool chi_square_passes = true;        // both tails above 0.001
  std::vector<ChannelAdequacy> channels;
  std::vector<std::string> warnings;    // plain words, for the terminal and fit.json
  bool adequate() const;
};

// r: the whitened residuals at the estimate (FitProblem::residuals); dof = N - p.
Adequacy assess_adequacy(const FitProblem& p, const std::vector<double>& r, int dof);

// The two-sided 0.1 % limit used by every test here (|z| > 3.29 fails).
inline constexpr double adequacy_z_limit = 3.2905;

}  // namespace icarus::fit
