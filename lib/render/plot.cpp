#include "render/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace bd::render {

void palette(size_t i, double rgb[3]) {
  // Okabe & Ito (2008) colour-blind-safe set, without yellow (illegible on white).
  static const double c[7][3] = {{0.000, 0.447, 0.698}, {0.835, 0.369, 0.000}, {0.000, 0.620, 0.451},
                                 {0.800, 0.475, 0.655}, {0.337, 0.706, 0.914}, {0.902, 0.624, 0.000},
                                 {0.0, 0.0, 0.0}};
  for (int k = 0; k < 3; ++k) rgb[k] = c[i % 7][k];
}

namespace {

double nice_step(double range, int n_target) {
  if (!(range > 0)) return 1.0;
  const double raw = range / n_target, p = std::pow(10.0, std::floor(std::log10(raw))), f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

std::string fmt(double v, double step) {
  char b[32];
  const int dec = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(b, sizeof b, "%.*f", dec, std::abs(v) < 1e-12 * step ? 0.0 : v);
  return b;
}

void text_at(cairo_t* cr, double x, double y, const std::string& s, double ax, double ay) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - ax * e.width - e.x_bearing, y - ay * e.height - e.y_bearing);
  cairo_show_text(cr, s.c_str());
}

void font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

}  // namespace

void draw_plot(cairo_t* cr, double w, double h, const PlotSpec& p, double s) {
  cairo_save(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, 0, 0, w, h);
  cairo_fill(cr);

  // Axis ranges in plotted coordinates (log10 of the value on a log axis; y in display units).
  auto tx = [&](double x) { return p.log_x ? std::log10(x) : x; };
  auto ty = [&](double y) { return p.log_y ? std::log10(y / p.y_unit) : y / p.y_unit; };
  auto usable = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!p.log_x || x > 0) && (!p.log_y || y > 0);
  };
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = p.log_y ? -1e300 : 0;
  auto extend = [&](double x, double y) {
    if (!usable(x, y)) return;
    x0 = std::min(x0, tx(x));
    x1 = std::max(x1, tx(x));
    y0 = std::min(y0, ty(y));
    y1 = std::max(y1, ty(y));
  };
  for (const auto& c : p.curves)
    for (size_t i = 0; i < c.x.size() && i < c.y.size(); ++i) extend(c.x[i], c.y[i]);
  for (const auto& mk : p.marks) extend(mk.x, mk.y);
  double ybot = 0, ytop = 0, ys = 1, xs = 1;
  if (p.log_x) {
    if (!(x1 >= x0)) x0 = 0, x1 = 1;
    x0 = std::floor(x0 - 0.1), x1 = std::ceil(x1 + 0.1);  // a tenth of a decade clear of the frame
    if (x1 - x0 < 1) x1 = x0 + 1;
  } else {
    if (!(x1 > x0)) x0 = 0, x1 = 1;
    xs = nice_step(x1 - x0, 10);
  }
  if (p.log_y) {
    if (!(y1 >= y0)) y0 = 0, y1 = 1;
    ybot = std::floor(y0 - 0.1), ytop = std::ceil(y1 + 0.1);
    if (ytop - ybot < 1) ytop = ybot + 1;
  } else {
    if (!(y1 > 0)) y1 = 1;
    ys = nice_step(y1 * 1.08, 6);
    ytop = std::ceil(y1 * 1.12 / ys) * ys;
  }
  const double L = 120 * s, R = 40 * s, T = (p.title.empty() ? 30 : 75) * s, B = 95 * s;
  const double pw = w - L - R, ph = h - T - B;
  // X, Y take plotted coordinates (after tx / ty); PX, PY take data values.
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * pw; };
  auto Y = [&](double y) { return T + ph - (y - ybot) / (ytop - ybot) * ph; };
  auto PX = [&](double x) { return X(tx(x)); };
  auto PY = [&](double y) { return Y(ty(y)); };

  // Grid and ticks: nice steps on a linear axis, decades (minor lines at 2..9) on a log axis.
  font(cr, 22 * s);
  cairo_set_line_width(cr, 1.0 * s);
  auto decade = [](double k) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", std::pow(10.0, k));
    return std::string(b);
  };
  auto grid_line = [&](double xa, double ya, double xb, double yb, double grey) {
    cairo_set_source_rgb(cr, grey, grey, grey);
    cairo_move_to(cr, xa, ya);
    cairo_line_to(cr, xb, yb);
    cairo_stroke(cr);
  };
  if (p.log_y) {
    for (double k = ybot; k <= ytop + 1e-9; k += 1) {
      grid_line(L, Y(k), L + pw, Y(k), 0.85);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      text_at(cr, L - 12 * s, Y(k), decade(k), 1.0, 0.5);
      for (int m = 2; m <= 9 && k + 1 <= ytop + 1e-9; ++m) grid_line(L, Y(k + std::log10(m)), L + pw, Y(k + std::log10(m)), 0.94);
    }
  } else {
    for (double y = 0; y <= ytop + 1e-9 * ys; y += ys) {
      grid_line(L, Y(y), L + pw, Y(y), 0.88);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      text_at(cr, L - 12 * s, Y(y), fmt(y, ys), 1.0, 0.5);
    }
  }
  if (p.log_x) {
    for (double k = x0; k <= x1 + 1e-9; k += 1) {
      grid_line(X(k), T, X(k), T + ph, 0.85);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      text_at(cr, X(k), T + ph + 12 * s, decade(k), 0.5, 0.0);
      for (int m = 2; m <= 9 && k + 1 <= x1 + 1e-9; ++m) grid_line(X(k + std::log10(m)), T, X(k + std::log10(m)), T + ph, 0.94);
    }
  } else {
    for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-9 * xs; x += xs) {
      grid_line(X(x), T, X(x), T + ph, 0.88);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      text_at(cr, X(x), T + ph + 12 * s, fmt(x, xs), 0.5, 0.0);
    }
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1.6 * s);
  cairo_rectangle(cr, L, T, pw, ph);
  cairo_stroke(cr);
  font(cr, 24 * s);
  text_at(cr, L + pw / 2, h - 22 * s, p.x_label, 0.5, 1.0);
  cairo_save(cr);
  cairo_translate(cr, 30 * s, T + ph / 2);
  cairo_rotate(cr, -M_PI / 2);
  text_at(cr, 0, 0, p.y_label, 0.5, 0.5);
  cairo_restore(cr);
  if (!p.title.empty()) {
    font(cr, 28 * s, true);
    text_at(cr, L, 24 * s, p.title, 0.0, 0.0);
  }

  // Curves, clipped to the frame.
  cairo_save(cr);
  cairo_rectangle(cr, L, T, pw, ph);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const auto& c : p.curves) {
    const size_t n = std::min(c.x.size(), c.y.size());
    if (n < 2) continue;
    cairo_set_source_rgb(cr, c.rgb[0], c.rgb[1], c.rgb[2]);
    cairo_set_line_width(cr, c.width * s);
    const double dash[2] = {10 * s, 6 * s};
    cairo_set_dash(cr, dash, c.dashed ? 2 : 0, 0);
    bool pen = false;  // a point a log axis cannot show breaks the line
    for (size_t i = 0; i < n; ++i) {
      if (!usable(c.x[i], c.y[i])) {
        pen = false;
        continue;
      }
      if (pen) cairo_line_to(cr, PX(c.x[i]), PY(c.y[i]));
      else cairo_move_to(cr, PX(c.x[i]), PY(c.y[i]));
      pen = true;
    }
    cairo_stroke(cr);
    if (c.points)
      for (size_t i = 0; i < n; ++i)
        if (usable(c.x[i], c.y[i])) {
          cairo_arc(cr, PX(c.x[i]), PY(c.y[i]), 3.2 * c.width * s, 0, 2 * M_PI);
          cairo_fill(cr);
        }
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  // Labelled points.
  font(cr, 22 * s, true);
  for (const auto& mk : p.marks) {
    if (!usable(mk.x, mk.y)) continue;
    cairo_set_source_rgb(cr, 0.75, 0.1, 0.1);
    cairo_arc(cr, PX(mk.x), PY(mk.y), 7 * s, 0, 2 * M_PI);
    cairo_fill(cr);
    const bool right_half = PX(mk.x) > L + 0.6 * pw;
    text_at(cr, PX(mk.x) + (right_half ? -14 : 14) * s, PY(mk.y) - 10 * s, mk.label, right_half ? 1.0 : 0.0, 1.0);
  }

  // Markers: F_P, F_S lines; t_S arrow from first contact to the peak; t_H bracket at half height.
  const auto& m = p.markers;
  if (m.show) {
    const double red[3] = {0.75, 0.1, 0.1}, grn[3] = {0.0, 0.45, 0.25};
    const double dash[2] = {8 * s, 6 * s};
    font(cr, 22 * s, true);
    cairo_set_line_width(cr, 1.8 * s);
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, red[0], red[1], red[2]);
    cairo_move_to(cr, L, PY(m.F_P_N));
    cairo_line_to(cr, L + pw, PY(m.F_P_N));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, grn[0], grn[1], grn[2]);
    cairo_move_to(cr, L, PY(m.F_S_N));
    cairo_line_to(cr, L + pw, PY(m.F_S_N));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    char b[96];
    cairo_set_source_rgb(cr, red[0], red[1], red[2]);
    std::snprintf(b, sizeof b, "F_P = %.0f kN", m.F_P_N / 1e3);
    text_at(cr, L + pw - 10 * s, PY(m.F_P_N) - 8 * s, b, 1.0, 1.0);
    cairo_arc(cr, PX(m.t_peak_s), PY(m.F_P_N), 7 * s, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, grn[0], grn[1], grn[2]);
    std::snprintf(b, sizeof b, "F_S = %.0f kN", m.F_S_N / 1e3);
    text_at(cr, L + pw - 10 * s, PY(m.F_S_N) - 8 * s, b, 1.0, 1.0);
    // t_S: arrow along the bottom of the frame.
    const double ya = T + ph - 30 * s;
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 1.6 * s);
    for (double t : {m.t_contact_s, m.t_peak_s}) {
      cairo_move_to(cr, PX(t), T + ph);
      cairo_line_to(cr, PX(t), ya - 14 * s);
    }
    cairo_stroke(cr);
    auto arrow = [&](double xa, double xb, double y) {
      cairo_move_to(cr, PX(xa), y);
      cairo_line_to(cr, PX(xb), y);
      cairo_stroke(cr);
      for (double xe : {xa, xb}) {
        const double d = xe == xa ? 1 : -1;
        cairo_move_to(cr, PX(xe), y);
        cairo_line_to(cr, PX(xe) + d * 12 * s, y - 6 * s);
        cairo_line_to(cr, PX(xe) + d * 12 * s, y + 6 * s);
        cairo_close_path(cr);
        cairo_fill(cr);
      }
    };
    arrow(m.t_contact_s, m.t_peak_s, ya);
    std::snprintf(b, sizeof b, "t_S = %.2f s", m.t_peak_s - m.t_contact_s);
    text_at(cr, PX(m.t_peak_s) + 12 * s, ya, b, 0.0, 0.5);
    // t_H at half height.
    const double yh = PY(m.F_S_N + 0.5 * (m.F_P_N - m.F_S_N));
    cairo_set_source_rgb(cr, 0.45, 0.1, 0.55);
    arrow(m.t_half_begin_s, m.t_half_end_s, yh);
    std::snprintf(b, sizeof b, "t_H = %.2f s", m.t_half_end_s - m.t_half_begin_s);
    text_at(cr, PX(m.t_half_end_s) + 12 * s, yh, b, 0.0, 0.5);
  }
  if (p.synthetic) {
    font(cr, 64 * s, true);
    cairo_set_source_rgba(cr, 0.85, 0.1, 0.1, 0.22);
    cairo_save(cr);
    cairo_translate(cr, L + pw / 2, T + ph / 2);
    cairo_rotate(cr, -0.35);
    text_at(cr, 0, 0, "SYNTHETIC DATA", 0.5, 0.5);
    cairo_restore(cr);
  }
  cairo_restore(cr);

  // Legend (top left, or top right, inside the frame; outside the clip so it is never cut).
  font(cr, 21 * s);
  double lw = 0;
  for (const auto& c : p.curves) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, c.label.c_str(), &e);
    lw = std::max(lw, e.x_advance + 70 * s);
  }
  const double lx = p.legend_right ? L + pw - 20 * s - lw : L;
  double ly = T + 18 * s;
  for (const auto& c : p.curves) {
    if (c.label.empty()) continue;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_text_extents_t e;
    cairo_text_extents(cr, c.label.c_str(), &e);
    cairo_rectangle(cr, lx + 10 * s, ly - 13 * s, e.x_advance + 70 * s, 28 * s);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, c.rgb[0], c.rgb[1], c.rgb[2]);
    cairo_set_line_width(cr, std::max(2.5, c.width) * s);
    const double dash[2] = {10 * s, 6 * s};
    cairo_set_dash(cr, dash, c.dashed ? 2 : 0, 0);
    cairo_move_to(cr, lx + 18 * s, ly);
    cairo_line_to(cr, lx + 58 * s, ly);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text_at(cr, lx + 66 * s, ly, c.label, 0.0, 0.5);
    ly += 30 * s;
  }
  cairo_restore(cr);
}

void write_plot_png(const std::string& path, const PlotSpec& p, int w_px, int h_px) {
  cairo_surface_t* sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w_px, h_px);
  cairo_t* cr = cairo_create(sf);
  draw_plot(cr, w_px, h_px, p, w_px / 1600.0);
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(sf, path.c_str());
  cairo_surface_destroy(sf);
  if (st != CAIRO_STATUS_SUCCESS) throw std::runtime_error("render: cannot write " + path + ": " + cairo_status_to_string(st));
}

PlotSpec force_plot_spec(const io::Result& r) {
  PlotSpec p;
  p.title = "Grain force on the barrier";
  p.synthetic = r.meta.synthetic;
  const auto& s = r.series;
  if (!s.force_axial_N.empty()) {
    Curve c{"F along the channel axis (raw)", s.t_s, s.force_axial_N, {0.62, 0.68, 0.80}, 1.4, false};
    p.curves.push_back(c);
  }
  if (!s.force_normal_N.empty()) {
    Curve c{"F normal to the barrier surface", s.t_s, s.force_normal_N, {0.835, 0.369, 0.0}, 1.8, true};
    p.curves.push_back(c);
  }
  if (!s.force_smoothed_N.empty()) {
    Curve c{"smoothing spline of F (axial)", s.t_s, s.force_smoothed_N, {0.0, 0.25, 0.6}, 3.2, false};
    p.curves.push_back(c);
  }
  const auto& u = r.summary;
  if (u.has("peak_force_N") && u.has("stationary_force_N") && u.has("t_S_s") && u.find_any({"first_contact_s", "t_first_contact_s"})) {
    auto& m = p.markers;
    m.show = true;
    m.F_P_N = u.get("peak_force_N", 0);
    m.F_S_N = u.get("stationary_force_N", 0);
    m.t_contact_s = u.get_any({"first_contact_s", "t_first_contact_s"}, 0);
    m.t_peak_s = m.t_contact_s + u.get("t_S_s", 0);
    // Half-height crossings around the peak on the smoothed series (t_H definition, SPEC Sec. 3).
    const auto& F = s.force_smoothed_N.empty() ? s.force_axial_N : s.force_smoothed_N;
    const double half = m.F_S_N + 0.5 * (m.F_P_N - m.F_S_N);
    size_t ip = 0;
    while (ip + 1 < s.t_s.size() && s.t_s[ip] < m.t_peak_s) ++ip;
    size_t a = ip, b = ip;
    while (a > 0 && F[a - 1] > half) --a;
    while (b + 1 < F.size() && F[b + 1] > half) ++b;
    m.t_half_begin_s = s.t_s.empty() ? 0 : s.t_s[a];
    m.t_half_end_s = s.t_s.empty() ? 0 : s.t_s[b];
    if (u.has("t_H_s")) m.t_half_end_s = m.t_half_begin_s + u.get("t_H_s", 0);
  }
  return p;
}

PlotSpec rim_energy_plot_spec(const io::Result& r) {
  PlotSpec p;
  p.title = "Stretching energy of the stiffened rim band";
  p.y_label = "rim energy [kJ]";
  p.synthetic = r.meta.synthetic;
  const auto& s = r.series;
  if (s.rim_energy_J.empty()) return p;
  Curve c{"membrane (stretching) energy of the rim band", s.t_s, s.rim_energy_J, {0.0, 0.447, 0.698}, 3.0, false};
  p.curves.push_back(c);
  // The peak: the summary value when the result has one (it is what the report tables show),
  // at the first output time where the series reaches it; the series maximum otherwise.
  size_t ip = 0;
  for (size_t i = 1; i < s.rim_energy_J.size(); ++i)
    if (s.rim_energy_J[i] > s.rim_energy_J[ip]) ip = i;
  const double peak = r.summary.get("rim_energy_peak_J", s.rim_energy_J[ip]);
  for (size_t i = 0; i < s.rim_energy_J.size(); ++i)
    if (s.rim_energy_J[i] >= peak * (1 - 1e-9)) {
      ip = i;
      break;
    }
  char b[96];
  std::snprintf(b, sizeof b, "peak %.4g kJ at t = %.2f s", peak / 1e3, s.t_s[ip]);
  p.marks.push_back({s.t_s[ip], peak, b});
  return p;
}

PlotSpec compare_plot_spec(const std::vector<const io::Result*>& results, const std::vector<std::string>& labels) {
  PlotSpec p;
  p.title = "Smoothed grain force on the barrier";
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& s = results[i]->series;
    Curve c;
    c.label = i < labels.size() ? labels[i] : "result " + std::to_string(i + 1);
    c.x = s.t_s;
    c.y = s.force_smoothed_N.empty() ? s.force_axial_N : s.force_smoothed_N;
    palette(i, c.rgb);
    c.width = 3.0;
    c.dashed = i >= 7;
    p.curves.push_back(std::move(c));
    p.synthetic = p.synthetic || results[i]->meta.synthetic;
  }
  return p;
}

}  // namespace bd::render
