#pragma once
// Optimizers on a FitProblem: Ceres (Levenberg-Marquardt, dogleg) with the parallel
// numeric Jacobian, NLopt (local and global, then a Ceres polish), multi-start in
// parallel threads and the discrete-value loop. Deterministic for a given spec.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fit/problem.hpp"

namespace icarus::fit {

struct IterationLog {
  std::string stage;   // "ceres", "nlopt", "polish"
  int iteration = 0;   // Ceres iteration, or NLopt evaluation count at a new best
  double cost = 0.0;   // 1/2 sum r^2
  double gradient_max_norm = 0.0, step_norm = 0.0;
  long simulations = 0;
  double time_s = 0.0;
};

struct SolveResult {
  std::vector<double> z;
  double initial_cost = 0.0, final_cost = 0.0;
  std::vector<IterationLog> history;
  int iterations = 0;
  int cost_evaluations = 0, jacobian_evaluations = 0, line_search_steps = 0;
  std::string termination;
  bool usable = false;  // a finite cost at z
  std::string method;
  // A global NLopt search: the best points of separate regions it visited (best
  // first, z[0] = z), each polished in turn (a search that ends in a side valley
  // still hands its other basins to the polish).
  std::vector<std::vector<double>> candidates;
};

// Progress lines (a line per iteration); empty function: silent.
using Progress = std::function<void(const std::string&)>;

// How bounds reach Ceres (docs/fitting.md, "Bounds"): a box manifold that clamps
// x + delta (no projected line search), or Ceres' own parameter bounds.
enum class BoundsMode { box_manifold, ceres_bounds };

// deadline_s: a time on steady_seconds()'s clock after which the optimizer stops with
// its best point so far (0: none). optimizer.max_time_s is a budget for the whole fit
// (every start and discrete combination), turned into one deadline by run_fit().
double steady_seconds();
SolveResult solve_ceres(const FitProblem& p, std::vector<double> z0, Method method, int threads,
                        const Progress& progress, BoundsMode bounds = BoundsMode::box_manifold, double deadline_s = 0.0);
SolveResult solve_nlopt(const FitProblem& p, std::vector<double> z0, Method method, int threads,
                        const Progress& progress, double deadline_s = 0.0);

// The spec's optimizer: NLopt then a Ceres polish when asked, multi-start (start 0 is
// the initial point, the others uniform in the bounds from the seed), best kept. A
// start that would begin after the deadline is not run.
SolveResult solve(const FitProblem& p, const Progress& progress, double deadline_s = 0.0);


// A fit with every discrete parameter chosen: one FitProblem per combination, best kept.
struct FitRun {
  std::unique_ptr<FitProblem> problem;
  SolveResult result;
  std::vector<std::pair<std::string, double>> fixed;           // the discrete values chosen
  std::vector<std::pair<std::vector<std::pair<std::string, double>>, double>> discrete_costs;  // each tried
};
FitRun run_fit(const FitSpec& spec, const std::vector<std::pair<TestRecord, Model>>& tests, const Progress& progress);

// Profile likelihood of a shared parameter: held on `points` values over +-3 se
// (within its bounds), the others refitted by LM from the estimate. lo, hi: where
// 2 (cost - cost_min) / s^2 = t95^2, by linear interpolation (NaN off the grid).
struct ProfilePoint {
  double value = 0.0, cost = 0.0;
  bool ok = false;
};
struct Profile {
  std::string id;
  std::vector<ProfilePoint> points;
  double lo = 0.0, hi = 0.0;
};
Profile profile_likelihood(const FitRun& run, const std::vector<std::pair<TestRecord, Model>>& tests,
                           const std::string& id, double estimate, double std_error, double s2, double t95, int points,
                           int threads, const Progress& progress);

}  // namespace icarus::fit
