// Writes the report: the page template (web/report.html) with its styles, the bundled page code
// and the run's data put in place. Everything is inside the one file.
#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "pgdvio/core/error.hpp"
#include "run_data.hpp"

namespace pgdvio {
namespace report_assets {
extern const char kReportHtml[];
extern const char kReportCss[];
extern const char kUplotCss[];
extern const char kReportJs[];
}  // namespace report_assets

namespace {

namespace fs = std::filesystem;

/// Replaces the one occurrence of `marker`; a template without it is a build error of ours.
void put(std::string& page, const std::string& marker, const std::string& content) {
  const auto at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("report template lacks " + marker);
  page.replace(at, marker.size(), content);
}

/// JSON inside <script type="application/json">: a "</script" in a string (a path, say) would end
/// the element, so every '<' becomes the JSON escape \u003c.
std::string script_safe_json(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

/// Text for an HTML element (the <title>).
std::string html_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

/// The bundle inside <script>: esbuild escapes "</script" in strings; this makes sure.
std::string script_safe_js(std::string js) {
  for (std::size_t at = js.find("</script"); at != std::string::npos; at = js.find("</script", at + 2))
    js.replace(at, 2, "<\\/");
  return js;
}

void write_file_atomically(const fs::path& out, const std::string& text) {
  fs::path tmp = out;
  tmp += fmt::format(".tmp{}", static_cast<long>(::getpid()));
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw InputError(out.string(), 0, "cannot create the report");
    f << text;
    f.close();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(out.string(), 0, "failed writing the report");
    }
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(out.string(), 0, "cannot rename the report into place");
  }
}

}  // namespace

ReportStats write_report(const ReportSources& sources, const ReportOptions& options, const fs::path& out) {
  using namespace report_detail;
  const RunData run = load_run(sources, options);
  ReportStats stats;
  nlohmann::json data;
  data["title"] = run.sources.run_dir.filename().empty() ? run.sources.run_dir.parent_path().filename().string()
                                                         : run.sources.run_dir.filename().string();
  data["view"] = view_json(run, options, stats);
  data["summary"] = summary_json(run);
  data["config"] = run.config_yaml;
  data["warnings"] = run.summary.value("warnings", nlohmann::json::object());
  stats.has_ground_truth = run.eval.has_value();
  stats.ground_truth = run.gt ? sources.gt.string() : std::string();

  std::string page = report_assets::kReportHtml;
  put(page, "/*PGDVIO_UPLOT_CSS*/", report_assets::kUplotCss);
  put(page, "/*PGDVIO_REPORT_CSS*/", report_assets::kReportCss);
  put(page, "PGDVIO_TITLE", html_text("pgdvio report: " + data["title"].get<std::string>()));
  put(page, "/*PGDVIO_DATA*/", script_safe_json(data));
  put(page, "/*PGDVIO_JS*/", script_safe_js(report_assets::kReportJs));
  write_file_atomically(out, page);
  stats.bytes = page.size();
  return stats;
}

}  // namespace pgdvio
