// icarus report: the fit report of a finished fit folder (reports/report.hpp).
#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "app/commands.hpp"
#include "reports/report.hpp"

namespace fs = std::filesystem;

namespace icarus::app {

fit::FileList report_files(const reports::Report& r, const std::string& plots_dir) {
  fit::FileList f = {{"report.html", r.html}, {"report.md", r.markdown}};
  for (const auto& [name, svg] : r.plots) f.push_back({plots_dir + "/" + name, svg});
  return f;
}

namespace {

struct ReportArgs {
  std::string dir, out;
  bool quiet = false;
};

bool is_icarus_report(const std::string& existing) {
  return existing.find("<meta name=\"generator\" content=\"icarus ") != std::string::npos;
}

int run_report_cmd(const ReportArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (!a.out.empty()) {
      // the HTML alone, elsewhere (an archived fit folder may be read-only)
      const reports::FitFolder f = reports::load_fit_folder(reports::folder_reader(a.dir), a.dir);
      const reports::Report r = reports::build_report(f);
      fit::write_file_atomic(a.out, r.html, is_icarus_report,
                             "exists and is not an icarus report; icarus will not replace it (choose another name)");
      if (!a.quiet)
        std::cout << fmt::format("wrote {} ({:.1f} MB) in {:.2f} s\n", a.out, r.html.size() / 1e6,
                                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      return exit_ok;
    }
    // into the fit folder itself: the folder is re-published whole with its report,
    // under the same lock and atomic swap as the fit that wrote it
    std::optional<fit::OutputTarget> target = claim_output(a.dir, "fit");
    if (!target) return exit_bad_input;
    fit::FileList files = fit::read_output_files(a.dir);
    std::erase_if(files, [](const auto& f) {
      return f.first == "report.html" || f.first == "report.md" || f.first.rfind("plots/", 0) == 0;
    });
    const reports::FitFolder folder = reports::load_fit_folder(reports::list_reader(files), a.dir);
    const reports::Report r = reports::build_report(folder);
    for (auto& f : report_files(r, "plots")) files.push_back(std::move(f));
    target->publish(files);
    if (!a.quiet)
      std::cout << fmt::format("wrote {0}/report.html ({1:.1f} MB), {0}/report.md and {2} plots under {0}/plots in "
                               "{3:.2f} s\n",
                               a.dir, r.html.size() / 1e6, r.plots.size(),
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return exit_ok;
  } catch (const reports::ReportError& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const fit::OutputError& e) {
    std::cerr << "icarus: " << e.what() << "\n";
    return exit_bad_input;
  }
}

}  // namespace

Runner add_report(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  auto* c = app.add_subcommand("report", "Write the fit report (report.html, report.md, plots/*.svg) of a fit folder");
  c->add_option("FITDIR", a->dir, "a folder written by icarus fit")->required()->check(CLI::ExistingDirectory);
  c->add_option("-o,--output", a->out,
                "write only the self-contained HTML, to this file (default: report.html, report.md and plots/ into "
                "FITDIR)")->check(output_folder);
  c->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  c->footer("Example:\n  icarus report out/fit-sled-joint\n  icarus report out/fit-sled-joint -o sled-joint.html\n"
            "The report is made from the folder alone: an archived fit folder gives the same bytes.\n"
            "Exit status: 0 written, 2 bad input (not a fit folder, or it cannot be written).");
  return [a]() { return run_report_cmd(*a); };
}

}  // namespace icarus::app
