// Simulator benchmarks (issue "Simulator I"): right-hand side on the rails and a
// whole run from handle pull to 1.5 s. Run: build/bin/icarus_bench
#include <benchmark/benchmark.h>

#include "sim/config/loader.hpp"
#include "sim/dynamics.hpp"
#include "sim/simulate.hpp"

using namespace icarus;

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }

// Right-hand side at a state on the rails of the 300 kt sled case (catapult
// thrusting, four slider blocks engaged, partial-exposure aerodynamics, friction).
void BM_RhsOnRails(benchmark::State& state) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  SimOptions o;
  o.record = false;
  o.end_time_s = 0.09;
  const Trajectory t = simulate(m, p, o);
  SeatManDynamics dyn(m, p);
  dyn.phase.locked = false;
  dyn.phase.catapult_on = true;
  dyn.phase.engaged = 0x3Fu & ~0x09u;  // blocks 1 and 4 have left the rails by 0.09 s
  std::vector<double> y = t.state_at_end, dy(y.size());
  double tt = 0.09;
  for (auto _ : state) {
    dyn(tt, y.data(), dy.data());
    benchmark::DoNotOptimize(dy.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RhsOnRails);

void run_case(benchmark::State& state, const char* file, bool record) {
  const Model m = config::load_case(src(file));
  const ParameterSet p = m.nominal();
  SimOptions o;
  o.record = record;
  o.end_time_s = 1.5;  // handle pull to 1.5 s (Simulator I target)
  long rhs = 0;
  for (auto _ : state) {
    Trajectory t = simulate(m, p, o);
    rhs = t.stats.rhs_evaluations;
    benchmark::DoNotOptimize(t.events.data());
  }
  state.counters["rhs_evals"] = static_cast<double>(rhs);
}
// Handle pull to 1.5 s with 1 kHz output rows (what `icarus sim` does).
void BM_HandlePullTo1p5s_Sled300(benchmark::State& s) { run_case(s, "configs/cases/sled-300kt.yaml", true); }
void BM_HandlePullTo1p5s_Flight250(benchmark::State& s) { run_case(s, "configs/cases/flight-250kt-10000ft.yaml", true); }
void BM_HandlePullTo1p5s_ZeroZero(benchmark::State& s) { run_case(s, "configs/cases/zero-zero.yaml", true); }
// The same without output rows (what a fit needs: events and summary).
void BM_HandlePullTo1p5s_Sled300_NoRows(benchmark::State& s) { run_case(s, "configs/cases/sled-300kt.yaml", false); }
BENCHMARK(BM_HandlePullTo1p5s_Sled300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HandlePullTo1p5s_Flight250)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HandlePullTo1p5s_ZeroZero)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HandlePullTo1p5s_Sled300_NoRows)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
