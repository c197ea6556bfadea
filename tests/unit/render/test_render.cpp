// Tests of lib/render: images are not blank (pixel statistics), the plot needs no display,
// a clear error when no display can be had, and the VTK files of lib/io load in VTK itself.
#include <gtest/gtest.h>

#include <cairo.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "io/synthetic.hpp"
#include "io/text.hpp"
#include "render/display.hpp"
#include "render/plot.hpp"
#include "render/render.hpp"
#include "render/vtk_check.hpp"

namespace fs = std::filesystem;
using namespace bd;

namespace {
std::string tmpdir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("bd_render_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

struct PixelStats {
  int w = 0, h = 0;
  double non_white = 0;      ///< fraction of pixels with any channel below 240
  double lum_std = 0;        ///< standard deviation of luminance (0..255)
  size_t n_colours = 0;      ///< distinct colours after quantising to 5 bits per channel
  double saturated = 0;      ///< fraction of clearly coloured pixels (max-min channel > 60)
};

PixelStats stats(const std::string& png) {
  PixelStats s;
  cairo_surface_t* sf = cairo_image_surface_create_from_png(png.c_str());
  if (cairo_surface_status(sf) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(sf);
    return s;
  }
  s.w = cairo_image_surface_get_width(sf);
  s.h = cairo_image_surface_get_height(sf);
  const int stride = cairo_image_surface_get_stride(sf);
  const unsigned char* d = cairo_image_surface_get_data(sf);
  std::set<unsigned> colours;
  double sum = 0, sum2 = 0;
  size_t nw = 0, sat = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) {
      const unsigned px = *reinterpret_cast<const uint32_t*>(d + y * stride + 4 * x);
      const int r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
      const double l = 0.2126 * r + 0.7152 * g + 0.0722 * b;
      sum += l;
      sum2 += l * l;
      if (r < 240 || g < 240 || b < 240) ++nw;
      if (std::max({r, g, b}) - std::min({r, g, b}) > 60) ++sat;
      colours.insert(((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3));
    }
  const double n = double(s.w) * s.h;
  s.non_white = nw / n;
  s.lum_std = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  s.n_colours = colours.size();
  s.saturated = sat / n;
  cairo_surface_destroy(sf);
  return s;
}
}  // namespace

// Non-blank thresholds (our own acceptance criteria, not physics): a blank or single-colour
// image has non_white = 0 or 1 and lum_std = 0; a legible render on white covers at least 5 %
// of the page with content, has contrast (lum_std > 15) and colour (> 100 quantised colours,
// > 1 % clearly coloured pixels from the colour maps).
TEST(RenderPlot, ForcePlotIsNotBlankAndNeedsNoDisplay) {
  const io::Result r = io::make_synthetic({.n_grains = 20, .node_spacing_m = 0.5, .n_times = 400});
  const std::string d = tmpdir("plot");
  const auto out = render::render_plots(r, d);
  ASSERT_EQ(out.size(), 2u);  // force_time.png and rim_energy.png
  for (const char* f : {"force_time.png", "rim_energy.png"}) {
    SCOPED_TRACE(f);
    const PixelStats s = stats(d + "/" + f);
    EXPECT_EQ(s.w, 1600);
    EXPECT_EQ(s.h, 950);
    EXPECT_GT(s.non_white, 0.03);
    EXPECT_LT(s.non_white, 0.6);
    EXPECT_GT(s.lum_std, 15.0);
    EXPECT_GT(s.saturated, 0.005);
  }
  fs::remove_all(d);
}

// Rim energy (SPEC Sec. 3): the peak mark sits on the series maximum, which the synthetic
// result makes equal to rim_energy_peak_J; a result without rim energy plans no rim plot.
TEST(RenderPlot, RimEnergyPlotMarksThePeak) {
  io::Result r = io::make_synthetic({.n_grains = 20, .node_spacing_m = 0.5, .n_times = 300});
  const auto p = render::rim_energy_plot_spec(r);
  ASSERT_EQ(p.curves.size(), 1u);
  ASSERT_EQ(p.marks.size(), 1u);
  const auto& e = r.series.rim_energy_J;
  const size_t ip = size_t(std::max_element(e.begin(), e.end()) - e.begin());
  EXPECT_NEAR(p.marks[0].y, r.summary.get("rim_energy_peak_J", -1), 1e-9 * p.marks[0].y);
  EXPECT_NEAR(p.marks[0].y, e[ip], 1e-9 * e[ip]);
  EXPECT_EQ(p.marks[0].x, r.series.t_s[ip]);
  std::fill(r.series.rim_energy_J.begin(), r.series.rim_energy_J.end(), 0.0);  // a rigid barrier
  for (const auto& im : render::planned_images(r)) EXPECT_NE(im.file, "rim_energy.png");
}

// Log-log plot (the convergence study's error against cost): decades, points, not blank.
TEST(RenderPlot, LogLogPlotIsNotBlank) {
  render::PlotSpec p;
  p.title = "error against cost";
  p.y_unit = 1;
  p.log_x = p.log_y = true;
  render::Curve c;
  c.label = "F_P";
  c.x = {1.5, 6.0, 24.0};
  c.y = {0.2, 0.05, 0.0125};
  c.points = true;
  p.curves.push_back(c);
  c.label = "with a zero";  // a non-positive value is left out, not drawn at -infinity
  c.y = {0.3, 0.0, 0.01};
  p.curves.push_back(c);
  const std::string d = tmpdir("loglog");
  render::write_plot_png(d + "/p.png", p);
  render::PlotSpec frame = p;  // the same axes without data
  frame.curves.clear();
  frame.log_x = frame.log_y = true;
  render::write_plot_png(d + "/frame.png", frame);
  const PixelStats s = stats(d + "/p.png"), f = stats(d + "/frame.png");
  EXPECT_EQ(s.w, 1600);
  // A sparse line plot covers little of the page. The two curves span about 1000 px each at
  // width 2 (5 px at scale 1 with the dots): they must add at least 1500 coloured pixels, i.e. one
  // 2 px line over 750 px, beyond the empty frame (a blank or axes-only image adds none).
  const double px = double(s.w) * s.h;
  EXPECT_GT((s.non_white - f.non_white) * px, 1500.0);
  EXPECT_GT((s.saturated - f.saturated) * px, 1500.0);
  EXPECT_GT(s.lum_std, 15.0);
  fs::remove_all(d);
}

TEST(RenderDisplay, ClearErrorWhenXvfbCannotStart) {
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  ::unsetenv("DISPLAY");
  try {
    render::DisplayGuard g("/nonexistent/Xvfb");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("DISPLAY is unset"), std::string::npos) << m;
  }
  if (!saved.empty()) ::setenv("DISPLAY", saved.c_str(), 1);
}

// Fill-level fluid snapshots (what lib/sim writes); the surface kind is rendered in the report test.
TEST(RenderVtk, ImagesAreNotBlank) {
  const io::Result r = io::make_synthetic({.n_grains = 300, .fill_level_fluid = true});
  const std::string d = tmpdir("vtk");
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  ::unsetenv("DISPLAY");  // as in CI: the renderer must start its own Xvfb
  std::vector<render::ImageInfo> out;
  try {
    out = render::render_result(r, d);
  } catch (const std::runtime_error& e) {
    if (!saved.empty()) ::setenv("DISPLAY", saved.c_str(), 1);
    FAIL() << e.what();
  }
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr) << "the private Xvfb must be stopped and DISPLAY restored";
  if (!saved.empty()) ::setenv("DISPLAY", saved.c_str(), 1);
  ASSERT_EQ(out.size(), 6u);
  for (const auto& im : out) {
    const PixelStats s = stats(d + "/" + im.file);
    SCOPED_TRACE(im.file);
    EXPECT_EQ(s.w, 1600);
    EXPECT_EQ(s.h, im.file == "force_time.png" || im.file == "rim_energy.png" ? 950 : 1000);
    // The one-curve rim-energy plot is held to the line-plot criteria of ForcePlotIsNotBlank;
    // the renders and the three-curve force plot to the render criteria.
    const bool line_plot = im.file == "rim_energy.png";
    EXPECT_GT(s.non_white, line_plot ? 0.03 : 0.05);
    EXPECT_GT(s.lum_std, 15.0);
    EXPECT_GT(s.n_colours, 100u);
    EXPECT_GT(s.saturated, line_plot ? 0.005 : 0.01);
  }
  if (const char* keep = std::getenv("BD_KEEP_TEST_IMAGES")) {
    fs::create_directories(keep);
    for (const auto& im : out) fs::copy_file(d + "/" + im.file, std::string(keep) + "/" + im.file, fs::copy_options::overwrite_existing);
  }
  fs::remove_all(d);
}

// The files lib/io writes load in VTK's own XML readers with the counts of the result.
TEST(RenderVtk, IoFilesLoadInVtkReaders) {
  for (bool fill : {false, true}) {
    const io::Result r = io::make_synthetic({.n_grains = 77, .node_spacing_m = 0.5, .n_times = 40, .fill_level_fluid = fill});
    const std::string d = tmpdir(fill ? "readfill" : "readsurf");
    io::write_result_folder(d, r);
    const auto b = render::read_vtk_info(d + "/vtk/barrier_000001.vtu");
    EXPECT_EQ(b.n_points, long(r.barrier.n_nodes()));
    EXPECT_EQ(b.n_cells, long(r.barrier.n_elements()));
    EXPECT_TRUE(b.has("stretching_energy_density_J_m2"));
    EXPECT_TRUE(b.has("membrane_force_N_m"));
    EXPECT_TRUE(b.has("displacement_m"));
    EXPECT_NEAR(b.range_max("stretching_energy_density_J_m2"),
                *std::max_element(r.barrier_snapshots[1].stretching_energy_density_J_m2.begin(),
                                  r.barrier_snapshots[1].stretching_energy_density_J_m2.end()),
                0.0);  // binary Float64: exact
    const auto g = render::read_vtk_info(d + "/vtk/grains_000000.vtp");
    EXPECT_EQ(g.n_points, 77);
    EXPECT_TRUE(g.has("radius_m"));
    EXPECT_TRUE(g.has("velocity_m_s"));
    const auto f = render::read_vtk_info(d + (fill ? "/vtk/fluid_000000.vti" : "/vtk/fluid_000000.vtp"));
    if (fill) {
      const auto& fs0 = r.fluid_snapshots[0];
      EXPECT_EQ(f.n_points, long(fs0.dims[0]) * fs0.dims[1] * fs0.dims[2]);
      EXPECT_TRUE(f.has("fill_level"));
    } else {
      EXPECT_EQ(f.n_points, long(r.fluid_snapshots[0].vertices_m.size() / 3));
      EXPECT_EQ(f.n_cells, long(r.fluid_snapshots[0].triangles.size() / 3));
    }
    const auto p = render::read_vtk_info(d + "/vtk/barrier.pvd");
    EXPECT_EQ(p.n_timesteps, 3);
    fs::remove_all(d);
  }
}
