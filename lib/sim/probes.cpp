#include "sim/probes.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/units.hpp"
#include "dem/system.hpp"
#include "lbm/solver.hpp"
#include "shell/shell.hpp"
#include "sim/design_checks.hpp"
#include "sim/force_analysis.hpp"

namespace bd::sim {

Recorder::Recorder(Model& m, io::Result& r) : m_(m), r_(r) {
  const auto& s = m.scene;
  auto& meta = r.meta;
  meta.scene_name = s.source;
  meta.labels.push_back({"title", s.title});
  meta.labels.push_back({"quality", m.quality.name});
  if (m.entry) meta.labels.push_back({"catalog_id", m.entry->id});
  for (size_t i = 0; i < m.plan.size(); ++i) meta.labels.push_back({"plan_" + std::to_string(i + 1), m.plan[i]});
  if (m.entry) {
    const auto& e = *m.entry;
    auto& c = meta.catalog;
    c.set("spacing_m", e.spacing_m, "m", "net opening s");
    c.set("cable_radius_m", e.cable_radius_m, "m");
    c.set("cable_modulus_Pa", e.cable_modulus_Pa, "Pa");
    c.set("cable_breaking_load_N", e.cable_breaking_load_N, "N");
    c.set("rim_cable_breaking_load_N", e.rim_cable_breaking_load_N, "N");
    c.set("partial_factor", e.partial_factor, "1");
    c.set("shell_thickness_m", m.shell_thickness_m, "m");
    c.set("shell_modulus_Pa", m.shell_modulus_Pa, "Pa", "Eq. 4.2");
    c.set("shell_density_kg_m3", m.shell_density_kg_m3, "kg/m^3");
    c.set("net_capacity_N_m", m.net_capacity_N_m, "N/m");
    c.set("rim_capacity_N", m.rim_capacity_N, "N");
  }
  auto& lc = meta.load_case;
  lc.set("slope_deg", m.slope_deg, "deg");
  lc.set("channel_diameter_m", 2 * m.channel_radius_m, "m");
  lc.set("channel_length_m", m.channel_length_m, "m");
  lc.set("fluid_volume_m3", m.fluid_volume_m3, "m^3");
  lc.set("grain_volume_m3", m.grain_volume_m3, "m^3");
  lc.set("grain_count", static_cast<double>(m.n_grains), "1");
  lc.set("grain_content", grain_content(m.grain_volume_m3, m.fluid_volume_m3), "1", "phi = V_g/(V_g+V_f), Eq. 5.2");
  lc.set("total_mass_kg", m.fluid_mass_kg + m.grain_mass_kg, "kg");
  lc.set("static_load_FT_N", static_load(m.fluid_mass_kg + m.grain_mass_kg, m.gravity_m_s2.norm(), m.slope_deg), "N", "F_T = m_T g sin(slope), Eq. 5.1");
  if (m.scene.barrier) {
    lc.set("release_distance_m", m.scene.barrier->release_distance_m, "m");
    lc.set("barrier_x_m", m.barrier_x_m, "m");
  }
  auto& res = meta.resolution;
  if (m.fluid) {
    res.set("dx_m", m.dx_m, "m");
    res.set("dt_fluid_s", m.fluid->dt_s(), "s");
    res.set("fluid_cells", static_cast<double>(m.fluid->n_fluid_cells()), "1");
    res.set("bytes_per_cell", m.fluid->bytes_per_cell(), "B");
  }
  if (m.grains) {
    res.set("dt_dem_s", m.dt_dem_s, "s");
    res.set("dem_substeps", m.n_sub, "1");
  }
  res.set("dt_outer_s", m.dt_outer_s, "s");
  if (m.scene.barrier) {
    res.set("barrier_nodes", static_cast<double>(m.shell ? m.shell->n_nodes() : m.rigid_x.size()), "1");
    res.set("node_spacing_m", m.node_spacing_m, "m");
  }
  // Barrier mesh.
  if (m.scene.barrier) {
    auto& B = r.barrier;
    const int n = m.shell ? m.shell->n_nodes() : static_cast<int>(m.rigid_x.size());
    for (int i = 0; i < n; ++i) {
      if (m.shell) {
        const auto& M = m.shell->mesh();
        B.reference_positions_m.insert(B.reference_positions_m.end(), {M.X_m[i], M.Y_m[i], M.Z_m[i]});
      } else {
        B.reference_positions_m.insert(B.reference_positions_m.end(), {m.rigid_x[i], m.rigid_y[i], m.rigid_z[i]});
      }
    }
    for (const auto& t : m.barrier_tri) B.triangles.insert(B.triangles.end(), {t[0], t[1], t[2]});
    B.rim_element.assign(m.barrier_rim.begin(), m.barrier_rim.end());
    B.pinned_node.assign(m.barrier_fixed.begin(), m.barrier_fixed.end());
  }
  // Probes.
  for (const auto& p : m.scene.probes) {
    std::string unit = p.kind == "front" ? "m" : p.kind == "section" ? "m" : p.kind == "grain" ? "m/s" : p.kind == "barrier_node" ? "m" : "N";
    r.series.probes.push_back({p.name, unit, {}});
    if (p.kind == "section") {
      r.series.probes.push_back({p.name + "_velocity", "m/s", {}});
      section_cells_i_.push_back(m.fluid ? std::clamp(static_cast<int>(p.position_m / m.dx_m), 0, m.fluid->dims()[0] - 1) : 0);
    }
  }
  // Node of each barrier_node probe: the one nearest its point in the reference mesh.
  probe_node_.assign(m.scene.probes.size(), -1);
  for (size_t pi = 0; pi < m.scene.probes.size() && m.shell; ++pi) {
    const auto& p = m.scene.probes[pi];
    if (p.kind != "barrier_node") continue;
    const auto& M = m.shell->mesh();
    double bd = 1e300;
    for (int i = 0; i < m.shell->n_nodes(); ++i) {
      const double d = std::hypot(M.X_m[i] - p.point_m[0], M.Y_m[i] - p.point_m[1], M.Z_m[i] - p.point_m[2]);
      if (d < bd) bd = d, probe_node_[pi] = i;
    }
  }
  fluid_mass0_ = m.fluid ? m.fluid->fluid_mass_kg() : 0.0;
  if (!m.scene.output.snapshot_times_s.empty()) snapshot_every_ = 0;
}

void Recorder::update_surface() {
  if (!m_.shell) return;
  const auto& sh = *m_.shell;
  const auto& M = sh.mesh();
  const int n = sh.n_nodes();
  if (surf_ny_ == 0) {  // bounds from the undeformed mesh, one bin of margin
    double y0 = 1e300, y1 = -1e300, z0 = 1e300, z1 = -1e300;
    for (int i = 0; i < n; ++i)
      y0 = std::min(y0, M.Y_m[i]), y1 = std::max(y1, M.Y_m[i]), z0 = std::min(z0, M.Z_m[i]), z1 = std::max(z1, M.Z_m[i]);
    surf_h_ = 2.0 * std::max(m_.node_spacing_m, 1e-3);
    surf_y0_ = y0 - surf_h_, surf_z0_ = z0 - surf_h_;
    surf_ny_ = static_cast<int>((y1 - y0) / surf_h_) + 3;
    surf_nz_ = static_cast<int>((z1 - z0) / surf_h_) + 3;
    surf_x_.assign(static_cast<size_t>(surf_ny_) * surf_nz_, 0.0);
    surf_n_.assign(surf_x_.size(), 0);
  }
  std::fill(surf_x_.begin(), surf_x_.end(), 0.0);
  std::fill(surf_n_.begin(), surf_n_.end(), 0);
  for (int i = 0; i < n; ++i) {
    const long k = surf_bin(sh.y_m[i], sh.z_m[i]);
    if (k < 0 || !std::isfinite(sh.x_m[i])) continue;
    surf_x_[size_t(k)] += sh.x_m[i];
    ++surf_n_[size_t(k)];
  }
  for (size_t k = 0; k < surf_x_.size(); ++k) surf_x_[k] = surf_n_[k] ? surf_x_[k] / surf_n_[k] : m_.barrier_x_m;
}

long Recorder::surf_bin(double y, double z) const {
  const double a = std::floor((y - surf_y0_) / surf_h_), b = std::floor((z - surf_z0_) / surf_h_);
  if (!(a >= 0 && b >= 0 && a < surf_ny_ && b < surf_nz_)) return -1;  // also NaN
  return static_cast<long>(b) * surf_ny_ + static_cast<long>(a);
}

bool Recorder::upstream(const Vec3& p) const {
  if (!m_.scene.barrier) return true;
  const long k = surf_ny_ ? surf_bin(p.y(), p.z()) : -1;
  return p.x() < (k < 0 ? m_.barrier_x_m : surf_x_[size_t(k)]);
}

Recorder::FluidScan Recorder::scan_fluid() const {
  FluidScan f;
  const auto& fl = *m_.fluid;
  const auto d = fl.dims();
  const double V = std::pow(m_.dx_m, 3);
  f.section_depth_m.assign(section_cells_i_.size(), 0.0);
  f.section_velocity_m_s.assign(section_cells_i_.size(), 0.0);
  std::vector<double> vsum(section_cells_i_.size(), 0.0), wsum(section_cells_i_.size(), 0.0);
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const auto c = fl.cell(i, j, k);
        const double phi = fl.fill(c);
        if (phi <= 0) continue;
        const double rho = fl.density_kg_m3(c);
        const double mass = phi * rho * V;
        const Vec3 x = fl.cell_centre_m(i, j, k);
        (upstream(x) ? f.mass_up_kg : f.mass_down_kg) += mass;
        f.com_x_num += mass * x.x();
        const Vec3 u = fl.velocity_m_s(c);
        f.kinetic_J += 0.5 * mass * u.squaredNorm();
        if (phi >= 0.5) f.front_x_m = std::max(f.front_x_m, x.x());
        for (size_t p = 0; p < section_cells_i_.size(); ++p)
          if (i == section_cells_i_[p] && phi >= 0.5) {
            f.section_depth_m[p] = std::max(f.section_depth_m[p], x.z() + 0.5 * m_.dx_m);
            vsum[p] += mass * u.x(), wsum[p] += mass;
          }
      }
  for (size_t p = 0; p < vsum.size(); ++p) f.section_velocity_m_s[p] = wsum[p] > 0 ? vsum[p] / wsum[p] : 0.0;
  return f;
}

void Recorder::sample(double t, const Vec3& F, double Fn) {
  auto& S = r_.series;
  S.t_s.push_back(t);
  update_surface();
  const bool barrier = m_.scene.barrier.has_value();
  if (barrier) {
    S.force_axial_N.push_back(F.x());
    S.force_normal_N.push_back(Fn);
    S.rim_energy_J.push_back(m_.shell ? m_.shell->energies().rim_membrane_J : 0.0);
  }
  double up = 0, down = 0;
  if (m_.grains) {
    const auto d = m_.grains->diagnostics();
    S.kinetic_energy_grains_J.push_back(d.kinetic_energy_J + d.rotational_energy_J);
    const auto& G = m_.grains->grains();
    for (size_t i = 0; i < G.size(); ++i) {
      if (!G.active[i]) down += G.m[i];
      else (upstream(G.x[i]) ? up : down) += G.m[i];
    }
  }
  FluidScan fs;
  if (m_.fluid) {
    fs = scan_fluid();
    S.kinetic_energy_fluid_J.push_back(fs.kinetic_J);
    up += fs.mass_up_kg;
    down += fs.mass_down_kg + m_.fluid->outflow_mass_kg();
  }
  S.retained_mass_kg.push_back(up);
  S.passed_mass_kg.push_back(down);
  size_t q = 0, sec = 0;
  for (size_t pi = 0; pi < m_.scene.probes.size(); ++pi) {
    const auto& p = m_.scene.probes[pi];
    double v = 0;
    if (p.kind == "front") v = fs.front_x_m;
    else if (p.kind == "barrier_force") v = F.x();
    else if (p.kind == "grain" && m_.grains && p.index < static_cast<long>(m_.grains->n_grains()))
      v = m_.grains->grains().v[m_.grains->index_of_id(static_cast<int>(p.index))].norm();
    else if (p.kind == "barrier_node" && m_.shell) {
      const auto& M = m_.shell->mesh();
      const int best = probe_node_[pi];
      v = std::hypot(m_.shell->x_m[best] - M.X_m[best], m_.shell->y_m[best] - M.Y_m[best], m_.shell->z_m[best] - M.Z_m[best]);
    }
    if (p.kind == "section") {
      const double h = sec < fs.section_depth_m.size() ? fs.section_depth_m[sec] : 0.0;
      const double u = sec < fs.section_velocity_m_s.size() ? fs.section_velocity_m_s[sec] : 0.0;
      S.probes[q++].values.push_back(h);
      S.probes[q++].values.push_back(u);
      if (sec == 0 && m_.channel_radius_m > 0) {  // the first section probe is the gauge for alpha
        const double R = m_.channel_radius_m, hh = std::min(h, R);
        const double w = 2 * std::sqrt(std::max(0.0, 2 * R * hh - hh * hh));
        if (u * u * h * w > gauge_best_) gauge_best_ = u * u * h * w, gauge_v_ = u, gauge_h_ = h, gauge_w_ = w;
      }
      ++sec;
      continue;
    }
    S.probes[q++].values.push_back(v);
  }
  // Snapshots: listed times, or every second.
  const auto& listed = m_.scene.output.snapshot_times_s;
  bool due = false;
  if (snapshot_every_ > 0) {
    if (t + 1e-12 >= next_snapshot_) due = true, next_snapshot_ += snapshot_every_;
  } else if (next_listed_ < listed.size() && t + 1e-12 >= listed[next_listed_]) {
    due = true;
    ++next_listed_;
  }
  if (due) snapshot(t);
}

void Recorder::snapshot(double t) {
  if (m_.shell) {
    io::BarrierSnapshot b;
    b.t_s = t;
    const auto& sh = *m_.shell;
    const auto& M = sh.mesh();
    for (int i = 0; i < sh.n_nodes(); ++i) {
      b.positions_m.insert(b.positions_m.end(), {sh.x_m[i], sh.y_m[i], sh.z_m[i]});
      b.displacement_m.insert(b.displacement_m.end(), {sh.x_m[i] - M.X_m[i], sh.y_m[i] - M.Y_m[i], sh.z_m[i] - M.Z_m[i]});
    }
    const auto ef = sh.element_fields();
    b.stretching_energy_density_J_m2 = ef.membrane_J_m2;
    b.membrane_force_N_m = ef.n1_N_m;
    r_.barrier_snapshots.push_back(std::move(b));
  }
  if (m_.grains) {
    io::GrainSnapshot g;
    g.t_s = t;
    const auto& G = m_.grains->grains();
    // in the order the grains were generated, whatever their present numbering
    for (size_t id = 0; id < G.size(); ++id) {
      const int i = m_.grains->index_of_id(static_cast<int>(id));
      if (!G.active[i]) continue;
      g.positions_m.insert(g.positions_m.end(), {G.x[i].x(), G.x[i].y(), G.x[i].z()});
      g.velocity_m_s.insert(g.velocity_m_s.end(), {G.v[i].x(), G.v[i].y(), G.v[i].z()});
      g.radius_m.push_back(G.r[i]);
    }
    r_.grain_snapshots.push_back(std::move(g));
  }
  if (m_.fluid) {  // fill level, coarsened 2x in each direction to bound the file size
    const auto& fl = *m_.fluid;
    const auto d = fl.dims();
    io::FluidSnapshot f;
    f.t_s = t;
    f.kind = "fill";
    const int c = 2;
    for (int a = 0; a < 3; ++a) f.dims[a] = (d[a] + c - 1) / c;
    const Vec3 o = fl.cell_centre_m(0, 0, 0);
    f.dx_m = c * m_.dx_m;
    for (int a = 0; a < 3; ++a) f.origin_m[a] = o[a] + 0.5 * (c - 1) * m_.dx_m;
    f.fill.assign(static_cast<size_t>(f.dims[0]) * f.dims[1] * f.dims[2], 0.0f);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const size_t idx = (static_cast<size_t>(k / c) * f.dims[1] + j / c) * f.dims[0] + i / c;
          f.fill[idx] += static_cast<float>(fl.fill(fl.cell(i, j, k)) / (c * c * c));
        }
    r_.fluid_snapshots.push_back(std::move(f));
  }
}

void Recorder::check_health(double t) const {
  const auto& S = r_.series;
  if (!S.force_axial_N.empty() && !std::isfinite(S.force_axial_N.back()))
    throw NumericalError("coupling", "non-finite grain force on the barrier at t = " + std::to_string(t) + " s");
  if (!S.kinetic_energy_grains_J.empty() && !std::isfinite(S.kinetic_energy_grains_J.back()))
    throw NumericalError("dem", "non-finite grain kinetic energy at t = " + std::to_string(t) + " s");
  if (m_.shell) {
    const auto e = m_.shell->energies();
    if (!std::isfinite(e.strain_J())) throw NumericalError("shell", "non-finite strain energy at t = " + std::to_string(t) + " s");
  }
  if (m_.fluid && fluid_mass0_ > 0) {
    const double now = m_.fluid->fluid_mass_kg() + m_.fluid->outflow_mass_kg();
    const double err = std::abs(now - fluid_mass0_) / fluid_mass0_;
    // 1 % of the fluid mass: far above the float round-off of mass tracking (docs/lbm.md), far
    // below what would change the barrier load noticeably.
    if (err > 0.01)
      throw NumericalError("lbm", "fluid mass changed by " + std::to_string(100 * err) + " % (limit 1 %) at t = " + std::to_string(t) + " s");
  }
}

bool Recorder::settled(double window, double tol) const {
  const auto& S = r_.series;
  if (S.t_s.empty() || S.t_s.back() < 2 * window) return false;
  std::vector<std::vector<double>> series;
  std::vector<double> floors;
  auto add = [&](const std::vector<double>& v) {
    if (v.empty()) return;
    double mx = 0;
    for (double x : v) mx = std::max(mx, std::abs(x));
    series.push_back(v);
    floors.push_back(0.01 * mx);  // changes below 1 % of the peak do not count
  };
  add(S.force_axial_N);
  add(S.kinetic_energy_grains_J);
  add(S.kinetic_energy_fluid_J);
  // Nothing has hit the barrier yet: not settled (the flow is still on its way).
  if (!S.force_axial_N.empty() && *std::max_element(S.force_axial_N.begin(), S.force_axial_N.end()) <= 0) return false;
  return bd::sim::settled(S.t_s, series, floors, window, tol);
}

void Recorder::finish(double t_end, bool settled_early, double max_overlap_barrier) {
  auto& sum = r_.summary;
  const auto& S = r_.series;
  const auto& sc = m_.scene;
  const double mT = m_.fluid_mass_kg + m_.grain_mass_kg;
  const double FT = static_load(mT, m_.gravity_m_s2.norm(), m_.slope_deg);
  sum.set("simulated_time_s", t_end, "s");
  sum.set("settled", settled_early ? 1 : 0, "1", "1 when the early-stop rule ended the run");
  sum.set("total_mass_kg", mT, "kg");
  sum.set("static_load_FT_N", FT, "N", "Eq. 5.1");
  sum.set("grain_content", grain_content(m_.grain_volume_m3, m_.fluid_volume_m3), "1", "Eq. 5.2");
  if (sc.barrier && S.t_s.size() >= 3) {
    const ForceMetrics fm = analyse_force(S.t_s, S.force_axial_N, sc.output.force_smoothing_s, sc.numerics.settle_window_s);
    r_.series.force_smoothed_N = fm.smoothed_N;
    const double inv = FT > 0 ? 1.0 / FT : 0.0;
    sum.set("first_contact_s", fm.t_first_contact_s, "s");
    sum.set("peak_force_N", fm.peak_force_N, "N", "F_P, first significant maximum of the smoothed axial force");
    sum.set("peak_force_over_FT", fm.peak_force_N * inv, "1");
    sum.set("t_S_s", fm.t_S_s, "s", "delay of F_P after first contact");
    sum.set("stationary_force_N", fm.stationary_force_N, "N", "F_S, mean over the settled tail");
    sum.set("stationary_force_over_FT", fm.stationary_force_N * inv, "1");
    sum.set("t_H_s", fm.t_H_s, "s", "burst width above F_S at half height");
    sum.set("max_raw_force_N", fm.max_raw_force_N, "N");
    sum.set("max_smoothed_force_N", fm.max_smoothed_force_N, "N",
            "largest smoothed axial force; the design load where it exceeds F_P");
    // Normal component of the force (paper Fig. 5 quantity).
    const ForceMetrics fn = analyse_force(S.t_s, S.force_normal_N, sc.output.force_smoothing_s, sc.numerics.settle_window_s);
    sum.set("peak_normal_force_N", fn.peak_force_N, "N");
    sum.set("stationary_normal_force_N", fn.stationary_force_N, "N");
    // Impulse delivered to the barrier.
    double J = 0;
    for (size_t i = 1; i < S.t_s.size(); ++i) J += S.force_axial_N[i] * (S.t_s[i] - S.t_s[i - 1]);
    sum.set("impulse_axial_N_s", J, "N s");
    if (!S.rim_energy_J.empty()) sum.set("rim_energy_peak_J", *std::max_element(S.rim_energy_J.begin(), S.rim_energy_J.end()), "J");
    // Analytic estimates.
    if (gauge_best_ > 0) {
      const double rho = mT / (m_.fluid_volume_m3 + m_.grain_volume_m3);
      const double a = alpha_sim(fm.peak_force_N, rho, gauge_v_, gauge_h_, gauge_w_);
      sum.set("gauge_velocity_m_s", gauge_v_, "m/s");
      sum.set("gauge_depth_m", gauge_h_, "m");
      sum.set("gauge_width_m", gauge_w_, "m");
      sum.set("bulk_density_kg_m3", rho, "kg/m^3");
      sum.set("alpha_sim", a, "1", place_in_bands(a));
      for (double al : {1.0, 1.5, 2.0})
        sum.set("hydrodynamic_force_alpha_" + std::to_string(static_cast<int>(al * 10)) + "_N",
                hydrodynamic_force(al, rho, gauge_v_, gauge_h_, gauge_w_), "N");
    }
  }
  // Masses and deposit.
  if (!S.retained_mass_kg.empty()) {
    sum.set("retained_mass_kg", S.retained_mass_kg.back(), "kg", "grains and fluid upstream of the deformed barrier surface");
    sum.set("passed_mass_kg", S.passed_mass_kg.back(), "kg");
  }
  double mx = 0, mm = 0;
  if (m_.grains) {
    const auto& G = m_.grains->grains();
    for (size_t i = 0; i < G.size(); ++i)
      if (G.active[i]) mx += G.m[i] * G.x[i].x(), mm += G.m[i];
    const auto d = m_.grains->diagnostics();
    sum.set("grains_in", static_cast<double>(d.n_in), "1");
    sum.set("grains_out", static_cast<double>(d.n_out), "1");
    sum.set("max_overlap_over_radius", std::max(d.max_overlap_seen, max_overlap_barrier), "1",
            "largest grain overlap / smaller radius (SPEC: < 0.05)");
  }
  if (m_.fluid) {
    const FluidScan fs = scan_fluid();
    mx += fs.com_x_num, mm += fs.mass_up_kg + fs.mass_down_kg;
    const double now = m_.fluid->fluid_mass_kg() + m_.fluid->outflow_mass_kg();
    r_.meta.conservation.set("fluid_mass_error_rel", fluid_mass0_ > 0 ? (now - fluid_mass0_) / fluid_mass0_ : 0.0, "1");
    r_.meta.conservation.set("fluid_outflow_kg", m_.fluid->outflow_mass_kg(), "kg");
    // Sub-cell films held at the film speed limit (docs/lbm.md "Film speed limit"): how often,
    // and the kinetic energy taken out, to set against the flow's.
    r_.meta.conservation.set("fluid_film_limited_cell_steps",
                             static_cast<double>(m_.fluid->film_limited_cell_steps()), "1",
                             "cell-steps of sub-cell films held at the film speed limit");
    r_.meta.conservation.set("fluid_film_limited_energy_J", m_.fluid->film_limited_energy_J(), "J",
                             "kinetic energy the film speed limit removed");
    // Hydrostatic estimate of the deposit: depth just upstream of the barrier.
    if (sc.barrier && m_.channel_radius_m > 0) {
      const auto d = m_.fluid->dims();
      const int ib = std::clamp(static_cast<int>(m_.barrier_x_m / m_.dx_m) - 1, 0, d[0] - 1);
      double h = 0;
      for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
          if (m_.fluid->fill(m_.fluid->cell(ib, j, k)) >= 0.5) h = std::max(h, (k + 1) * m_.dx_m);
      const double R = m_.channel_radius_m, hh = std::min(h, R);
      const double w = 2 * std::sqrt(std::max(0.0, 2 * R * hh - hh * hh));
      const double gn = m_.gravity_m_s2.norm() * std::cos(units::deg_to_rad(m_.slope_deg));
      sum.set("deposit_depth_m", h, "m");
      sum.set("hydrostatic_force_N", hydrostatic_force(1.0, sc.fluid->density_kg_m3, gn, h, w), "N", "k rho g h^2 w / 2, k = 1");
    }
  }
  if (mm > 0 && sc.barrier) sum.set("deposit_distance_m", m_.barrier_x_m - mx / mm, "m", "barrier minus debris centre of mass");
  r_.meta.conservation.set("max_overlap_barrier_over_radius", max_overlap_barrier, "1");
  // Barrier demand, reactions and verdict.
  if (m_.shell) {
    const auto& sh = *m_.shell;
    // Largest principal membrane force per width, net and rim band apart, over the snapshots
    // and the final state.
    double n_net = 0, n_rim = 0;
    auto take = [&](const std::vector<double>& n1) {
      for (size_t e = 0; e < n1.size(); ++e) {
        double& worst = m_.barrier_rim[e] ? n_rim : n_net;
        worst = std::max(worst, n1[e]);
      }
    };
    for (const auto& b : r_.barrier_snapshots) take(b.membrane_force_N_m);
    take(sh.element_fields().n1_N_m);
    const double rim_force = n_rim * m_.rim_band_width_m;
    sum.set("max_membrane_force_net_N_m", n_net, "N/m", "largest principal membrane force per width outside the rim band (at snapshots)");
    sum.set("max_membrane_force_rim_N_m", n_rim, "N/m");
    sum.set("rim_band_force_N", rim_force, "N", "rim band membrane force x band width");
    sum.set("max_deflection_m", sh.max_displacement_m(), "m", "at the end of the run");
    std::vector<double> rx, ry, rz;
    sh.reactions(rx, ry, rz);
    double tx = 0, ty = 0, tz = 0, rmax = 0;
    for (size_t i = 0; i < rx.size(); ++i) {
      tx -= rx[i], ty -= ry[i], tz -= rz[i];
      rmax = std::max(rmax, std::sqrt(rx[i] * rx[i] + ry[i] * ry[i] + rz[i] * rz[i]));
    }
    sum.set("support_reaction_x_N", tx, "N", "anchor load along the axis, end of run");
    sum.set("support_reaction_total_N", std::sqrt(tx * tx + ty * ty + tz * tz), "N");
    sum.set("support_reaction_max_node_N", rmax, "N");
    const bool impact = sum.get("peak_force_N", 0.0) > 0;
    if (!impact) log::warn("no grain reached the barrier in the simulated time: no verdict");
    if (impact && m_.net_capacity_N_m > 0 && m_.rim_capacity_N > 0) {
      const Utilisation u = utilisation(n_net, m_.net_capacity_N_m, rim_force, m_.rim_capacity_N);
      sum.set("utilisation_net", u.net, "1");
      sum.set("utilisation_rim", u.rim, "1");
      sum.set("utilisation", u.governing, "1", "governing: " + u.governing_part);
      r_.verdict = u.pass ? "PASS" : "FAIL";
    }
  }
  if (!settled_early && sc.barrier)
    log::warn("the barrier load had not settled by t = ", t_end, " s: F_S is the mean of the last ",
              sc.numerics.settle_window_s, " s and may still change");
}

}  // namespace bd::sim
