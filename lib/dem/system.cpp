// dem::System: set-up, derivation of numerics (logged), stepping, outflow, diagnostics.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/error.hpp"
#include "core/log.hpp"

namespace bd::dem {

System::System(Config config, std::vector<Material> materials)
    : cfg_(std::move(config)), materials_(std::move(materials)) {
  if (materials_.empty()) materials_.push_back(Material{});
  if (materials_.size() > 255) throw InputError("dem: at most 255 materials");
}

int System::add_grain(const Vec3& x_m, double r_m, int material, const Vec3& v_m_s,
                      const Vec3& w_rad_s) {
  if (initialised_) throw InputError("dem: grains must be added before initialise()");
  if (!(r_m > 0.0)) throw InputError({{"", "grains.radius", std::to_string(r_m) + " m", "must be > 0"}});
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw InputError("dem: grain material index " + std::to_string(material) + " out of range");
  if (!x_m.allFinite() || !v_m_s.allFinite() || !w_rad_s.allFinite())
    throw InputError("dem: non-finite grain position or velocity");
  Grains& g = g_;
  const double mass = materials_[material].density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r_m * r_m * r_m;
  g.x.push_back(x_m);
  g.v.push_back(v_m_s);
  g.w.push_back(w_rad_s);
  g.f.push_back(Vec3::Zero());
  g.t.push_back(Vec3::Zero());
  g.f_ext.push_back(Vec3::Zero());
  g.t_ext.push_back(Vec3::Zero());
  g.r.push_back(r_m);
  g.m.push_back(mass);
  g.inv_m.push_back(1.0 / mass);
  g.inv_I.push_back(1.0 / (0.4 * mass * r_m * r_m));
  g.mat.push_back(static_cast<uint8_t>(material));
  g.active.push_back(1);
  for (auto* p : {&g.a, &g.x3, &g.x4, &g.x5, &g.wd, &g.w2, &g.w3}) p->push_back(Vec3::Zero());
  id_.push_back(static_cast<int>(g.size()) - 1);
  index_of_id_.push_back(static_cast<int>(g.size()) - 1);
  return static_cast<int>(g.size()) - 1;
}

void System::add_wall(const Wall& w) {
  if (initialised_) throw InputError("dem: walls must be added before initialise()");
  if (w.material < 0 || w.material >= static_cast<int>(materials_.size()))
    throw InputError("dem: wall material index out of range");
  walls_.push_back(w);
}
void System::add_outflow(const Outflow& o) { outflows_.push_back(o); }
void System::add_channel(const ChannelSpec& c) {
  std::vector<Wall> ws;
  channel_walls(c, ws, outflows_);
  for (auto& w : ws) add_wall(w);
}
void System::add_box(const BoxSpec& b) {
  std::vector<Wall> ws;
  box_walls(b, ws);
  for (auto& w : ws) add_wall(w);
}

const PairParams& System::pair(int a, int b, bool wall) const {
  const int nm = static_cast<int>(materials_.size());
  return wall ? wall_pairs_.at(a * nm + b) : pairs_.at(a * nm + b);
}

void System::initialise() {
  if (initialised_) return;
  if (cfg_.integrator == "gear") integ_ = IntegratorKind::gear;
  else if (cfg_.integrator == "verlet") integ_ = IntegratorKind::verlet;
  else throw InputError({{"", "dem.integrator", cfg_.integrator, "one of: gear, verlet"}});
  if (cfg_.tangential_model == "spring") tang_ = TangentialKind::spring;
  else if (cfg_.tangential_model == "viscous") tang_ = TangentialKind::viscous;
  else throw InputError({{"", "dem.tangential_model", cfg_.tangential_model, "one of: spring, viscous"}});
  if (cfg_.normal_model != "hertz_brilliantov")
    throw InputError({{"", "dem.normal_model", cfg_.normal_model, "one of: hertz_brilliantov"}});
  if (!cfg_.gravity_m_s2.allFinite()) throw InputError("dem: gravity must be finite");
  if (!(cfg_.v_ref_m_s > 0.0)) throw InputError({{"", "dem.v_ref_m_s", std::to_string(cfg_.v_ref_m_s), "must be > 0 m/s"}});
  for (std::size_t k = 0; k < materials_.size(); ++k)
    validate_material(materials_[k], "dem.material[" + std::to_string(k) + "]");

  const std::size_t n = g_.size();
  double r_min = 1e300, r_max = 0.0, r_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r_min = std::min(r_min, g_.r[i]);
    r_max = std::max(r_max, g_.r[i]);
    r_sum += g_.r[i];
  }
  if (n == 0) r_min = r_max = r_sum = cfg_.r_ref_m > 0.0 ? cfg_.r_ref_m : 0.1;
  const double r_ref = cfg_.r_ref_m > 0.0 ? cfg_.r_ref_m : r_sum / std::max<std::size_t>(n, 1);

  const int nm = static_cast<int>(materials_.size());
  pairs_.resize(nm * nm);
  wall_pairs_.resize(nm * nm);
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) {
      pairs_[a * nm + b] = derive_pair(materials_[a], materials_[b], r_ref, cfg_.v_ref_m_s, false);
      wall_pairs_[a * nm + b] = derive_pair(materials_[a], materials_[b], r_ref, cfg_.v_ref_m_s, true);
      const PairParams& p = pairs_[a * nm + b];
      log::info("dem: pair ", materials_[a].name, "-", materials_[b].name, ": E* = ", p.E_star_Pa,
                " Pa, G* = ", p.G_star_Pa, " Pa, mu = ", p.mu, ", A = ", p.A_s,
                " s (e = ", p.restitution, " at v_ref = ", cfg_.v_ref_m_s, " m/s, r_ref = ", r_ref,
                " m; grain-wall A = ", wall_pairs_[a * nm + b].A_s, " s), tangential ",
                p.gamma_t_kg_s >= 0.0 ? "gamma = " + std::to_string(p.gamma_t_kg_s) + " kg/s"
                                      : "damping ratio = " + std::to_string(p.zeta_t));
    }
  plan_ = plan_time_step(materials_, r_min, cfg_.v_max_m_s, cfg_.steps_per_contact,
                         cfg_.rayleigh_fraction, cfg_.dt_s);
  log::info("dem: time step ", plan_.dt_s, " s (", plan_.limited_by, "): Hertz contact time ",
            plan_.t_contact_s, " s at v_max = ", cfg_.v_max_m_s, " m/s for r = ", r_min,
            " m -> ", plan_.dt_hertz_s, " s; Rayleigh limit ", plan_.dt_rayleigh_s, " s");
  if (plan_.dt_s > std::min(plan_.dt_hertz_s, plan_.dt_rayleigh_s) * 1.0000001)
    log::warn("dem: user time step ", plan_.dt_s, " s exceeds the derived limit ",
              std::min(plan_.dt_hertz_s, plan_.dt_rayleigh_s), " s");
  {
    const Material& m0 = materials_[0];
    const double mg = m0.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r_min * r_min * r_min;
    const double dmax = hertz_max_overlap(0.5 * mg, 0.5 * r_min, reduced_modulus(m0, m0), cfg_.v_max_m_s);
    log::info("dem: elastic overlap at v_max for the smallest pair: ", dmax / r_min,
              " of the radius (SPEC: keep below 0.05)");
  }
  {
    // Linear stability floor of the integrator for the stiffest damped contacts: the smallest
    // grains (pair and against a wall) at v_max (docs/dem.md Sec. 6).
    const Material& m0 = materials_[0];
    const double mg = m0.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r_min * r_min * r_min;
    const PairParams& pp = pairs_[0];
    const PairParams& pw = wall_pairs_[0];
    const double zn = std::max(
        brilliantov_peak_damping_ratio(pp.A_s, 0.5 * mg, 0.5 * r_min, pp.E_star_Pa, cfg_.v_max_m_s),
        brilliantov_peak_damping_ratio(pw.A_s, mg, r_min, pw.E_star_Pa, cfg_.v_max_m_s));
    const double zt = tang_ == TangentialKind::spring && pp.gamma_t_kg_s < 0.0 ? pp.zeta_t : 0.0;
    const double need = min_stable_steps_per_contact(cfg_.integrator, zn, zt);
    const double have = plan_.t_contact_s / plan_.dt_s;
    log::info("dem: peak damping ratio ", zn, " (smallest grains at v_max), tangential ", zt, "; ",
              cfg_.integrator, " is linearly stable on a binary contact from ", need,
              " steps per contact (gear ", min_stable_steps_per_contact("gear", zn, zt), ", verlet ",
              min_stable_steps_per_contact("verlet", zn, zt), "); this run: ", have);
    if (have < need)
      log::warn("dem: ", have, " steps per contact is below the linear stability floor of ", need, " for ",
                cfg_.integrator, " at damping ratio ", zn,
                " (dense packings need more); use more steps or integrator verlet (docs/dem.md Sec. 6)");
  }
  skin_m_ = cfg_.skin_m >= 0.0 ? cfg_.skin_m : 0.2 * r_max;
  use_threads(cfg_.threads > 0 ? cfg_.threads : omp_get_max_threads());
  wall_spring_.assign(walls_.size() * n, Vec3::Zero());
  inv_m3_.assign(3 * n, 0.0);
  inv_I3_.assign(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      inv_m3_[3 * i + c] = g_.active[i] ? g_.inv_m[i] : 0.0;
      inv_I3_[3 * i + c] = g_.active[i] ? g_.inv_I[i] : 0.0;
    }
  log::info("dem: ", n, " grains, ", walls_.size(), " walls, ", outflows_.size(), " outflows, integrator ",
            cfg_.integrator, ", tangential ", cfg_.tangential_model, ", skin ", skin_m_, " m, ",
            n_threads_, " threads");
  initialised_ = true;
  apply_outflows();
  nl_.build(g_.x, g_.r, g_.active, skin_m_);
  list_changed();
  force_rebuild_ = false;
}

void System::list_changed() {
  compute_splits();
  const int n = static_cast<int>(g_.size());
  const int* row = nl_.row.data();
  const int* col = nl_.col.data();
  const double* r = g_.r.data();
  const double* m = g_.m.data();
  pair_rm_.resize(2 * std::size_t(nl_.row[n]));
  for (int i = 0; i < n; ++i)
    for (int k = row[i]; k < row[i + 1]; ++k) {
      const int j = col[k];
      pair_rm_[2 * std::size_t(k)] = r[i] * r[j] / (r[i] + r[j]);
      pair_rm_[2 * std::size_t(k) + 1] = m[i] * m[j] / (m[i] + m[j]);
    }
}

void System::compute_splits() {
  // Rows weighted by their work: every listed pair costs a distance test, a pair in contact at
  // the time of the build about kContactCost more (the contact law, two square roots, the
  // tangential spring), every grain one unit (its wall tests, integration and reduction follow
  // the same ranges; a larger grain weight was not faster on the peer cases, docs/dem.md).
  // Weighting by listed pairs alone left a quarter of the two-thread chute in barrier waits
  // (the dilute front lists pairs that are not in contact; docs/dem.md).
  constexpr double kContactCost = 4.0;
  const int n = static_cast<int>(g_.size());
  split_.assign(n_threads_ + 1, n);
  split_[0] = 0;
  acc_end_.assign(n_threads_, n);
  if (n_threads_ == 1) return;
  row_work_.resize(n + 1);
  row_work_[0] = 0.0;
  const Vec3* x = g_.x.data();
  const double* r = g_.r.data();
  for (int i = 0; i < n; ++i) {
    int contacts = 0;
    for (int k = nl_.row[i]; k < nl_.row[i + 1]; ++k) {
      const int j = nl_.col[k];
      const double rs = r[i] + r[j];
      contacts += (x[j] - x[i]).squaredNorm() < rs * rs ? 1 : 0;
    }
    row_work_[i + 1] = row_work_[i] + 1.0 + (nl_.row[i + 1] - nl_.row[i]) + kContactCost * contacts;
  }
  const double total = row_work_[n];
  int t = 1;
  for (int i = 0; i < n && t < n_threads_; ++i) {
    const double done = row_work_[i + 1];
    while (t < n_threads_ && done >= total * t / n_threads_) split_[t++] = i + 1;
  }
  // The half list holds j > i only, so thread t writes its accumulator at [split_[t], acc_end_[t]):
  // it zeroes and the reduction reads no more than that (the rest would only carry cache lines
  // between the cores every step; docs/dem.md, "Two threads").
  for (int q = 0; q < n_threads_; ++q) {
    int hi = split_[q + 1];
    for (int i = split_[q]; i < split_[q + 1]; ++i)
      if (nl_.row[i + 1] > nl_.row[i]) hi = std::max(hi, nl_.col[nl_.row[i + 1] - 1] + 1);
    acc_end_[q] = hi;
  }
}

void System::apply_outflows() {
  bool removed = false;
  const long n = static_cast<long>(g_.size());
  for (const Outflow& o : outflows_) {
    for (long i = 0; i < n; ++i) {
      if (!g_.active[i]) continue;
      if ((g_.x[i] - o.point_m).dot(o.normal) < 0.0) {
        g_.active[i] = 0;  // frozen: zero velocity and Gear derivatives
        for (auto* a : {&g_.v, &g_.w, &g_.a, &g_.x3, &g_.x4, &g_.x5, &g_.wd, &g_.w2, &g_.w3}) (*a)[i].setZero();
        if (inv_m3_.size() == 3 * g_.size())
          for (int c = 0; c < 3; ++c) inv_m3_[3 * i + c] = inv_I3_[3 * i + c] = 0.0;
        ++diag_.n_out;
        diag_.mass_out_kg += g_.m[i];
        removed = true;
      }
    }
  }
  if (removed) force_rebuild_ = true;
}

void System::step(double dt_s) {
  if (!initialised_) initialise();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw InputError({{"", "dem.dt_s", std::to_string(dt_s), "must be > 0 s"}});
  if (integ_ == IntegratorKind::gear) gear_step(dt_s);
  else verlet_step(dt_s);
  t_s_ += dt_s;
  last_dt_ = dt_s;
  apply_outflows();
}

void System::begin_step(double dt_s) {
  if (!initialised_) initialise();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw InputError({{"", "dem.dt_s", std::to_string(dt_s), "must be > 0 s"}});
  if (n_threads_ != 1 || step_pending_)
    throw std::logic_error("dem::System::begin_step needs one DEM thread and no step pending");
  if (integ_ == IntegratorKind::gear) gear_step(dt_s, true);
  else verlet_step(dt_s, true);
  step_pending_ = true;
  pending_dt_ = dt_s;
}

void System::finish_step() {
  finish_grains(0, static_cast<long>(g_.size()));
  end_step();
}

void System::finish_grains(long begin, long end) {
  if (!step_pending_) throw std::logic_error("dem::System::finish_grains without begin_step");
  begin = std::max(0L, begin), end = std::min(static_cast<long>(g_.size()), end);
  if (begin < end) reduce_finish(0, begin, end, integ_ == IntegratorKind::gear ? Finish::gear_correct : Finish::verlet_kick);
}

void System::end_step() {
  if (!step_pending_) throw std::logic_error("dem::System::end_step without begin_step");
  step_pending_ = false;
  t_s_ += pending_dt_;
  last_dt_ = pending_dt_;
  apply_outflows();
}

void System::use_threads(int n) {
  n = std::max(1, n);
  // Every grain belongs to one thread's range (split_), so a region must run with exactly
  // n_threads_ threads: a runtime that grants fewer (thread limit, dynamic teams) sets the count.
  int team = n;
  if (n > 1) {
#pragma omp parallel num_threads(n)
#pragma omp single
    team = omp_get_num_threads();
  }
  if (team != n) log::warn("dem: ", n, " threads asked for, the OpenMP runtime gives ", team, "; using ", team);
  n_threads_ = team;
  const std::size_t ng = g_.size();
  fbuf_.assign(n_threads_, std::vector<Vec3>(ng, Vec3::Zero()));
  tbuf_.assign(n_threads_, std::vector<Vec3>(ng, Vec3::Zero()));
  thr_.assign(n_threads_, ThreadStats{});
}

void System::set_threads(int n) {
  if (!initialised_) initialise();
  if (std::max(1, n) == n_threads_) return;
  if (step_pending_) throw std::logic_error("dem::System::set_threads with a step pending");
  use_threads(n);
  compute_splits();
  log::debug("dem: now ", n_threads_, " thread(s)");
}

void System::substeps(int n, double dt_s) {
  for (int k = 0; k < n; ++k) step(dt_s);
}

void System::clear_external() {
  std::fill(g_.f_ext.begin(), g_.f_ext.end(), Vec3::Zero());
  std::fill(g_.t_ext.begin(), g_.t_ext.end(), Vec3::Zero());
}

Diagnostics System::diagnostics() const {
  Diagnostics d = diag_;
  d.t_s = t_s_;
  d.kinetic_energy_J = 0.0;
  d.rotational_energy_J = 0.0;
  d.n_in = 0;
  for (std::size_t i = 0; i < g_.size(); ++i) {
    if (!g_.active[i]) continue;
    ++d.n_in;
    d.kinetic_energy_J += 0.5 * g_.m[i] * g_.v[i].squaredNorm();
    d.rotational_energy_J += 0.5 * g_.w[i].squaredNorm() / g_.inv_I[i];
  }
  d.n_neighbor_builds = nl_.n_builds();
  return d;
}

}  // namespace bd::dem
