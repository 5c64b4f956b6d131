#pragma once
// A moving-block bootstrap of the residuals (issue "Honest uncertainty"): percentile
// intervals that hold when the residuals are correlated, made by refitting N
// pseudo-records. Each replicate resamples the fitted residuals in blocks within each
// test's channel (event markers, one residual each, are resampled from their pooled
// set), adds them to the fitted model values, and refits from the estimate. Replicate
// b draws from its own stream (seed, b), so the result is the same for any thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "fit/solve.hpp"

namespace icarus::fit {

struct BootstrapResult {
  int replicates = 0, failed = 0;      // failed: replicates whose refit did not converge to a usable point
  std::vector<int> block_lengths;      // per block of residuals (a test's channel), samples
  std::vector<std::vector<double>> samples;  // [param][replicate], x units (failed ones left out)
  std::vector<double> std_error;       // sample standard deviation of each parameter's replicates
  std::vector<std::pair<double, double>> ci95;  // 2.5 and 97.5 percentiles
};

// The block length of n residuals with lag-1 autocorrelation rho: Andrews' AR(1)
// plug-in rate, l = 1.1447 (alpha n)^(1/3) with alpha = 4 rho^2 / ((1 - rho)^2 (1 + rho)^2),
// rho clamped to [0, 0.97]; at least 1 (independent resampling for white residuals).
int bootstrap_block_length(int n, double rho);

// r: the residuals at the estimate run.result.z (of run.problem). Throws
// std::invalid_argument for a spec the bootstrap cannot resample (a robust loss).
BootstrapResult moving_block_bootstrap(const FitRun& run, const std::vector<double>& r, int replicates,
                                       std::uint64_t seed, int threads, const Progress& progress);

}  // namespace icarus::fit
