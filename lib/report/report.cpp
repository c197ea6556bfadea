#include "report/report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "core/log.hpp"
#include "io/text.hpp"
#include "render/plot.hpp"
#include "render/render.hpp"

namespace bd::report {

std::string default_template_dir() {
  if (const char* e = std::getenv("BD_TEMPLATE_DIR"); e && *e) return e;
  return BD_TEMPLATE_DIR;
}

namespace {
void check_formats(const std::vector<std::string>& formats) {
  for (const auto& f : formats)
    if (f != "pdf" && f != "html")
      throw InputError(std::vector<InputIssue>{{"", "--format", f, "pdf | html (comma separated)"}});
}

std::vector<std::string> write_formats(const std::string& dir, const std::string& stem, const ReportModel& m,
                                       const std::vector<std::string>& formats, const std::string& template_dir) {
  std::vector<std::string> out;
  for (const auto& f : formats) {
    const std::string path = dir + "/" + stem + "." + f;
    if (f == "html") {
      const std::string tmpl = io::read_text_file(template_dir + "/report.html.mustache");
      io::write_text_file(path, render_html(m, tmpl));
    } else {
      const int pages = write_pdf(m, dir, path);
      log::info("report: ", path, " (", pages, " pages)");
    }
    out.push_back(path);
  }
  return out;
}
}  // namespace

std::vector<std::string> write_report(const std::string& dir, const io::Result& r, const std::vector<std::string>& formats,
                                      const std::string& template_dir) {
  check_formats(formats);
  std::filesystem::create_directories(dir + "/images");
  bool missing = false;  // the cairo plots are always in the report: make them when absent
  for (const auto& im : render::planned_images(r))
    if ((im.file == "force_time.png" || im.file == "rim_energy.png") && !std::filesystem::exists(dir + "/images/" + im.file))
      missing = true;
  if (missing) render::render_plots(r, dir + "/images");
  const ReportModel m = build_model(r, dir);
  auto out = write_formats(dir, "report", m, formats, template_dir);
  log::info("report: wrote ", out.size(), " file(s) to ", dir, m.synthetic ? " (SYNTHETIC DATA)" : "");
  return out;
}

std::vector<std::string> write_comparison(const std::string& dir, const std::vector<const io::Result*>& results,
                                          const std::vector<std::string>& labels, const std::vector<std::string>& formats,
                                          const std::string& template_dir) {
  check_formats(formats);
  if (results.empty()) throw InputError("compare: no results to compare");
  std::filesystem::create_directories(dir + "/images");
  std::vector<std::string> out;
  std::string csv =
      "entry,verdict,utilisation,peak_force_N,peak_force_over_FT,stationary_force_N,t_S_s,t_H_s,rim_energy_peak_J,"
      "max_deflection_m,retained_mass_kg,synthetic\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = *results[i];
    const auto& U = r.summary;
    char b[512];
    std::snprintf(b, sizeof b, "%s,%s,%.6g,%.9g,%.6g,%.9g,%.6g,%.6g,%.9g,%.6g,%.9g,%d\n",
                  (i < labels.size() ? labels[i] : r.meta.label("catalog_id")).c_str(), r.verdict.c_str(),
                  U.get("utilisation", NAN), U.get("peak_force_N", NAN), U.get("peak_force_over_FT", NAN),
                  U.get("stationary_force_N", NAN), U.get("t_S_s", NAN), U.get("t_H_s", NAN), U.get("rim_energy_peak_J", NAN),
                  U.get("max_deflection_m", NAN), U.get("retained_mass_kg", NAN), r.meta.synthetic ? 1 : 0);
    csv += b;
  }
  io::write_text_file(dir + "/comparison.csv", csv);
  out.push_back(dir + "/comparison.csv");
  const ReportModel m = build_compare_model(results, labels);
  render::write_plot_png(dir + "/images/compare_forces.png", m.plots[0]);
  out.push_back(dir + "/images/compare_forces.png");
  for (const auto& p : write_formats(dir, "comparison", m, formats, template_dir)) out.push_back(p);
  return out;
}

std::vector<std::string> write_all(const std::string& dir, const io::Result& r, const OutputOptions& o) {
  check_formats(o.formats);
  io::write_result_folder(dir, r);
  std::vector<std::string> out = {dir + "/result.h5", dir + "/summary.json", dir + "/forces.csv", dir + "/vtk"};
  try {
    for (const auto& im : o.render ? render::render_result(r, dir + "/images") : render::render_plots(r, dir + "/images"))
      out.push_back(dir + "/images/" + im.file);
  } catch (const std::runtime_error& e) {
    log::warn(e.what(), "; the report is written without 3-D renders");
    for (const auto& im : render::render_plots(r, dir + "/images")) out.push_back(dir + "/images/" + im.file);
  }
  if (!o.formats.empty())
    for (const auto& p : write_report(dir, r, o.formats)) out.push_back(p);
  return out;
}

std::string end_summary(const io::Result& r, const std::string& dir) {
  const auto& U = r.summary;
  auto q = [&](const char* key) {
    const io::Scalar* s = U.find(key);
    if (!s) return std::string("n/a");
    const auto [v, u] = fmt_quantity(s->value, s->unit);
    return v + " " + u;
  };
  std::string s;
  if (r.meta.synthetic) s += "SYNTHETIC DATA (not a simulation)\n";
  s += "verdict      " + (r.verdict.empty() ? std::string("-") : r.verdict) + "  (utilisation " +
       fmt_number(U.get("utilisation", NAN), 3) + ")\n";
  s += "F_P          " + q("peak_force_N") + "  (F_P/F_T = " + fmt_number(U.get("peak_force_over_FT", NAN), 3) + ")\n";
  s += "F_S          " + q("stationary_force_N") + "\n";
  s += "t_S, t_H     " + q("t_S_s") + ", " + q("t_H_s") + "\n";
  s += "rim energy   " + q("rim_energy_peak_J") + " (peak)\n";
  // Name only what the folder really holds (a --no-render run has no images or report).
  std::string files;
  for (const char* f : {"summary.json", "result.h5", "forces.csv", "vtk", "images", "report.pdf", "report.html"})
    if (std::filesystem::exists(std::filesystem::path(dir) / f))
      files += std::string(files.empty() ? "" : ", ") + f + (std::filesystem::is_directory(std::filesystem::path(dir) / f) ? "/" : "");
  s += "results in   " + dir + "/ (" + files + ")\n";
  return s;
}

}  // namespace bd::report
