#pragma once
// Uncertainty of a fit from the whitened Jacobian at the estimate: the dense-SVD
// pseudo-inverse of J^T J scaled by s^2 = SSR / (N - p), standard errors, 95 %
// Student-t intervals, correlations, and flags (|rho| > 0.95, at a bound, rank
// deficiency with the unidentifiable direction named).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "fit/problem.hpp"
#include "fit/validated.hpp"

namespace icarus::fit {

// How the covariance is estimated (docs/fitting.md, "Uncertainty").
enum class IntervalMethod {
  classic,     // s^2 (J^T J)^-1: residuals white, of the stated sigma up to s^2
  newey_west,  // sandwich (J^T J)^-1 Omega (J^T J)^-1, Omega a Bartlett-kernel HAC
               // estimate within each test and channel, bandwidth from each block's rho_1
  automatic,   // newey_west when a channel fails the whiteness tests, else classic
  bootstrap    // moving-block bootstrap percentiles (fit/bootstrap.hpp); the covariance
               // and correlations stay the classic ones
};
const char* to_string(IntervalMethod m);
// A fit spec's uncertainty.method ("classic", "newey_west", "bootstrap", else "auto").
IntervalMethod interval_method_of(const std::string& name);

struct Uncertainty {
  IntervalMethod method = IntervalMethod::classic;  // the method that produced the intervals
  std::string method_reason;
  std::vector<int> hac_bandwidths;  // newey_west: the bandwidth of each block
  int n_residuals = 0;    // residuals that carry information (a model value or an event)
  int n_params = 0;
  int dof = 0;
  double ssr = 0.0, s2 = 0.0, t95 = 0.0;
  int rank = 0;
  std::vector<double> singular_values;      // of the column-scaled Jacobian, descending
  std::vector<double> estimate, std_error;  // x units
  std::vector<std::pair<double, double>> ci95;
  // how each interval was made: "t" (estimate +- t95 se), or "logit" / "log" when the
  // t-interval crossed a bound: the t-interval of the transformed parameter mapped back
  // (it lies inside the bounds and is asymmetric); "-" at a bound
  std::vector<std::string> ci95_kind;
  std::vector<bool> near_bound;  // within 1 % of its range from a bound (not at it)
  std::vector<std::vector<double>> covariance, correlation;
  std::vector<bool> at_bound;
  std::vector<std::string> flags;           // human-readable warnings
  std::vector<std::string> null_directions; // e.g. "0.71 k_x - 0.70 k_z"
  // method bootstrap: the usable refits, [refit][parameter] in x units (fit.json's
  // bootstrap.samples; accept keeps them, a sweep's Monte Carlo draws from them)
  std::vector<std::vector<double>> bootstrap_samples;
};

// J: row-major N x p Jacobian dr/dz at z (z = x / scale); r the residuals there.
// method automatic takes any_correlated: whether a channel failed the whiteness tests.
// held_cov_z (optional, p x p, z units): a covariance added to the estimate's before the
// errors, intervals, flags and correlations are made from it: the uncertainty of values
// the fit held, carried in (consider_covariance_z).
Uncertainty estimate_uncertainty(const FitProblem& p, const std::vector<double>& z, const std::vector<double>& r,
                                 const std::vector<double>& J, IntervalMethod method = IntervalMethod::classic,
                                 bool any_correlated = false, const Eigen::MatrixXd* held_cov_z = nullptr);
// The uncertainty of held values carried into a fit that holds them (a staged fit's
// earlier stage, `icarus fit --params`): the "consider" covariance of sequential
// estimation (Tapley, Schutz and Born, Statistical Orbit Determination, 2004, sec. 6.3;
// Bierman's consider analysis). The least-squares estimate moves with the held values h
// by S = dz/dh = -(J^T J)^+ J^T J_h, so their covariance C_h adds S C_h S^T to its own.
// J: N x p (row-major) dr/dz at the estimate; J_h: N x m (row-major) dr/dh, h in its
// units; C_h: m x m. Returns S C_h S^T (p x p, z units).
Eigen::MatrixXd consider_covariance_z(const std::vector<double>& J, int n_params, const std::vector<double>& J_h,
                                      const Eigen::MatrixXd& C_h);
// The held values of a fit whose covariance an accepted case carries (`--params DIR`):
// J_h by central differences (each value moved by relative_step max(|h|, 1e-3), the
// problem rebuilt with it held there, at the same z), then consider_covariance_z.
// held: (id, value) as the fit held them; fixed: the problem's own held values (the
// discrete ones chosen). A parameter the case has no covariance for is not carried.
struct HeldCovariance {
  std::vector<std::string> ids;  // carried, in the order of C_h
  std::vector<double> std_error; // theirs, from the case
  Eigen::MatrixXd cov_z;         // S C_h S^T (p x p, z units); empty when nothing is carried
  std::string failure;           // why it could not be computed (a run failed), or empty
};
HeldCovariance held_covariance(const FitSpec& spec, const std::vector<std::pair<TestRecord, Model>>& tests,
                               const std::vector<std::pair<std::string, double>>& fixed,
                               const std::vector<std::pair<std::string, double>>& held, const ValidatedCase& v,
                               const std::vector<double>& z, const std::vector<double>& J, int threads);

// Residuals that carry information: a sample where the model has no value gives r = 0
// and a zero Jacobian row.
int informative_residuals(const std::vector<double>& r, const std::vector<double>& J, int n_params);

// The HAC middle of the sandwich: Omega = sum over blocks of sum_{|l| <= L_b}
// w_l sum_i s_i s_{i+l}^T, s_i = J_i r_i (row i of J times r_i), Bartlett weights
// w_l = 1 - |l| / (L_b + 1). blocks: [begin, end) index ranges of residuals in time
// order; the bandwidth of each is Andrews' (1991) AR(1) plug-in for the Bartlett kernel,
// L = 1.1447 (alpha n)^(1/3), alpha = 4 rho^2 / ((1 - rho)^2 (1 + rho)^2), rho the
// block's lag-1 autocorrelation of r (clamped to [0, 0.97]). bandwidths gets each L.
Eigen::MatrixXd hac_middle(const Eigen::Ref<const Eigen::MatrixXd>& J, const std::vector<double>& r,
                           const std::vector<std::pair<int, int>>& blocks, std::vector<int>* bandwidths = nullptr);

// A 95 % interval inside [lo, hi] (docs/fitting.md, "Uncertainty"): the t-interval
// x +- t95 se when it fits ("t"); else the t-interval of the logit u = ln((x - lo) / (hi -
// x)) ("logit", both bounds finite) or of ln(x - lo) or ln(hi - x) ("log", one), its se by
// the delta method, mapped back: inside the bounds, asymmetric. (+-1e300 or more: no bound.)
struct BoundedInterval {
  std::pair<double, double> ci;
  std::string kind;
};
BoundedInterval interval_inside(double x, double se, double t95, double lo, double hi);

// Student t quantile (inverse CDF) for dof > 0; p in (0, 1).
double student_t_quantile(double p, double dof);
// Regularized incomplete beta I_x(a, b).
double incomplete_beta(double a, double b, double x);

}  // namespace icarus::fit
