#include "report/convergence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/json.hpp"
#include "report/sweep.hpp"

namespace bd::report {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kOrderMin = 0.1, kOrderMax = 10.0;

double rel(double v, double ref) {
  if (!std::isfinite(v) || !std::isfinite(ref) || ref == 0) return kNaN;
  return std::abs(v - ref) / std::abs(ref);
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
}  // namespace

Richardson richardson(double h1, double f1, double h2, double f2, double h3, double f3) {
  Richardson R;
  if (!(h1 > h2 && h2 > h3 && h3 > 0)) {
    R.note = "steps must decrease";
    return R;
  }
  const double d12 = f1 - f2, d23 = f2 - f3;
  const double scale = std::max({std::abs(f1), std::abs(f2), std::abs(f3)});
  if (std::abs(d12) <= 1e-14 * scale && std::abs(d23) <= 1e-14 * scale) {
    R.valid = true;
    R.order = kNaN;
    R.estimate = f3;
    R.note = "all rungs agree to round-off";
    return R;
  }
  if (d23 == 0 || d12 / d23 <= 0) {
    R.note = "differences change sign (oscillating or noise-dominated): no asymptotic range";
    return R;
  }
  const double q = d12 / d23;
  // g(p) = (h1^p - h2^p) / (h2^p - h3^p) rises monotonically with p; bisection on log g.
  auto g = [&](double p) { return (std::pow(h1, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h3, p)); };
  double lo = kOrderMin, hi = kOrderMax;
  if (q < g(lo) || q > g(hi)) {
    R.note = "observed order outside [" + num(kOrderMin) + ", " + num(kOrderMax) + "]";
    R.order = std::log(q) / std::log(h1 / h2);  // the constant-ratio value, for information
    return R;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < q ? lo : hi) = mid;
  }
  R.order = 0.5 * (lo + hi);
  const double C = d23 / (std::pow(h2, R.order) - std::pow(h3, R.order));
  R.estimate = f3 - C * std::pow(h3, R.order);
  R.valid = true;
  R.note = "monotone convergence";
  return R;
}

void mean_sem(const std::vector<double>& v, double& mean, double& sem) {
  mean = kNaN, sem = kNaN;
  if (v.empty()) return;
  double m = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  mean = m;
  if (v.size() < 2) return;
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  sem = std::sqrt(ss / double(v.size() - 1) / double(v.size()));
}

namespace {
bool seeded(const ConvergenceStudy& s) {
  for (const auto& r : s.rungs)
    if (r.members > 1) return true;
  return false;
}
}  // namespace

const std::vector<std::string>& study_scalar_keys() {
  static const std::vector<std::string> k = {"peak_force_N", "stationary_force_N", "t_S_s", "rim_energy_peak_J"};
  return k;
}

void analyse_study(ConvergenceStudy& s) {
  s.quantities.clear();
  std::vector<size_t> done;
  for (size_t i = 0; i < s.rungs.size(); ++i)
    if (s.rungs[i].finished()) done.push_back(i);
  if (done.empty()) return;
  // Finest finished rung: smallest h.
  const size_t fin = *std::min_element(done.begin(), done.end(), [&](size_t a, size_t b) { return s.rungs[a].h < s.rungs[b].h; });
  for (const auto& x : s.rungs[fin].values.items) {
    bool everywhere = true;
    for (size_t i : done) everywhere = everywhere && s.rungs[i].values.has(x.key);
    if (!everywhere) continue;
    QuantityConvergence q;
    q.key = x.key;
    q.unit = x.unit;
    q.value.assign(s.rungs.size(), kNaN);
    for (size_t i : done) q.value[i] = s.rungs[i].values.get(x.key, kNaN);
    q.sem.assign(s.rungs.size(), kNaN);
    for (size_t i : done) q.sem[i] = s.rungs[i].sem.get(x.key, kNaN);
    q.err_finest.assign(s.rungs.size(), kNaN);
    for (size_t i : done) q.err_finest[i] = rel(q.value[i], q.value[fin]);
    q.err_extrapolated.assign(s.rungs.size(), kNaN);
    if (done.size() >= 3) {
      std::vector<size_t> by_h = done;
      std::sort(by_h.begin(), by_h.end(), [&](size_t a, size_t b) { return s.rungs[a].h > s.rungs[b].h; });
      const size_t a = by_h[by_h.size() - 3], b = by_h[by_h.size() - 2], c = by_h[by_h.size() - 1];
      q.richardson = richardson(s.rungs[a].h, q.value[a], s.rungs[b].h, q.value[b], s.rungs[c].h, q.value[c]);
      // Seed means: both differences must stand out of their own scatter.
      auto resolved = [&](size_t u, size_t w) {
        const double e = std::hypot(q.sem[u], q.sem[w]);
        return !std::isfinite(e) || std::abs(q.value[u] - q.value[w]) > 2.0 * e;
      };
      // (Rungs that agree to round-off, e.g. the zero rim energy of a rigid barrier, keep their
      // note: there is no difference to resolve.)
      if (q.richardson.valid && std::isfinite(q.richardson.order) && (!resolved(a, b) || !resolved(b, c))) {
        q.richardson.valid = false;
        q.richardson.note = "a difference between rungs is within twice its seed standard error: not resolved";
      }
      if (q.richardson.valid)
        for (size_t i : done) q.err_extrapolated[i] = rel(q.value[i], q.richardson.estimate);
    } else {
      q.richardson.note = "needs three finished rungs";
    }
    s.quantities.push_back(std::move(q));
  }
}

std::string study_csv(const ConvergenceStudy& s) {
  const bool sd = seeded(s);
  std::string t = "rung,folder,h,dx_m,dt_dem_s,wall_s,exit_code,status";
  if (sd) t += ",members";
  for (const auto& q : s.quantities) {
    t += "," + q.key + "," + q.key + "_err_finest," + q.key + "_err_extrapolated";
    if (sd) t += "," + q.key + "_sem";
  }
  t += ",error\n";
  for (size_t i = 0; i < s.rungs.size(); ++i) {
    const auto& r = s.rungs[i];
    t += std::to_string(i) + "," + csv_cell(r.folder) + "," + num(r.h) + "," + num(r.dx_m) + "," + num(r.dt_dem_s) + "," +
         num(r.wall_s) + "," + std::to_string(r.exit_code) + "," + r.status;
    if (sd) t += "," + std::to_string(r.members);
    for (const auto& q : s.quantities) {
      t += "," + num(q.value[i]) + "," + num(q.err_finest[i]) + "," + num(q.err_extrapolated[i]);
      if (sd) t += "," + num(q.sem[i]);
    }
    t += "," + csv_cell(r.error) + "\n";
  }
  return t;
}

std::string study_json(const ConvergenceStudy& s) {
  json::Object o;
  o.str("scene", s.scene).str("ladder", s.ladder).num("ratio", s.ratio);
  std::vector<std::string> rungs;
  for (const auto& r : s.rungs) {
    json::Object j;
    j.str("folder", r.folder).num("h", r.h).num("dx_m", r.dx_m).num("dt_dem_s", r.dt_dem_s).num("wall_s", r.wall_s);
    j.integer("members", r.members);
    j.integer("exit_code", r.exit_code).str("status", r.status).str("error", r.error);
    rungs.push_back(j.dump());
  }
  std::string arr = "[";
  for (size_t i = 0; i < rungs.size(); ++i) arr += std::string(i ? ",\n  " : "\n  ") + rungs[i];
  o.raw("rungs", arr + (rungs.empty() ? "]" : "\n]"));
  json::Object qs;
  auto nums = [](const std::vector<double>& v) {
    std::vector<std::string> x;
    for (double d : v) x.push_back(json::number(d));
    return json::array(x);
  };
  for (const auto& q : s.quantities) {
    json::Object j;
    j.str("unit", q.unit).raw("values", nums(q.value)).raw("err_finest", nums(q.err_finest));
    j.raw("err_extrapolated", nums(q.err_extrapolated)).raw("sem", nums(q.sem));
    json::Object R;
    R.boolean("valid", q.richardson.valid).num("order", q.richardson.order);
    R.num("estimate", q.richardson.valid ? q.richardson.estimate : kNaN).str("note", q.richardson.note);
    j.obj("richardson", R);
    qs.obj(q.key, j);
  }
  o.raw("quantities", qs.dump(2));
  return o.dump(2) + "\n";
}

render::PlotSpec study_plot_spec(const ConvergenceStudy& s) {
  render::PlotSpec p;
  p.title = "Convergence study (" + s.ladder + " ladder): error against cost";
  p.x_label = "wall time [s]";
  p.y_label = "relative error";
  p.y_unit = 1.0;
  p.log_x = p.log_y = true;
  p.legend_right = true;  // errors fall to the right: the top right corner is free
  for (size_t k = 0; k < s.quantities.size(); ++k) {
    const auto& q = s.quantities[k];
    const bool ext = q.richardson.valid;
    render::Curve c;
    c.label = q.key + (ext ? " vs Richardson estimate" : " vs finest rung");
    for (size_t i = 0; i < s.rungs.size(); ++i) {
      const double e = ext ? q.err_extrapolated[i] : q.err_finest[i];
      if (std::isfinite(e) && e > 0 && s.rungs[i].wall_s > 0) {
        c.x.push_back(s.rungs[i].wall_s);
        c.y.push_back(e);
      }
    }
    if (c.x.empty()) continue;
    render::palette(k, c.rgb);
    c.width = 2.5;
    c.points = true;
    p.curves.push_back(std::move(c));
  }
  return p;
}

}  // namespace bd::report
