#include "fit/solve.hpp"
#include "fit/random.hpp"

#include <ceres/ceres.h>
#include <nlopt.hpp>

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <mutex>
#include <random>

namespace icarus::fit {

namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

double cost_of(const std::vector<double>& r) {
  double s = 0.0;
  for (double v : r) s += v * v;
  return 0.5 * s;
}

// The whole fit as one Ceres residual block: the residuals share one simulation per
// test, and the Jacobian is FitProblem's parallel numeric one.
class FitCost : public ceres::CostFunction {
 public:
  FitCost(const FitProblem& p, int threads, int* jac_count) : p_(p), threads_(threads), jac_count_(jac_count) {
    set_num_residuals(p.num_residuals());
    mutable_parameter_block_sizes()->push_back(p.num_params());
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    if (!p_.residuals(params[0], residuals, threads_)) return false;
    if (jacobians && jacobians[0]) {
      ++*jac_count_;
      // a failed perturbed run falls back to a one-sided difference inside jacobian()
      p_.jacobian(params[0], residuals, jacobians[0], threads_);
    }
    return true;
  }

 private:
  const FitProblem& p_;
  int threads_;
  int* jac_count_;
};

// Bounds as a manifold: Plus(x, delta) = clamp(x + delta, lower, upper). Ceres then sees
// an unconstrained problem and skips the projected line search it runs on every step
// of a bounded problem (docs/fitting.md, "Bounds").
class BoxManifold : public ceres::Manifold {
 public:
  BoxManifold(std::vector<double> lo, std::vector<double> hi) : lo_(std::move(lo)), hi_(std::move(hi)) {}
  int AmbientSize() const override { return static_cast<int>(lo_.size()); }
  int TangentSize() const override { return static_cast<int>(lo_.size()); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    for (std::size_t i = 0; i < lo_.size(); ++i) x_plus_delta[i] = std::clamp(x[i] + delta[i], lo_[i], hi_[i]);
    return true;
  }
  bool PlusJacobian(const double*, double* jacobian) const override {
    const std::size_t n = lo_.size();
    std::fill(jacobian, jacobian + n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) jacobian[i * n + i] = 1.0;
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    for (std::size_t i = 0; i < lo_.size(); ++i) y_minus_x[i] = y[i] - x[i];
    return true;
  }
  bool MinusJacobian(const double* x, double* jacobian) const override { return PlusJacobian(x, jacobian); }

 private:
  std::vector<double> lo_, hi_;
};

class ProgressCallback : public ceres::IterationCallback {
 public:
  ProgressCallback(const FitProblem& p, const Progress& progress, SolveResult& r, std::string stage, double t0)
      : p_(p), progress_(progress), r_(r), stage_(std::move(stage)), t0_(t0) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    IterationLog log{stage_, s.iteration, s.cost, s.gradient_max_norm, s.step_norm, p_.simulations(), now_s() - t0_};
    r_.history.push_back(log);
    if (progress_)
      // 80 columns: stage, iteration of its limit, cost, |g|, step, accepted, runs, time
      progress_(fmt::format("{:<6} {:3d}/{:<3d} cost {:.5e} |g| {:.1e} step {:.1e} {} sims {:5d} {:6.1f} s", stage_,
                            s.iteration, p_.spec().optimizer.max_iterations, s.cost, s.gradient_max_norm, s.step_norm,
                            s.step_is_successful ? "ok " : "rej", log.simulations, log.time_s));
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const FitProblem& p_;
  const Progress& progress_;
  SolveResult& r_;
  std::string stage_;
  double t0_;
};

void bounds_z(const FitProblem& p, std::vector<double>& lo, std::vector<double>& hi) {
  lo.clear();
  hi.clear();
  for (const auto& f : p.free_params()) {
    lo.push_back(f.lower / f.scale);
    hi.push_back(f.upper / f.scale);
  }
}

}  // namespace

namespace {
// Nothing left to fit (a profile point of a one-parameter fit): the cost at z.
SolveResult evaluate_only(const FitProblem& p, std::vector<double> z, Method method, int threads) {
  SolveResult out;
  out.method = to_string(method);
  std::vector<double> r(static_cast<std::size_t>(p.num_residuals()));
  out.usable = p.residuals(z.data(), r.data(), threads);
  out.initial_cost = out.final_cost = out.usable ? cost_of(r) : std::numeric_limits<double>::infinity();
  out.cost_evaluations = 1;
  out.termination = "no free parameters: cost evaluated";
  out.z = std::move(z);
  return out;
}
}  // namespace

SolveResult solve_ceres(const FitProblem& p, std::vector<double> z, Method method, int threads,
                        const Progress& progress, BoundsMode bounds, double deadline_s) {
  if (p.num_params() == 0) return evaluate_only(p, std::move(z), method, threads);
  SolveResult out;
  out.method = to_string(method);
  const OptimizerSettings& o = p.spec().optimizer;
  std::vector<double> lo, hi;
  bounds_z(p, lo, hi);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = std::clamp(z[i], lo[i], hi[i]);
  int jac_count = 0;
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new FitCost(p, threads, &jac_count), nullptr, z.data());
  if (bounds == BoundsMode::box_manifold) {
    problem.SetManifold(z.data(), new BoxManifold(lo, hi));
  } else {
    for (std::size_t i = 0; i < z.size(); ++i) {
      problem.SetParameterLowerBound(z.data(), static_cast<int>(i), lo[i]);
      problem.SetParameterUpperBound(z.data(), static_cast<int>(i), hi[i]);
    }
  }
  ceres::Solver::Options so;
  so.trust_region_strategy_type = method == Method::dogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  if (deadline_s > 0) so.max_solver_time_in_seconds = std::max(1e-3, deadline_s - now_s());
  so.num_threads = 1;  // one residual block; the parallelism is inside FitCost
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.update_state_every_iteration = false;
  ProgressCallback cb(p, progress, out, method == Method::dogleg ? "dogleg" : "lm", now_s());
  so.callbacks.push_back(&cb);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.z = z;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.cost_evaluations = summary.num_residual_evaluations;
  out.jacobian_evaluations = jac_count;
  out.line_search_steps = summary.num_line_search_steps;
  out.termination = summary.message;
  out.usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  return out;
}

namespace {
// Keeps the best point of each separate region a search visits, at most 3, best first:
// a point within 0.1 of the box (max norm) of a kept one replaces it when better.
void keep_elite(std::vector<std::pair<double, std::vector<double>>>& elite, double cost, const double* x,
                const std::vector<double>& lo, const std::vector<double>& hi) {
  constexpr std::size_t keep = 3;
  constexpr double radius = 0.1;
  if (!(cost < 1e299)) return;
  const std::size_t n = lo.size();
  auto dist = [&](const std::vector<double>& e) {
    double m = 0.0;
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, std::abs(e[i] - x[i]) / std::max(hi[i] - lo[i], 1e-300));
    return m;
  };
  for (auto& [c, e] : elite)
    if (dist(e) <= radius) {
      if (cost < c) {
        c = cost;
        e.assign(x, x + n);
      }
      std::stable_sort(elite.begin(), elite.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      return;
    }
  if (elite.size() < keep) elite.push_back({cost, std::vector<double>(x, x + n)});
  else if (cost < elite.back().first) elite.back() = {cost, std::vector<double>(x, x + n)};
  else return;
  std::stable_sort(elite.begin(), elite.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}
}  // namespace

SolveResult solve_nlopt(const FitProblem& p, std::vector<double> z, Method method, int threads,
                        const Progress& progress, double deadline_s) {
  if (p.num_params() == 0) return evaluate_only(p, std::move(z), method, threads);
  SolveResult out;
  out.method = to_string(method);
  const OptimizerSettings& o = p.spec().optimizer;
  const unsigned n = static_cast<unsigned>(p.num_params());
  nlopt::algorithm alg = nlopt::LN_BOBYQA;
  switch (method) {
    case Method::bobyqa: alg = nlopt::LN_BOBYQA; break;
    case Method::sbplx: alg = nlopt::LN_SBPLX; break;
    case Method::cobyla: alg = nlopt::LN_COBYLA; break;
    case Method::neldermead: alg = nlopt::LN_NELDERMEAD; break;
    case Method::crs2_lm: alg = nlopt::GN_CRS2_LM; break;
    case Method::isres: alg = nlopt::GN_ISRES; break;
    case Method::direct_l: alg = nlopt::GN_DIRECT_L; break;
    case Method::mlsl: alg = nlopt::G_MLSL_LDS; break;
    default: throw std::invalid_argument("not an NLopt method");
  }
  std::vector<double> lo, hi;
  bounds_z(p, lo, hi);
  for (unsigned i = 0; i < n; ++i) {
    z[i] = std::clamp(z[i], lo[i], hi[i]);
    if (is_global(method) && !(std::isfinite(lo[i]) && std::isfinite(hi[i]) && hi[i] - lo[i] < 1e200))
      throw std::invalid_argument(p.free_params()[i].label + ": a global method needs finite lower and upper bounds");
  }
  nlopt::srand(o.seed);  // the stochastic methods (CRS2, ISRES, MLSL) draw from it
  nlopt::opt opt(alg, n);
  nlopt::opt local(nlopt::LN_BOBYQA, n);
  if (method == Method::mlsl) {
    local.set_xtol_rel(1e-6);
    local.set_maxeval(std::max(50, o.max_evaluations / 20));
    opt.set_local_optimizer(local);
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_maxeval(o.max_evaluations);
  if (deadline_s > 0) opt.set_maxtime(std::max(1e-3, deadline_s - now_s()));
  if (!is_global(method)) opt.set_xtol_rel(o.parameter_tolerance > 1e-8 ? o.parameter_tolerance : 1e-8);
  std::vector<double> step(n);
  for (unsigned i = 0; i < n; ++i) step[i] = std::min(1.0, 0.25 * (hi[i] - lo[i]));
  if (!is_global(method)) opt.set_initial_step(step);

  struct Data {
    const FitProblem* p;
    int threads;
    std::vector<double> r;
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> best_z;
    int evals = 0;
    double t0;
    const Progress* progress;
    SolveResult* out;
    // the best points of separate regions (max-norm distance > 0.1 of the box)
    // (a global search only: a local one is polished from its end point alone)
    bool global;
    std::vector<std::pair<double, std::vector<double>>> elite;
    std::vector<double> lo, hi;
  } d{&p, threads, std::vector<double>(static_cast<std::size_t>(p.num_residuals())),
      std::numeric_limits<double>::infinity(), z, 0, now_s(), &progress, &out, is_global(method), {}, lo, hi};
  auto f = [](unsigned, const double* x, double*, void* data) -> double {
    Data& dd = *static_cast<Data*>(data);
    ++dd.evals;
    // a failed run is a very high cost, never an aborted fit
    if (!dd.p->residuals(x, dd.r.data(), dd.threads)) return 1e300;
    const double c = cost_of(dd.r);
    if (dd.evals == 1) dd.out->initial_cost = c;
    if (dd.global) keep_elite(dd.elite, c, x, dd.lo, dd.hi);
    // a heartbeat through a long global search: a line every 50 evaluations without a new best
    if (!(c < dd.best) && *dd.progress && dd.evals % 50 == 0)
      (*dd.progress)(fmt::format("nlopt  {:5d}/{:<5d} best {:.5e} (searching)  sims {:6d} {:6.1f} s", dd.evals,
                                 dd.p->spec().optimizer.max_evaluations, dd.best, dd.p->simulations(), now_s() - dd.t0));
    if (c < dd.best) {
      dd.best = c;
      dd.best_z.assign(x, x + dd.p->num_params());
      IterationLog log{"nlopt", dd.evals, c, 0.0, 0.0, dd.p->simulations(), now_s() - dd.t0};
      dd.out->history.push_back(log);
      if (*dd.progress)
        (*dd.progress)(fmt::format("nlopt  {:5d}/{:<5d} cost {:.5e} (new best)   sims {:6d} {:6.1f} s", dd.evals,
                                   dd.p->spec().optimizer.max_evaluations, c, log.simulations, log.time_s));
    }
    return c;
  };
  opt.set_min_objective(f, &d);
  double fmin = 0.0;
  try {
    const nlopt::result res = opt.optimize(z, fmin);
    out.termination = fmt::format("NLopt {} finished (code {})", to_string(method), static_cast<int>(res));
  } catch (const std::exception& e) {  // roundoff_limited, forced_stop: the best point so far stands
    out.termination = fmt::format("NLopt {} stopped: {}", to_string(method), e.what());
  }
  out.z = d.best_z;
  out.final_cost = d.best;
  if (is_global(method))
    for (const auto& [c, x] : d.elite) out.candidates.push_back(x);
  out.cost_evaluations = d.evals;
  out.iterations = d.evals;
  out.usable = std::isfinite(d.best) && d.best < 1e299;
  return out;
}

double steady_seconds() { return now_s(); }

namespace {
// optimizer.scan (docs/fitting.md "A scan for a timing parameter"): the grid's lowest
// point as the first start. Every point of the product grid of the scanned parameters
// is simulated with the others at the start; each per-test copy of a scanned parameter
// takes one value per point (all copies alike), and since it moves only its own test's
// part of the cost, each test then takes the value of its own lowest part: the grid of
// shared values is searched for the lowest sum over tests of each test's best part.
// Returns the start (z) and a note for the termination line; nullopt without a scan.
struct ScanOutcome {
  std::vector<double> z;
  std::string note;
};
std::optional<ScanOutcome> scan_start(const FitProblem& p, std::vector<double> z, int threads, const Progress& progress,
                                      double deadline_s) {
  const OptimizerSettings& o = p.spec().optimizer;
  struct Dim {
    std::string id;
    std::vector<double> values;  // in the parameter's own units
    std::vector<int> copies;     // free-parameter indices (one, or one per test)
    bool per_test = false;
  };
  std::vector<Dim> dims;
  for (const auto& sc : o.scan) {
    Dim d;
    d.id = p.spec().parameters[static_cast<std::size_t>(sc.spec_index)].id;
    for (int j = 0; j < p.num_params(); ++j)
      if (p.free_params()[j].spec_index == sc.spec_index) {
        d.copies.push_back(j);
        d.per_test = p.free_params()[j].test >= 0;
      }
    if (d.copies.empty()) continue;  // held here (a profile point, a discrete value)
    const FreeParam& f = p.free_params()[d.copies[0]];
    for (int i = 0; i < sc.points; ++i) d.values.push_back(f.lower + (f.upper - f.lower) * i / (sc.points - 1));
    dims.push_back(std::move(d));
  }
  if (dims.empty()) return std::nullopt;
  // point index = shared part * (per-test grid size) + per-test part
  std::size_t n_shared = 1, n_test = 1;
  for (const Dim& d : dims) (d.per_test ? n_test : n_shared) *= d.values.size();
  const std::size_t n_points = n_shared * n_test, nt = p.tests().size();
  auto point_values = [&](std::size_t point) {  // each dim's value index at a point
    std::vector<std::size_t> idx(dims.size());
    std::size_t a = point / n_test, b = point % n_test;
    for (std::size_t d = dims.size(); d-- > 0;) {
      std::size_t& rest = dims[d].per_test ? b : a;
      idx[d] = rest % dims[d].values.size();
      rest /= dims[d].values.size();
    }
    return idx;
  };
  auto set_point = [&](std::vector<double>& zz, const std::vector<std::size_t>& idx, int only_test) {
    for (std::size_t d = 0; d < dims.size(); ++d)
      for (int j : dims[d].copies) {
        const FreeParam& f = p.free_params()[j];
        if (only_test >= 0 && f.test >= 0 && f.test != only_test) continue;
        zz[j] = dims[d].values[idx[d]] / f.scale;
      }
  };
  // part[point][k]: test k's half sum of squares at the point (inf: a failed simulation)
  std::vector<std::vector<double>> part(n_points, std::vector<double>(nt, HUGE_VAL));
  parallel_for(static_cast<int>(n_points), threads, [&](int point) {
    if (deadline_s > 0 && now_s() >= deadline_s) return;
    std::vector<double> zz = z, res(static_cast<std::size_t>(p.num_residuals()));
    set_point(zz, point_values(static_cast<std::size_t>(point)), -1);
    if (!p.residuals(zz.data(), res.data(), 1)) return;
    for (std::size_t k = 0; k < nt; ++k) {
      const Test& t = p.tests()[k];
      double c = 0.0;
      for (std::size_t i = t.offset; i < t.offset + t.count; ++i) c += 0.5 * res[i] * res[i];
      part[static_cast<std::size_t>(point)][k] = std::isfinite(c) ? c : HUGE_VAL;
    }
  });
  double best_total = HUGE_VAL;
  std::size_t best_shared = 0;
  std::vector<std::size_t> best_test(nt, 0);
  for (std::size_t a = 0; a < n_shared; ++a) {
    double total = 0.0;
    std::vector<std::size_t> which(nt, 0);
    for (std::size_t k = 0; k < nt; ++k) {
      double lowest = HUGE_VAL;
      for (std::size_t b = 0; b < n_test; ++b)
        if (part[a * n_test + b][k] < lowest) { lowest = part[a * n_test + b][k]; which[k] = b; }
      total += lowest;
    }
    if (total < best_total) { best_total = total; best_shared = a; best_test = which; }
  }
  std::string note;
  if (!std::isfinite(best_total) || best_total >= HUGE_VAL) {
    note = fmt::format("scan of {} points: no point simulated; started from the spec's initial values", n_points);
    if (progress) progress(note);
    return ScanOutcome{z, note};
  }
  for (std::size_t k = 0; k < nt; ++k) set_point(z, point_values(best_shared * n_test + best_test[k]), static_cast<int>(k));
  if (n_test == 1 || nt == 0) set_point(z, point_values(best_shared * n_test), -1);
  std::string at;
  for (std::size_t d = 0; d < dims.size(); ++d) {
    const int j0 = dims[d].copies[0];
    at += fmt::format("{}{} = {:.6g}", d ? ", " : "", dims[d].id, z[j0] * p.free_params()[j0].scale);
    if (dims[d].copies.size() > 1) at += " (test 1)";
  }
  note = fmt::format("scan of {} points, lowest cost {:.6e} at {}", n_points, best_total, at);
  if (progress) progress(note);
  return ScanOutcome{z, note};
}
}  // namespace

SolveResult solve_from(const FitProblem& p, const Progress& progress, double deadline_s, const std::vector<double>& first);

SolveResult solve(const FitProblem& p, const Progress& progress, double deadline_s) {
  const int threads = resolve_threads(p.spec().optimizer.threads);
  const auto scanned = scan_start(p, p.initial_z(), threads, progress, deadline_s);
  if (!scanned) return solve_from(p, progress, deadline_s, p.initial_z());
  SolveResult r = solve_from(p, progress, deadline_s, scanned->z);
  r.termination = scanned->note + "; " + r.termination;
  return r;
}

SolveResult solve_from(const FitProblem& p, const Progress& progress, double deadline_s, const std::vector<double>& first) {
  const OptimizerSettings& o = p.spec().optimizer;
  const int threads = resolve_threads(o.threads);
  const int starts = std::max(1, o.multistart);
  std::vector<std::vector<double>> z0(starts, first);
  std::mt19937_64 rng(o.seed);
  auto u = [](std::mt19937_64& g) { return random::canonical(g); };  // fit/random.hpp: any standard library
  for (int s = 1; s < starts; ++s)
    for (int j = 0; j < p.num_params(); ++j) {
      const auto& f = p.free_params()[j];
      const double lo = f.lower / f.scale, hi = f.upper / f.scale;
      z0[s][j] = (std::isfinite(lo) && std::isfinite(hi) && hi - lo < 1e200) ? lo + (hi - lo) * u(rng) : z0[0][j];
    }
  auto one = [&](const std::vector<double>& start, int jac_threads, const Progress& prog) {
    if (deadline_s > 0 && now_s() >= deadline_s) {
      SolveResult skipped;
      skipped.z = start;
      skipped.method = to_string(o.method);
      skipped.termination = "not run: the fit's time budget (optimizer.max_time_s) was spent";
      return skipped;
    }
    if (is_ceres(o.method)) return solve_ceres(p, start, o.method, jac_threads, prog, BoundsMode::box_manifold, deadline_s);
    SolveResult r = solve_nlopt(p, start, o.method, jac_threads, prog, deadline_s);
    if (o.polish && r.usable) {
      // polish the search's best point; after a global search also the best points of
      // its other regions and the start itself (so the result is never worse than a
      // local fit from the start), keeping the lowest
      std::vector<std::vector<double>> from{r.z};
      if (is_global(o.method)) {
        for (std::size_t i = 1; i < r.candidates.size(); ++i) from.push_back(r.candidates[i]);
        from.push_back(start);
      }
      SolveResult pol;
      std::size_t chosen = 0;
      for (std::size_t i = 0; i < from.size(); ++i) {
        SolveResult one_polish = solve_ceres(p, from[i], Method::levenberg_marquardt, jac_threads, prog,
                                             BoundsMode::box_manifold, deadline_s);
        if (i == 0 || (one_polish.usable && (!pol.usable || one_polish.final_cost < pol.final_cost))) {
          pol = std::move(one_polish);
          chosen = i;
        }
      }
      pol.initial_cost = r.initial_cost;
      pol.history.insert(pol.history.begin(), r.history.begin(), r.history.end());
      pol.cost_evaluations += r.cost_evaluations;
      pol.method = r.method + "+lm";
      const std::string from_what = chosen == 0 ? std::string("its best point")
                                    : chosen + 1 == from.size() && is_global(o.method)
                                        ? std::string("the start")
                                        : fmt::format("the best point of its region {}", chosen + 1);
      pol.termination = r.termination +
                        (from.size() > 1 ? fmt::format("; polish from {} points, lowest from {}: ", from.size(), from_what)
                                         : std::string("; polish: ")) +
                        pol.termination;
      if (pol.usable && pol.final_cost <= r.final_cost) return pol;
      // at the noise floor of the simulation the polish may not improve: keep NLopt's point
      r.termination += fmt::format("; polish did not improve (cost {:.6e}): {}", pol.final_cost, pol.termination);
    }
    return r;
  };
  if (starts == 1) return one(z0[0], threads, progress);
  // one optimizer per thread; each start's Jacobian runs serially inside it
  std::vector<SolveResult> results(starts);
  std::mutex m;
  parallel_for(starts, threads, [&](int s) {
    const Progress prog = progress ? Progress([&, s](const std::string& line) {
      std::lock_guard<std::mutex> lock(m);
      progress(fmt::format("[start {}] {}", s, line));
    }) : Progress();
    results[s] = one(z0[s], 1, prog);
  });
  int best = -1;
  for (int s = 0; s < starts; ++s)
    if (results[s].usable && (best < 0 || results[s].final_cost < results[best].final_cost)) best = s;
  SolveResult r = results[best < 0 ? 0 : best];
  r.termination = fmt::format("best of {} starts (start {}): {}", starts, best < 0 ? 0 : best, r.termination);
  // Per-test blocks: the cost is a sum over tests and a per-test parameter moves only its
  // own test's part, so the starts may each have found some tests' basins (a logger
  // clock's lag at 20 Hz has several) and none all of them. Each test's parameters are
  // then taken from the start where that test's part of the cost is lowest, the shared
  // ones from the best start, and the point polished by Levenberg-Marquardt; kept when
  // lower. With no shared parameter the tests are separate problems and this is each
  // test's best start exactly.
  bool per_test = false;
  for (const auto& f : p.free_params()) per_test |= f.test >= 0;
  if (per_test && best >= 0 && p.tests().size() > 1 && !(deadline_s > 0 && now_s() >= deadline_s)) {
    const std::size_t nt = p.tests().size();
    std::vector<std::vector<double>> part(static_cast<std::size_t>(starts), std::vector<double>(nt, HUGE_VAL));
    std::vector<double> res(static_cast<std::size_t>(p.num_residuals()));
    for (int s = 0; s < starts; ++s) {
      if (!results[s].usable || !p.residuals(results[s].z.data(), res.data(), threads)) continue;
      for (std::size_t k = 0; k < nt; ++k) {
        const Test& t = p.tests()[k];
        double c = 0.0;
        for (std::size_t i = t.offset; i < t.offset + t.count; ++i) c += 0.5 * res[i] * res[i];
        part[static_cast<std::size_t>(s)][k] = c;
      }
    }
    std::vector<int> from(nt, best);
    for (std::size_t k = 0; k < nt; ++k)
      for (int s = 0; s < starts; ++s)
        if (part[static_cast<std::size_t>(s)][k] < part[static_cast<std::size_t>(from[k])][k]) from[k] = s;
    std::vector<double> z = r.z;
    bool moved = false;
    for (int j = 0; j < p.num_params(); ++j) {
      const int k = p.free_params()[j].test;
      if (k < 0 || from[static_cast<std::size_t>(k)] == best) continue;
      z[j] = results[from[static_cast<std::size_t>(k)]].z[j];
      moved = true;
    }
    if (moved) {
      SolveResult c = solve_ceres(p, z, Method::levenberg_marquardt, threads, progress, BoundsMode::box_manifold, deadline_s);
      if (c.usable && c.final_cost < r.final_cost) {
        std::string which;
        for (std::size_t k = 0; k < nt; ++k)
          which += fmt::format("{}{} {}", k ? ", " : "", p.tests()[k].record.id, from[k]);
        c.initial_cost = results[0].initial_cost;
        c.termination = fmt::format("best of {} starts combined test by test (start of each: {}), polished: {}", starts,
                                    which, c.termination);
        return c;
      }
      r.termination += fmt::format("; the tests' best starts combined gave no lower cost ({:.6e})", c.final_cost);
    }
  }
  return r;
}

FitRun run_fit(const FitSpec& spec, const std::vector<std::pair<TestRecord, Model>>& tests, const Progress& progress) {
  // resource guard before any work: optimizer runs = discrete combinations x starts
  double runs = std::max(1, spec.optimizer.multistart);
  std::string why = fmt::format("{} start(s)", std::max(1, spec.optimizer.multistart));
  for (const auto& ps : spec.parameters)
    if (!ps.discrete.empty()) {
      runs *= static_cast<double>(ps.discrete.size());
      why += fmt::format(" x {} values of {}", ps.discrete.size(), ps.id);
    }
  if (runs > spec.optimizer.max_runs)
    throw std::invalid_argument(fmt::format(
        "the fit would make {:.4g} optimizer runs ({}); the limit is optimizer.max_runs = {}: take fewer discrete "
        "values or starts, or raise max_runs",
        runs, why, spec.optimizer.max_runs));
  const double deadline = spec.optimizer.max_time_s > 0 ? now_s() + spec.optimizer.max_time_s : 0.0;
  // every combination of the discrete parameters' values
  std::vector<std::vector<std::pair<std::string, double>>> combos = {{}};
  for (const auto& ps : spec.parameters) {
    if (ps.discrete.empty()) continue;
    std::vector<std::vector<std::pair<std::string, double>>> next;
    for (const auto& c : combos)
      for (double v : ps.discrete) {
        auto cc = c;
        cc.push_back({ps.id, v});
        next.push_back(cc);
      }
    combos = next;
  }
  FitRun best;
  for (const auto& combo : combos) {
    if (best.problem && deadline > 0 && now_s() >= deadline) {
      if (progress) progress("time budget (optimizer.max_time_s) spent: the remaining discrete combinations are not tried");
      break;
    }
    auto problem = std::make_unique<FitProblem>(spec, tests, combo);
    if (progress && !combo.empty()) {
      std::string s;
      for (const auto& [id, v] : combo) s += fmt::format(" {}={}", id, v);
      progress("discrete:" + s);
    }
    SolveResult r = solve(*problem, progress, deadline);
    best.discrete_costs.push_back({combo, r.usable ? r.final_cost : std::numeric_limits<double>::infinity()});
    if (!best.problem || (r.usable && (!best.result.usable || r.final_cost < best.result.final_cost))) {
      best.problem = std::move(problem);
      best.result = std::move(r);
      best.fixed = combo;
    }
  }
  return best;
}

Profile profile_likelihood(const FitRun& run, const std::vector<std::pair<TestRecord, Model>>& tests,
                           const std::string& id, double est, double se, double s2, double t95, int n, int threads,
                           const Progress& progress) {
  const FitProblem& p = *run.problem;
  int a = -1;
  for (int j = 0; j < p.num_params(); ++j)
    if (p.free_params()[j].label == id) a = j;
  if (a < 0) throw std::invalid_argument(id + ": only a shared, fitted, continuous parameter can be profiled");
  const auto& f = p.free_params()[a];
  if (!(std::isfinite(se) && se > 0)) se = f.scale;
  Profile pr;
  pr.id = id;
  for (int i = 0; i < n; ++i) {
    const double v = std::clamp(est + se * (-3.0 + 6.0 * i / (n - 1)), f.lower, f.upper);
    auto fixed = run.fixed;
    fixed.push_back({id, v});
    const FitProblem sub(p.spec(), tests, fixed);
    std::vector<double> z0;
    for (int j = 0; j < p.num_params(); ++j)
      if (j != a) z0.push_back(run.result.z[j]);
    const SolveResult s = solve_ceres(sub, z0, Method::levenberg_marquardt, threads, Progress());
    pr.points.push_back({v, s.final_cost, s.usable});
    if (progress) progress(fmt::format("profile {} = {:.6g}: cost {:.6e}", id, v, s.final_cost));
  }
  const double lim = run.result.final_cost + 0.5 * s2 * t95 * t95;
  pr.lo = pr.hi = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i + 1 < n; ++i) {
    const auto &A = pr.points[i], &B = pr.points[i + 1];
    if (!A.ok || !B.ok || A.cost == B.cost || (A.cost - lim) * (B.cost - lim) > 0) continue;
    const double v = A.value + (lim - A.cost) / (B.cost - A.cost) * (B.value - A.value);
    if (v <= est) pr.lo = v;
    else if (std::isnan(pr.hi)) pr.hi = v;
  }
  return pr;
}

}  // namespace icarus::fit
