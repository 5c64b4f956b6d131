// Fit report generation for the size the issue asks to stay usable: one test of 20
// channels x 20,000 samples (a 200 Hz record of 100 s), 10 parameters. Times reading
// the folder's files (residuals.csv parsing included) and building report.html,
// report.md and the SVGs; reports the page's size.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reports/report.hpp"

namespace {

std::vector<std::pair<std::string, std::string>> big_fit_folder(int channels, int samples) {
  using nlohmann::json;
  json fit = {{"schema", "icarus-fit-result/1"}, {"spec", "bench"}};
  json params = json::array(), corr = json::array();
  for (int i = 0; i < 10; ++i) {
    params.push_back({{"id", fmt::format("p{}", i)}, {"unit", "-"}, {"initial", 1.0}, {"nominal", 1.0},
                      {"estimate", 1.01}, {"std_error", 0.001}, {"ci95", {1.008, 1.012}}, {"lower", 0.5},
                      {"upper", 1.5}, {"at_bound", false}, {"test", nullptr}});
    json row = json::array();
    for (int j = 0; j < 10; ++j) row.push_back(i == j ? 1.0 : 0.1);
    corr.push_back(row);
  }
  fit["parameters"] = params;
  fit["correlation"] = corr;
  fit["uncertainty"] = {{"s2", 1.0}, {"dof", channels * samples - 10}, {"n_residuals", channels * samples},
                        {"flags", json::array()}, {"null_directions", json::array()}};
  fit["result"] = {{"initial_cost", 1e6}, {"final_cost", 2e5}, {"usable", true}, {"simulations", 100},
                   {"wall_time_s", 10.0}, {"termination", "bench"}, {"iterations", 10}};
  fit["events"] = json::array({{{"test", "big"}, {"event", "line_stretch"}, {"used", true}, {"t_record", 2.0},
                                {"sigma", 0.01}, {"t_sim", 2.001}, {"dt", 0.001}}});
  fit["cost_history"] = json::array();
  for (int i = 0; i < 10; ++i) fit["cost_history"].push_back({{"stage", "lm"}, {"iteration", i}, {"cost", 1e6 / (i + 1)}});
  json chans = json::array();
  std::string csv = "t[s],channel,unit,measured,model_initial,model,whitened_residual,used\n";
  csv.reserve(static_cast<std::size_t>(channels) * samples * 70);
  for (int c = 0; c < channels; ++c) {
    chans.push_back({{"channel", fmt::format("ch{}", c)}, {"unit", "g"}, {"n", samples}, {"sigma", 0.1},
                     {"rms", 0.1}, {"rms_over_sigma", 1.0}});
    for (int i = 0; i < samples; ++i) {
      const double t = 0.005 * i, m = std::sin(0.7 * t + c) * 5.0, noise = 0.1 * std::sin(12345.678 * i + c);
      csv += fmt::format("{:.9f},ch{},g,{:.10g},{:.10g},{:.10g},{:.6g},{}\n", t, c, m + noise, 1.1 * m, m, noise / 0.1,
                         t < 90 ? 1 : 0);
    }
  }
  fit["tests"] = json::array({{{"id", "big"}, {"record", "big"}, {"case", "big.yaml"}, {"time_zero_s", 0.0},
                               {"time_offset_s", 0.0}, {"channels", chans}}});
  return {{"fit.json", fit.dump(2)}, {"big/residuals.csv", csv}, {"big/events.csv", "event,t[s]\nline_stretch,2.001\n"}};
}

void BM_Report_20Channels20kSamples(benchmark::State& state) {
  const auto files = big_fit_folder(20, 20000);
  std::size_t html = 0, svg = 0;
  for (auto _ : state) {
    const auto folder = icarus::reports::load_fit_folder(icarus::reports::list_reader(files), "bench");
    const auto r = icarus::reports::build_report(folder);
    html = r.html.size();
    svg = 0;
    for (const auto& p : r.plots) svg += p.second.size();
    benchmark::DoNotOptimize(r);
  }
  // ICARUS_REPORT_BENCH_HTML=FILE keeps the page, to open it in a browser
  if (const char* keep = std::getenv("ICARUS_REPORT_BENCH_HTML")) {
    const auto folder = icarus::reports::load_fit_folder(icarus::reports::list_reader(files), "bench");
    std::ofstream(keep, std::ios::binary) << icarus::reports::build_report(folder).html;
  }
  state.counters["html_MB"] = static_cast<double>(html) / 1e6;
  state.counters["svg_MB"] = static_cast<double>(svg) / 1e6;
}
BENCHMARK(BM_Report_20Channels20kSamples)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
