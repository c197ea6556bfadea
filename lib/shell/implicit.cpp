// Implicit time integration of the shell: Newmark average acceleration and the generalised-alpha
// method of Chung & Hulbert (1993, J. Appl. Mech. 60:371), solved by modified Newton with the
// analytic tangent (mechanics.cpp), a fixed sparsity pattern, a sparse LDL^T whose symbolic
// analysis is done once, and a factor that is reused across iterations and steps.
//
// Generalised-alpha with f_ext held over the step:
//   M a_{n+1-am} + C v_{n+1-af} + f_int(x_{n+1-af}) = f_ext,
//   x_{n+1} = x_n + dt v_n + dt^2 [(1/2 - beta) a_n + beta a_{n+1}],
//   v_{n+1} = v_n + dt [(1 - gamma) a_n + gamma a_{n+1}],
//   y_{n+1-a} = (1 - a) y_{n+1} + a y_n,
//   am = (2 rho - 1)/(rho + 1), af = rho/(rho + 1), gamma = 1/2 - am + af, beta = (1 - am + af)^2 / 4
// (second order; rho = rho_inf is the spectral radius at omega dt -> infinity). Newmark average
// acceleration is am = af = 0, beta = 1/4, gamma = 1/2. The unknown is x_{n+1}; the residual
// divided by (1 - af) is the gradient of an incremental potential (mass and Rayleigh terms are
// quadratic, f_int(x_{n+1-af}) is d U(x_{n+1-af}) / dx_{n+1} / (1 - af)), so its Jacobian
//   J = c0 M + ck K(x_{n+1-af}),  c0 = (1 - am)/((1 - af) beta dt^2) + alpha gamma/(beta dt),
//   ck = 1 + beta_R gamma/(beta dt)
// is symmetric and a line search on the directional derivative of that potential is sound.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <Eigen/SparseCholesky>

#include "core/error.hpp"
#include "core/log.hpp"
#include "shell/shell.hpp"

namespace bd::shell {

struct Shell::Implicit {
  bool ready = false;
  std::vector<int> map;
  int nf = 0;
  std::vector<int> dof_node;
  std::vector<int> dof_comp;
  Eigen::SparseMatrix<double> K, J;  // same full symmetric pattern over the free DOFs
  std::vector<int> diag;             // value index of (d, d)
  // Scatter of element Hessian blocks into K: entries [sc_ptr[e], sc_ptr[e+1]) of element e.
  std::vector<int> sc_ptr, sc_block;
  std::vector<double> sc_w;
  std::vector<std::array<int, 3>> sc_dst;  // value index of (row block start, column 3 rb + j)
  std::vector<double> He;                  // n_elements * 36 * 36
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analysed = false, factor_valid = false, K_valid = false;
  double c0_f = 0, ck_f = 0, shift_f = 0;  // coefficients of the factorised J
  Eigen::VectorXd mdiag, r, d, rt, kv, q, alpha_h, rho_h;
  Eigen::MatrixXd S, Y;  // L-BFGS history (columns)
  std::vector<double> x0[3], v0[3], a0[3], xa[3], f[3], xbest[3];
  double force_floor = 0;  // N: membrane force of a 1e-6 strain over one spacing (scale floor, far above round-off)
  ImplicitStats stats;
};

void Shell::ImplicitDeleter::operator()(Implicit* p) const { delete p; }

const ImplicitStats& Shell::implicit_stats() const {
  static const ImplicitStats none{};
  return imp_ ? imp_->stats : none;
}

Shell::Implicit& Shell::implicit() {
  if (imp_ && imp_->ready) return *imp_;
  imp_.reset(new Implicit());
  Implicit& I = *imp_;
  const int nn = n_nodes(), ne = n_elements();
  I.nf = free_dof_map(I.map);
  I.dof_node.resize(I.nf);
  I.dof_comp.resize(I.nf);
  for (int i = 0; i < nn; ++i)
    for (int k = 0; k < 3; ++k)
      if (I.map[3 * i + k] >= 0) { I.dof_node[I.map[3 * i + k]] = i; I.dof_comp[I.map[3 * i + k]] = k; }
  // Control point -> (real node, weight) expansions through the ghost rules.
  auto expand = [&](int c, std::vector<std::pair<int, double>>& out) {
    out.clear();
    if (c < nn) { out.push_back({c, 1.0}); return; }
    const int g = c - nn;
    for (int k = mesh_.ghost_ptr[g]; k < mesh_.ghost_ptr[g + 1]; ++k) out.push_back({mesh_.ghost_node[k], mesh_.ghost_w[k]});
  };
  struct Raw { int block, ra, rb; double w; };
  std::vector<Raw> raw;
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<std::pair<int, double>> ea, eb;
  I.sc_ptr.assign(ne + 1, 0);
  for (int e = 0; e < ne; ++e) {
    for (int qa = 0; qa < kPatchSize; ++qa) {
      expand(mesh_.patch[e][qa], ea);
      for (int qb = 0; qb < kPatchSize; ++qb) {
        expand(mesh_.patch[e][qb], eb);
        for (auto [ra, wa] : ea)
          for (auto [rb, wb] : eb) {
            if (mesh_.fixed[ra] || mesh_.fixed[rb] || wa * wb == 0) continue;
            raw.push_back({qa * kPatchSize + qb, ra, rb, wa * wb});
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j) trip.emplace_back(I.map[3 * ra + i], I.map[3 * rb + j], 1.0);
          }
      }
    }
    I.sc_ptr[e + 1] = int(raw.size());
  }
  I.K.resize(I.nf, I.nf);
  I.K.setFromTriplets(trip.begin(), trip.end());
  I.K.makeCompressed();
  auto index_of = [&](int row, int col) {
    const int* inner = I.K.innerIndexPtr();
    const int b = I.K.outerIndexPtr()[col], e = I.K.outerIndexPtr()[col + 1];
    const int* p = std::lower_bound(inner + b, inner + e, row);
    if (p == inner + e || *p != row) throw NumericalError("shell", "tangent pattern: missing entry (internal error)");
    return int(p - inner);
  };
  I.sc_block.resize(raw.size());
  I.sc_w.resize(raw.size());
  I.sc_dst.resize(raw.size());
  for (size_t k = 0; k < raw.size(); ++k) {
    I.sc_block[k] = raw[k].block;
    I.sc_w[k] = raw[k].w;
    for (int j = 0; j < 3; ++j) I.sc_dst[k][j] = index_of(I.map[3 * raw[k].ra], I.map[3 * raw[k].rb + j]);
  }
  I.diag.resize(I.nf);
  for (int d = 0; d < I.nf; ++d) I.diag[d] = index_of(d, d);
  I.J = I.K;
  I.He.resize(size_t(ne) * 1296);
  I.mdiag.resize(I.nf);
  for (int d = 0; d < I.nf; ++d) I.mdiag[d] = mass_[I.dof_node[d]];
  I.r.resize(I.nf); I.d.resize(I.nf); I.rt.resize(I.nf); I.kv.resize(I.nf); I.q.resize(I.nf);
  const int mh = config_.integrator.quasi_newton_pairs;
  I.S.resize(I.nf, mh); I.Y.resize(I.nf, mh); I.alpha_h.resize(mh); I.rho_h.resize(mh);
  for (int k = 0; k < 3; ++k)
    for (auto* v : {&I.x0[k], &I.v0[k], &I.a0[k], &I.xa[k], &I.f[k], &I.xbest[k]}) v->assign(nn, 0.0);
  double cm = 0;
  for (const auto& m : mat_) cm = std::max(cm, m.Cm);
  I.force_floor = 1e-6 * cm * mesh_.spacing_m;
  I.ready = true;
  log::debug("shell implicit: ", I.nf, " free DOFs, ", I.K.nonZeros(), " tangent non-zeros, ", raw.size(), " scatter blocks");
  return I;
}

namespace {
double wall() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
struct Coefficients {
  double am, af, beta, gamma;
};
Coefficients coefficients(const std::string& scheme, double rho) {
  if (scheme == "newmark") return {0.0, 0.0, 0.25, 0.5};
  const double am = (2 * rho - 1) / (rho + 1), af = rho / (rho + 1);
  const double g = 0.5 - am + af;
  return {am, af, 0.25 * (1 - am + af) * (1 - am + af), g};
}
}  // namespace

bool Shell::try_implicit(double dt, const std::string& scheme) {
  Implicit& I = implicit();
  const int nn = n_nodes(), nf = I.nf, ne = n_elements(), nq = qt_.rule.n;
  const auto& ic = config_.integrator;
  const auto [am, af, be, ga] = coefficients(scheme, ic.rho_inf);
  double* X[3] = {x_m.data(), y_m.data(), z_m.data()};
  double* V[3] = {vx_m_s.data(), vy_m_s.data(), vz_m_s.data()};
  double* A[3] = {nm_ax_.data(), nm_ay_.data(), nm_az_.data()};
  const double* F[3] = {fx_ext_N.data(), fy_ext_N.data(), fz_ext_N.data()};
  if (!nm_init_ || !forces_valid_) {
    internal_forces(x_m.data(), y_m.data(), z_m.data(), I.f[0].data(), I.f[1].data(), I.f[2].data(), nullptr, nullptr, nullptr);
    for (int i = 0; i < nn; ++i)
      for (int k = 0; k < 3; ++k)
        A[k][i] = mesh_.fixed[i] ? 0.0 : (F[k][i] - I.f[k][i]) / mass_[i] - alpha_ * V[k][i];
    nm_init_ = forces_valid_ = true;
  }
  for (int k = 0; k < 3; ++k) {
    std::copy(X[k], X[k] + nn, I.x0[k].begin());
    std::copy(V[k], V[k] + nn, I.v0[k].begin());
    std::copy(A[k], A[k] + nn, I.a0[k].begin());
  }
  const double bdt2 = be * dt * dt;
  const double c0 = (1 - am) / ((1 - af) * bdt2) + alpha_ * ga / (be * dt);
  const double ck = 1 + beta_ * ga / (be * dt);
  // State at x1 (free DOF d): xh = x0 + dt v0 + dt^2 (1/2 - beta) a0, a1 = (x1 - xh)/(beta dt^2),
  // v1 = v0 + dt ((1 - gamma) a0 + gamma a1).
  auto kin = [&](int d, double x1, double& a1, double& v1) {
    const int i = I.dof_node[d], k = I.dof_comp[d];
    const double xh = I.x0[k][i] + dt * I.v0[k][i] + dt * dt * (0.5 - be) * I.a0[k][i];
    a1 = (x1 - xh) / bdt2;
    v1 = I.v0[k][i] + dt * ((1 - ga) * I.a0[k][i] + ga * a1);
  };
  // Residual R / (1 - af) at the current x_m into `out`; returns |R|_inf / force scale.
  auto residual = [&](Eigen::VectorXd& out) {
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < nn; ++i) I.xa[k][i] = (1 - af) * X[k][i] + af * I.x0[k][i];
    internal_forces(I.xa[0].data(), I.xa[1].data(), I.xa[2].data(), I.f[0].data(), I.f[1].data(), I.f[2].data(),
                    nullptr, nullptr, nullptr);
    ++I.stats.force_evaluations;
    double rmax = 0, scale = I.force_floor;
    for (int d = 0; d < nf; ++d) {
      const int i = I.dof_node[d], k = I.dof_comp[d];
      double a1, v1;
      kin(d, X[k][i], a1, v1);
      const double vt = (1 - af) * v1 + af * I.v0[k][i];
      const double inert = mass_[i] * ((1 - am) * a1 + am * I.a0[k][i] + alpha_ * vt);
      const double R = inert + I.f[k][i] - F[k][i];
      out[d] = R;
      rmax = std::max(rmax, std::abs(R));
      scale = std::max({scale, std::abs(inert), std::abs(I.f[k][i]), std::abs(F[k][i])});
    }
    if (beta_ > 0 && I.K_valid) {
      // Stiffness-proportional damping beta K v_{n+1-af} with the last assembled tangent.
      for (int d = 0; d < nf; ++d) {
        const int i = I.dof_node[d], k = I.dof_comp[d];
        double a1, v1;
        kin(d, X[k][i], a1, v1);
        I.rt[d] = (1 - af) * v1 + af * I.v0[k][i];
      }
      I.kv = beta_ * (I.K * I.rt);
      out += I.kv;
      rmax = out.lpNorm<Eigen::Infinity>();
    }
    out /= (1 - af);
    return rmax / scale;
  };
  auto refresh = [&](bool new_tangent) {
    const double t0 = wall();
    if (new_tangent) {
      expand_to_control(mesh_, I.xa[0].data(), I.xa[1].data(), I.xa[2].data(), xc_.data(), yc_.data(), zc_.data());
      for (int e = 0; e < ne; ++e) {
        double xe[kPatchSize][3];
        for (int q = 0; q < kPatchSize; ++q) {
          const int c = mesh_.patch[e][q];
          xe[q][0] = xc_[c]; xe[q][1] = yc_[c]; xe[q][2] = zc_[c];
        }
        element_hessian(qt_, &ref_[size_t(e) * nq], mat_[e], xe, &I.He[size_t(e) * 1296], ic.tension_only_tangent);
      }
      double* val = I.K.valuePtr();
      std::fill(val, val + I.K.nonZeros(), 0.0);
      for (int e = 0; e < ne; ++e) {
        const double* H = &I.He[size_t(e) * 1296];
        for (int s = I.sc_ptr[e]; s < I.sc_ptr[e + 1]; ++s) {
          const int qa = I.sc_block[s] / kPatchSize, qb = I.sc_block[s] % kPatchSize;
          const double w = I.sc_w[s];
          for (int j = 0; j < 3; ++j) {
            double* dst = val + I.sc_dst[s][j];
            const double* src = H + (3 * qa) * 36 + 3 * qb + j;
            dst[0] += w * src[0]; dst[1] += w * src[36]; dst[2] += w * src[72];
          }
        }
      }
      I.K_valid = true;
      ++I.stats.tangents;
    }
    const double t1 = wall();
    I.stats.tangent_s += t1 - t0;
    // J = (c0 + shift) M + ck K; a shift (extra mass term) only where J is not positive definite,
    // which changes the iteration matrix, not the solution.
    double shift = 0;
    for (int attempt = 0; attempt < 12; ++attempt) {
      const double* kval = I.K.valuePtr();
      double* jval = I.J.valuePtr();
      for (Eigen::Index k = 0; k < I.K.nonZeros(); ++k) jval[k] = ck * kval[k];
      for (int d = 0; d < nf; ++d) jval[I.diag[d]] += (c0 + shift) * I.mdiag[d];
      if (!I.analysed) { I.ldlt.analyzePattern(I.J); I.analysed = true; }
      I.ldlt.factorize(I.J);
      ++I.stats.factorisations;
      if (I.ldlt.info() == Eigen::Success && I.ldlt.vectorD().minCoeff() > 0) {
        I.stats.factor_s += wall() - t1;
        I.factor_valid = true; I.c0_f = c0; I.ck_f = ck; I.shift_f = shift;
        if (shift > 0) log::debug("shell implicit: tangent indefinite, iteration matrix shifted by ", shift, " M at t = ", time_s_);
        return;
      }
      shift = shift == 0 ? 0.1 * c0 : 4 * shift;
    }
    throw NumericalError("shell", log::cat("implicit: iteration matrix not positive definite even with a mass shift at t = ",
                                           time_s_, " s"));
  };
  auto set_x = [&](double s) {  // x = xbest + s d on the free DOFs
    for (int d = 0; d < nf; ++d) {
      const int i = I.dof_node[d], k = I.dof_comp[d];
      X[k][i] = I.xbest[k][i] + s * I.d[d];
    }
  };
  auto restore = [&] {
    for (int k = 0; k < 3; ++k) {
      std::copy(I.x0[k].begin(), I.x0[k].end(), X[k]);
      std::copy(I.v0[k].begin(), I.v0[k].end(), V[k]);
      std::copy(I.a0[k].begin(), I.a0[k].end(), A[k]);
    }
  };

  // Predictor: constant velocity (the acceleration of unresolved modes is not worth extrapolating).
  for (int d = 0; d < nf; ++d) {
    const int i = I.dof_node[d], k = I.dof_comp[d];
    X[k][i] = I.x0[k][i] + dt * I.v0[k][i];
  }
  double rel = residual(I.r);
  double rn = I.r.norm();
  bool fresh = false;  // factor assembled at this iterate
  int hist = 0, head = 0;  // L-BFGS pairs stored / next slot (reset per step and per refresh)
  const int m_hist = int(I.S.cols());
  const int slow = ic.refresh_iterations;
  int it = 0;
  for (; it <= ic.newton_max_iter; ++it) {
    if (!std::isfinite(rel)) { restore(); return false; }
    if (rel <= ic.newton_tol) break;
    if (it == ic.newton_max_iter) { restore(); return false; }
    if (!I.factor_valid || !I.K_valid || (it == 2 * slow && !fresh)) { refresh(true); fresh = true; hist = 0; }
    else if (I.c0_f != c0 || I.ck_f != ck) { refresh(false); hist = 0; }
    // Direction: L-BFGS two-loop recursion with the factorised J as the initial inverse Hessian
    // (quasi-Newton corrections of a stale tangent; exact Newton when the factor is fresh).
    const double ts = wall();
    I.q = I.r;
    for (int h = 0; h < hist; ++h) {
      const int c = (head - 1 - h + m_hist) % m_hist;
      I.alpha_h[c] = I.rho_h[c] * I.S.col(c).dot(I.q);
      I.q.noalias() -= I.alpha_h[c] * I.Y.col(c);
    }
    I.d = I.ldlt.solve(I.q);
    for (int h = hist - 1; h >= 0; --h) {
      const int c = (head - 1 - h + m_hist) % m_hist;
      const double bh = I.rho_h[c] * I.Y.col(c).dot(I.d);
      I.d.noalias() += (I.alpha_h[c] - bh) * I.S.col(c);
    }
    I.d = -I.d;
    I.stats.solve_s += wall() - ts;
    double g0 = I.r.dot(I.d);
    if (!(g0 < 0) && !fresh) {  // stale model gave no descent direction: refresh and retry
      refresh(true); fresh = true; hist = 0;
      I.d = -I.ldlt.solve(I.r);
      g0 = I.r.dot(I.d);
    }
    for (int k = 0; k < 3; ++k) std::copy(X[k], X[k] + nn, I.xbest[k].begin());
    double s_acc = 1.0;
    set_x(1.0);
    double rel_t = residual(I.rt);
    double rn_t = I.rt.norm();
    if (!(std::isfinite(rn_t) && rn_t < rn) && g0 < 0) {
      // Line search on phi'(s) = R(x + s d) . d (the potential's directional derivative):
      // secant / regula falsi towards its root in (0, 1) when the full step overshoots.
      ++I.stats.line_searches;
      double sa = 0, ga_ = g0, sb = 1, gb = std::isfinite(rn_t) ? I.rt.dot(I.d) : 1e300;
      if (gb > 0) {
        for (int ls = 0; ls < 6; ++ls) {
          double sl = std::isfinite(gb) && gb < 1e299 ? sa - ga_ * (sb - sa) / (gb - ga_) : 0.5 * (sa + sb);
          sl = std::clamp(sl, sa + 0.05 * (sb - sa), sb - 0.05 * (sb - sa));
          set_x(sl);
          s_acc = sl;
          rel_t = residual(I.rt);
          rn_t = I.rt.norm();
          const double gs = std::isfinite(rn_t) ? I.rt.dot(I.d) : 1e300;
          if (std::abs(gs) <= 0.5 * std::abs(g0)) break;
          if (gs > 0) { sb = sl; gb = gs; } else { sa = sl; ga_ = gs; }
        }
      }
    }
    // Curvature pair (s, y) for the quasi-Newton update; kept only when s.y > 0.
    if (std::isfinite(rn_t) && m_hist > 0) {
      const int c = head;
      I.S.col(c) = s_acc * I.d;
      I.Y.col(c) = I.rt - I.r;
      const double sy = I.S.col(c).dot(I.Y.col(c));
      if (sy > 1e-14 * I.S.col(c).norm() * I.Y.col(c).norm()) {
        I.rho_h[c] = 1.0 / sy;
        head = (head + 1) % m_hist;
        hist = std::min(hist + 1, m_hist);
      }
    }
    const bool stalled = fresh && !(rn_t < 0.5 * rn);
    fresh = false;
    I.r.swap(I.rt);
    rn = rn_t;
    rel = rel_t;
    ++I.stats.newton_iterations;
    // Round-off floor: a full Newton step with a fresh tangent no longer halves the residual
    // while it is already far below the forces; further iterations only stir round-off.
    if (stalled && rel <= 1e-6) break;
  }
  // Slow step: refresh the tangent at the start of the next one.
  if (it > slow) I.factor_valid = false;
  // Converged: update velocities and accelerations; work of the held external force and of damping.
  double wext = 0, wd = 0;
  for (int d = 0; d < nf; ++d) {
    const int i = I.dof_node[d], k = I.dof_comp[d];
    double a1, v1;
    kin(d, X[k][i], a1, v1);
    const double dx = X[k][i] - I.x0[k][i];
    const double vt = (1 - af) * v1 + af * I.v0[k][i];
    wext += F[k][i] * dx;
    wd += (alpha_ * mass_[i] * vt + (beta_ > 0 && I.K_valid ? I.kv[d] : 0.0)) * dx;
    V[k][i] = v1;
    A[k][i] = a1;
  }
  work_ext_ += wext;
  work_damp_ += wd;
  ++I.stats.steps;
  forces_valid_ = true;
  return true;
}

void Shell::step_implicit(double dt, const std::string& scheme, int depth) {
  if (try_implicit(dt, scheme)) return;
  auto& st = implicit().stats;
  if (depth >= config_.integrator.max_halvings)
    throw NumericalError("shell", log::cat(scheme, ": Newton did not converge at t = ", time_s_, " s even after ", depth,
                                           " step halvings (dt = ", dt, " s); reduce numerics max_dt or check the loads"));
  ++st.halvings;
  log::debug("shell ", scheme, ": Newton failed at dt = ", dt, " s, t = ", time_s_, " s; two half steps");
  implicit().factor_valid = false;
  step_implicit(0.5 * dt, scheme, depth + 1);
  step_implicit(0.5 * dt, scheme, depth + 1);
}

}  // namespace bd::shell
