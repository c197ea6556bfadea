// Off-screen images of a result (SPEC Sec. 4 `images/`), for the report and the design file:
//   barrier_energy.png   deformed barrier coloured by stretching-energy density with a scalar
//                        bar, at the snapshot of largest rim energy (like paper Fig. 10)
//   flow_before.png, flow_during.png, flow_after.png   grains (spheres coloured by speed),
//                        fluid surface, channel and deformed barrier at three instants
//   force_time.png       force-time plot with F_P, F_S, t_S, t_H marked (cairo, plot.hpp)
//   rim_energy.png       rim-band stretching energy against time with its peak (cairo; only when
//                        the series holds energy: a rigid barrier or no contact has none)
// White background, DejaVu fonts, sizes for an A4 page (1600 x 1000 px at 200 dpi = 203 mm).
// VTK renders through X: render_result opens a DisplayGuard (private Xvfb when DISPLAY is unset).
#pragma once
#include <string>
#include <vector>

#include "io/result.hpp"

namespace bd::render {

/// Image sizes and fonts.
struct RenderOptions {
  int width_px = 1600;   ///< 3-D renders
  int height_px = 1000;
  int plot_width_px = 1600, plot_height_px = 950;
  std::string font_file = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::string bold_font_file = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
};

/// One image of the set: file name inside images/, caption for the report, and the result
/// time it shows (NaN for plots).
struct ImageInfo {
  std::string file, caption;
  double t_s = 0;
};

/// The images render_result makes for `r` (no rendering; used by the report to find them).
std::vector<ImageInfo> planned_images(const io::Result& r);

/// Renders every planned image into `images_dir` (created). Returns what was written.
/// Throws std::runtime_error when no display can be had (see DisplayGuard) or a write fails.
std::vector<ImageInfo> render_result(const io::Result& r, const std::string& images_dir, const RenderOptions& o = {});

/// Only the cairo plots (force_time.png, rim_energy.png); needs no display.
std::vector<ImageInfo> render_plots(const io::Result& r, const std::string& images_dir, const RenderOptions& o = {});

/// True when the rim-energy series holds a positive value (rim_energy.png is planned then).
bool has_rim_energy(const io::Result& r);

/// Index of the barrier snapshot with the largest total stretching energy in the rim band
/// (whole barrier when no rim flags); 0 when there is none.
size_t peak_barrier_snapshot(const io::Result& r);

}  // namespace bd::render
