#include "render/render.hpp"

#include <vtkActor.h>
#include <vtkAutoInit.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkContourFilter.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "core/log.hpp"
#include "render/display.hpp"
#include "render/plot.hpp"

VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingFreeType);
VTK_MODULE_INIT(vtkInteractionStyle);

namespace bd::render {

namespace {

struct Stage {
  const char* file;
  const char* name;
  double t_s;
};

/// Before / during / after instants: first and last snapshot, and the one closest to the peak.
std::vector<Stage> stages(const io::Result& r) {
  std::vector<double> ts;
  for (const auto& g : r.grain_snapshots) ts.push_back(g.t_s);
  if (ts.empty())
    for (const auto& f : r.fluid_snapshots) ts.push_back(f.t_s);
  if (ts.empty()) return {};
  double t_peak = r.summary.get_any({"first_contact_s", "t_first_contact_s"}, std::numeric_limits<double>::quiet_NaN()) +
                  r.summary.get("t_S_s", 0);
  if (!std::isfinite(t_peak)) t_peak = 0.5 * (ts.front() + ts.back());
  size_t im = 0;
  for (size_t i = 1; i < ts.size(); ++i)
    if (std::abs(ts[i] - t_peak) < std::abs(ts[im] - t_peak)) im = i;
  // Without a barrier there is no impact: the stages are named by time only.
  const bool impact = r.barrier.n_nodes() > 0;
  std::vector<Stage> s = {{"flow_before.png", impact ? "before impact" : "at the start", ts.front()}};
  if (im != 0 && im + 1 != ts.size()) s.push_back({"flow_during.png", impact ? "during impact" : "mid-run", ts[im]});
  if (ts.size() > 1) s.push_back({"flow_after.png", impact ? "after impact" : "at the end", ts.back()});
  return s;
}

template <class V>
int nearest(const V& snaps, double t) {
  int best = -1;
  for (size_t i = 0; i < snaps.size(); ++i)
    if (best < 0 || std::abs(snaps[i].t_s - t) < std::abs(snaps[size_t(best)].t_s - t)) best = int(i);
  return best;
}

void style_text(vtkTextProperty* p, const RenderOptions& o, double size, bool bold, double r = 0.08, double g = 0.08,
                double b = 0.08) {
  p->SetFontFamily(VTK_FONT_FILE);
  p->SetFontFile((bold ? o.bold_font_file : o.font_file).c_str());
  p->SetFontSize(int(size));
  p->SetColor(r, g, b);
  p->SetBold(0);
  p->SetItalic(0);
  p->SetShadow(0);
}

/// Perceptually ordered blue-cyan-yellow-red map (after the "turbo" map, Mikhailov 2019).
vtkSmartPointer<vtkLookupTable> energy_lut(double lo, double hi) {
  vtkNew<vtkColorTransferFunction> ctf;
  const double pts[][4] = {{0.0, 0.19, 0.07, 0.23}, {0.12, 0.27, 0.42, 0.93}, {0.3, 0.10, 0.80, 0.83},
                           {0.5, 0.45, 0.99, 0.37}, {0.68, 0.95, 0.80, 0.20}, {0.85, 0.97, 0.45, 0.10},
                           {1.0, 0.60, 0.05, 0.02}};
  for (const auto& p : pts) ctf->AddRGBPoint(p[0], p[1], p[2], p[3]);
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  for (int i = 0; i < 256; ++i) {
    double c[3];
    ctf->GetColor(i / 255.0, c);
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  lut->SetTableRange(lo, hi > lo ? hi : lo + 1.0);
  lut->Build();
  return lut;
}

vtkSmartPointer<vtkPolyData> tri_mesh(const std::vector<double>& xyz, const std::vector<int32_t>& tris) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (size_t i = 0; i + 2 < xyz.size(); i += 3) pts->InsertNextPoint(xyz[i], xyz[i + 1], xyz[i + 2]);
  vtkNew<vtkCellArray> cells;
  for (size_t e = 0; e + 2 < tris.size(); e += 3) {
    const vtkIdType ids[3] = {tris[e], tris[e + 1], tris[e + 2]};
    cells->InsertNextCell(3, ids);
  }
  pd->SetPoints(pts);
  pd->SetPolys(cells);
  return pd;
}

vtkSmartPointer<vtkPolyData> channel_mesh(const io::Result& r) {
  const double D = r.meta.load_case.get("channel_diameter_m", 0), L = r.meta.load_case.get("channel_length_m", 0);
  if (!(D > 0 && L > 0)) return nullptr;
  // Only the stretch around the barrier (17 m upstream, 7 m downstream) when its position is known.
  const double xb = r.meta.load_case.get("barrier_x_m", -1.0);
  const double xa = xb > 0 ? std::max(0.0, xb - 17.0) : 0.0, xe = xb > 0 ? std::min(L, xb + 7.0) : L;
  std::vector<double> xyz;
  std::vector<int32_t> tri;
  const int nx = 40, na = 32;
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= na; ++j) {
      const double a = M_PI + M_PI * j / na;
      xyz.insert(xyz.end(), {xa + (xe - xa) * i / nx, 0.5 * D * std::cos(a), 0.5 * D * std::sin(a)});
    }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < na; ++j) {
      const int a = i * (na + 1) + j, b = a + na + 1;
      tri.insert(tri.end(), {a, b, b + 1, a, b + 1, a + 1});
    }
  return tri_mesh(xyz, tri);
}

void add_text(vtkRenderer* ren, const RenderOptions& o, const std::string& s, double x, double y, double size, bool bold,
              int justify = 0) {
  vtkNew<vtkTextActor> t;
  t->SetInput(s.c_str());
  style_text(t->GetTextProperty(), o, size, bold);
  t->GetTextProperty()->SetJustification(justify);
  t->GetTextProperty()->SetVerticalJustificationToTop();
  t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedDisplay();
  t->GetPositionCoordinate()->SetValue(x, y);
  ren->AddActor2D(t);
}

void add_watermark(vtkRenderer* ren, const RenderOptions& o) {
  vtkNew<vtkTextActor> t;
  t->SetInput("SYNTHETIC DATA");
  style_text(t->GetTextProperty(), o, 96, true, 0.85, 0.1, 0.1);
  t->GetTextProperty()->SetOpacity(0.35);
  t->GetTextProperty()->SetJustificationToCentered();
  t->GetTextProperty()->SetVerticalJustificationToCentered();
  t->GetTextProperty()->SetOrientation(20);
  t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedDisplay();
  t->GetPositionCoordinate()->SetValue(0.5, 0.5);
  ren->AddActor2D(t);
}

vtkSmartPointer<vtkScalarBarActor> scalar_bar(vtkLookupTable* lut, const std::string& title, const RenderOptions& o,
                                              double x, double y, double w, double h) {
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(lut);
  bar->SetTitle(title.c_str());
  bar->SetNumberOfLabels(6);
  bar->SetLabelFormat("%.3g");
  bar->SetOrientationToVertical();
  bar->UnconstrainedFontSizeOn();
  style_text(bar->GetTitleTextProperty(), o, 26, true);
  style_text(bar->GetLabelTextProperty(), o, 22, false);
  bar->SetBarRatio(0.25);
  bar->SetTextPad(6);
  bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedDisplay();
  bar->GetPositionCoordinate()->SetValue(x, y);
  bar->SetWidth(w);
  bar->SetHeight(h);
  return bar;
}

void write_png(vtkRenderWindow* win, const std::string& path) {
  win->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputConnection(grab->GetOutputPort());
  w->Write();
  if (!std::filesystem::exists(path)) throw std::runtime_error("render: cannot write " + path);
}

/// A window with a 3-D renderer and a transparent 2-D overlay layer for texts and bars; the
/// camera's window centre shifts the 3-D picture left and down to leave room for them.
/// (FXAA stays off: under Xvfb/llvmpipe it blanks the frame.)
struct Scene {
  vtkNew<vtkRenderWindow> win;
  vtkNew<vtkRenderer> ren;
  vtkNew<vtkRenderer> overlay;
  Scene(const RenderOptions& o) {
    win->SetOffScreenRendering(1);
    win->SetSize(o.width_px, o.height_px);
    win->SetNumberOfLayers(2);
    win->AddRenderer(ren);
    win->AddRenderer(overlay);
    ren->SetLayer(0);
    ren->SetBackground(1, 1, 1);
    overlay->SetLayer(1);
    overlay->SetViewport(0.0, 0.0, 1.0, 1.0);
    overlay->InteractiveOff();
  }
};

std::string time_text(double t) {
  char b[64];
  std::snprintf(b, sizeof b, "t = %.2f s", t);
  return b;
}

vtkSmartPointer<vtkActor> barrier_actor(const io::Result& r, const io::BarrierSnapshot& s, vtkLookupTable* lut) {
  auto pd = tri_mesh(s.positions_m, r.barrier.triangles);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  if (lut) {
    vtkNew<vtkDoubleArray> e;
    e->SetName("stretching_energy_density_J_m2");
    for (double v : s.stretching_energy_density_J_m2) e->InsertNextValue(v);
    pd->GetCellData()->SetScalars(e);
    mapper->SetLookupTable(lut);
    mapper->SetScalarModeToUseCellData();
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
  } else {
    mapper->ScalarVisibilityOff();
  }
  mapper->SetInputData(pd);
  auto a = vtkSmartPointer<vtkActor>::New();
  a->SetMapper(mapper);
  a->GetProperty()->EdgeVisibilityOn();
  a->GetProperty()->SetEdgeColor(0.35, 0.35, 0.35);
  a->GetProperty()->SetLineWidth(1.0);
  if (!lut) a->GetProperty()->SetColor(0.55, 0.62, 0.72);
  a->GetProperty()->SetAmbient(0.25);
  a->GetProperty()->SetDiffuse(0.8);
  return a;
}

void render_barrier_energy(const io::Result& r, const std::string& path, const RenderOptions& o) {
  const size_t k = peak_barrier_snapshot(r);
  const auto& s = r.barrier_snapshots[k];
  const auto& e = s.stretching_energy_density_J_m2;
  const double hi = e.empty() ? 1.0 : *std::max_element(e.begin(), e.end());
  auto lut = energy_lut(0.0, hi);
  Scene sc(o);
  sc.ren->AddActor(barrier_actor(r, s, lut));
  sc.overlay->AddActor2D(scalar_bar(lut, "stretching energy\ndensity [J/m\xc2\xb2]", o, 0.84, 0.12, 0.12, 0.72));
  add_text(sc.overlay, o, "Barrier stretching-energy density, " + time_text(s.t_s), 0.03, 0.97, 34, true);
  char b[200];
  double dmax = 0;  // largest displacement in this snapshot (not the run maximum)
  for (size_t i = 0; i + 2 < s.positions_m.size() && i + 2 < r.barrier.reference_positions_m.size(); i += 3) {
    const double dx = s.positions_m[i] - r.barrier.reference_positions_m[i], dy = s.positions_m[i + 1] - r.barrier.reference_positions_m[i + 1],
                 dz = s.positions_m[i + 2] - r.barrier.reference_positions_m[i + 2];
    dmax = std::max(dmax, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  std::snprintf(b, sizeof b, "deformed mesh seen from upstream; largest displacement here %.3g m; peak %.3g J/m\xc2\xb2",
                dmax, hi);
  add_text(sc.overlay, o, b, 0.03, 0.915, 24, false);
  if (r.meta.synthetic) add_watermark(sc.overlay, o);
  sc.ren->ResetCamera();
  auto* cam = sc.ren->GetActiveCamera();
  double c[3];
  cam->GetFocalPoint(c);
  cam->SetViewUp(0, 0, 1);
  cam->SetPosition(c[0] - 14.0, c[1] - 4.0, c[2] + 3.0);
  sc.ren->ResetCamera();
  cam->Zoom(1.15);
  cam->SetWindowCenter(0.2, 0.1);
  write_png(sc.win, path);
}

void render_flow(const io::Result& r, const Stage& st, const std::string& path, const RenderOptions& o) {
  Scene sc(o);
  if (auto ch = channel_mesh(r)) {
    vtkNew<vtkPolyDataMapper> m;
    m->SetInputData(ch);
    vtkNew<vtkActor> a;
    a->SetMapper(m);
    a->GetProperty()->SetColor(0.86, 0.86, 0.84);
    a->GetProperty()->SetAmbient(0.35);
    sc.ren->AddActor(a);
  }
  double vmax = 1.0;
  for (const auto& g : r.grain_snapshots)
    for (size_t i = 0; i + 2 < g.velocity_m_s.size(); i += 3)
      vmax = std::max(vmax, std::sqrt(g.velocity_m_s[i] * g.velocity_m_s[i] + g.velocity_m_s[i + 1] * g.velocity_m_s[i + 1] +
                                      g.velocity_m_s[i + 2] * g.velocity_m_s[i + 2]));
  auto lut = energy_lut(0.0, std::ceil(vmax));
  const int gi = nearest(r.grain_snapshots, st.t_s);
  if (gi >= 0) {
    const auto& g = r.grain_snapshots[size_t(gi)];
    vtkNew<vtkPolyData> pd;
    vtkNew<vtkPoints> pts;
    vtkNew<vtkDoubleArray> rad, spd;
    rad->SetName("radius_m");
    spd->SetName("speed_m_s");
    for (size_t i = 0; i < g.n_grains(); ++i) {
      pts->InsertNextPoint(g.positions_m[3 * i], g.positions_m[3 * i + 1], g.positions_m[3 * i + 2]);
      rad->InsertNextValue(g.radius_m[i]);
      const double* v = &g.velocity_m_s[3 * i];
      spd->InsertNextValue(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    }
    pd->SetPoints(pts);
    pd->GetPointData()->AddArray(rad);
    pd->GetPointData()->SetScalars(spd);
    vtkNew<vtkSphereSource> sph;
    sph->SetRadius(1.0);
    sph->SetThetaResolution(14);
    sph->SetPhiResolution(10);
    vtkNew<vtkGlyph3DMapper> gm;
    gm->SetInputData(pd);
    gm->SetSourceConnection(sph->GetOutputPort());
    gm->SetScaleArray("radius_m");
    gm->SetScaleModeToScaleByMagnitude();
    gm->SetLookupTable(lut);
    gm->UseLookupTableScalarRangeOn();
    gm->ScalarVisibilityOn();
    vtkNew<vtkActor> a;
    a->SetMapper(gm);
    a->GetProperty()->SetAmbient(0.2);
    sc.ren->AddActor(a);
    sc.overlay->AddActor2D(scalar_bar(lut, "grain speed\n[m/s]", o, 0.86, 0.12, 0.1, 0.66));
  }
  const int fi = nearest(r.fluid_snapshots, st.t_s);
  if (fi >= 0) {
    const auto& f = r.fluid_snapshots[size_t(fi)];
    vtkSmartPointer<vtkPolyData> surf;
    if (f.kind == "surface") {
      surf = tri_mesh(f.vertices_m, f.triangles);
    } else if (f.dims[0] > 1 && f.dims[1] > 1 && f.dims[2] > 1) {
      // Free surface of a fill-level image: the 0.5 iso-surface of the fill level at cell
      // centres (the interface position of the mass-tracking free surface, Koerner et al. 2005).
      vtkNew<vtkImageData> img;
      img->SetDimensions(f.dims[0], f.dims[1], f.dims[2]);
      img->SetOrigin(f.origin_m[0], f.origin_m[1], f.origin_m[2]);
      img->SetSpacing(f.dx_m, f.dx_m, f.dx_m);
      vtkNew<vtkFloatArray> fill;
      fill->SetName("fill_level");
      fill->SetNumberOfValues(vtkIdType(f.fill.size()));
      for (size_t i = 0; i < f.fill.size(); ++i) fill->SetValue(vtkIdType(i), f.fill[i]);
      img->GetPointData()->SetScalars(fill);
      vtkNew<vtkContourFilter> iso;
      iso->SetInputData(img);
      iso->SetValue(0, 0.5);
      iso->Update();
      surf = iso->GetOutput();
    }
    if (surf && surf->GetNumberOfPoints() > 0) {
      vtkNew<vtkPolyDataNormals> nrm;
      nrm->SetInputData(surf);
      vtkNew<vtkPolyDataMapper> m;
      m->SetInputConnection(nrm->GetOutputPort());
      m->ScalarVisibilityOff();
      vtkNew<vtkActor> a;
      a->SetMapper(m);
      a->GetProperty()->SetColor(0.62, 0.47, 0.30);
      a->GetProperty()->SetOpacity(0.55);
      sc.ren->AddActor(a);
    }
  }
  const int bi = nearest(r.barrier_snapshots, st.t_s);
  if (bi >= 0) sc.ren->AddActor(barrier_actor(r, r.barrier_snapshots[size_t(bi)], nullptr));
  std::string title = "Flow " + std::string(st.name) + ", " + time_text(st.t_s);
  add_text(sc.overlay, o, title, 0.03, 0.97, 34, true);
  std::string legend;
  if (gi >= 0) legend += "grains coloured by speed";
  if (fi >= 0) legend += std::string(legend.empty() ? "" : "; ") + "brown: fluid free surface";
  if (bi >= 0) legend += std::string(legend.empty() ? "" : "; ") + "blue-grey: barrier";
  add_text(sc.overlay, o, legend, 0.03, 0.915, 24, false);
  if (r.meta.synthetic) add_watermark(sc.overlay, o);
  sc.ren->ResetCamera();
  auto* cam = sc.ren->GetActiveCamera();
  const double xb = r.meta.load_case.get("barrier_x_m", 0.0);
  const double fx = xb > 0 ? xb - 5.0 : cam->GetFocalPoint()[0];
  cam->SetFocalPoint(fx, 0.0, -2.5);
  cam->SetViewUp(0, 0, 1);
  cam->SetPosition(fx - 11.0, -11.0, 12.0);
  cam->SetViewAngle(46);
  cam->SetWindowCenter(0.12, 0.05);
  sc.ren->ResetCameraClippingRange();
  write_png(sc.win, path);
}

}  // namespace

size_t peak_barrier_snapshot(const io::Result& r) {
  size_t best = 0;
  double best_e = -1;
  for (size_t k = 0; k < r.barrier_snapshots.size(); ++k) {
    const auto& e = r.barrier_snapshots[k].stretching_energy_density_J_m2;
    double s = 0;
    for (size_t i = 0; i < e.size(); ++i)
      if (r.barrier.rim_element.empty() || r.barrier.rim_element[i]) s += e[i];
    if (s > best_e) best_e = s, best = k;
  }
  return best;
}

bool has_rim_energy(const io::Result& r) {
  const auto& e = r.series.rim_energy_J;
  return std::any_of(e.begin(), e.end(), [](double x) { return x > 0; });
}

std::vector<ImageInfo> planned_images(const io::Result& r) {
  std::vector<ImageInfo> v;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!r.series.t_s.empty())
    v.push_back({"force_time.png",
                 "Grain force on the barrier against time, with the peak F_P, the stationary force F_S, the peak "
                 "delay t_S and the burst duration t_H marked.",
                 nan});
  if (has_rim_energy(r))
    v.push_back({"rim_energy.png",
                 "Stretching (membrane) energy of the stiffened rim band against time, with its peak marked "
                 "(SPEC Sec. 3 rim energy).",
                 nan});
  if (!r.barrier_snapshots.empty()) {
    const double t = r.barrier_snapshots[peak_barrier_snapshot(r)].t_s;
    v.push_back({"barrier_energy.png",
                 "Stretching (membrane) energy density on the deformed barrier at " + time_text(t) +
                     ", the snapshot of largest rim energy (compare paper Fig. 10).",
                 t});
  }
  for (const auto& s : stages(r))
    v.push_back({s.file, "Grains, fluid surface and barrier " + std::string(s.name) + ", " + time_text(s.t_s) + ".", s.t_s});
  return v;
}

std::vector<ImageInfo> render_plots(const io::Result& r, const std::string& dir, const RenderOptions& o) {
  std::filesystem::create_directories(dir);
  std::vector<ImageInfo> out;
  for (const auto& im : planned_images(r))
    if (im.file == "force_time.png" || im.file == "rim_energy.png") {
      write_plot_png(dir + "/" + im.file, im.file == "force_time.png" ? force_plot_spec(r) : rim_energy_plot_spec(r),
                     o.plot_width_px, o.plot_height_px);
      out.push_back(im);
    }
  return out;
}

std::vector<ImageInfo> render_result(const io::Result& r, const std::string& dir, const RenderOptions& o) {
  std::vector<ImageInfo> out = render_plots(r, dir, o);
  const auto plan = planned_images(r);
  if (plan.size() == out.size()) return out;
  DisplayGuard display;
  const auto st = stages(r);
  for (const auto& im : plan) {
    const std::string path = dir + "/" + im.file;
    if (im.file == "barrier_energy.png") {
      render_barrier_energy(r, path, o);
    } else {
      bool done = false;
      for (const auto& s : st)
        if (im.file == s.file) {
          render_flow(r, s, path, o);
          done = true;
        }
      if (!done) continue;
    }
    out.push_back(im);
    log::info("render: wrote ", path);
  }
  return out;
}

}  // namespace bd::render
