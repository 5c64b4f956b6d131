#pragma once
// Uncertainty of a fit from the whitened Jacobian at the estimate: the dense-SVD
// pseudo-inverse of J^T J scaled by s^2 = SSR / (N - p), standard errors, 95 %
// Student-t intervals, correlations, and flags (|rho| > 0.95, at a bound, rank
// deficiency with the unidentifiable direction named).
#include <string>
#include <vector>

#include "fit/problem.hpp"

namespace icarus::fit {

struct Uncertainty {
  int n_residuals = 0;    // residuals that carry information (a model value or an event)
  int n_params = 0;
  int dof = 0;
  double ssr = 0.0, s2 = 0.0, t95 = 0.0;
  int rank = 0;
  std::vector<double> singular_values;      // of the column-scaled Jacobian, descending
  std::vector<double> estimate, std_error;  // x units
  std::vector<std::pair<double, double>> ci95;
  std::vector<std::vector<double>> covariance, correlation;
  std::vector<bool> at_bound;
  std::vector<std::string> flags;           // human-readable warnings
  std::vector<std::string> null_directions; // e.g. "0.71 k_x - 0.70 k_z"
};

// J: row-major N x p Jacobian dr/dz at z (z = x / scale); r the residuals there.
Uncertainty estimate_uncertainty(const FitProblem& p, const std::vector<double>& z, const std::vector<double>& r,
                                 const std::vector<double>& J);

// Student t quantile (inverse CDF) for dof > 0; p in (0, 1).
double student_t_quantile(double p, double dof);
// Regularized incomplete beta I_x(a, b).
double incomplete_beta(double a, double b, double x);

}  // namespace icarus::fit
