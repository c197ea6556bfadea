// The report model: what the design report says, as formatted text, built once from a Result
// and written by two writers (HTML through a mustache template, PDF directly with cairo), so
// that both formats always carry the same content (issue 7; SPEC Sec. 1, 3, 4).
#pragma once
#include <string>
#include <vector>

#include "io/result.hpp"
#include "render/plot.hpp"

namespace bd::report {

/// A table of formatted cells; rows have header.size() cells.
struct Table {
  std::string id;                          ///< stable anchor, e.g. "results"
  std::string title;
  std::string intro;                       ///< one paragraph above the table (may be empty)
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;                        ///< small print below the table (sources, rules)
};

/// A symbol and its definition (F_P, F_S, t_S, t_H ...).
struct Definition {
  std::string symbol, text;
};

/// An image of the result folder, path relative to the folder (e.g. "images/force_time.png").
struct Figure {
  std::string file, caption;
  int plot = -1;  ///< index into ReportModel::plots: the PDF draws it as vector graphics; the HTML shows `file`
};

struct ReportModel {
  std::string title, subtitle;
  std::string verdict;        ///< "PASS", "FAIL" or "-" (no verdict)
  std::string verdict_text;   ///< one sentence: largest utilisation and where
  bool synthetic = false;     ///< every page / the page carries "SYNTHETIC DATA"
  std::string version, created_utc, scene_name;
  std::vector<Table> tables;
  std::vector<Definition> definitions;
  std::vector<Figure> figures;
  std::vector<render::PlotSpec> plots;  ///< plots of the figures (same data as their PNG files)
  std::vector<std::string> limits;  ///< statements of model limits
  std::string scene_text;           ///< appendix: the resolved scene
};

/// Builds the design report of one result. `result_dir` is searched for images/ (planned by
/// render::planned_images); missing images are left out, except the force and rim-energy plots,
/// which the PDF always draws and write_report always writes as PNGs for the HTML.
ReportModel build_model(const io::Result& r, const std::string& result_dir);

/// Ranked comparison of several results (`compare ID ID...`): a table of the key figures with
/// units, ranked by largest utilisation (smallest first: most reserve), and the overlaid force
/// curves (images/compare_forces.png).
ReportModel build_compare_model(const std::vector<const io::Result*>& results, const std::vector<std::string>& labels);

/// Number with `sig` significant digits, no exponent for 1e-3 <= |v| < 1e6 ("1108", "0.643").
std::string fmt_number(double v, int sig = 4);
/// Value in a display unit for engineers: N -> kN, N/m -> kN/m, J -> kJ, Pa -> MPa or GPa;
/// other units unchanged. Returns {text, unit}.
std::pair<std::string, std::string> fmt_quantity(double v, const std::string& unit, int sig = 4);

}  // namespace bd::report
