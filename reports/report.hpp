#pragma once
// The fit report (issue "Fit reports"; docs/fitting.md, "Reports"): report.html, one
// self-contained page (dygraphs, the page's script and style and every datum inline)
// with interactive plots; report.md, the same tables in Markdown, linking standalone
// SVG figures under plots/. Made from a fit folder alone (reports/fit_folder.hpp); the
// same folder gives the same bytes.
#include <string>
#include <utility>
#include <vector>

#include "reports/fit_folder.hpp"

namespace icarus::reports {

struct ReportOptions {
  std::string plots_dir = "plots";  // where report.md finds the SVGs, relative to it
  // points per channel drawn on the page and in an SVG; a longer channel is decimated
  // for display by the min and max of each bucket of samples (peaks are kept)
  int page_points = 4000;
  // and on the whole page: each channel gets page_total_points / channels, at least
  // page_min_points (issue 31: 149 channels of a system validation made a 4.9 MB page)
  int page_total_points = 50000;
  int page_min_points = 300;
  int svg_points = 1600;
};

struct Report {
  std::string html, markdown;
  std::vector<std::pair<std::string, std::string>> plots;  // file name under plots_dir -> SVG
};

// Throws ReportError on a folder that makes no sense.
Report build_report(const FitFolder& folder, const ReportOptions& options = {});

// The name of a test and channel's SVG: characters outside [A-Za-z0-9._-] become '_'.
std::string plot_file_name(const std::string& test, const std::string& channel);

// Display decimation: indices of the samples to draw, at most about max_points, in
// order: all of them when they fit, else the minimum and maximum of a and of b (NaN
// skipped) within each of max_points / 4 equal buckets.
std::vector<std::size_t> display_indices(const std::vector<double>& a, const std::vector<double>& b, int max_points);

}  // namespace icarus::reports
