// Simulator benchmarks (issue "Simulator I"): right-hand side on the rails and a
// whole run from handle pull to 1.5 s. Run: build/bin/icarus_bench
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>

#include "sim/config/loader.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/components/assembly.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/word.hpp"
#include "sim/simulate.hpp"
#include "app/output.hpp"

#include <fmt/format.h>

using namespace icarus;

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }

// Runs a seat system case to t_end and gives `dyn` its units' stages as they ended; the
// state to evaluate from is the trajectory's.
Trajectory run_and_restore(const Model& m, const ParameterSet& p, double t_end_s, SeatManDynamics& dyn) {
  SimOptions o;
  o.record = false;
  o.end_time_s = t_end_s;
  o.at_end = [&dyn](const Assembly& a) {
    for (const EjectionSeatComponent* seat : a.parts<const EjectionSeatComponent>()) dyn.restore_stages(seat->dynamics());
  };
  return simulate(m, p, o);
}

// Right-hand side at a state on the rails of the 300 kt sled case (catapult
// thrusting, four slider blocks engaged, partial-exposure aerodynamics, friction).
void BM_RhsOnRails(benchmark::State& state) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const ParameterSet p = m.nominal();
  SeatManDynamics dyn(m, p);
  const Trajectory t = run_and_restore(m, p, 0.09, dyn);  // on the rails: blocks 1 and 4 have left them by 0.09 s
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
// Simulator II: the busiest phase is canopy extraction (phase 1): seat/man, drogue chute,
// WORD, recovery chute, three lines. flight-300kt-5000ft at 1.60 s is in it (1.30 s before docs P-17's longer intermediate delay, 1.25 s before the rockets fired after catapult separation, docs P-9). The
// drogue, the WORD and the recovery chute are components of their own, so this is the
// whole assembly's right-hand side (its three passes: the carrier, the seat's sequence,
// the drogue, the WORD, the chute; the man and the seat alone idle in the seat), with
// the stages a run left there.
void BM_RhsBusiestPhase(benchmark::State& state) {
  const Model m = config::load_case(src("configs/cases/flight-300kt-5000ft.yaml"));
  const ParameterSet p = m.nominal();
  const Environment env{m.settings.atmosphere, m.settings.wind_efcs_ft_s, m.settings.terrain_elevation_ft, &m.carrier,
                        &m.settings};
  const std::unique_ptr<Assembly> a = make_assembly(m, p, env);
  SimOptions o;
  o.record = false;
  o.end_time_s = 1.60;
  o.at_end = [&a](const Assembly& run) { a->take_stages_of(run); };
  std::vector<double> y = simulate(m, p, o).state_at_end, dy(y.size());
  // the seat's parts, under its name (a seat system run alone: "")
  const auto* chute = a->part<const RecoveryChuteComponent>("");
  const auto* drogue = a->part<const DrogueComponent>("");
  const auto* word = a->part<const WordComponent>("");
  if (!chute || !drogue || !word) {
    state.SkipWithError("flight-300kt-5000ft has no recovery chute, drogue or WORD");
    return;
  }
  if (chute->stage() != RecoveryChuteComponent::Stage::extraction ||
      word->stage() != WordComponent::Stage::burning || drogue->stage() != DrogueComponent::Stage::chute)
    state.SkipWithError("flight-300kt-5000ft at 1.60 s is no longer in canopy extraction");
  for (auto _ : state) {
    a->derivatives(1.60, y.data(), dy.data());
    benchmark::DoNotOptimize(dy.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_RhsBusiestPhase);

// Handle pull to 2 s after full_inflation, with output rows at the case's rate
// (zero-zero: 1 kHz). Peak resident memory of the process is reported as a counter.
void run_to_full_inflation(benchmark::State& state, const char* file, bool record = true, double tol = 0) {
  Model m = config::load_case(src(file));
  if (tol > 0) m.settings.step.rtol = m.settings.step.atol = tol;
  m.settings.end_event = "full_inflation";
  m.settings.end_delay_s = 2.0;
  m.settings.output_rate_hz = 1000;
  const ParameterSet p = m.nominal();
  long rows = 0;
  SimOptions o;
  o.record = record;
  long rhs = 0, rejected = 0, accepted = 0;
  for (auto _ : state) {
    Trajectory t = simulate(m, p, o);
    rows = static_cast<long>(t.rows());
    rhs = t.stats.rhs_evaluations;
    rejected = t.stats.steps_rejected;
    accepted = t.stats.steps_accepted;
    benchmark::DoNotOptimize(t.data.data());
  }
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["rhs_evals"] = static_cast<double>(rhs);
  state.counters["steps"] = static_cast<double>(accepted);
  state.counters["rejected"] = static_cast<double>(rejected);
  state.counters["peak_rss_MB"] = static_cast<double>(ru.ru_maxrss) / 1024.0;
}
void BM_ToFullInflationPlus2s_ZeroZero(benchmark::State& s) { run_to_full_inflation(s, "configs/cases/zero-zero.yaml"); }
void BM_ToFullInflationPlus2s_Flight300(benchmark::State& s) { run_to_full_inflation(s, "configs/cases/flight-300kt-5000ft.yaml"); }
void BM_ToFullInflationPlus2s_ZeroZero_NoRows(benchmark::State& s) {
  run_to_full_inflation(s, "configs/cases/zero-zero.yaml", false);
}
BENCHMARK(BM_ToFullInflationPlus2s_ZeroZero)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ToFullInflationPlus2s_ZeroZero_NoRows)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ToFullInflationPlus2s_Flight300)->Unit(benchmark::kMillisecond);
// The same at rtol = atol = 1e-9 (the default before Simulator II's time target) and 1e-10.
void BM_ToFullInflationPlus2s_ZeroZero_Tol(benchmark::State& s) {
  run_to_full_inflation(s, "configs/cases/zero-zero.yaml", true, std::pow(10.0, -static_cast<double>(s.range(0))));
}
BENCHMARK(BM_ToFullInflationPlus2s_ZeroZero_Tol)->Arg(9)->Arg(10)->Unit(benchmark::kMillisecond);

// Systems of components (sim/components/): the drop test of a payload under a C-9
// to 10 s, and two crew side by side from handle pull to 1.5 s (twice one seat's
// work, each seat in its own slices: the assembly's cost over two plain seat runs).
void BM_Components_DropTestC9_10s(benchmark::State& state) {
  const Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
  SimOptions o;
  o.end_time_s = 10.0;
  long rhs = 0;
  for (auto _ : state) {
    Trajectory t = simulate(m, m.nominal(), o);
    rhs = t.stats.rhs_evaluations;
    benchmark::DoNotOptimize(t.data.data());
  }
  state.counters["rhs_evals"] = static_cast<double>(rhs);
}
BENCHMARK(BM_Components_DropTestC9_10s)->Unit(benchmark::kMillisecond);
void BM_Components_TwoCrewTo1p5s(benchmark::State& s) { run_case(s, "configs/cases/two-crew-250kt.yaml", true); }
BENCHMARK(BM_Components_TwoCrewTo1p5s)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_HandlePullTo1p5s_Sled300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HandlePullTo1p5s_Flight250)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HandlePullTo1p5s_ZeroZero)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HandlePullTo1p5s_Sled300_NoRows)->Unit(benchmark::kMillisecond);

// trajectory.csv of the longest bundled case (flight-200kt-20000ft: 40,001 rows of 134
// columns, 38 MB), against the fmt "{:.10g}" writer it replaced (issue 31: at least 3x
// faster, the same bytes; tests/test_output.cpp checks the bytes).
const Trajectory& flight200_trajectory() {
  static const Trajectory t = [] {
    const Model m = config::load_case(src("configs/cases/flight-200kt-20000ft.yaml"));
    return simulate(m, m.nominal());
  }();
  return t;
}
void BM_TrajectoryCsv_Flight200(benchmark::State& state) {
  const Trajectory& t = flight200_trajectory();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = io::trajectory_csv(t);
    bytes = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes) * state.iterations());
}
BENCHMARK(BM_TrajectoryCsv_Flight200)->Unit(benchmark::kMillisecond);
void BM_TrajectoryCsv_Flight200_FmtBaseline(benchmark::State& state) {
  const Trajectory& t = flight200_trajectory();
  const std::size_t nc = t.channels.size();
  std::size_t bytes = 0;
  for (auto _ : state) {
    fmt::memory_buffer buf;
    for (std::size_t r = 0; r < t.rows(); ++r)
      for (std::size_t c = 0; c < nc; ++c) {
        if (c) buf.push_back(',');
        const double v = t.data[r * nc + c];
        if (!std::isnan(v)) fmt::format_to(std::back_inserter(buf), "{:.10g}", v == 0.0 ? 0.0 : v);
        if (c + 1 == nc) buf.push_back('\n');
      }
    bytes = buf.size();
    benchmark::DoNotOptimize(buf.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes) * state.iterations());
}
BENCHMARK(BM_TrajectoryCsv_Flight200_FmtBaseline)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
