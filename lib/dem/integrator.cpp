// Time integrators, each one OpenMP parallel region per step (predict or kick-drift, neighbour
// check, forces, reduction fused with the correction or second kick: two barriers and the
// region's end a step, one more when the list is rebuilt).
// Gear predictor-corrector (Gear 1971, ref. [27] of the paper; Allen & Tildesley 1987, App. E):
// 6 values (5th order) for translation with corrector coefficients 3/16, 251/360, 1, 11/18, 1/6,
// 1/60; 4 values for the first-order rotation equation with 3/8, 1, 3/4, 1/6. Derivatives are
// stored unscaled so that dt may change between steps.
// Velocity Verlet (kick-drift-kick, as LIGGGHTS nve/sphere) is the cross-check.
#include <omp.h>

#include <cmath>

#include "dem/system.hpp"

namespace bd::dem {

void System::gear_step(double dt, bool defer) {
  Grains& g = g_;
  const long n = static_cast<long>(g.size());
  const int nthr = n_threads_;
  if (!gear_started_) {
    // Initial accelerations; dt = 0 leaves the springs untouched. The higher derivatives keep
    // what the grains hold: zero from add_grain() (exact for free flight and for rest), or the
    // values a caller set. A wrong start (e.g. zero jerk in a moving contact) costs one O(dt^2)
    // velocity error while the corrector pulls the history in (docs/dem.md Sec. 3).
    compute_forces(0.0);
    for (long i = 0; i < n; ++i) {
      g.a[i] = g.f[i] * g.inv_m[i];
      g.wd[i] = g.t[i] * g.inv_I[i];
    }
    gear_started_ = true;
  }
  const double h = dt, h2 = h * h / 2.0, h3 = h * h * h / 6.0, h4 = h2 * h2 / 6.0, h5 = h4 * h / 5.0;
  constexpr double c0 = 3.0 / 16.0, c1 = 251.0 / 360.0, c3 = 11.0 / 18.0, c4 = 1.0 / 6.0, c5 = 1.0 / 60.0;
  constexpr double r0 = 3.0 / 8.0, r2 = 3.0 / 4.0, r3 = 1.0 / 6.0;
  gear_k_[0] = c0 * h * h / 2.0;
  gear_k_[1] = c1 * h / 2.0;
  gear_k_[3] = 3.0 * c3 / h;
  gear_k_[4] = 12.0 * c4 / (h * h);
  gear_k_[5] = 60.0 * c5 / (h * h * h);
  gear_q_[0] = r0 * h;
  gear_q_[1] = 2.0 * r2 / h;
  gear_q_[2] = 6.0 * r3 / (h * h);
  const std::vector<Vec3>& xr = nl_.x_ref();
  const bool have_ref = nl_.built() && xr.size() == g.size();
#pragma omp parallel num_threads(nthr)
  {
    const int tid = omp_get_thread_num();
    double worst = 0.0, step2 = 0.0;
    long bad = -1, step_i = -1;
    // predictor: Taylor expansion of every stored derivative, as flat double loops over the
    // 3 components of the thread's own grains (removed grains have all derivatives zero and stay
    // put). `simd`: without it GCC 12 does not vectorise this loop inside the outlined parallel
    // region. Each thread predicts, checks, reduces and corrects the grains of its pair-loop rows
    // (split_), so their state stays in its core's cache (docs/dem.md, "Two threads").
    const long own_begin = split_[tid], own_end = split_[tid + 1];
    const long k_begin = 3 * own_begin, k_end = 3 * own_end;
    double* __restrict X = g.x.data()->data();
    double* __restrict V = g.v.data()->data();
    double* __restrict A = g.a.data()->data();
    double* __restrict B = g.x3.data()->data();
    double* __restrict C = g.x4.data()->data();
    const double* __restrict D = g.x5.data()->data();
    double* __restrict W = g.w.data()->data();
    double* __restrict AL = g.wd.data()->data();
    double* __restrict B2 = g.w2.data()->data();
    const double* __restrict B3 = g.w3.data()->data();
#pragma omp simd
    for (long k = k_begin; k < k_end; ++k) {
      const double a = A[k], b = B[k], c = C[k], d = D[k];
      X[k] += h * V[k] + h2 * a + h3 * b + h4 * c + h5 * d;
      V[k] += h * a + h2 * b + h3 * c + h4 * d;
      A[k] = a + h * b + h2 * c + h3 * d;
      B[k] = b + h * c + h2 * d;
      C[k] = c + h * d;
      const double al = AL[k], b2 = B2[k], b3 = B3[k];
      W[k] += h * al + h2 * b2 + h3 * b3;
      AL[k] = al + h * b2 + h2 * b3;
      B2[k] = b2 + h * b3;
    }
    if (have_ref) {
      for (long i = own_begin; i < own_end; ++i) {
        if (!g.active[i]) continue;
        const double d2 = (g.x[i] - xr[i]).squaredNorm();
        if (!(d2 <= 1e30)) bad = i;
        else worst = d2 > worst ? d2 : worst;
        const double s2 = g.v[i].squaredNorm() * (h * h) / (g.r[i] * g.r[i]);
        if (s2 > step2) {
          step2 = s2;
          step_i = i;
        }
      }
    }
    thr_[tid].disp2 = worst;
    thr_[tid].bad = bad;
    thr_[tid].step2 = step2;
    thr_[tid].step_i = step_i;
#pragma omp barrier
    if (rebuild_in_region(nthr)) force_region_dispatch(dt, tid, nthr, defer ? Finish::deferred : Finish::gear_correct);
  }
  post_force_checks(dt);
}

void System::verlet_step(double dt, bool defer) {
  Grains& g = g_;
  const int nthr = n_threads_;
  if (!gear_started_) {
    compute_forces(0.0);
    gear_started_ = true;
  }
  const double hh = 0.5 * dt;
  kick_h_ = hh;
  const std::vector<Vec3>& xr = nl_.x_ref();
  const bool have_ref = nl_.built() && xr.size() == g.size();
#pragma omp parallel num_threads(nthr)
  {
    const int tid = omp_get_thread_num();
    double worst = 0.0, step2 = 0.0;
    long bad = -1, step_i = -1;
    for (long i = split_[tid]; i < split_[tid + 1]; ++i) {  // own grains, as in gear_step
      if (!g.active[i]) continue;
      g.v[i] += (hh * g.inv_m[i]) * g.f[i];
      g.w[i] += (hh * g.inv_I[i]) * g.t[i];
      g.x[i] += dt * g.v[i];
      const double s2 = g.v[i].squaredNorm() * (dt * dt) / (g.r[i] * g.r[i]);
      if (s2 > step2) {
        step2 = s2;
        step_i = i;
      }
      if (have_ref) {
        const double d2 = (g.x[i] - xr[i]).squaredNorm();
        if (!(d2 <= 1e30)) bad = i;
        else worst = d2 > worst ? d2 : worst;
      }
    }
    thr_[tid].disp2 = worst;
    thr_[tid].bad = bad;
    thr_[tid].step2 = step2;
    thr_[tid].step_i = step_i;
#pragma omp barrier
    if (rebuild_in_region(nthr)) force_region_dispatch(dt, tid, nthr, defer ? Finish::deferred : Finish::verlet_kick);
  }
  post_force_checks(dt);
}

}  // namespace bd::dem
