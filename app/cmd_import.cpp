// icarus import: a test record from a data logger's own file (fit/import.hpp).
#include <fmt/format.h>
#include <iostream>

#include "app/commands.hpp"
#include "app/fit_report.hpp"
#include "app/output.hpp"
#include "fit/import.hpp"
#include "fit/synth.hpp"

namespace icarus::app {

namespace {
struct ImportArgs {
  std::string log, map, out, id;
  bool quiet = false;
};

int run_import(const ImportArgs& a) {
  fit::ImportResult res;
  try {
    res = fit::import_log(a.log, a.map);
  } catch (const config::ConfigException& e) {
    std::cerr << e.errors().format();
    std::cerr << fmt::format("icarus: {} error(s) importing {} with {}\n", e.errors().size(), a.log, a.map);
    return exit_bad_input;
  }
  if (!a.id.empty()) {
    std::string why;
    if (!fit::is_plain_name(a.id, &why)) {
      std::cerr << fmt::format("icarus: --id '{}': {}\n", a.id, why);
      return exit_bad_input;
    }
    res.record.id = a.id;
  }
  std::optional<fit::OutputTarget> target = claim_output(a.out, "import");
  if (!target) return exit_bad_input;
  std::vector<std::pair<std::string, std::string>> prov = {
      {"program", fmt::format("icarus {}", io::version())},
      {"command", fmt::format("icarus import {} --map {} -o {}", a.log, a.map, a.out)},
      {"log", a.log},
      {"log_hash", file_hash(a.log)},
      {"map", a.map},
      {"map_hash", file_hash(a.map)},
      {"rows", fmt::format("{} read, {} kept", res.rows_read, res.rows_kept)}};
  for (std::size_t k = 0; k < res.joined.size(); ++k) {  // the map's join: files, read beside the log
    prov.push_back({fmt::format("join_{}", k), res.joined[k]});
    prov.push_back({fmt::format("join_{}_hash", k), file_hash(res.joined[k])});
  }
  if (res.release_s) prov.push_back({"release", fmt::format("detected at {:.6g} s of the log: the record's time zero", *res.release_s)});
  if (res.window_s) prov.push_back({"window", fmt::format("{:.6g} to {:.6g} s of the log", res.window_s->first, res.window_s->second)});
  if (!res.dropped.empty())
    prov.push_back({"dropped", fmt::format("{} row(s) outside the window that could not be read; the first: {}",
                                           res.dropped.size(), res.dropped.front())});
  try {
    target->publish(fit::record_files(res.record, a.out, prov));
  } catch (const fit::OutputError& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (!a.quiet && !res.dropped.empty()) {
    // the policy of docs/fitting.md: unreadable rows outside the window are dropped, and said
    constexpr std::size_t shown = 10;
    for (std::size_t i = 0; i < res.dropped.size() && i < shown; ++i)
      std::cerr << res.dropped[i] << " (outside the window: dropped)\n";
    if (res.dropped.size() > shown) std::cerr << fmt::format("... and {} more such rows\n", res.dropped.size() - shown);
    std::cerr << fmt::format("icarus: dropped {} row(s) of {} outside the window that could not be read\n",
                             res.dropped.size(), a.log);
  }
  if (!a.quiet) {
    std::cout << fmt::format("wrote {}: {} channels x {} rows (of {} in the log){}\n", a.out, res.record.channels.size(),
                             res.rows_kept, res.rows_read,
                             res.release_s ? fmt::format("; release at {:.4g} s of the log, the record's time zero", *res.release_s) : "");
  }
  return exit_ok;
}
}  // namespace

Runner add_import(CLI::App& app) {
  auto a = std::make_shared<ImportArgs>();
  auto* c = app.add_subcommand("import", "Make a test record (record.yaml, telemetry.csv) from a data logger's file");
  c->add_option("LOGFILE", a->log, "the logger's CSV or TSV file")->required()->check(CLI::ExistingFile);
  c->add_option("--map", a->map, "the map (schema icarus-import/1): layout, time, columns to channels")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", a->out, "the record folder to write, replaced atomically")->required()->check(output_folder);
  c->add_option("--id", a->id, "the record's id (default: the map's record.id)");
  c->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  c->footer("Example:\n  icarus import testdata/logs/drop-1.csv --map testdata/logs/drop-1-map.yaml -o out/drop-1\n"
            "Exit status: 0 written, 2 bad input (each problem as file:line:column: key: message).");
  return [a]() { return run_import(*a); };
}

}  // namespace icarus::app
