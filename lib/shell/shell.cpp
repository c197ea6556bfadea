#include "shell/shell.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "core/error.hpp"
#include "core/log.hpp"

namespace bd::shell {

namespace {
// OpenMP only pays above these sizes. The element loop of a force evaluation: on a quiet 2-core
// Xeon (14 Dec) two threads take the coupled paper net's 675 elements from 53 to 47 us per
// explicit step (bench coupled, docs/shell.md "Two threads"); on a loaded machine a fork-join
// with a descheduled thread costs far more than the work (load ~12: 30 ms per force evaluation
// of a 128-element mesh against 35 us on one thread), which is why runs on a shared machine
// should ask for --threads 1. One thread never enters an OpenMP region here. From this size on
// the element forces are serial or threaded as measured at run time (threaded_forces_next).
constexpr int kParallelElements = 512;
constexpr int kParallelNodes = 20000;

void validate(const ShellConfig& c) {
  std::vector<InputIssue> is;
  const auto& m = c.material;
  if (!(m.thickness_m > 0)) is.push_back({"", "barrier.thickness", std::to_string(m.thickness_m) + " m", "must be > 0"});
  if (!(m.E_Pa > 0)) is.push_back({"", "barrier.youngs_modulus", std::to_string(m.E_Pa) + " Pa", "must be > 0"});
  if (!(m.nu >= 0 && m.nu < 0.5)) is.push_back({"", "barrier.poisson_ratio", std::to_string(m.nu), "must be in [0, 0.5)"});
  if (!(m.density_kg_m3 > 0)) is.push_back({"", "barrier.density", std::to_string(m.density_kg_m3) + " kg/m^3", "must be > 0"});
  if (!(m.mass_scale >= 1 && m.mass_scale <= 1e4))
    is.push_back({"", "numerics.barrier_mass_scale", std::to_string(m.mass_scale), "must be in [1, 10000] (1: no node mass scaling)"});
  if (!(m.rim_stiffening >= 1)) is.push_back({"", "barrier.rim_stiffening", std::to_string(m.rim_stiffening), "must be >= 1"});
  const auto& d = c.damping;
  if (d.model != "none" && d.model != "rayleigh") is.push_back({"", "barrier.damping", d.model, "must be none or rayleigh"});
  if (!(d.damping_ratio >= 0 && d.alpha_1_s >= 0 && d.beta_s >= 0)) is.push_back({"", "barrier.damping", "", "coefficients must be >= 0"});
  const auto& i = c.integrator;
  if (i.name != "central_difference" && i.name != "newmark" && i.name != "generalized_alpha" && i.name != "auto")
    is.push_back({"", "numerics.shell_integrator", i.name, "must be auto, central_difference, newmark or generalized_alpha"});
  if (!(i.rho_inf >= 0 && i.rho_inf <= 1)) is.push_back({"", "shell.rho_inf", std::to_string(i.rho_inf), "must be in [0, 1]"});
  if (!(i.newton_tol > 0 && i.newton_tol < 1)) is.push_back({"", "shell.newton_tol", std::to_string(i.newton_tol), "must be in (0, 1)"});
  if (!(i.newton_max_iter >= 1)) is.push_back({"", "shell.newton_max_iter", std::to_string(i.newton_max_iter), "must be >= 1"});
  if (!(i.refresh_iterations >= 1)) is.push_back({"", "shell.refresh_iterations", std::to_string(i.refresh_iterations), "must be >= 1"});
  if (!(i.quasi_newton_pairs >= 0 && i.quasi_newton_pairs <= 100)) is.push_back({"", "shell.quasi_newton_pairs", std::to_string(i.quasi_newton_pairs), "must be in [0, 100]"});
  if (!(i.max_halvings >= 0 && i.max_halvings <= 20)) is.push_back({"", "shell.max_halvings", std::to_string(i.max_halvings), "must be in [0, 20]"});
  if (!(i.auto_max_omega1_dt >= 0)) is.push_back({"", "shell.auto_max_omega1_dt", std::to_string(i.auto_max_omega1_dt), "must be >= 0 (0: off)"});
  if (!(i.auto_max_substeps >= 1)) is.push_back({"", "shell.auto_max_substeps", std::to_string(i.auto_max_substeps), "must be >= 1"});
  if (!(i.safety > 0 && i.safety <= 1)) is.push_back({"", "shell.safety", std::to_string(i.safety), "must be in (0, 1]"});
  if (!(i.max_dt_s > 0)) is.push_back({"", "shell.max_dt", std::to_string(i.max_dt_s) + " s", "must be > 0"});
  if (!is.empty()) throw InputError(is);
}
}  // namespace

Shell::Shell(const ShellConfig& config) : config_(config) {
  validate(config_);
  mesh_ = build_mesh(config_.mesh);
  qt_ = make_quadrature_table(config_.quadrature_points);
  const int nn = n_nodes(), ne = n_elements(), nc = mesh_.n_control(), nq = qt_.rule.n;
  X0_ = mesh_.X_m; Y0_ = mesh_.Y_m; Z0_ = mesh_.Z_m;
  xc_.resize(nc); yc_.resize(nc); zc_.resize(nc);
  fcx_.resize(nc); fcy_.resize(nc); fcz_.resize(nc);
  expand_to_control(mesh_, X0_.data(), Y0_.data(), Z0_.data(), xc_.data(), yc_.data(), zc_.data());

  // Reference geometry, per-element material, lumped mass (rho h A_e / 3 to each corner).
  const auto& mc = config_.material;
  ref_.resize(size_t(ne) * nq);
  mat_.resize(ne);
  mass_.assign(nn, 0.0);
  double area = 0;
  for (int e = 0; e < ne; ++e) {
    double X[kPatchSize][3];
    for (int q = 0; q < kPatchSize; ++q) {
      const int c = mesh_.patch[e][q];
      X[q][0] = xc_[c]; X[q][1] = yc_[c]; X[q][2] = zc_[c];
    }
    element_reference(qt_, X, &ref_[size_t(e) * nq]);
    double Ae = 0;
    for (int q = 0; q < nq; ++q) Ae += ref_[size_t(e) * nq + q].dA_m2;
    area += Ae;
    const double E = mc.E_Pa * (mesh_.rim[e] ? mc.rim_stiffening : 1.0), h = mc.thickness_m;
    mat_[e] = {E * h / (1 - mc.nu * mc.nu), E * h * h * h / (12 * (1 - mc.nu * mc.nu)), mc.nu};
    for (int k : mesh_.tri[e]) mass_[k] += mc.density_kg_m3 * h * Ae / 3.0;
  }
  const int nb = (ne + kBatch - 1) / kBatch;
  ref_b_.resize(size_t(nb) * nq);
  mat_b_.resize(nb);
  for (int e = 0; e < ne; ++e) set_batch_lane(e);
  // Gather indices per batch lane and the incidence lists control point -> force slots in fb_
  // (ascending element order), for internal_forces.
  fb_.resize(nb);
  gidx_.resize(size_t(nb) * kPatchSize * kBatch);
  for (int b = 0; b < nb; ++b)
    for (int q = 0; q < kPatchSize; ++q)
      for (int l = 0; l < kBatch; ++l)
        gidx_[(size_t(b) * kPatchSize + q) * kBatch + l] = mesh_.patch[std::min(b * kBatch + l, ne - 1)][q];
  fb_ptr_.assign(nc + 1, 0);
  for (const auto& p : mesh_.patch)
    for (int c : p) ++fb_ptr_[c + 1];
  for (int c = 0; c < nc; ++c) fb_ptr_[c + 1] += fb_ptr_[c];
  fb_off_.resize(fb_ptr_[nc]);
  {
    std::vector<int> fill(fb_ptr_.begin(), fb_ptr_.end() - 1);
    for (int e = 0; e < ne; ++e)
      for (int q = 0; q < kPatchSize; ++q)
        fb_off_[fill[mesh_.patch[e][q]]++] = ((e / kBatch * kPatchSize + q) * 3) * kBatch + e % kBatch;
  }
  mass_phys_ = mass_;
  for (double& mk : mass_) mk *= mc.mass_scale;
  inv_mass_.assign(nn, 0.0);
  for (int i = 0; i < nn; ++i) inv_mass_[i] = mesh_.fixed[i] ? 0.0 : 1.0 / mass_[i];
  free_w_.assign(nn, 0.0);
  for (int i = 0; i < nn; ++i)
    if (!mesh_.fixed[i]) { free_nodes_.push_back(i); free_w_[i] = 1.0; }

  node_elem_.assign(nn, -1);
  node_corner_.assign(nn, 0);
  for (int e = 0; e < ne; ++e)
    for (int k = 0; k < 3; ++k)
      if (node_elem_[mesh_.tri[e][k]] < 0) { node_elem_[mesh_.tri[e][k]] = e; node_corner_[mesh_.tri[e][k]] = k; }

  x_m = X0_; y_m = Y0_; z_m = Z0_;
  vx_m_s.assign(nn, 0); vy_m_s.assign(nn, 0); vz_m_s.assign(nn, 0);
  vhx_m_s.assign(nn, 0); vhy_m_s.assign(nn, 0); vhz_m_s.assign(nn, 0);
  fx_ext_N.assign(nn, 0); fy_ext_N.assign(nn, 0); fz_ext_N.assign(nn, 0);
  for (auto* v : {&fx_int_, &fy_int_, &fz_int_, &ax_, &ay_, &az_, &fx_prev_, &fy_prev_, &fz_prev_,
                  &nm_ax_, &nm_ay_, &nm_az_, &fxa_, &fya_, &fza_, &xb_, &yb_, &zb_})
    v->assign(nn, 0.0);

  const double c_m = std::sqrt(mc.E_Pa / (mc.density_kg_m3 * (1 - mc.nu * mc.nu)));
  log::info("shell: h = ", mc.thickness_m, " m, E = ", mc.E_Pa, " Pa (rim x", mc.rim_stiffening,
            "), nu = ", mc.nu, ", rho = ", mc.density_kg_m3, " kg/m^3, area ", area, " m^2, mass ",
            mc.density_kg_m3 * mc.thickness_m * area, " kg, membrane wave speed ", c_m, " m/s, ",
            nq, " quadrature points per element");
  if (mc.mass_scale != 1.0)
    log::info("shell: node mass scaling x", mc.mass_scale, " on inertia (weight and reported kinetic energy from the ",
              "physical mass): explicit stable step x", std::sqrt(mc.mass_scale));
  if (config_.damping.model == "rayleigh") {
    beta_ = config_.damping.beta_s;
    alpha_ = config_.damping.alpha_1_s;
    if (alpha_ <= 0 && config_.damping.damping_ratio > 0) {
      const double w1 = first_frequency_rad_s();
      alpha_ = 2 * config_.damping.damping_ratio * w1;
      log::info("shell damping: alpha = 2 zeta omega_1 = ", alpha_, " 1/s (omega_1 = ", w1, " rad/s)");
    }
    log::info("shell damping: Rayleigh alpha = ", alpha_, " 1/s, beta = ", beta_, " s");
  }
  if (config_.integrator.name == "central_difference" || config_.integrator.name == "auto") update_stable_dt();
}

void Shell::set_batch_lane(int e) {
  const int nq = qt_.rule.n, ne = n_elements(), b = e / kBatch;
  // Element e fills its own lane and, if it is the last element, the padding lanes after it.
  const int l_end = e == ne - 1 ? kBatch : e % kBatch + 1;
  for (int l = e % kBatch; l < l_end; ++l) {
    for (int q = 0; q < nq; ++q) {
      const QpRef& r = ref_[size_t(e) * nq + q];
      QpRefBatch& rb = ref_b_[size_t(b) * nq + q];
      for (int k = 0; k < 3; ++k) { rb.A[k][l] = r.A[k]; rb.Ainv[k][l] = r.Ainv[k]; rb.B[k][l] = r.B[k]; }
      rb.dA_m2[l] = r.dA_m2;
    }
    mat_b_[b].Cm[l] = mat_[e].Cm; mat_b_[b].Db[l] = mat_[e].Db; mat_b_[b].nu[l] = mat_[e].nu;
  }
}

int Shell::free_dof_map(std::vector<int>& map) const {
  map.assign(3 * size_t(n_nodes()), -1);
  int n = 0;
  for (int i = 0; i < n_nodes(); ++i)
    if (!mesh_.fixed[i])
      for (int k = 0; k < 3; ++k) map[3 * i + k] = n++;
  return n;
}

void Shell::internal_forces(const double* x, const double* y, const double* z, double* fx, double* fy,
                            double* fz, double* U_membrane, double* U_bending, double* U_rim) const {
  const int ne = n_elements(), nc = mesh_.n_control(), nn = n_nodes(), nq = qt_.rule.n;
  expand_to_control(mesh_, x, y, z, xc_.data(), yc_.data(), zc_.data());
  const int nb = int(fb_.size());
  const double *xc = xc_.data(), *yc = yc_.data(), *zc = zc_.data();
  // kBatch elements at once (SIMD lanes): gather the 12 control points of each lane (one
  // contiguous index row per patch slot), evaluate, and leave the forces in fb_[bch].
  auto batch = [&](int bch, double& um, double& ub, double& ur) {
    alignas(64) double xe[kPatchSize][3][kBatch];
    alignas(64) double a[kBatch], b[kBatch];
    const int* ix = &gidx_[size_t(bch) * kPatchSize * kBatch];
    for (int q = 0; q < kPatchSize; ++q)
#pragma omp simd
      for (int l = 0; l < kBatch; ++l) {
        const int c = ix[q * kBatch + l];
        xe[q][0][l] = xc[c]; xe[q][1][l] = yc[c]; xe[q][2][l] = zc[c];
      }
    element_forces_batch(qt_, &ref_b_[size_t(bch) * nq], mat_b_[bch], xe, fb_[bch].f, a, b);
    const int e0 = bch * kBatch, nl = std::min(kBatch, ne - e0);
    for (int l = 0; l < nl; ++l) {
      um += a[l]; ub += b[l];
      if (mesh_.rim[e0 + l]) ur += a[l];
    }
  };
  // Sum of the element forces on control point c over its incidences (ascending element order).
  // (Tried: groups of 4 points with equal incidence counts, for independent add chains and no
  // mispredicted loop exits: no measurable gain; the sum is bound by its loads.)
  const double* F = &fb_[0].f[0][0][0];
  auto gather = [&](int c) {
    double sx = 0, sy = 0, sz = 0;
    for (int k = fb_ptr_[c]; k < fb_ptr_[c + 1]; ++k) {
      const double* f = F + fb_off_[k];
      sx += f[0]; sy += f[kBatch]; sz += f[2 * kBatch];
    }
    fcx_[c] = sx; fcy_[c] = sy; fcz_[c] = sz;
  };
  double um = 0, ub = 0, ur = 0;
  // From kParallelElements on, with more than one thread: one region for both loops (one
  // fork-join per call). The forces are the same for any thread count (each batch and each
  // control-point sum is one thread's); the energy sums are a reduction, so their last bits
  // follow the thread count. Otherwise no OpenMP region at all (an if(false) region still costs a
  // runtime call per loop).
  const bool threaded = ne >= kParallelElements && omp_get_max_threads() > 1 && threaded_forces_next();
  if (threaded) {
#pragma omp parallel
    {
#pragma omp for schedule(static) reduction(+ : um, ub, ur)
      for (int bch = 0; bch < nb; ++bch) batch(bch, um, ub, ur);
#pragma omp for schedule(static) nowait
      for (int c = 0; c < nc; ++c) gather(c);
    }
  } else {
    for (int bch = 0; bch < nb; ++bch) batch(bch, um, ub, ur);
    for (int c = 0; c < nc; ++c) gather(c);
  }
  std::copy(fcx_.begin(), fcx_.begin() + nn, fx);
  std::copy(fcy_.begin(), fcy_.begin() + nn, fy);
  std::copy(fcz_.begin(), fcz_.begin() + nn, fz);
  for (int g = 0; g < mesh_.n_ghosts(); ++g)
    for (int k = mesh_.ghost_ptr[g]; k < mesh_.ghost_ptr[g + 1]; ++k) {
      const int r = mesh_.ghost_node[k];
      const double w = mesh_.ghost_w[k];
      fx[r] += w * fcx_[nn + g]; fy[r] += w * fcy_[nn + g]; fz[r] += w * fcz_[nn + g];
    }
  if (U_membrane) *U_membrane = um;
  if (U_bending) *U_bending = ub;
  if (U_rim) *U_rim = ur;
}

void Shell::check_state(const char* where) const {
  // Fast test first (every advance() call): v * 0 is 0 for finite v and NaN for NaN or Inf, and
  // a sum of zeros cannot overflow, so the sum is 0 exactly when every value is finite.
  const int nn = n_nodes();
  double z = 0;
  for (int i = 0; i < nn; ++i)
    z += (x_m[i] + y_m[i] + z_m[i] + vx_m_s[i] + vy_m_s[i] + vz_m_s[i]) * 0.0;
  if (z == 0) return;
  for (int i = 0; i < n_nodes(); ++i) {
    const double s = x_m[i] + y_m[i] + z_m[i] + vx_m_s[i] + vy_m_s[i] + vz_m_s[i];
    if (!std::isfinite(s))
      throw NumericalError("shell", log::cat("non-finite position/velocity at node ", i, ", t = ", time_s_,
                                             " s (", where, "); reduce the step or check loads"));
  }
}

void Shell::advance(double dt_outer_s) {
  if (!(dt_outer_s > 0)) throw InputError({{"", "shell.advance dt", std::to_string(dt_outer_s) + " s", "must be > 0"}});
  const auto& ic = config_.integrator;
  const bool measures = ic.name == "central_difference" || ic.name == "auto";
  if (measures && ic.dt_update_period_s > 0 && dt_stable_s_ > 0 && time_s_ - t_dt_measured_s_ >= ic.dt_update_period_s)
    update_stable_dt();
  // Resolve "auto": explicit while its sub-step count stays small (measured costs: docs/shell.md).
  // Names by reference to static strings: no allocation per call.
  static const std::string kExplicit = "central_difference", kImplicit = "generalized_alpha";
  const std::string* chosen = &ic.name;
  if (ic.name == "auto") {
    const int n_expl = std::max(1, int(std::ceil(dt_outer_s / stable_dt_s() * (1 - 1e-12))));
    chosen = n_expl <= ic.auto_max_substeps ? &kExplicit : &kImplicit;
  }
  const std::string& scheme = *chosen;
  if (scheme != last_integrator_ && !last_integrator_.empty()) {
    // Switching between schemes: both re-derive their start accelerations from the forces.
    forces_valid_ = false;
    nm_init_ = false;
  }
  const bool expl = scheme == "central_difference";
  double lim = expl ? stable_dt_s() : ic.max_dt_s;
  if (!expl && ic.name == "auto" && ic.auto_max_omega1_dt > 0) {
    // Accuracy rule of the auto implicit step: omega_1 dt <= auto_max_omega1_dt.
    if (t_omega1_s_ < 0 || (ic.dt_update_period_s > 0 && time_s_ - t_omega1_s_ >= ic.dt_update_period_s)) update_omega1();
    if (omega1_ > 0) lim = std::min(lim, ic.auto_max_omega1_dt / omega1_);
  }
  const int n = std::max(1, int(std::ceil(dt_outer_s / lim * (1 - 1e-12))));
  if (n != last_logged_substeps_ || scheme != last_integrator_) {
    log::info("shell: ", scheme, (ic.name == "auto" ? " (auto)" : ""), " sub-steps ", n, " of dt = ", dt_outer_s / n,
              " s per outer step ", dt_outer_s, " s (limit ", lim, " s)");
    last_logged_substeps_ = n;
  }
  last_integrator_ = scheme;
  for (int s = 0; s < n; ++s) step_with(scheme, dt_outer_s / n);
  last_substeps_ = n;
  check_state("advance");
}

void Shell::step(double dt) {
  static const std::string kExplicit = "central_difference", kImplicit = "generalized_alpha";
  const std::string& scheme = config_.integrator.name != "auto" ? config_.integrator.name
                              : dt <= stable_dt_s()             ? kExplicit
                                                                : kImplicit;
  if (scheme != last_integrator_ && !last_integrator_.empty()) { forces_valid_ = false; nm_init_ = false; }
  last_integrator_ = scheme;
  step_with(scheme, dt);
}

void Shell::step_with(const std::string& scheme, double dt) {
  if (scheme == "central_difference") {
    step_explicit(dt);
  } else {
    xb_ = x_m; yb_ = y_m; zb_ = z_m;  // capacity kept: no allocation
    step_implicit(dt, scheme);
    const double inv = 1.0 / dt;
    for (int i = 0; i < n_nodes(); ++i) {
      vhx_m_s[i] = (x_m[i] - xb_[i]) * inv; vhy_m_s[i] = (y_m[i] - yb_[i]) * inv; vhz_m_s[i] = (z_m[i] - zb_[i]) * inv;
    }
  }
  time_s_ += dt;
}

void Shell::step_explicit(double dt) {
  // Per-node loops without branches or divisions, so that they vectorise: inv_mass_ is 0 at
  // fixed nodes and the updates of fixed nodes are masked (free_w_ = 0 there), so fixed nodes
  // never move and keep zero accelerations whatever their velocity arrays hold. The work sums
  // are vector reductions (their round-off differs from a sequential sum; they are diagnostics).
  const int nn = n_nodes();
  const double* im = inv_mass_.data();
  const double* fw = free_w_.data();
  if (!forces_valid_) {
    internal_forces(x_m.data(), y_m.data(), z_m.data(), fx_int_.data(), fy_int_.data(), fz_int_.data(),
                    nullptr, nullptr, nullptr);
    for (int i = 0; i < nn; ++i) {
      ax_[i] = im[i] * (fx_ext_N[i] - fx_int_[i] - alpha_ * mass_[i] * vx_m_s[i]);
      ay_[i] = im[i] * (fy_ext_N[i] - fy_int_[i] - alpha_ * mass_[i] * vy_m_s[i]);
      az_[i] = im[i] * (fz_ext_N[i] - fz_int_[i] - alpha_ * mass_[i] * vz_m_s[i]);
    }
    forces_valid_ = true;
  } else {
    // The external force is the force at the current positions x_n (a contact law evaluated
    // between two steps). The last half kick (t_n - dt/2 -> t_n) used the force held from the
    // step before, so replace it there too: v_n += dt_prev/2 (f_new - f_old)/m, and in a_n.
    // Then v_{n+1/2} = v_{n-1/2} + dt a(x_n) with the force at x_n, as in the leapfrog form of
    // the central difference. Without this the force of x_n acted first at x_{n+1}: a one-step
    // lag that makes a stiff undamped spring (the grain-node trapping spring) unstable at any
    // step (|z| = sqrt(1 + (omega dt)^2) per step; docs/shell.md). (An unchanged force adds 0.)
    const double h0 = 0.5 * dt_last_explicit_;
#pragma omp simd
    for (int i = 0; i < nn; ++i) {
      const bool f = fw[i] != 0.0;
      const double dx = im[i] * (fx_ext_N[i] - fxa_[i]), dy = im[i] * (fy_ext_N[i] - fya_[i]),
                   dz = im[i] * (fz_ext_N[i] - fza_[i]);
      vx_m_s[i] = f ? vx_m_s[i] + h0 * dx : vx_m_s[i];
      vy_m_s[i] = f ? vy_m_s[i] + h0 * dy : vy_m_s[i];
      vz_m_s[i] = f ? vz_m_s[i] + h0 * dz : vz_m_s[i];
      ax_[i] = f ? ax_[i] + dx : ax_[i];
      ay_[i] = f ? ay_[i] + dy : ay_[i];
      az_[i] = f ? az_[i] + dz : az_[i];
    }
  }
  // Velocity-Verlet form of the central difference scheme; external forces held over the step.
  std::copy(fx_ext_N.begin(), fx_ext_N.end(), fxa_.begin());
  std::copy(fy_ext_N.begin(), fy_ext_N.end(), fya_.begin());
  std::copy(fz_ext_N.begin(), fz_ext_N.end(), fza_.begin());
  double* __restrict x = x_m.data();
  double* __restrict y = y_m.data();
  double* __restrict z = z_m.data();
  double* __restrict vx = vx_m_s.data();
  double* __restrict vy = vy_m_s.data();
  double* __restrict vz = vz_m_s.data();
  double* __restrict hx = vhx_m_s.data();
  double* __restrict hy = vhy_m_s.data();
  double* __restrict hz = vhz_m_s.data();
  double* __restrict ax = ax_.data();
  double* __restrict ay = ay_.data();
  double* __restrict az = az_.data();
  const double* __restrict ex = fx_ext_N.data();
  const double* __restrict ey = fy_ext_N.data();
  const double* __restrict ez = fz_ext_N.data();
  const double hdt = 0.5 * dt;
  double wext = 0;
#pragma omp simd reduction(+ : wext)
  for (int i = 0; i < nn; ++i) {
    // ax = 0 at fixed nodes, so their velocities stay; the mask keeps them in place.
    const double m = fw[i];
    vx[i] += hdt * ax[i]; vy[i] += hdt * ay[i]; vz[i] += hdt * az[i];
    hx[i] = m * vx[i] + (1 - m) * hx[i]; hy[i] = m * vy[i] + (1 - m) * hy[i]; hz[i] = m * vz[i] + (1 - m) * hz[i];
    const double dx = m * (dt * vx[i]), dy = m * (dt * vy[i]), dz = m * (dt * vz[i]);
    x[i] += dx; y[i] += dy; z[i] += dz;
    wext += ex[i] * dx + ey[i] * dy + ez[i] * dz;
  }
  work_ext_ += wext;
  dt_last_explicit_ = dt;
  std::swap(fx_prev_, fx_int_); std::swap(fy_prev_, fy_int_); std::swap(fz_prev_, fz_int_);
  internal_forces(x_m.data(), y_m.data(), z_m.data(), fx_int_.data(), fy_int_.data(), fz_int_.data(),
                  nullptr, nullptr, nullptr);
  const double* __restrict fix = fx_int_.data();
  const double* __restrict fiy = fy_int_.data();
  const double* __restrict fiz = fz_int_.data();
  const double* __restrict fpx = fx_prev_.data();
  const double* __restrict fpy = fy_prev_.data();
  const double* __restrict fpz = fz_prev_.data();
  const double* __restrict ms = mass_.data();
  const double bdt = beta_ / dt, h = 0.5 * dt, den = 1.0 / (1 + alpha_ * h), al = alpha_;
  double wd = 0;
#pragma omp simd reduction(+ : wd)
  for (int i = 0; i < nn; ++i) {
    // Fixed nodes: 1/m = 0 and the mask m = 0 keep v and a at their values (v = 0, a = 0).
    const double m = fw[i], imi = im[i];
    // Stiffness-proportional damping beta K v ~ beta (f_int,n+1 - f_int,n)/dt.
    const double bx = bdt * (fix[i] - fpx[i]), by = bdt * (fiy[i] - fpy[i]), bz = bdt * (fiz[i] - fpz[i]);
    const double vhx = vx[i], vhy = vy[i], vhz = vz[i];
    const double gx = imi * (ex[i] - fix[i] - bx), gy = imi * (ey[i] - fiy[i] - by), gz = imi * (ez[i] - fiz[i] - bz);
    const double hm = h * imi;
    const double nx = (vhx + hm * (ex[i] - fix[i] - bx)) * den, ny = (vhy + hm * (ey[i] - fiy[i] - by)) * den,
                 nz = (vhz + hm * (ez[i] - fiz[i] - bz)) * den;
    vx[i] = m * nx + (1 - m) * vhx; vy[i] = m * ny + (1 - m) * vhy; vz[i] = m * nz + (1 - m) * vhz;
    ax[i] = m * (gx - al * nx); ay[i] = m * (gy - al * ny); az[i] = m * (gz - al * nz);
    wd += m * (dt * (al * ms[i] * (vhx * vhx + vhy * vhy + vhz * vhz) + bx * vhx + by * vhy + bz * vhz));
  }
  work_damp_ += wd;
}

void Shell::set_element_material(int e, double h, double E) {
  if (e < 0 || e >= n_elements()) throw InputError({{"", "shell element", std::to_string(e), "index out of range"}});
  if (!(h > 0) || !(E > 0)) throw InputError({{"", "shell element material", std::to_string(h) + " m, " + std::to_string(E) + " Pa", "must be > 0"}});
  const double nu = config_.material.nu, rho = config_.material.density_kg_m3;
  const int nq = qt_.rule.n;
  double Ae = 0;
  for (int q = 0; q < nq; ++q) Ae += ref_[size_t(e) * nq + q].dA_m2;
  const double h_old = mat_[e].Cm > 0 ? std::sqrt(12 * mat_[e].Db / mat_[e].Cm) : 0.0;
  for (int k : mesh_.tri[e]) {
    mass_phys_[k] += rho * (h - h_old) * Ae / 3.0;
    mass_[k] = config_.material.mass_scale * mass_phys_[k];
    inv_mass_[k] = mesh_.fixed[k] ? 0.0 : 1.0 / mass_[k];
  }
  mat_[e] = {E * h / (1 - nu * nu), E * h * h * h / (12 * (1 - nu * nu)), nu};
  set_batch_lane(e);
  dt_stable_s_ = 0;
  forces_valid_ = false;
}

Energies Shell::energies() const {
  Energies e;
  std::vector<double>& fx = scratch_x_;  // reused: energies() is called at probe cadence
  std::vector<double>& fy = scratch_y_;
  std::vector<double>& fz = scratch_z_;
  fx.resize(n_nodes()); fy.resize(n_nodes()); fz.resize(n_nodes());
  internal_forces(x_m.data(), y_m.data(), z_m.data(), fx.data(), fy.data(), fz.data(), &e.membrane_J,
                  &e.bending_J, &e.rim_membrane_J);
  for (int i = 0; i < n_nodes(); ++i) {
    const double v2 = vx_m_s[i] * vx_m_s[i] + vy_m_s[i] * vy_m_s[i] + vz_m_s[i] * vz_m_s[i];
    e.kinetic_J += 0.5 * mass_phys_[i] * v2;
    e.kinetic_inertial_J += 0.5 * mass_[i] * v2;
  }
  e.external_work_J = work_ext_;
  e.damping_dissipated_J = work_damp_;
  return e;
}

void Shell::add_gravity_forces(const Vec3& g, double* fx, double* fy, double* fz) const {
  for (int i = 0; i < n_nodes(); ++i) {
    fx[i] += mass_phys_[i] * g.x();
    fy[i] += mass_phys_[i] * g.y();
    fz[i] += mass_phys_[i] * g.z();
  }
}

void Shell::reactions(std::vector<double>& rx, std::vector<double>& ry, std::vector<double>& rz) const {
  const int nn = n_nodes();
  rx.assign(nn, 0); ry.assign(nn, 0); rz.assign(nn, 0);
  std::vector<double> fx(nn), fy(nn), fz(nn);
  internal_forces(x_m.data(), y_m.data(), z_m.data(), fx.data(), fy.data(), fz.data(), nullptr, nullptr, nullptr);
  for (int i = 0; i < nn; ++i)
    if (mesh_.fixed[i]) {
      rx[i] = fx[i] - fx_ext_N[i]; ry[i] = fy[i] - fy_ext_N[i]; rz[i] = fz[i] - fz_ext_N[i];
    }
}

ElementFields Shell::element_fields() const {
  const int ne = n_elements(), nq = qt_.rule.n;
  ElementFields out;
  for (auto* v : {&out.n1_N_m, &out.n2_N_m, &out.membrane_J_m2, &out.bending_J_m2, &out.centroid_x_m,
                  &out.centroid_y_m, &out.centroid_z_m})
    v->assign(ne, 0.0);
  expand_to_control(mesh_, x_m.data(), y_m.data(), z_m.data(), xc_.data(), yc_.data(), zc_.data());
#pragma omp parallel for schedule(static) if (ne >= kParallelElements)
  for (int e = 0; e < ne; ++e) {
    double xe[kPatchSize][3], fe[kPatchSize][3];
    for (int q = 0; q < kPatchSize; ++q) {
      const int c = mesh_.patch[e][q];
      xe[q][0] = xc_[c]; xe[q][1] = yc_[c]; xe[q][2] = zc_[c];
    }
    double a, b;
    ElementResultants r;
    element_forces(qt_, &ref_[size_t(e) * nq], mat_[e], xe, fe, a, b, &r);
    // Principal values of the mixed tensor n^a_b (eigenvalues of a 2x2 real matrix; it is
    // self-adjoint in the reference metric, so they are real).
    const double tr = r.mixed[0] + r.mixed[3], det = r.mixed[0] * r.mixed[3] - r.mixed[1] * r.mixed[2];
    const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
    out.n1_N_m[e] = 0.5 * tr + disc;
    out.n2_N_m[e] = 0.5 * tr - disc;
    out.membrane_J_m2[e] = a / r.area_m2;
    out.bending_J_m2[e] = b / r.area_m2;
    for (int k : mesh_.tri[e]) {
      out.centroid_x_m[e] += x_m[k] / 3; out.centroid_y_m[e] += y_m[k] / 3; out.centroid_z_m[e] += z_m[k] / 3;
    }
  }
  return out;
}

Vec3 Shell::limit_point(int k) const {
  const int e = node_elem_.at(k), c = node_corner_[k];
  const BasisPoint b = loop_basis(c == 1 ? 1.0 : 0.0, c == 2 ? 1.0 : 0.0);
  expand_to_control(mesh_, x_m.data(), y_m.data(), z_m.data(), xc_.data(), yc_.data(), zc_.data());
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < kPatchSize; ++i) {
    const int q = mesh_.patch[e][i];
    p += b.N[i] * Vec3(xc_[q], yc_[q], zc_[q]);
  }
  return p;
}

void Shell::node_normals(double* nx, double* ny, double* nz) const {
  // Basis derivatives at the three triangle corners (same for every regular patch).
  static const std::array<BasisPoint, 3> corner = {loop_basis(0, 0), loop_basis(1, 0), loop_basis(0, 1)};
  expand_to_control(mesh_, x_m.data(), y_m.data(), z_m.data(), xc_.data(), yc_.data(), zc_.data());
#pragma omp parallel for schedule(static) if (n_nodes() >= kParallelNodes)
  for (int k = 0; k < n_nodes(); ++k) {
    const BasisPoint& b = corner[node_corner_[k]];
    const auto& p = mesh_.patch[node_elem_[k]];
    Vec3 a1 = Vec3::Zero(), a2 = Vec3::Zero();
    for (int i = 0; i < kPatchSize; ++i) {
      const Vec3 x(xc_[p[i]], yc_[p[i]], zc_[p[i]]);
      a1 += b.d[0][i] * x;
      a2 += b.d[1][i] * x;
    }
    const Vec3 n = a1.cross(a2).normalized();
    nx[k] = n.x(); ny[k] = n.y(); nz[k] = n.z();
  }
}

double Shell::max_displacement_m() const {
  double m = 0;
  for (int i = 0; i < n_nodes(); ++i)
    m = std::max(m, std::sqrt(std::pow(x_m[i] - X0_[i], 2) + std::pow(y_m[i] - Y0_[i], 2) + std::pow(z_m[i] - Z0_[i], 2)));
  return m;
}

void Shell::add_pressure_forces(double p, double* fx, double* fy, double* fz) const {
  // f_c = int p N_c a_3 dA_current = sum_q w_q p N_c (a_1 x a_2) (the current area element
  // times the unit normal is a_1 x a_2 per unit parameter area).
  const int nn = n_nodes(), nc = mesh_.n_control();
  expand_to_control(mesh_, x_m.data(), y_m.data(), z_m.data(), xc_.data(), yc_.data(), zc_.data());
  std::vector<double> gx(nc, 0), gy(nc, 0), gz(nc, 0);
  for (int e = 0; e < n_elements(); ++e)
    for (int q = 0; q < qt_.rule.n; ++q) {
      const BasisPoint& bp = qt_.basis[q];
      Vec3 a1 = Vec3::Zero(), a2 = Vec3::Zero();
      for (int i = 0; i < kPatchSize; ++i) {
        const int c = mesh_.patch[e][i];
        const Vec3 xi(xc_[c], yc_[c], zc_[c]);
        a1 += bp.d[0][i] * xi;
        a2 += bp.d[1][i] * xi;
      }
      const Vec3 n = p * qt_.rule.w[q] * a1.cross(a2);
      for (int i = 0; i < kPatchSize; ++i) {
        const int c = mesh_.patch[e][i];
        gx[c] += bp.N[i] * n.x(); gy[c] += bp.N[i] * n.y(); gz[c] += bp.N[i] * n.z();
      }
    }
  for (int i = 0; i < nn; ++i) { fx[i] += gx[i]; fy[i] += gy[i]; fz[i] += gz[i]; }
  for (int g = 0; g < mesh_.n_ghosts(); ++g)
    for (int k = mesh_.ghost_ptr[g]; k < mesh_.ghost_ptr[g + 1]; ++k) {
      const int r = mesh_.ghost_node[k];
      const double w = mesh_.ghost_w[k];
      fx[r] += w * gx[nn + g]; fy[r] += w * gy[nn + g]; fz[r] += w * gz[nn + g];
    }
}

}  // namespace bd::shell
