// Fitting-engine benchmarks (issue "Fitting engine"): the joint fit of three sled
// tests from a 30 % perturbed start (configs/fits/sled-joint.yaml), the parallel
// Jacobian speed-up, and the bounds remedy (box manifold vs Ceres' own bounds).
// Run: build/bin/icarus_fit_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "fit/solve.hpp"
#include "fit/sweep.hpp"
#include "sim/config/loader.hpp"

using namespace icarus;

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }


// The whole fit: simulations, fit overhead (everything that is not a simulation:
// residual assembly, Ceres, the SVD is not included) and the result.
void BM_JointSledFit(benchmark::State& state) {
  fit::FitSpec spec = fit::load_fit_spec(src("configs/fits/sled-joint.yaml"));
  spec.optimizer.threads = static_cast<int>(state.range(0));
  const auto tests = fit::load_tests(spec);
  long sims = 0;
  double cost = 0, iters = 0, sim_s = 0, wall = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const fit::FitRun run = fit::run_fit(spec, tests, fit::Progress());
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sims = run.problem->simulations();
    cost = run.result.final_cost;
    iters = run.result.iterations;
    sim_s = run.problem->simulation_seconds();
  }
  // overhead: the fit's CPU time beyond the simulations (and their sensor models),
  // on one thread the wall time minus the simulation time
  state.counters["simulations"] = static_cast<double>(sims);
  state.counters["iterations"] = iters;
  state.counters["final_cost"] = cost;
  state.counters["ms_per_sim"] = sim_s / static_cast<double>(sims) * 1e3;
  state.counters["sim_cpu_s"] = sim_s;
  if (state.range(0) == 1) state.counters["overhead_s"] = wall - sim_s;
}
BENCHMARK(BM_JointSledFit)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// One Jacobian of the joint problem (8 columns x 3 tests x 2 sides = 48 runs).
void BM_JacobianThreads(benchmark::State& state) {
  const fit::FitSpec spec = fit::load_fit_spec(src("configs/fits/sled-joint.yaml"));
  const auto tests = fit::load_tests(spec);
  const fit::FitProblem p(spec, tests);
  std::vector<double> z = p.initial_z(), r(static_cast<std::size_t>(p.num_residuals()));
  p.residuals(z.data(), r.data(), 1);
  std::vector<double> J(r.size() * static_cast<std::size_t>(p.num_params()));
  for (auto _ : state) {
    p.jacobian(z.data(), r.data(), J.data(), static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_JacobianThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The bounds remedy: Ceres' own bounds run a projected line search on every step
// (extra cost evaluations); the box manifold clamps the step instead.
void BM_Bounds(benchmark::State& state) {
  const fit::FitSpec spec = fit::load_fit_spec(src("configs/fits/sled-300kt-catapult.yaml"));
  const auto tests = fit::load_tests(spec);
  const auto mode = state.range(0) == 0 ? fit::BoundsMode::box_manifold : fit::BoundsMode::ceres_bounds;
  fit::SolveResult res;
  long sims = 0;
  for (auto _ : state) {
    const fit::FitProblem p(spec, tests);
    res = fit::solve_ceres(p, p.initial_z(), fit::Method::levenberg_marquardt, 2, fit::Progress(), mode);
    sims = p.simulations();
  }
  state.SetLabel(state.range(0) == 0 ? "box manifold" : "ceres bounds");
  state.counters["cost_evaluations"] = res.cost_evaluations;
  state.counters["line_search_steps"] = res.line_search_steps;
  state.counters["iterations"] = res.iterations;
  state.counters["simulations"] = static_cast<double>(sims);
  state.counters["final_cost"] = res.final_cost;
}
BENCHMARK(BM_Bounds)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Issue 32: the cost of an envelope. A sweep spec in the temp folder (load_sweep_spec
// reads a file): the bundled validated seat at `axes`, with `extra` after them.
fit::SweepSpec bench_sweep(const std::string& name, const std::string& axes, const std::string& extra) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("icarus_bench_sweep_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << "schema: icarus-sweep/1\ncase: " << src("configs/cases/flight-300kt-5000ft.yaml")
                   << "\nparams: " << src("configs/validated/seu3a-escape") << "\naxes:\n" << axes << extra;
  fit::SweepSpec s = fit::load_sweep_spec(p.string());
  std::filesystem::remove(p);
  return s;
}

// Monte Carlo samples of the 300 KEAS / 5,000 ft point (events and summary only), 64 an
// iteration (and the nominal run) on 1 or 2 threads: samples per second. The issue's
// 10,000 sequences in 2 minutes on 2 cores need 83 a second. Second argument 1: each run
// a full sequence as TR-3098's, catapult to full inflation (the bundled sweeps'
// end_after_full_inflation_s: 1, full inflation at 3.1 s); 0: every run on to 12 s of
// descent under the canopy as well.
void BM_SweepMonteCarloSamples(benchmark::State& state) {
  const bool to_full_inflation = state.range(1) == 1;
  const fit::SweepSpec s = bench_sweep("mc", "  speed_keas: [300]\n  altitude_ft: [5000]\n",
                                       std::string("monte_carlo: {samples: 64, seed: 1}\nend_time_s: 12\n") +
                                           (to_full_inflation ? "end_after_full_inflation_s: 1\n" : ""));
  for (auto _ : state) benchmark::DoNotOptimize(fit::run_sweep(s, static_cast<int>(state.range(0))));
  state.SetLabel(to_full_inflation ? "to full inflation + 1 s" : "to 12 s");
  state.counters["samples_per_s"] = benchmark::Counter(65.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SweepMonteCarloSamples)
    ->Args({1, 1})->Args({2, 1})->Args({1, 0})->Args({2, 0})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// One minimum-safe-altitude search (250 KEAS sinking at 60 ft/s, clearance 50 ft, bracket
// 10-3,000 ft to 10 ft): its runs and its time.
void BM_MinimumSafeAltitudeSearch(benchmark::State& state) {
  const fit::SweepSpec s = bench_sweep("msa", "  speed_keas: [250]\n  sink_rate_ft_s: [60]\n",
                                       "minimum_safe_altitude: {clearance_ft: 50, altitude_ft: [10, 3000], "
                                       "tolerance_ft: 10}\nend_time_s: 12\n");
  int runs = 0;
  for (auto _ : state) runs = fit::run_sweep(s, 1).front().runs;
  state.counters["runs_per_search"] = runs;
}
BENCHMARK(BM_MinimumSafeAltitudeSearch)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
