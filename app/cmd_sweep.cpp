// icarus sweep: an escape envelope from a (validated) model (fit/sweep.*; docs/envelope.md).
#include <unistd.h>

#include <chrono>
#include <fmt/format.h>
#include <iostream>

#include "app/commands.hpp"
#include "fit/files.hpp"
#include "fit/sweep.hpp"
#include "sim/config/yaml_reader.hpp"

namespace icarus::app {

namespace {
struct SweepArgs {
  std::string spec, out;
  int threads = 0;
  int monte_carlo = 0;           // --monte-carlo N: samples per point (over the spec's)
  std::uint64_t seed = 0;
  bool seed_given = false;
  bool quiet = false, progress = false;
};

int run_sweep_cmd(const SweepArgs& a) {
  fit::SweepSpec spec;
  try {
    spec = fit::load_sweep_spec(a.spec);
  } catch (const config::ConfigException& e) {
    std::cerr << e.errors().format() << fmt::format("icarus: {} error(s) in {}\n", e.errors().size(), a.spec);
    return exit_bad_input;
  }
  if (a.monte_carlo > 0 || a.seed_given) {
    if (spec.minimum_safe_altitude) {
      std::cerr << fmt::format("icarus: sweep {}: --monte-carlo with a minimum-safe-altitude search is not built yet\n",
                               a.spec);
      return exit_bad_input;
    }
    if (!spec.monte_carlo) {
      if (a.monte_carlo <= 0) {
        std::cerr << fmt::format("icarus: sweep {}: --seed without --monte-carlo N (and no monte_carlo: block)\n", a.spec);
        return exit_bad_input;
      }
      spec.monte_carlo = fit::SweepSpec::MonteCarlo{};
      spec.monte_carlo->covariance = !spec.params_dir.empty();  // the validated case's, when it has one
    }
    if (a.monte_carlo > 0) spec.monte_carlo->samples = a.monte_carlo;
    if (a.seed_given) spec.monte_carlo->seed = a.seed;
  }
  const std::string out = a.out.empty() ? "out/sweep-" + spec.name : a.out;
  std::optional<fit::OutputTarget> target = claim_output(out, "sweep");
  if (!target) return exit_bad_input;
  const bool progress = !a.quiet && (a.progress || ::isatty(STDERR_FILENO));
  const auto t0 = std::chrono::steady_clock::now();
  if (progress)
    std::cerr << fmt::format("sweep {}: {} points of {}{}\n", spec.name, spec.point_count(), spec.case_path,
                             spec.minimum_safe_altitude ? " (a minimum-safe-altitude search each)" : "");
  std::vector<fit::SweepRow> rows;
  try {
    rows = fit::run_sweep(spec, a.threads, [&](int done, int n, const fit::SweepRow& r) {
      if (!progress) return;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::string at;
      for (std::size_t k = 0; k < spec.axes.size(); ++k)
        at += fmt::format("{}{} {:g}", k ? ", " : "", spec.axes[k].key, r.coords[k]);
      std::string what = !r.ok ? "FAILED: " + r.reason.substr(0, 60)
                         : std::isfinite(r.full_inflation_height_ft)
                             ? fmt::format("full at {:.2f} s, {:.0f} ft above terrain", r.t_full_inflation_s,
                                           r.full_inflation_height_ft)
                             : std::string("no full inflation");
      if (spec.minimum_safe_altitude)
        what = std::isfinite(r.minimum_safe_altitude_ft)
                   ? fmt::format("minimum safe altitude {:.0f} ft ({} runs)", r.minimum_safe_altitude_ft, r.runs)
                   : r.msa_note;
      std::cerr << fmt::format("  {:>4}/{} {}: {}  [{:.0f} s, ETA {:.0f} s]\n", done, n, at, what, s,
                               s / done * (n - done));
    });
  } catch (const std::exception& e) {  // the base case or the validated values unreadable
    std::cerr << fmt::format("icarus: sweep {}: {}\n", a.spec, e.what());
    return exit_bad_input;
  }
  try {
    target->publish({{"sweep.csv", fit::sweep_csv(spec, rows)}, {"sweep.json", fit::sweep_json(spec, rows).dump(2) + "\n"}});
  } catch (const fit::OutputError& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (!a.quiet) {
    int failed = 0;
    for (const auto& r : rows) failed += r.ok ? 0 : 1;
    std::cout << fmt::format("sweep {}: {} points, {} failed; wrote {}/sweep.csv, sweep.json\n", spec.name, rows.size(),
                             failed, out);
  }
  return exit_ok;
}
}  // namespace

Runner add_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* c = app.add_subcommand("sweep", "Run a case over a grid of flight conditions (an escape envelope); write sweep.csv");
  c->add_option("SWEEP", a->spec, "sweep specification (schema icarus-sweep/1; docs/envelope.md)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", a->out, "output folder (default: out/sweep-<name>), replaced atomically")->check(output_folder);
  c->add_option("--threads", a->threads, "points run in parallel on this many threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  c->add_option("--monte-carlo", a->monte_carlo,
                "N samples per point: the validated case's parameters drawn from its covariance, with the spec's "
                "dispersions (docs/envelope.md)")
      ->check(CLI::Range(1, 1000000));
  c->add_option("--seed", a->seed, "the Monte Carlo's seed (sample i of point j draws from (seed, j, i) alone)")->check(seed_number)
      ->each([a](const std::string&) { a->seed_given = true; });
  c->add_flag("--progress", a->progress, "print a line per finished point even when stderr is not a terminal");
  c->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  c->footer("Example:\n  icarus sweep configs/sweeps/small.yaml -o out/sweep-small\n"
            "  icarus sweep configs/sweeps/seu3a-envelope.yaml --threads 2\n"
            "  icarus sweep configs/sweeps/monte-carlo.yaml --monte-carlo 200 --seed 7\n"
            "A point whose run fails is a row with its reason, not an abort.\n"
            "Exit status: 0 the sweep ran (failed points included), 2 bad input.");
  return [a]() { return run_sweep_cmd(*a); };
}

}  // namespace icarus::app
