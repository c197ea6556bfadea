// The design report of a result folder: report.html (mustache template in templates/) and
// report.pdf (cairo, A4), both from one ReportModel (model.hpp). Also the comparison report
// of `compare ID ID...`.
#pragma once
#include <string>
#include <vector>

#include "io/result.hpp"
#include "report/model.hpp"

namespace bd::report {

/// HTML text of `m` through the mustache template text `tmpl`. Throws bd::InputError naming
/// the template problem when it does not parse.
std::string render_html(const ReportModel& m, const std::string& tmpl);

/// Writes the PDF (A4 portrait) of `m` to `path`; figures are read from `result_dir`
/// (PNG, scaled to the text width) or, for plots, drawn as vector graphics. Returns the
/// number of pages written.
int write_pdf(const ReportModel& m, const std::string& result_dir, const std::string& path);

/// Default template folder: <compiled source dir>/templates.
std::string default_template_dir();

/// Writes report.<fmt> for every fmt in `formats` ("pdf", "html") into `dir`, and the plots
/// images/force_time.png and images/rim_energy.png (when planned) when they are missing (no
/// display needed). Throws bd::InputError for an unknown format. Returns the paths written.
std::vector<std::string> write_report(const std::string& dir, const io::Result& r, const std::vector<std::string>& formats,
                                      const std::string& template_dir = default_template_dir());

/// `compare`: writes into `dir` comparison.csv (one row per entry, SI units in the header),
/// images/compare_forces.png and comparison.<fmt> (ranked summary report). Returns paths.
std::vector<std::string> write_comparison(const std::string& dir, const std::vector<const io::Result*>& results,
                                          const std::vector<std::string>& labels, const std::vector<std::string>& formats,
                                          const std::string& template_dir = default_template_dir());

/// What write_all writes besides the data files.
struct OutputOptions {
  bool render = true;                                ///< VTK renders (needs X or Xvfb); plots are always made
  std::vector<std::string> formats = {"pdf", "html"};  ///< report formats; empty: no report
};

/// Everything a finished run leaves in its folder (SPEC Sec. 4): result.h5, summary.json,
/// forces.csv, vtk/, images/ and report.pdf/.html. A failed render (no display) is logged as a
/// warning and the report is written without the 3-D images. Returns the paths written.
std::vector<std::string> write_all(const std::string& dir, const io::Result& r, const OutputOptions& o = {});

/// A few lines for the end of a run: verdict, F_P, F_S, t_S, t_H, utilisation and where the
/// files are (for the CLI to print on stdout).
std::string end_summary(const io::Result& r, const std::string& dir);

}  // namespace bd::report
