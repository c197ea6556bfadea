// Tangent stiffness, its matrix-free product and the stable explicit step from it, static Newton
// solver, natural frequency and the implicit Newmark step.
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/SparseCholesky>

#include "core/error.hpp"
#include "core/log.hpp"
#include "shell/shell.hpp"

namespace bd::shell {

namespace {
// Element Hessians (about 2 force evaluations of work each) go parallel above this size.
constexpr int kParallelHessianElements = 10000;
}  // namespace

void Shell::tangent_times(const Eigen::VectorXd& u, Eigen::VectorXd& Ku) const {
  // Central difference of the exact internal force along u: K u = (f(x + d u) - f(x - d u)) / 2d
  // + O(d^2). d moves the node with the largest |u| by kTangentFdStep of the node spacing: the
  // truncation error is ~(d / h_e)^2 ~ 1e-10 relative, the round-off of the forces ~1e-16 times
  // (strain / 1e-5), and the rounding of x + d u (|x| ~ 30 m) ~1e-9 relative.
  constexpr double kTangentFdStep = 1e-5;
  const int nn = n_nodes(), nfn = int(free_nodes_.size());
  if (u.size() != 3 * nfn)
    throw InputError({{"", "shell.tangent_times u", std::to_string(u.size()) + " entries",
                       "must have 3 x (free nodes) = " + std::to_string(3 * nfn) + " entries (free_dof_map order)"}});
  Ku.setZero(3 * nfn);
  const double umax = u.size() ? u.cwiseAbs().maxCoeff() : 0.0;
  if (!(umax > 0)) return;
  const double d = kTangentFdStep * (mesh_.spacing_m > 0 ? mesh_.spacing_m : 1.0) / umax;
  kv_scratch_.resize(size_t(12) * nn);
  double* p[6];
  for (int k = 0; k < 6; ++k) p[k] = &kv_scratch_[size_t(k) * nn];
  double* f[6];
  for (int k = 0; k < 6; ++k) f[k] = &kv_scratch_[size_t(6 + k) * nn];
  for (int s = 0; s < 2; ++s) {
    const double sd = s == 0 ? d : -d;
    double *px = p[3 * s], *py = p[3 * s + 1], *pz = p[3 * s + 2];
    std::copy(x_m.begin(), x_m.end(), px);
    std::copy(y_m.begin(), y_m.end(), py);
    std::copy(z_m.begin(), z_m.end(), pz);
    for (int k = 0; k < nfn; ++k) {
      const int i = free_nodes_[k];
      px[i] += sd * u[3 * k]; py[i] += sd * u[3 * k + 1]; pz[i] += sd * u[3 * k + 2];
    }
    internal_forces(px, py, pz, f[3 * s], f[3 * s + 1], f[3 * s + 2], nullptr, nullptr, nullptr);
  }
  const double inv = 0.5 / d;
  for (int k = 0; k < nfn; ++k) {
    const int i = free_nodes_[k];
    for (int c = 0; c < 3; ++c) Ku[3 * k + c] = inv * (f[c][i] - f[3 + c][i]);
  }
}

void Shell::update_stable_dt() {
  // Largest eigenvalue of M^-1 K on the free DOFs: power iteration on M^-1/2 K M^-1/2, matrix
  // free (K u by central differences of the internal force, tangent_times: two force
  // evaluations per iteration instead of assembling the sparse tangent, which cost ~20 warm
  // iterations' worth); the Rayleigh quotient approaches omega_max^2 from below, so a 5 % margin
  // is added before the safety factor.
  const int nfn = int(free_nodes_.size()), nf = 3 * nfn;
  if (nf == 0) { dt_stable_s_ = 1e30; omega_max_ = 0; return; }
  Eigen::VectorXd minv_sqrt(nf);
  for (int k = 0; k < nfn; ++k) minv_sqrt.segment<3>(3 * k).setConstant(1.0 / std::sqrt(mass_[free_nodes_[k]]));
  // Start from the previous eigenvector when there is one (the mode moves little between
  // measurements), mixed with 1 % of a fixed random vector so that a new, orthogonal maximum is
  // still found; a cold start needs 30-300 iterations, a warm one a few.
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::VectorXd v(nf), u(nf), w(nf);
  for (int i = 0; i < nf; ++i) v[i] = U(gen);
  v.normalize();
  const bool warm = omega_mode_.size() == nf;
  if (warm) v = (omega_mode_ + 0.01 * v).normalized();
  double lam = 0;
  const int min_it = warm ? 3 : 30;
  int it = 0;
  for (; it < 300; ++it) {
    u = minv_sqrt.cwiseProduct(v);
    tangent_times(u, w);
    w.array() *= minv_sqrt.array();
    const double l = v.dot(w);
    v = w.normalized();
    if (it > min_it && std::abs(l - lam) < 1e-6 * std::abs(l)) { lam = l; break; }
    lam = l;
  }
  omega_mode_ = v;
  omega_iterations_ = it + 1;
  t_dt_measured_s_ = time_s_;
  omega_max_ = 1.05 * std::sqrt(std::max(lam, 0.0));
  const double xi = 0.5 * beta_ * omega_max_, old = dt_stable_s_;
  dt_stable_s_ = config_.integrator.safety * (2.0 / omega_max_) * (std::sqrt(1 + xi * xi) - xi);
  const bool changed = old <= 0 || std::abs(dt_stable_s_ / old - 1) > 0.1;
  const log::Level lv = changed ? log::Level::info : log::Level::debug;
  if (log::level() <= lv)
    log::write(lv, log::cat("shell: omega_max = ", omega_max_, " rad/s (", omega_iterations_,
                      " power iterations, +5 % margin), explicit stable dt = ",
                      dt_stable_s_, " s (safety ", config_.integrator.safety, ") at t = ", time_s_, " s"));
}

Eigen::SparseMatrix<double> Shell::tangent_stiffness(const double* x, const double* y, const double* z,
                                                     const std::vector<int>& map, int n_dof, bool tension_only) const {
  const int ne = n_elements(), nn = n_nodes(), nq = qt_.rule.n;
  std::vector<double> xc(mesh_.n_control()), yc(xc.size()), zc(xc.size());
  expand_to_control(mesh_, x, y, z, xc.data(), yc.data(), zc.data());
  std::vector<double> He(size_t(ne) * 36 * 36);
#pragma omp parallel for schedule(static) if (ne >= kParallelHessianElements)
  for (int e = 0; e < ne; ++e) {
    double xe[kPatchSize][3];
    for (int q = 0; q < kPatchSize; ++q) {
      const int c = mesh_.patch[e][q];
      xe[q][0] = xc[c]; xe[q][1] = yc[c]; xe[q][2] = zc[c];
    }
    element_hessian(qt_, &ref_[size_t(e) * nq], mat_[e], xe, &He[size_t(e) * 1296], tension_only);
  }
  // Expand control points into real nodes (ghost rules) and keep only mapped DOFs.
  auto expand = [&](int c, std::vector<std::pair<int, double>>& out) {
    out.clear();
    if (c < nn) { out.push_back({c, 1.0}); return; }
    const int g = c - nn;
    for (int k = mesh_.ghost_ptr[g]; k < mesh_.ghost_ptr[g + 1]; ++k) out.push_back({mesh_.ghost_node[k], mesh_.ghost_w[k]});
  };
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(size_t(ne) * 1296 * 2);
  std::vector<std::pair<int, double>> ea, eb;
  for (int e = 0; e < ne; ++e) {
    const double* H = &He[size_t(e) * 1296];
    for (int qa = 0; qa < kPatchSize; ++qa) {
      expand(mesh_.patch[e][qa], ea);
      for (int qb = 0; qb < kPatchSize; ++qb) {
        expand(mesh_.patch[e][qb], eb);
        for (auto [ra, wa] : ea)
          for (auto [rb, wb] : eb)
            for (int i = 0; i < 3; ++i) {
              const int row = map[3 * ra + i];
              if (row < 0) continue;
              for (int j = 0; j < 3; ++j) {
                const int col = map[3 * rb + j];
                if (col < 0) continue;
                trip.emplace_back(row, col, wa * wb * H[(3 * qa + i) * 36 + 3 * qb + j]);
              }
            }
      }
    }
  }
  Eigen::SparseMatrix<double> K(n_dof, n_dof);
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

namespace {
using Solver = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>;
}

int Shell::solve_static(double rel_tol, int max_iter, const ExtraLoad& extra) {
  const int nn = n_nodes();
  std::vector<int> map;
  const int nf = free_dof_map(map);
  std::vector<double> fx(nn), fy(nn), fz(nn), ex(nn), ey(nn), ez(nn);
  // Residual r = dU/dx - f_ext - f_extra over free DOFs; returns its norm and a force scale.
  auto residual = [&](const double* x, const double* y, const double* z, Eigen::VectorXd& r, double& scale) {
    internal_forces(x, y, z, fx.data(), fy.data(), fz.data(), nullptr, nullptr, nullptr);
    std::fill(ex.begin(), ex.end(), 0.0); std::fill(ey.begin(), ey.end(), 0.0); std::fill(ez.begin(), ez.end(), 0.0);
    if (extra) extra(x, y, z, ex.data(), ey.data(), ez.data());
    r.resize(nf);
    scale = 0;
    for (int i = 0; i < nn; ++i) {
      const double f[3] = {fx[i] - fx_ext_N[i] - ex[i], fy[i] - fy_ext_N[i] - ey[i], fz[i] - fz_ext_N[i] - ez[i]};
      const double s[3] = {std::abs(fx_ext_N[i] + ex[i]) + std::abs(fx[i]), std::abs(fy_ext_N[i] + ey[i]) + std::abs(fy[i]),
                           std::abs(fz_ext_N[i] + ez[i]) + std::abs(fz[i])};
      for (int k = 0; k < 3; ++k)
        if (map[3 * i + k] >= 0) { r[map[3 * i + k]] = f[k]; scale = std::max(scale, s[k]); }
    }
    return r.norm();
  };
  Eigen::VectorXd r;
  double scale;
  double rn = residual(x_m.data(), y_m.data(), z_m.data(), r, scale);
  int it = 0, full_steps = 0;
  for (; it < max_iter; ++it) {
    if (rn <= rel_tol * std::max(scale, 1e-300) * std::sqrt(double(nf)) || rn == 0) break;
    Eigen::SparseMatrix<double> K = tangent_stiffness(x_m.data(), y_m.data(), z_m.data(), map, nf);
    if (extra) {
      // Load stiffness -d f_extra/dx by central differences over the nodes the load touches
      // (assumes the load on a node depends only on nodes that carry load).
      std::vector<int> touched;
      for (int i = 0; i < nn; ++i)
        if (ex[i] != 0 || ey[i] != 0 || ez[i] != 0) touched.push_back(i);
      const double eps = 1e-6 * mesh_.spacing_m;
      std::vector<double> px(nn), py(nn), pz(nn), mx(nn), my(nn), mz(nn);
      std::vector<Eigen::Triplet<double>> tl;
      std::vector<double> xx = x_m, yy = y_m, zz = z_m;
      for (int j : touched)
        for (int d = 0; d < 3; ++d) {
          const int col = map[3 * j + d];
          if (col < 0) continue;
          double* v = d == 0 ? &xx[j] : d == 1 ? &yy[j] : &zz[j];
          const double v0 = *v;
          std::fill(px.begin(), px.end(), 0.0); std::fill(py.begin(), py.end(), 0.0); std::fill(pz.begin(), pz.end(), 0.0);
          std::fill(mx.begin(), mx.end(), 0.0); std::fill(my.begin(), my.end(), 0.0); std::fill(mz.begin(), mz.end(), 0.0);
          *v = v0 + eps; extra(xx.data(), yy.data(), zz.data(), px.data(), py.data(), pz.data());
          *v = v0 - eps; extra(xx.data(), yy.data(), zz.data(), mx.data(), my.data(), mz.data());
          *v = v0;
          for (int i : touched) {
            const double g[3] = {px[i] - mx[i], py[i] - my[i], pz[i] - mz[i]};
            for (int k = 0; k < 3; ++k)  // structural zeros skipped (a load on every node: n^2 of them)
              if (map[3 * i + k] >= 0 && g[k] != 0) tl.emplace_back(map[3 * i + k], col, -g[k] / (2 * eps));
          }
        }
      Eigen::SparseMatrix<double> KL(nf, nf);
      KL.setFromTriplets(tl.begin(), tl.end());
      K += KL;
    }
    Solver solver(K);
    if (solver.info() != Eigen::Success)
      throw NumericalError("shell", log::cat("static solve: tangent factorisation failed at Newton iteration ", it));
    const Eigen::VectorXd d = solver.solve(-r);
    // Backtracking on the residual norm.
    std::vector<double> x0 = x_m, y0 = y_m, z0 = z_m;
    double lam = 1.0, rn_new = 0;
    for (int ls = 0; ls < 8; ++ls) {
      for (int i = 0; i < nn; ++i) {
        if (map[3 * i] >= 0) x_m[i] = x0[i] + lam * d[map[3 * i]];
        if (map[3 * i + 1] >= 0) y_m[i] = y0[i] + lam * d[map[3 * i + 1]];
        if (map[3 * i + 2] >= 0) z_m[i] = z0[i] + lam * d[map[3 * i + 2]];
      }
      rn_new = residual(x_m.data(), y_m.data(), z_m.data(), r, scale);
      if (std::isfinite(rn_new) && rn_new < rn) break;
      lam *= 0.5;
    }
    if (!std::isfinite(rn_new)) throw NumericalError("shell", log::cat("static solve: non-finite residual at iteration ", it));
    if (rn_new >= rn) {
      // No descent even for tiny steps. At the round-off floor (residual already tiny against
      // the force scale) this is convergence; otherwise take the full Newton step a few times
      // (the residual norm is not a merit function Newton must decrease), then give up.
      const double rn_old = rn;
      x_m = x0; y_m = y0; z_m = z0;
      rn = residual(x_m.data(), y_m.data(), z_m.data(), r, scale);
      if (rn <= 1e-6 * std::max(scale, 1e-300) * std::sqrt(double(nf))) break;
      if (++full_steps > 5)
        throw NumericalError("shell", log::cat("static solve stalled at iteration ", it, " (residual ", rn_old, " N)"));
      for (int i = 0; i < nn; ++i) {
        if (map[3 * i] >= 0) x_m[i] = x0[i] + d[map[3 * i]];
        if (map[3 * i + 1] >= 0) y_m[i] = y0[i] + d[map[3 * i + 1]];
        if (map[3 * i + 2] >= 0) z_m[i] = z0[i] + d[map[3 * i + 2]];
      }
      rn_new = residual(x_m.data(), y_m.data(), z_m.data(), r, scale);
      if (!std::isfinite(rn_new)) throw NumericalError("shell", log::cat("static solve: non-finite residual at iteration ", it));
    }
    rn = rn_new;
    log::debug("shell static: iteration ", it, " residual ", rn, " N, step ", lam);
  }
  forces_valid_ = false;
  if (it >= max_iter) throw NumericalError("shell", log::cat("static solve did not converge in ", max_iter, " iterations (residual ", rn, " N)"));
  return it;
}

double Shell::lowest_omega2(bool tension_only, Eigen::VectorXd& v, int max_iter, double tol) const {
  std::vector<int> map;
  const int nf = free_dof_map(map);
  if (nf == 0) return -1;
  const Eigen::SparseMatrix<double> K = tangent_stiffness(x_m.data(), y_m.data(), z_m.data(), map, nf, tension_only);
  Eigen::VectorXd m(nf);
  for (int i = 0; i < n_nodes(); ++i)
    for (int k = 0; k < 3; ++k)
      if (map[3 * i + k] >= 0) m[map[3 * i + k]] = mass_[i];
  Solver solver(K);
  if (solver.info() != Eigen::Success) return -1;
  if (v.size() != nf) v = Eigen::VectorXd::Ones(nf);
  Eigen::VectorXd w;
  double lam = 0;
  for (int it = 0; it < max_iter; ++it) {
    w = solver.solve(m.cwiseProduct(v));
    const double l = v.dot(m.cwiseProduct(v)) / v.dot(m.cwiseProduct(w));  // Rayleigh-type estimate
    v = w / std::sqrt(w.dot(m.cwiseProduct(w)));
    if (it > 5 && std::abs(l - lam) < tol * l) { lam = l; break; }
    lam = l;
  }
  if (!v.allFinite()) { v.resize(0); return -1; }
  const Eigen::VectorXd Kv = K * v;
  return v.dot(Kv) / v.dot(m.cwiseProduct(v));
}

double Shell::first_frequency_rad_s(std::vector<double>* mode) const {
  Eigen::VectorXd v;
  const double lam = lowest_omega2(false, v, 500, 1e-13);
  if (lam == -1) throw NumericalError("shell", "first frequency: singular tangent (unconstrained shell?)");
  if (mode) {
    std::vector<int> map;
    free_dof_map(map);
    mode->assign(3 * size_t(n_nodes()), 0.0);
    for (size_t i = 0; i < map.size(); ++i)
      if (map[i] >= 0) (*mode)[i] = v[map[i]];
  }
  return std::sqrt(std::max(lam, 0.0));
}

void Shell::update_omega1() {
  // Tension-only tangent: positive definite on a pinned net under load (the exact one is
  // indefinite under a point load, where compressed regions wrinkle, and its inverse iteration
  // then finds no usable omega_1). 50 GPa pressure case: 680 rad/s here against 696 rad/s from
  // the exact tangent (first_frequency_rad_s, a few ms later). Warm-started: a few iterations.
  const double lam = lowest_omega2(true, omega1_mode_, 60, 1e-6);
  omega1_ = lam > 0 ? std::sqrt(lam) : 0.0;
  t_omega1_s_ = time_s_;
  log::debug("shell: loaded omega_1 = ", omega1_, " rad/s (tension-only tangent) at t = ", time_s_, " s");
}

}  // namespace bd::shell
