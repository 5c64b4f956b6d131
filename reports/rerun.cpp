#include "reports/rerun.hpp"

#include <cmath>
#include <fmt/format.h>

#include "reports/svg.hpp"

namespace icarus::reports {

namespace assets {
extern const char* const report_css;
}

using nlohmann::json;

namespace {
std::string g(const json& v) {
  if (!v.is_number()) return "-";
  return fmt::format("{:.7g}", v.get<double>());
}
// failing rows first, then in the order the rerun scored them
std::vector<json> ordered(const json& rows) {
  std::vector<json> out;
  for (const bool pass : {false, true})
    for (const auto& r : rows)
      if (r.value("pass", false) == pass) out.push_back(r);
  return out;
}
}  // namespace

std::string rerun_html(const json& rr) {
  using svg::escape;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"generator\" content=\"icarus " + escape(rr.value("program", "")) + "\">\n";
  h += "<title>icarus rerun</title>\n<style>\n";
  h += assets::report_css;
  h += "\n</style>\n</head>\n<body>\n<header><h1>Rerun of validated cases</h1>\n";
  const bool all = rr.value("pass", false);
  h += fmt::format("<p class=\"verdict {}\" id=\"verdict\"><b>{}</b>: {} of {} cases pass.</p>\n", all ? "good" : "bad",
                   all ? "all pass" : "FAILED", rr.value("cases_passed", 0), rr.value("cases", json::array()).size());
  h += "<nav>";
  for (const auto& c : rr.value("cases", json::array()))
    h += "<a href=\"#case-" + escape(c.value("name", "")) + "\">" + escape(c.value("name", "")) + "</a> ";
  h += "</nav></header>\n";
  for (const auto& c : rr.value("cases", json::array())) {
    const bool pass = c.value("pass", false);
    h += "<section id=\"case-" + escape(c.value("name", "")) + "\"><h2>" + escape(c.value("name", "")) + "</h2>\n";
    h += fmt::format("<p class=\"verdict {}\"><b>{}</b>: {} of {} checks pass{}</p>\n", pass ? "good" : "bad",
                     pass ? "pass" : "FAIL", c.value("rows_passed", 0), c.value("rows", json::array()).size(),
                     c.contains("error") ? "; " + escape(c["error"].get<std::string>()) : "");
    h += "<p class=\"note\">folder " + escape(c.value("dir", "")) + "; accepted by " + escape(c.value("accepted_by", "")) +
         " on " + escape(c.value("accepted_at", "")) + " from " + escape(c.value("from_fit", "")) + " (" +
         escape(c.value("accepted_program", "")) + ")" +
         (c.value("forced", "").empty() ? "" : "; FORCED: " + escape(c.value("forced", ""))) + "</p>\n";
    h += "<table><thead><tr><th>test</th><th>item</th><th>metric</th><th>limit</th><th>value</th><th>pass</th>"
         "<th>note</th></tr></thead><tbody>\n";
    for (const auto& r : ordered(c.value("rows", json::array()))) {
      const bool ok = r.value("pass", false);
      h += fmt::format("<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                       ok ? "" : " class=\"bad\"", escape(r.value("test", "")), escape(r.value("item", "")),
                       escape(r.value("metric", "")), g(r["limit"]), g(r["value"]), ok ? "yes" : "NO",
                       escape(r.value("note", "")));
    }
    h += "</tbody></table></section>\n";
  }
  h += "</body>\n</html>\n";
  return h;
}

std::string rerun_markdown(const json& rr) {
  std::string m = "# Rerun of validated cases\n\n";
  m += fmt::format("**{}**: {} of {} cases pass.\n\n", rr.value("pass", false) ? "all pass" : "FAILED",
                   rr.value("cases_passed", 0), rr.value("cases", json::array()).size());
  for (const auto& c : rr.value("cases", json::array())) {
    m += "## " + c.value("name", "") + "\n\n";
    m += fmt::format("{}: {} of {} checks pass{}.\n\n", c.value("pass", false) ? "pass" : "FAIL", c.value("rows_passed", 0),
                     c.value("rows", json::array()).size(),
                     c.contains("error") ? "; " + c["error"].get<std::string>() : "");
    m += "| test | item | metric | limit | value | pass | note |\n| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto& r : ordered(c.value("rows", json::array())))
      m += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.value("test", ""), r.value("item", ""),
                       r.value("metric", ""), g(r["limit"]), g(r["value"]), r.value("pass", false) ? "yes" : "NO",
                       r.value("note", ""));
    m += "\n";
  }
  return m;
}

}  // namespace icarus::reports
