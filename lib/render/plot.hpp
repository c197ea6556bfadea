// Line plots drawn with cairo (no display needed): the force-time plot with F_P, F_S, t_S and
// t_H marked (SPEC Sec. 3 definitions), and overlaid force curves for `compare`. The same
// drawing code paints PNG files and pages of the PDF report (vector output).
#pragma once
#include <string>
#include <vector>

#include "io/result.hpp"

typedef struct _cairo cairo_t;

namespace bd::render {

/// One curve; x and y in SI (s, N); colour as RGB in 0..1.
struct Curve {
  std::string label;
  std::vector<double> x, y;
  double rgb[3] = {0.1, 0.2, 0.6};
  double width = 2.0;  ///< line width in output units (px for PNG, pt for PDF)
  bool dashed = false;
  bool points = false;  ///< also a dot at every data point
};

/// A labelled point (e.g. the peak of a series), drawn as a dot with its text.
struct Mark {
  double x = 0, y = 0;  ///< SI, like the curves
  std::string label;
};

/// The characteristic values of SPEC Sec. 3 to mark on a force plot (SI).
struct ForceMarkers {
  bool show = false;
  double F_P_N = 0, F_S_N = 0;      ///< peak and stationary force
  double t_contact_s = 0;           ///< first contact
  double t_peak_s = 0;              ///< t_contact_s + t_S
  double t_half_begin_s = 0, t_half_end_s = 0;  ///< crossings of F_S + (F_P - F_S)/2 around the peak (t_H)
};

/// What to draw. y values are divided by y_unit_N for display (1e3: kN).
struct PlotSpec {
  std::string title, x_label = "time t [s]", y_label = "force [kN]";
  double y_unit = 1e3;
  std::vector<Curve> curves;
  ForceMarkers markers;
  std::vector<Mark> marks;
  /// Logarithmic axes (decades; non-positive values are left out). A linear y axis starts at 0.
  bool log_x = false, log_y = false;
  bool legend_right = false;  ///< legend in the top right corner (default top left)
  bool synthetic = false;  ///< draws a "SYNTHETIC DATA" watermark
};

/// Paints `p` into the rectangle (0,0)-(w,h) of `cr` (white background included).
/// `font_scale` scales every text and line (1 for a 1600 px wide PNG).
void draw_plot(cairo_t* cr, double w, double h, const PlotSpec& p, double font_scale = 1.0);
/// Writes a PNG of w_px x h_px; throws std::runtime_error naming the path when cairo fails.
void write_plot_png(const std::string& path, const PlotSpec& p, int w_px = 1600, int h_px = 950);

/// Force plot of one result: raw axial force (light), its smoothing spline (bold), the normal
/// force (dashed) and the F_P, F_S, t_S, t_H markers from the summary scalars
/// (peak_force_N, stationary_force_N, first_contact_s, t_S_s) and the smoothed series.
PlotSpec force_plot_spec(const io::Result& r);
/// Rim energy of one result (SPEC Sec. 3): stretching energy of the stiffened top band against
/// time (series rim_energy_J) with its peak (rim_energy_peak_J, else the series maximum) marked.
PlotSpec rim_energy_plot_spec(const io::Result& r);
/// Smoothed axial force of several results on one plot (raw force where no smoothed series).
PlotSpec compare_plot_spec(const std::vector<const io::Result*>& results, const std::vector<std::string>& labels);

/// A distinct colour for curve `i` (colour-blind-safe palette, Okabe & Ito 2008).
void palette(size_t i, double rgb[3]);

}  // namespace bd::render
