// Contact force kernels: grain-grain over the Verlet list and grain-wall, OpenMP with one
// accumulator per thread (no atomics or critical sections), then a per-grain reduction that adds
// gravity and the external forces.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "dem/contact.hpp"
#include "dem/system.hpp"

namespace bd::dem {

namespace {
inline double tangential_gamma(const PairParams& p, double m_star, double k_t) {
  return p.gamma_t_kg_s >= 0.0 ? p.gamma_t_kg_s : 2.0 * p.zeta_t * std::sqrt(m_star * k_t);
}
}  // namespace

template <TangentialKind TK>
void System::force_region(double dt, int tid, int nthr, Finish fin) {
  const long n = static_cast<long>(g_.size());
  const int nm = static_cast<int>(materials_.size());
  const bool release = cfg_.release_spring_on_slip;
  const Vec3* __restrict x = g_.x.data();
  const Vec3* __restrict v = g_.v.data();
  const Vec3* __restrict w = g_.w.data();
  const double* __restrict r = g_.r.data();
  const double* __restrict m = g_.m.data();
  const uint8_t* __restrict mat = g_.mat.data();
  const uint8_t* __restrict act = g_.active.data();
  const int* __restrict row = nl_.row.data();
  const int* __restrict col = nl_.col.data();
  Vec3* __restrict spring = nl_.spring.data();
  const double* __restrict rm = pair_rm_.data();
  const int nw = static_cast<int>(walls_.size());

  // thread 0 accumulates straight into g.f / g.t (smaller working set), the others into their
  // own buffers; nobody reads g.f / g.t during the contact phase. Each thread writes only grains
  // [split_[tid], acc_end_[tid]) (its rows and their partners j > i), so it zeroes only those:
  // the reduction reads no other entry of its buffer.
  const long own_begin = split_[tid], own_end = split_[tid + 1];
  Vec3* __restrict F = tid == 0 ? g_.f.data() : fbuf_[tid].data();
  Vec3* __restrict T = tid == 0 ? g_.t.data() : tbuf_[tid].data();
  std::fill(F + own_begin, F + acc_end_[tid], Vec3::Zero());
  std::fill(T + own_begin, T + acc_end_[tid], Vec3::Zero());
  double maxov = 0.0;
  long ncont = 0;
  // grain-grain: each thread owns a balanced block of rows; partners j go to its own buffer.
  for (long i = own_begin; i < own_end; ++i) {
    const int k0 = row[i], k1 = row[i + 1];
    if (k0 == k1) continue;
    const Vec3 xi = x[i], vi = v[i], wi = w[i];
    const double ri = r[i];
    const PairParams* prow = &pairs_[mat[i] * nm];
    Vec3 Fi = Vec3::Zero(), Ti = Vec3::Zero();
    for (int k = k0; k < k1; ++k) {
      const int j = col[k];
      const Vec3 d = x[j] - xi;
      const double rj = r[j], rs = ri + rj;
      const double d2 = d.squaredNorm();
      if (d2 >= rs * rs) {
        if constexpr (TK == TangentialKind::spring) spring[k].setZero();
        continue;
      }
      const double dist = std::sqrt(d2);
      const Vec3 nrm = d * (1.0 / dist);
      const double delta = rs - dist;
      const PairParams& p = prow[mat[j]];
      const double R_star = rm[2 * k];
      const double ai = ri - 0.5 * delta, aj = rj - 0.5 * delta;
      const Vec3 vrel = vi - v[j] + (ai * wi + aj * w[j]).cross(nrm);
      const double vn = vrel.dot(nrm);
      // Eq. 2.6 and Mindlin stiffness share sqrt(R* delta)
      const double sRd = std::sqrt(R_star * delta);
      double Fn = (4.0 / 3.0) * p.E_star_Pa * sRd * (delta + p.A_s * vn);
      Fn = Fn > 0.0 ? Fn : 0.0;
      const Vec3 vt = vrel - vn * nrm;
      const double m_star = rm[2 * k + 1];
      const double kt = 8.0 * p.G_star_Pa * sRd;
      const double gam = tangential_gamma(p, m_star, kt);
      Vec3 Ft;
      if constexpr (TK == TangentialKind::spring)
        Ft = tangential_spring_coulomb(spring[k], nrm, vt, dt, kt, gam, p.mu, Fn, release);
      else
        Ft = tangential_viscous_coulomb(vt, Fn, p.mu, gam);
      const Vec3 Fc = Ft - Fn * nrm;  // on i
      const Vec3 tq = nrm.cross(Ft);
      Fi += Fc;
      F[j] -= Fc;
      Ti += ai * tq;
      T[j] += aj * tq;
      const double ov = delta / (ri < rj ? ri : rj);
      maxov = ov > maxov ? ov : maxov;
      ++ncont;
    }
    F[i] += Fi;
    T[i] += Ti;
  }
  // grain-wall: R* = r, m* = m (rigid, immobile wall); one pass over the thread's own grains.
  const Wall* __restrict walls = walls_.data();
  Vec3* __restrict wsp_all = wall_spring_.data();
  for (long i = own_begin; i < own_end; ++i) {
    if (!act[i] || nw == 0) continue;
    const double ri = r[i];
    const Vec3 xi = x[i];
    Vec3 Fw = Vec3::Zero(), Tw = Vec3::Zero();
    for (int iw = 0; iw < nw; ++iw) {
      const Wall& wall = walls[iw];
      Vec3& sp = wsp_all[static_cast<std::size_t>(iw) * n + i];
      double gap;
      Vec3 nc;  // unit vector from the grain centre towards the wall
      if (wall.kind == Wall::Kind::plane) {
        gap = (xi - wall.point_m).dot(wall.normal);
        if (gap >= ri) {
          if constexpr (TK == TangentialKind::spring) sp.setZero();
          continue;
        }
        nc = -wall.normal;
      } else {
        const double dy = xi.y() - wall.point_m.y(), dz = xi.z() - wall.point_m.z();
        const double rho2 = dy * dy + dz * dz;
        const double lim = wall.radius_m - ri;
        if (rho2 <= (lim > 0.0 ? lim * lim : 0.0) || rho2 <= 0.0) {
          if constexpr (TK == TangentialKind::spring) sp.setZero();
          continue;
        }
        const double rho = std::sqrt(rho2);
        gap = wall.radius_m - rho;
        nc = Vec3(0.0, dy / rho, dz / rho);
      }
      const double delta = ri - gap;
      const PairParams& p = wall_pairs_[mat[i] * nm + wall.material];
      const double a = ri - delta;
      const Vec3 vrel = v[i] + a * w[i].cross(nc);
      const double vn = vrel.dot(nc);
      const double sRd = std::sqrt(ri * delta);
      double Fn = (4.0 / 3.0) * p.E_star_Pa * sRd * (delta + p.A_s * vn);
      Fn = Fn > 0.0 ? Fn : 0.0;
      const Vec3 vt = vrel - vn * nc;
      const double kt = 8.0 * p.G_star_Pa * sRd;
      const double gam = tangential_gamma(p, m[i], kt);
      Vec3 Ft;
      if constexpr (TK == TangentialKind::spring)
        Ft = tangential_spring_coulomb(sp, nc, vt, dt, kt, gam, p.mu, Fn, release);
      else
        Ft = tangential_viscous_coulomb(vt, Fn, p.mu, gam);
      Fw += Ft - Fn * nc;
      Tw += a * nc.cross(Ft);
      const double ov = delta / ri;
      maxov = ov > maxov ? ov : maxov;
      ++ncont;
    }
    F[i] += Fw;
    T[i] += Tw;
  }
  thr_[tid].max_ov = maxov;
  thr_[tid].contacts = ncont;
  if (fin == Finish::deferred) return;  // one thread: finish_grains() reduces
#pragma omp barrier
  reduce_finish(tid, fin);
}

void System::reduce_finish(int tid, Finish fin) { reduce_finish(tid, split_[tid], split_[tid + 1], fin); }

void System::reduce_finish(int tid, long own_begin, long own_end, Finish fin) {
  const uint8_t* __restrict act = g_.active.data();
  // reduction over the thread buffers, gravity, external forces; then the integrator's finish.
  // Each thread reduces and finishes its own grains, so no barrier is needed between the two.
  // A buffer entry outside [split_[q], acc_end_[q]) was not written this step and is skipped
  // (it would add +0; g.f there still holds the last total and stands for 0).
  const Vec3 gvec = cfg_.gravity_m_s2;
  Grains& g = g_;
  const double k0 = gear_k_[0], k1 = gear_k_[1], k3 = gear_k_[3], k4 = gear_k_[4], k5 = gear_k_[5];
  const double q0 = gear_q_[0], q2 = gear_q_[1], q3 = gear_q_[2], hh = kick_h_;
  const int* __restrict acc_end = acc_end_.data();
  const int* __restrict split = split_.data();
  for (long i = own_begin; i < own_end; ++i) {
    const bool base = i < acc_end[0];
    Vec3 f = (base ? g.f[i] : Vec3::Zero()) + g.m[i] * gvec + g.f_ext[i];
    Vec3 t = (base ? g.t[i] : Vec3::Zero()) + g.t_ext[i];
    for (int q = 1; q <= tid; ++q) {
      if (i < split[q] || i >= acc_end[q]) continue;
      f += fbuf_[q][i];
      t += tbuf_[q][i];
    }
    g.f[i] = f;
    g.t[i] = t;
    if (fin != Finish::verlet_kick || !act[i]) continue;
    g.v[i] += (hh * g.inv_m[i]) * f;
    g.w[i] += (hh * g.inv_I[i]) * t;
  }
  if (fin == Finish::gear_correct) {
    // Gear corrector as one flat loop over the 3 components of the thread's own grains (reduced
    // just above by the same thread); removed grains have 1/m = 1/I = 0 here and zero
    // derivatives, so they do not move.
    const long k_begin = 3 * own_begin, k_end = 3 * own_end;
    const double* __restrict FF = g.f.data()->data();
    const double* __restrict TT = g.t.data()->data();
    const double* __restrict IM = inv_m3_.data();
    const double* __restrict II = inv_I3_.data();
    double* __restrict X = g.x.data()->data();
    double* __restrict V = g.v.data()->data();
    double* __restrict A = g.a.data()->data();
    double* __restrict B = g.x3.data()->data();
    double* __restrict C = g.x4.data()->data();
    double* __restrict D = g.x5.data()->data();
    double* __restrict W = g.w.data()->data();
    double* __restrict AL = g.wd.data()->data();
    double* __restrict B2 = g.w2.data()->data();
    double* __restrict B3 = g.w3.data()->data();
#pragma omp simd
    for (long k = k_begin; k < k_end; ++k) {
      const double da = FF[k] * IM[k] - A[k];
      X[k] += k0 * da;
      V[k] += k1 * da;
      A[k] += da;
      B[k] += k3 * da;
      C[k] += k4 * da;
      D[k] += k5 * da;
      const double dw = TT[k] * II[k] - AL[k];
      W[k] += q0 * dw;
      AL[k] += dw;
      B2[k] += q2 * dw;
      B3[k] += q3 * dw;
    }
  }
}

template void System::force_region<TangentialKind::spring>(double, int, int, Finish);
template void System::force_region<TangentialKind::viscous>(double, int, int, Finish);

void System::force_region_dispatch(double dt, int tid, int nthr, Finish fin) {
  if (tang_ == TangentialKind::spring) force_region<TangentialKind::spring>(dt, tid, nthr, fin);
  else force_region<TangentialKind::viscous>(dt, tid, nthr, fin);
}

bool System::rebuild_in_region(int nthr) {
  double worst = 0.0;
  for (int q = 0; q < nthr; ++q) {
    if (thr_[q].bad >= 0) return false;
    worst = std::max(worst, thr_[q].disp2);
  }
  // Every thread takes the same decision: force_rebuild_ is only reset after the region.
  const bool rb = force_rebuild_ || worst > 0.25 * skin_m_ * skin_m_;
  if (rb) {
    nl_.build_in_region(g_.x, g_.r, g_.active, skin_m_, omp_get_thread_num(), nthr);
#pragma omp single
    list_changed();
  }
  return true;
}

void System::post_force_checks(double dt) {
  force_rebuild_ = false;
  for (int q = 0; q < n_threads_; ++q)
    if (thr_[q].bad >= 0)
      throw NumericalError("dem", "non-finite position of grain " + grain_name(thr_[q].bad) + " at t = " +
                                      std::to_string(t_s_) + " s");
  // Travel per step (the grains' CFL number): the velocity of the predictor (Gear) or of the
  // half kick (Verlet) times dt, against the radius.
  double step2 = 0.0;
  long step_i = -1;
  for (int q = 0; q < n_threads_; ++q)
    if (thr_[q].step2 > step2) {
      step2 = thr_[q].step2;
      step_i = thr_[q].step_i;
    }
  const double lim = cfg_.step_travel_limit;
  if (!(step2 <= lim * lim)) {
    const std::size_t i = std::size_t(step_i < 0 ? 0 : step_i);
    throw NumericalError("dem", "grain " + grain_name(static_cast<long>(i)) + " (radius " + std::to_string(g_.r[i]) +
                                    " m) moved " + std::to_string(std::sqrt(step2)) +
                                    " radii in one step (speed " + std::to_string(g_.v[i].norm()) +
                                    " m/s, dt " + std::to_string(dt) + " s) at t = " +
                                    std::to_string(t_s_) + " s; limit " + std::to_string(lim) +
                                    " radii per step: lower numerics.dem_dt_factor or check the forces");
  }
  double maxov = 0.0;
  long nc = 0;
  for (int q = 0; q < n_threads_; ++q) {
    maxov = std::max(maxov, thr_[q].max_ov);
    nc += thr_[q].contacts;
  }
  diag_.max_overlap_over_radius = maxov;
  diag_.max_overlap_seen = std::max(diag_.max_overlap_seen, maxov);
  diag_.n_contacts = nc;
  if (!(maxov <= cfg_.overlap_blowup))
    throw NumericalError("dem", "overlap blow-up: largest overlap/radius = " + std::to_string(maxov) + " > " +
                                    std::to_string(cfg_.overlap_blowup) + " at t = " + std::to_string(t_s_) +
                                    " s (dt too large or grains too soft)");
}

void System::compute_forces(double dt_s) {
  if (!initialised_) initialise();
  const int nthr = n_threads_;
  for (ThreadStats& ts : thr_) {
    ts.bad = -1;
    ts.step2 = 0.0;
  }
  if (force_rebuild_) {
    nl_.build(g_.x, g_.r, g_.active, skin_m_);
    list_changed();
    force_rebuild_ = false;
  }
#pragma omp parallel num_threads(nthr)
  force_region_dispatch(dt_s, omp_get_thread_num(), nthr, Finish::none);
  post_force_checks(dt_s);
}

}  // namespace bd::dem
