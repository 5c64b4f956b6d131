// icarus sweep: an escape envelope from a (validated) model (fit/sweep.*; docs/envelope.md).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

#include "app/commands.hpp"
#include "app/fit_report.hpp"
#include "app/mpi.hpp"
#include "app/sweep_charts.hpp"
#include "fit/files.hpp"
#include "fit/sweep.hpp"
#include "sim/config/loader.hpp"
#include "sim/config/yaml_reader.hpp"

namespace icarus::app {

namespace {
namespace fs = std::filesystem;

// The files a sweep's result depends on, each with its hash: a shard records them and the
// merge refuses shards made from other inputs (or another binary's spec reading).
nlohmann::json sweep_inputs(const fit::SweepSpec& spec, const std::string& spec_path) {
  std::vector<std::string> files = {spec_path, spec.case_path};
  try {
    const Model m = config::load_case(spec.case_path);
    if (!m.system_file.empty()) files.push_back(m.system_file);
  } catch (const std::exception&) {
  }
  if (!spec.params_dir.empty()) files.push_back(fit::parameter_set_file(spec.params_dir));
  if (spec.monte_carlo && !spec.monte_carlo->population_path.empty()) files.push_back(spec.monte_carlo->population_path);
  nlohmann::json j = nlohmann::json::array();
  for (const auto& f : files) {
    // (a name that is not UTF-8 cannot go into JSON as it is: its bytes escaped, as \xFF;
    // it aborted a shard after all its work, issue 33)
    std::string name = fs::path(f).filename().string();
    if (!json_text(name)) {
      std::string escaped;
      for (unsigned char c : name)
        escaped += c < 0x80 && c != '\\' ? std::string(1, static_cast<char>(c)) : fmt::format("\\x{:02X}", c);
      name = escaped;
    }
    j.push_back({{"file", name}, {"hash", file_hash(f)}});
  }
  return j;
}

// What the command line changed in the spec's Monte Carlo (--monte-carlo N, --seed S): a
// shard keeps it, and the merge applies it, so that both describe the same sweep.
nlohmann::json monte_carlo_settings(const fit::SweepSpec& spec) {
  if (!spec.monte_carlo) return nullptr;
  return {{"samples", spec.monte_carlo->samples},
          {"seed", spec.monte_carlo->seed},
          {"covariance", spec.monte_carlo->covariance},
          {"until_ci", spec.monte_carlo->until_ci ? nlohmann::json(spec.monte_carlo->until_ci->text) : nlohmann::json(nullptr)}};
}

// What a sweep (or a merge of its shards) publishes: the table, its JSON and the charts.
std::vector<std::pair<std::string, std::string>> sweep_files(const fit::SweepSpec& spec,
                                                             const std::vector<fit::SweepRow>& rows) {
  std::vector<std::pair<std::string, std::string>> files = {
      {"sweep.csv", fit::sweep_csv(spec, rows)}, {"sweep.json", fit::sweep_json(spec, rows).dump(2) + "\n"}};
  for (auto& [name, text] : sweep_charts(spec, rows)) files.push_back({"plots/" + name, std::move(text)});
  return files;
}

struct SweepArgs {
  std::string spec, out;
  std::string shard;  // "I/N": run shard I of N, write shard.json
  int threads = 0;
  int monte_carlo = 0;           // --monte-carlo N: samples per point (over the spec's)
  std::string until_ci;          // --until-ci P(complete)=W: stop a point's sampling (N the cap)
  std::uint64_t seed = 0;
  bool seed_given = false;
  bool quiet = false, progress = false;
  bool mpi = false;  // --mpi: the points split over the ranks of mpirun, rank 0 writes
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
  if (!a.until_ci.empty()) {
    if (!spec.monte_carlo) {
      std::cerr << fmt::format("icarus: sweep {}: --until-ci without --monte-carlo N (the cap; and no monte_carlo: block)\n",
                               a.spec);
      return exit_bad_input;
    }
    std::string why;
    spec.monte_carlo->until_ci = fit::parse_until_ci(a.until_ci, &why);
    if (!spec.monte_carlo->until_ci) {
      std::cerr << fmt::format("icarus: sweep: --until-ci {}: {}\n", a.until_ci, why);
      return exit_bad_input;
    }
  }
  fit::SweepShard shard;
  if (!a.shard.empty()) {
    int i = -1, n = 0;
    char slash = 0, extra = 0;
    std::istringstream in(a.shard);
    if (!(in >> i >> slash >> n) || slash != '/' || (in >> extra) || n < 1 || i < 0 || i >= n || n > 100000) {
      std::cerr << fmt::format("icarus: sweep: --shard {}: expected I/N with 0 <= I < N (shard I of N, from 0)\n", a.shard);
      return exit_bad_input;
    }
    shard = {i, n};
  }
  // --mpi (issue 32): rank r of K runs shard r of K; rank 0 alone claims the output and
  // writes the merged result (MPI is initialized from here to the end of the command)
  std::optional<mpi::World> world;
  if (a.mpi) {
    if (!a.shard.empty()) {
      std::cerr << "icarus: sweep: --mpi and --shard: the ranks are the shards (give one or the other)\n";
      return exit_bad_input;
    }
    try {
      world.emplace();
    } catch (const std::runtime_error& e) {
      std::cerr << fmt::format("icarus: sweep: --mpi: {}\n", e.what());
      return exit_bad_input;
    }
    if (world->size() > 1) shard = {world->rank(), world->size()};
  }
  const bool root = !world || world->root();
  const std::string out = a.out.empty() ? (a.shard.empty() ? "out/sweep-" + spec.name
                                                            : fmt::format("out/sweep-{}-shard-{}-of-{}", spec.name,
                                                                          shard.index, shard.count))
                                        : a.out;
  std::optional<fit::OutputTarget> target;
  if (root) target = claim_output(out, "sweep");
  if (!(world ? world->broadcast(target.has_value()) : target.has_value())) return exit_bad_input;
  const bool progress = root && !a.quiet && (a.progress || ::isatty(STDERR_FILENO));
  const auto t0 = std::chrono::steady_clock::now();
  if (progress)
    std::cerr << fmt::format("sweep {}: {} points of {}{}{}\n", spec.name, spec.point_count(), spec.case_path,
                             spec.minimum_safe_altitude ? " (a minimum-safe-altitude search each)" : "",
                             a.shard.empty() ? (world && world->size() > 1
                                                    ? fmt::format("; over {} MPI ranks, this is rank 0's", world->size())
                                                    : "")
                                             : fmt::format("; shard {} of {}", shard.index, shard.count));
  std::vector<fit::SweepRow> rows;
  std::string failure;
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
    }, shard);
  } catch (const std::exception& e) {  // the base case or the validated values unreadable
    failure = e.what();
  }
  if (world && world->size() > 1) {
    // every rank's rows (or its failure) to rank 0, which fills the points of the others
    nlohmann::json mine = nlohmann::json::array();
    if (failure.empty())
      for (std::size_t p = 0; p < rows.size(); ++p)
        if (shard.has(static_cast<int>(p))) mine.push_back({{"point", p}, {"row", fit::sweep_row_json(rows[p])}});
    const std::vector<std::string> all = world->gather(failure.empty() ? mine.dump() : "E" + failure);
    if (!root) return failure.empty() ? exit_ok : exit_bad_input;
    for (std::size_t r = 1; r < all.size() && failure.empty(); ++r) {
      if (!all[r].empty() && all[r][0] == 'E') {
        failure = fmt::format("rank {}: {}", r, all[r].substr(1));
        break;
      }
      for (const auto& e : nlohmann::json::parse(all[r]))
        rows.at(e.at("point").get<std::size_t>()) = fit::sweep_row_from_json(e.at("row"));
    }
  }
  if (!failure.empty()) {
    std::cerr << fmt::format("icarus: sweep {}: {}\n", a.spec, failure);
    return exit_bad_input;
  }
  if (world && world->size() > 1) shard = {};  // rank 0 now holds every point
  try {
    if (!a.shard.empty()) {
      // shard.json: this shard's rows, exactly, for `icarus sweep-merge`
      nlohmann::json j = {{"schema", "icarus-sweep-shard/1"},
                          {"name", spec.name},
                          {"inputs", sweep_inputs(spec, a.spec)},
                          {"monte_carlo", monte_carlo_settings(spec)},
                          {"shard", {{"index", shard.index}, {"count", shard.count}}},
                          {"points", spec.point_count()},
                          {"rows", nlohmann::json::array()}};
      for (std::size_t p = 0; p < rows.size(); ++p)
        if (shard.has(static_cast<int>(p))) j["rows"].push_back({{"point", p}, {"row", fit::sweep_row_json(rows[p])}});
      target->publish({{"shard.json", j.dump(1) + "\n"}});
    } else {
      target->publish(sweep_files(spec, rows));
    }
  } catch (const fit::OutputError& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (!a.quiet) {
    int failed = 0, mine = 0;
    for (std::size_t p = 0; p < rows.size(); ++p)
      if (shard.has(static_cast<int>(p))) ++mine, failed += rows[p].ok ? 0 : 1;
    if (a.shard.empty())
      std::cout << fmt::format("sweep {}: {} points, {} failed; wrote {}/sweep.csv, sweep.json, plots/\n", spec.name,
                               rows.size(), failed, out);
    else
      std::cout << fmt::format("sweep {}: shard {} of {}: {} of {} points, {} failed; wrote {}/shard.json (merge with "
                               "icarus sweep-merge)\n",
                               spec.name, shard.index, shard.count, mine, rows.size(), failed, out);
  }
  return exit_ok;
}

struct MergeArgs {
  std::string spec, out;
  std::vector<std::string> shards;
  bool quiet = false;
};

int run_sweep_merge_cmd(const MergeArgs& a) {
  fit::SweepSpec spec;
  try {
    spec = fit::load_sweep_spec(a.spec);
  } catch (const config::ConfigException& e) {
    std::cerr << e.errors().format() << fmt::format("icarus: {} error(s) in {}\n", e.errors().size(), a.spec);
    return exit_bad_input;
  }
  const std::size_t n = spec.point_count();
  std::vector<std::optional<fit::SweepRow>> rows(n);
  std::optional<int> count;
  std::set<int> seen_shards;
  nlohmann::json mc_settings;
  bool first = true;
  for (const auto& dir : a.shards) {
    const std::string file = (fs::path(dir) / "shard.json").string();
    auto bad = [&](const std::string& why) {
      std::cerr << fmt::format("icarus: sweep-merge: {}: {}\n", file, why);
      return exit_bad_input;
    };
    std::ifstream in(file, std::ios::binary);
    if (!in) return bad("cannot be read (a folder written by icarus sweep --shard I/N holds it)");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      return bad(fmt::format("not JSON ({})", e.what()));
    }
    try {
      if (j.value("schema", "") != "icarus-sweep-shard/1") return bad("not a sweep shard (schema icarus-sweep-shard/1)");
      if (j.at("name").get<std::string>() != spec.name)
        return bad(fmt::format("a shard of sweep '{}', not of '{}' ({})", j.at("name").get<std::string>(), spec.name, a.spec));
      if (j.at("inputs") != sweep_inputs(spec, a.spec))
        return bad(fmt::format("made from other inputs than {} now reads (its inputs: {}; now: {})", a.spec,
                               j.at("inputs").dump(), sweep_inputs(spec, a.spec).dump()));
      if (j.at("points").get<std::size_t>() != n) return bad(fmt::format("{} points, the spec has {}", j.at("points").dump(), n));
      const int idx = j.at("shard").at("index").get<int>(), cnt = j.at("shard").at("count").get<int>();
      if (count && cnt != *count) return bad(fmt::format("shard {} of {}, the others are of {}", idx, cnt, *count));
      count = cnt;
      if (!seen_shards.insert(idx).second) return bad(fmt::format("shard {} of {} is given twice", idx, cnt));
      if (first) mc_settings = j.at("monte_carlo");
      else if (j.at("monte_carlo") != mc_settings)
        return bad(fmt::format("its Monte Carlo ({}) is not the other shards' ({}): made with other --monte-carlo or --seed",
                               j.at("monte_carlo").dump(), mc_settings.dump()));
      first = false;
      const fit::SweepShard sh{idx, cnt};
      for (const auto& e : j.at("rows")) {
        const std::size_t p = e.at("point").get<std::size_t>();
        if (p >= n || !sh.has(static_cast<int>(p))) return bad(fmt::format("point {} is not one of shard {} of {}", p, idx, cnt));
        rows[p] = fit::sweep_row_from_json(e.at("row"));
      }
    } catch (const nlohmann::json::exception& e) {
      return bad(fmt::format("a damaged shard ({})", e.what()));
    }
  }
  if (!count || static_cast<int>(seen_shards.size()) != *count) {
    std::string missing;
    for (int i = 0; count && i < *count; ++i)
      if (!seen_shards.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    std::cerr << fmt::format("icarus: sweep-merge: shards {} of {} are missing\n", missing.empty() ? "?" : missing,
                             count ? *count : 0);
    return exit_bad_input;
  }
  std::vector<fit::SweepRow> all;
  for (std::size_t p = 0; p < n; ++p) {
    if (!rows[p]) {
      std::cerr << fmt::format("icarus: sweep-merge: point {} is in no shard (a shard's rows were cut)\n", p);
      return exit_bad_input;
    }
    all.push_back(*rows[p]);
  }
  // the shards' Monte Carlo, as their command lines set it
  if (mc_settings.is_null()) {
    spec.monte_carlo.reset();
  } else {
    if (!spec.monte_carlo) spec.monte_carlo = fit::SweepSpec::MonteCarlo{};
    spec.monte_carlo->samples = mc_settings.at("samples").get<int>();
    spec.monte_carlo->seed = mc_settings.at("seed").get<std::uint64_t>();
    spec.monte_carlo->covariance = mc_settings.at("covariance").get<bool>();
    spec.monte_carlo->until_ci.reset();
    if (mc_settings.at("until_ci").is_string())
      spec.monte_carlo->until_ci = fit::parse_until_ci(mc_settings.at("until_ci").get<std::string>(), nullptr);
  }
  const std::string out = a.out.empty() ? "out/sweep-" + spec.name : a.out;
  std::optional<fit::OutputTarget> target = claim_output(out, "sweep");
  if (!target) return exit_bad_input;
  try {
    target->publish(sweep_files(spec, all));
  } catch (const fit::OutputError& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (!a.quiet) {
    int failed = 0;
    for (const auto& r : all) failed += r.ok ? 0 : 1;
    std::cout << fmt::format("sweep {}: {} shards merged, {} points, {} failed; wrote {}/sweep.csv, sweep.json, plots/\n",
                             spec.name, *count, all.size(), failed, out);
  }
  return exit_ok;
}
}  // namespace

Runner add_sweep_merge(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  auto* c = app.add_subcommand("sweep-merge", "Merge the shards of a sweep (icarus sweep --shard I/N) into sweep.csv and sweep.json");
  c->add_option("SWEEP", a->spec, "the sweep specification the shards ran")->required()->check(CLI::ExistingFile);
  c->add_option("SHARDS", a->shards, "the shards' output folders, every shard once, in any order")
      ->required()
      ->check(CLI::ExistingDirectory);
  c->add_option("-o,--output", a->out, "output folder (default: out/sweep-<name>), replaced atomically")->check(output_folder);
  c->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  c->footer("Example (a Slurm job array of 4, then the merge; docs/envelope.md):\n"
            "  icarus sweep configs/sweeps/monte-carlo.yaml --shard $SLURM_ARRAY_TASK_ID/4 -o out/mc-$SLURM_ARRAY_TASK_ID\n"
            "  icarus sweep-merge configs/sweeps/monte-carlo.yaml out/mc-0 out/mc-1 out/mc-2 out/mc-3 -o out/mc\n"
            "The merged files are the bytes of the same sweep run in one process. A shard made from other inputs, with "
            "another --monte-carlo or --seed, given twice or missing is refused.\n"
            "Exit status: 0 merged, 2 bad input.");
  return [a]() { return run_sweep_merge_cmd(*a); };
}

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
  c->add_option("--until-ci", a->until_ci,
                "stop sampling a point once a 95 % interval is this narrow, N being the cap: P(complete)=W (Wilson's) or "
                "pNN(FIGURE)=W (a percentile of full_inflation_height, dri, seat_man_peak, man_alone_peak), W the "
                "half-width; in batches of 20 samples, each point's stop in sweep.csv (mc_stop)");
  c->add_option("--seed", a->seed, "the Monte Carlo's seed (sample i of point j draws from (seed, j, i) alone)")->check(seed_number)
      ->each([a](const std::string&) { a->seed_given = true; });
  c->add_option("--shard", a->shard,
                "I/N: run shard I of N (from 0; the points j with j % N == I and all their samples) and write "
                "shard.json, to merge with icarus sweep-merge (a batch system's job array)");
  c->add_flag("--mpi", a->mpi,
              "under mpirun: rank r of K runs the points j with j % K == r (as --shard r/K) and rank 0 writes the "
              "merged result, the bytes of one process (docs/envelope.md \"On a cluster\")");
  c->add_flag("--progress", a->progress, "print a line per finished point even when stderr is not a terminal");
  c->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  c->footer("Example:\n  icarus sweep configs/sweeps/small.yaml -o out/sweep-small\n"
            "  icarus sweep configs/sweeps/seu3a-envelope.yaml --threads 2\n"
            "  icarus sweep configs/sweeps/monte-carlo.yaml --monte-carlo 200 --seed 7\n"
            "  icarus sweep configs/sweeps/monte-carlo.yaml --monte-carlo 2000 --until-ci 'P(complete)=0.02'\n"
            "  mpirun -np 4 icarus sweep configs/sweeps/seu3a-envelope.yaml --mpi --threads 1\n"
            "  icarus sweep configs/sweeps/small.yaml --shard 0/2 -o out/small-0   (then icarus sweep-merge)\n"
            "A point whose run fails is a row with its reason, not an abort.\n"
            "Exit status: 0 the sweep ran (failed points included), 2 bad input.");
  return [a]() { return run_sweep_cmd(*a); };
}

}  // namespace icarus::app
