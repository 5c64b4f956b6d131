// The `icarus` command line: check, params, sim here; synth, fit, jaccheck in
// app/cmd_*.cpp; main() in app/main.cpp (the fuzz harness tests/fuzz/fuzz_cli.cpp
// calls run_cli too).
#include <CLI/CLI.hpp>
#include <glog/logging.h>
#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <cstdlib>
#include <iostream>
#include <optional>

#include "app/commands.hpp"
#include "app/fit_report.hpp"
#include "fit/sweep.hpp"
#include "fit/validated.hpp"
#include "app/output.hpp"
#include "app/sim_report.hpp"
#include "fit/files.hpp"
#include "fit/import.hpp"
#include "fit/record.hpp"
#include "fit/spec.hpp"
#include "sim/config/loader.hpp"
#include "sim/simulate.hpp"

namespace fs = std::filesystem;
using namespace icarus;

namespace icarus::app {
std::optional<fit::OutputTarget> claim_output(const std::string& dir, std::string_view command) {
  try {
    return fit::OutputTarget::claim(dir, command);
  } catch (const std::exception& e) {  // OutputError, or a path the filesystem refuses
    std::cerr << "icarus: " << e.what() << "\n";
    return std::nullopt;
  }
}

bool load_with_overrides(const std::string& path, const std::vector<std::string>& sets, Model& model,
                         ParameterSet& params, const std::string& validated_dir) {
  try {
    model = config::load_case(path);
  } catch (const config::ConfigException& e) {
    std::cerr << e.errors().format();
    std::cerr << fmt::format("icarus: {} error(s) in configuration\n", e.errors().size());
    return false;
  }
  params = model.nominal();
  if (!validated_dir.empty()) {
    // a validated parameter set under the --set values: its shared parameters and held
    // values (a per-test parameter belongs to its own test)
    try {
      const fit::ValidatedCase v = fit::load_parameter_set(validated_dir);  // a validated case or a fit folder
      fit::apply_validated(v, params);
    } catch (const config::ConfigException& e) {
      std::cerr << e.errors().format();
      std::cerr << fmt::format("icarus: --params {}: {} error(s)\n", validated_dir, e.errors().size());
      return false;
    }
  }
  bool ok = true;
  for (const auto& s : sets) {
    const std::string err = apply_override(params, s);
    if (!err.empty()) {
      std::cerr << "icarus: " << err << "\n";
      ok = false;
      continue;
    }
    // a system moves only with the parameters it binds: any other would change nothing,
    // silently (as a fit of it is refused)
    const auto id = find_param(s.substr(0, s.find('=')));
    if (id) {
      const std::vector<ParamId> b = bound_parameters(model);
      if (std::find(b.begin(), b.end(), *id) == b.end()) {
        std::string list;
        for (const ParamId& p : b) list += (list.empty() ? "" : ", ") + param_name(p);
        std::cerr << fmt::format("icarus: --set {}: {} has no effect on the system '{}' ({}; its parameters: {})\n", s,
                                 param_name(*id), system_name(model), model.system_file,
                                 list.empty() ? "none" : list);
        ok = false;
      }
    }
  }
  return ok;
}
}  // namespace icarus::app

namespace {
using app::exit_bad_input;
using app::exit_ok;
using app::load_with_overrides;

// A system or case file, a fit spec, or a record (its record.yaml, or the folder).
config::ErrorList check_any_file(const std::string& f, std::string& what) {
  std::string path = f;
  std::error_code ec;
  if (fs::is_directory(f, ec)) path = (fs::path(f) / "record.yaml").string();
  std::string schema;
  {
    // the strict loader (a folder or a bad file never reaches yaml-cpp, which leaks on
    // one); its errors are reported again by the loaders below, with the position
    config::ErrorList ignored;
    if (const auto n = config::load_yaml_file(path, ignored)) schema = config::scalar_at(*n, "schema");
  }
  try {
    if (schema == "icarus-fit/1") {
      what = "fit specification";
      fit::load_fit_spec(path);
      // issue 34: check passes nothing fit refuses before it simulates
      if (!app::check_fit_inputs(path)) {
        config::ErrorList e;
        e.add(config::ConfigError{path, 0, 0, "tests", "refused by the checks `icarus fit` makes before it simulates (above)"});
        return e;
      }
      return {};
    }
    if (schema == "icarus-sweep/1") {  // what `icarus sweep` refuses before it runs
      what = "sweep specification";
      fit::load_sweep_spec(path);
      return {};
    }
    if (schema == "icarus-validated/1") {  // an accepted case: its values, covariance, criteria
      what = "validated case";
      fit::load_validated(fs::path(path).parent_path().string());
      return {};
    }
    if (schema == "icarus-import/1") {  // a logger file's map: everything but the log
      what = "import map";
      fit::check_import_map(path);
      return {};
    }
    if (schema == "icarus-record/1") {
      const fs::path dir = fs::path(path).parent_path();
      if (fs::exists(dir / "telemetry.csv", ec)) {
        what = "test record";
        const fit::TestRecord rec = fit::load_record(dir.string());
        if (rec.case_found_by != "the record folder") what += "; its case " + rec.case_path + " through " + rec.case_found_by;
      } else {
        what = "channel spec";
        fit::load_record_spec(path);
      }
      return {};
    }
  } catch (const config::ConfigException& e) {
    return e.errors();
  }
  if (schema != "icarus-system/1" && schema != "icarus-case/1") {
    // none of the kinds check reads: say which those are (a criteria file, a validated
    // case's validated.yaml or fit.json are read by the command that takes them)
    config::ErrorList e;
    config::ConfigError err{path, 0, 0, "schema",
                            fmt::format("{}: check reads systems (icarus-system/1), cases (icarus-case/1), fit specs "
                                        "(icarus-fit/1), sweeps (icarus-sweep/1), records and channel specs "
                                        "(icarus-record/1), import maps (icarus-import/1) and validated cases (icarus-validated/1)",
                                        schema.empty() ? "no schema line" : "schema '" + schema + "' is not one of them")};
    config::ErrorList loaded;
    if (const auto n = config::load_yaml_file(path, loaded)) {  // at the schema line, or the file's start
      const YAML::Node at = (*n)["schema"] ? (*n)["schema"] : *n;
      err.line = at.Mark().line + 1;
      err.column = at.Mark().column + 1;
    } else {
      return loaded;
    }
    e.add(err);
    return e;
  }
  return config::check_file(path, &what);
}

int cmd_check(const std::vector<std::string>& files) {
  int status = exit_ok;
  for (const auto& f : files) {
    std::string what;
    const config::ErrorList errors = check_any_file(f, what);
    if (errors.empty()) {
      std::cout << fmt::format("{}: ok ({})\n", f, what);
    } else {
      std::cerr << errors.format();
      std::cerr << fmt::format("{}: {} error(s)\n", f, errors.size());
      status = exit_bad_input;
    }
  }
  return status;
}

int cmd_params(const std::string& path, const std::vector<std::string>& sets, const std::string& validated) {
  Model model;
  ParameterSet params;
  if (!load_with_overrides(path, sets, model, params, validated)) return exit_bad_input;
  const ParameterSet nominal = model.nominal();
  const std::vector<ParamId> bound = bound_parameters(model);
  std::size_t width = 18;  // the id column: the registry's longest, or a component's own name
  for (const ParamId& id : bound) width = std::max(width, param_name(id).size());
  std::cout << fmt::format("{:<{}} {:>14} {:>14} {:<8} {}\n", "id", width, "nominal", "value", "unit", "meaning");
  // only the parameters the system binds: the shared ones in the registry's order, then
  // the components' own
  for (const ParamId& id : bound) {
    const ParamInfo& info = param_info(id.role);
    std::cout << fmt::format("{:<{}} {:>14.6g} {:>14.6g} {:<8} {}{}\n", param_name(id), width, nominal[id], params[id], info.unit,
                             info.meaning, id.shared() ? "" : " (of " + id.owner + ")");
  }
  return exit_ok;
}

int cmd_sim(const std::string& path, std::string out_dir, const std::vector<std::string>& sets, bool quiet,
            double max_output_mb, const std::string& validated, bool report) {
  Model model;
  ParameterSet params;
  if (!load_with_overrides(path, sets, model, params, validated)) return exit_bad_input;
  if (out_dir.empty()) out_dir = (fs::path("out") / fs::path(path).stem()).string();
  std::optional<fit::OutputTarget> target = app::claim_output(out_dir, "sim");
  if (!target) return exit_bad_input;
  Trajectory traj;
  try {
    SimOptions opt;
    opt.max_output_bytes = static_cast<std::size_t>(max_output_mb * 1048576.0);
    traj = simulate(model, params, opt);
  } catch (const SimulationError& e) {
    std::cerr << fmt::format("icarus: {}: simulation failed: {}\n", path, e.what());
    return exit_bad_input;
  } catch (const TableRangeError& e) {
    std::cerr << fmt::format("icarus: {}: simulation failed: {}\n", path, e.what());
    return exit_bad_input;
  } catch (const std::domain_error& e) {
    std::cerr << fmt::format("icarus: {}: simulation failed: {}\n", path, e.what());
    return exit_bad_input;
  } catch (const std::exception& e) {  // a model the inputs make impossible that check could not see: never an abort
    std::cerr << fmt::format("icarus: {}: simulation failed: {}\n", path, e.what());
    return exit_bad_input;
  }
  try {
    // everything is computed before anything is written, then published as one folder
    const nlohmann::json summary = io::summary_json(model, params, traj);
    // (trajectory.csv written as it is formatted, a few blocks of rows at a time)
    std::vector<std::pair<std::string, std::string>> files = {{"events.csv", io::events_csv(traj)},
                                                              {"summary.json", summary.dump(2) + "\n"}};
    if (report) files.push_back({"report.html", app::sim_report_html(traj, summary)});
    target->publish(files, {{"trajectory.csv", [&traj](const fit::Sink& sink) { io::write_trajectory_csv(traj, sink); }}});
  } catch (const std::exception& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (!quiet) {
    std::cout << fmt::format("case {} ({}), system {}\n", model.settings.name, path, system_name(model));
    std::cout << io::event_table(traj);
    const auto& s = traj.summary;
    std::cout << fmt::format("end: {} at {:.6f} s\n", s.end_reason, s.t_end_s);
    if (!s.mode.empty())
      std::cout << fmt::format("sequencer row: {} ({:.1f} KEAS, {:.0f} ft pressure altitude at SBR ignition), {}\n",
                               s.mode, s.mode_keas, s.mode_pressure_altitude_ft, s.word_mode.empty() ? "WORD not fired" : s.word_mode);
    if (s.seat_man.seen)
      std::cout << fmt::format("seat/man: peak |a| {:.2f} g at {:.4f} s, DRI {:.2f}\n", s.seat_man.magnitude.value,
                               s.seat_man.magnitude.t_s, s.dri);
    if (s.man_alone.seen)
      std::cout << fmt::format("man alone: peak |a| {:.2f} g at {:.4f} s; peak riser tension {:.0f} / {:.0f} lbf\n",
                               s.man_alone.magnitude.value, s.man_alone.magnitude.t_s, s.riser_tension_lbf[0].value,
                               s.riser_tension_lbf[1].value);
    for (const Summary& seat : s.seats) {
      if (seat.seat_man.seen)
        std::cout << fmt::format("{}: seat/man peak |a| {:.2f} g at {:.4f} s, DRI {:.2f}\n", seat.component,
                                 seat.seat_man.magnitude.value, seat.seat_man.magnitude.t_s, seat.dri);
      if (seat.man_alone.seen)
        std::cout << fmt::format("{}: man alone peak |a| {:.2f} g at {:.4f} s; peak riser tension {:.0f} / {:.0f} lbf\n",
                                 seat.component, seat.man_alone.magnitude.value, seat.man_alone.magnitude.t_s,
                                 seat.riser_tension_lbf[0].value, seat.riser_tension_lbf[1].value);
      if (seat.full_inflation)
        std::cout << fmt::format("{}: full inflation t {:.4f} s at {:.0f} ft\n", seat.component,
                                 seat.full_inflation_t_s, seat.full_inflation_altitude_ft);
    }
    for (const auto& [name, p] : s.body_peaks)
      if (p.seen) std::cout << fmt::format("{}: peak |a| {:.2f} g at {:.4f} s\n", name, p.magnitude.value, p.magnitude.t_s);
    for (const auto& [name, v] : s.line_peaks)
      std::cout << fmt::format("line {}: peak tension {:.0f} lbf at {:.4f} s\n", name, v.value, v.t_s);
    if (s.canopies.size() > 1)  // a cluster: each canopy's own (the lines below read the first's)
      for (const Summary::CanopyMilestones& c : s.canopies)
        std::cout << (c.full_inflation ? fmt::format("canopy {}: full inflation t {:.4f} s at {:.0f} ft\n", c.name,
                                                     c.full_inflation_t_s, c.full_inflation_altitude_ft)
                                       : fmt::format("canopy {}: never full\n", c.name));
    if (s.full_inflation) {
      std::cout << fmt::format("full inflation: t {:.4f} s at {:.0f} ft; final descent rate {:.2f} ft/s\n",
                               s.full_inflation_t_s, s.full_inflation_altitude_ft, s.final_descent_rate_ft_s);
      const double terrain = model.settings.terrain_elevation_ft;
      std::cout << (s.canopy_carrying
                        ? fmt::format("canopy above its load, carrying its weight: t {:.4f} s at {:.0f} ft above terrain\n",
                                      s.canopy_carrying_t_s, s.canopy_carrying_altitude_ft - terrain)
                        : std::string("canopy above its load, carrying its weight: never\n"));
      std::cout << (s.steady_descent
                        ? fmt::format("steady descent: from t {:.4f} s at {:.0f} ft above terrain, {:.2f} ft/s\n",
                                      s.steady_descent_t_s, s.steady_descent_altitude_ft - terrain,
                                      s.steady_descent_rate_ft_s)
                        : std::string("steady descent: not reached\n"));
    }
    if (s.rail_exit.valid)
      std::cout << fmt::format("rail exit: t {:.4f} s, speed relative to carrier {:.2f} ft/s\n", s.rail_exit.t_s,
                               s.rail_exit.velocity_rel_carrier_ft_s.norm());
    std::cout << fmt::format("wrote {}/trajectory.csv ({} rows), events.csv, summary.json\n", out_dir, traj.rows());
  }
  return exit_ok;
}

}  // namespace

namespace icarus::app {

int run_cli(int argc, char** argv, bool parse_only) {
  // Ceres logs through glog; its warnings ("Terminating: ...") repeat what the fit
  // reports in its own words, so only fatal ones are printed unless GLOG_minloglevel
  // asks for more.
  if (!std::getenv("GLOG_minloglevel")) FLAGS_minloglevel = google::GLOG_FATAL;
  CLI::App app{"icarus: TR-3098 (ICARUS) aircrew escape system simulation and test-data fitting"};
  app.set_version_flag("--version", fmt::format("icarus {} ({})", io::version(), io::git_revision()));
  app.require_subcommand(1);
  app.footer("Run 'icarus SUBCOMMAND --help' for the options of one subcommand.");

  std::vector<std::string> check_files;
  auto* check = app.add_subcommand("check", "Validate input files without running them (what the commands that read them refuse)");
  check->add_option("FILE", check_files,
                    "YAML files (icarus-system/1, icarus-case/1, icarus-fit/1, icarus-sweep/1, icarus-record/1, "
                    "icarus-import/1, icarus-validated/1) or record folders")
      ->required()->check(CLI::ExistingPath);
  check->footer("Example:\n  icarus check configs/systems/seu3a.yaml configs/cases/zero-zero.yaml \\\n"
                "      configs/fits/sled-joint.yaml testdata/records/sled-300kt testdata/logs/drop-1-map.yaml\n"
                "Exit status: 0 all valid, 2 any error (each printed as file:line:column: key: message).");

  std::string params_case, params_validated;
  std::vector<std::string> params_sets;
  auto* params = app.add_subcommand("params", "List the fittable parameters of a case with nominal values");
  params->add_option("CASE", params_case, "case file")->required()->check(CLI::ExistingFile);
  params->add_option("--set", params_sets, "override a parameter: ID=VALUE (repeatable)");
  params->add_option("--params", params_validated, "a validated case's folder (or a fit folder: its estimates): its parameters, under --set")
      ->check(CLI::ExistingDirectory);
  params->footer("Example:\n  icarus params configs/cases/sled-300kt.yaml --set k_x=2e5\n"
                 "  icarus params configs/cases/drop-test-c9.yaml --params configs/validated/drop-c9-campaign");

  std::string sim_case, sim_out, sim_validated;
  std::vector<std::string> sim_sets;
  bool sim_quiet = false, sim_report = false;
  double sim_max_output_mb = 2048;
  auto* sim = app.add_subcommand("sim", "Simulate a case; write trajectory.csv, events.csv, summary.json");
  sim->add_option("CASE", sim_case, "case file")->required()->check(CLI::ExistingFile);
  sim->add_option("-o,--output", sim_out, "output folder (default: out/<case name>)")->check(output_folder);
  sim->add_option("--set", sim_sets, "override a parameter: ID=VALUE (repeatable; see 'icarus params')");
  sim->add_option("--params", sim_validated, "a validated case's folder (or a fit folder: its estimates): run with its parameters (--set on top)")
      ->check(CLI::ExistingDirectory);
  sim->add_flag("-q,--quiet", sim_quiet, "print nothing on success");
  sim->add_flag("--report", sim_report,
                "also write report.html: one offline page with the summary, the events and the curves (heights, "
                "trajectory, accelerations, total and axis rates, attitude, line loads, canopies)");
  sim->add_option("--max-output-mb", sim_max_output_mb, "resource guard: stop a run whose trajectory outgrows this")
      ->default_val(2048)->check(CLI::Range(1.0, 1048576.0))->check(finite_number);
  sim->footer("Example:\n  icarus sim configs/cases/zero-zero.yaml -o out/zz --set T_C_scale=1.05\n"
              "  icarus sim configs/cases/drop-test-c9-release.yaml --report   (then open out/drop-test-c9-release/report.html)\n"
              "Exit status: 0 success, 2 bad input (configuration, --set, or a run the inputs make impossible).");

  const app::Runner synth = app::add_synth(app);
  const app::Runner fit = app::add_fit(app);
  const app::Runner jaccheck = app::add_jaccheck(app);
  const app::Runner report = app::add_report(app);
  const app::Runner import = app::add_import(app);
  const app::Runner accept = app::add_accept(app);
  const app::Runner rerun = app::add_rerun(app);
  const app::Runner sweep = app::add_sweep(app);
  const app::Runner sweep_merge = app::add_sweep_merge(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : exit_bad_input;
  }
  if (parse_only) {
    // the cheap checks of every --set value, with no file read and no work done
    ParameterSet ps{};
    for (const auto* sets : {&params_sets, &sim_sets})
      for (const auto& s : *sets)
        if (!apply_override(ps, s).empty()) return exit_bad_input;
    return exit_ok;
  }
  auto dispatch = [&]() -> int {
    // tests only (as fit/files.cpp's ICARUS_FAULT_AT): an exception no command expects
    if (const char* f = std::getenv("ICARUS_FAULT_THROW")) {
      const std::string kind = f;
      if (kind == "bad_alloc") throw std::bad_alloc();
      if (kind == "logic_error") throw std::logic_error("injected by ICARUS_FAULT_THROW");
      if (kind == "unknown") throw 42;
    }
    if (*check) return cmd_check(check_files);
    if (*params) return cmd_params(params_case, params_sets, params_validated);
    if (*sim) return cmd_sim(sim_case, sim_out, sim_sets, sim_quiet, sim_max_output_mb, sim_validated, sim_report);
    if (app.got_subcommand("synth")) return synth();
    if (app.got_subcommand("fit")) return fit();
    if (app.got_subcommand("jaccheck")) return jaccheck();
    if (app.got_subcommand("report")) return report();
    if (app.got_subcommand("import")) return import();
    if (app.got_subcommand("accept")) return accept();
    if (app.got_subcommand("rerun")) return rerun();
    if (app.got_subcommand("sweep")) return sweep();
    if (app.got_subcommand("sweep-merge")) return sweep_merge();
    return exit_bad_input;
  };
  // issue 33: no exception reaches std::terminate. Each command turns what it expects
  // into its message and exit; what is left is out of memory (the inputs ask for more
  // than the machine has: bad input, with the remedy) or a bug (exit 3, with what to
  // report). Outputs are untouched either way: every command publishes its folder whole,
  // after its work.
  auto report_inputs = [&]() {
    std::string list;
    for (int i = 1; i < argc; ++i) {
      std::error_code ec;
      if (fs::is_regular_file(argv[i], ec)) list += fmt::format("\n  {} ({})", argv[i], app::file_hash(argv[i]));
    }
    return list;
  };
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  try {
    return dispatch();
  } catch (const std::bad_alloc&) {
    std::cerr << fmt::format("icarus: out of memory: `{}` needs more memory than this machine gives it; ask for less "
                             "(a shorter run or window, a lower output rate, fewer points or samples)\n",
                             command);
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << fmt::format("icarus: internal error: {}\nPlease report it with the command `{}` and its input "
                             "files:{}\n",
                             e.what(), command, report_inputs());
    return exit_internal_error;
  } catch (...) {
    std::cerr << fmt::format("icarus: internal error (an unknown exception)\nPlease report it with the command `{}` "
                             "and its input files:{}\n",
                             command, report_inputs());
    return exit_internal_error;
  }
}

}  // namespace icarus::app
