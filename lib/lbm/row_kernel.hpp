// Vectorised D3Q19 TRT/BGK collision with Guo forcing over a contiguous span of cells (one x-row
// of a brick). Same model as collide_row in kernel.hpp (Guo, Zheng & Shi 2002; TRT: Ginzburg,
// Verhaeghe & d'Humieres 2008; Bingham closures of paper Eq. 4.1, docs/lbm.md), written so that
// the compiler keeps the 19 populations of a lane in vector registers:
//  - one `omp simd` loop over the cells, the whole per-cell collision inside it;
//  - the moments, the equilibria and the stress written out per direction pair, so that no
//    product with a zero lattice-velocity component is left (IEEE rules forbid the compiler to
//    drop x * 0; with the generic loops over e_i those products were a third of the
//    instructions, callgrind);
//  - populations read from `src + so[q] + v` and written to `dst + dq[q] + v` through restrict
//    pointers, so a caller pulls straight from the lattice (so[q] = q n + c0 - off_q) or from a
//    patched staging row (so[q] = q V), and stores straight into the other lattice array;
//  - options fixed at compile time (rheology, per-cell force, per-cell tau override, per-cell
//    Smagorinsky constant of interface lanes), so the
//    loop has no branches on them (TRT/BGK too: GCC cannot vectorise a select on a uniform bool
//    between two per-lane values); every remaining choice (Smagorinsky, yielded or
//    not, override) computes both sides and selects: with the default -ftrapping-math GCC does
//    not if-convert a conditional division or sqrt, and one such branch keeps the whole loop
//    scalar (-fopt-info-vec: "control flow in loop").
// Velocity targets are not handled here (kernel.hpp collide_row does; bricks holding targets use
// it).
#pragma once
#include <cmath>
#include <cstdint>

#include "lbm/d3q19.hpp"
#include "lbm/kernel.hpp"

namespace bd::lbm {

/// Rheology variant of collide_span: kFixed: Newtonian without subgrid model (omega fixed, no
/// stress); kNewtonStress: Newtonian with Smagorinsky; kCapped: bingham_capped (reads and
/// writes the node tau); kExact: bingham_exact.
enum RowRheo : int { kFixed = 0, kNewtonStress = 1, kCapped = 2, kExact = 3 };

/// Collides cells v = 0..nv-1: reads populations src[so[q] + v], writes dst[dq[q] + v].
/// ts: node tau (kCapped only, required there; ts[v] read and written); fe: external force 3
/// per cell, lane-major (fe[3 v + a]; kForce only); tov: tau override (> 0 replaces the
/// rheology; kOvr only); sml: 36 C_s^2 per cell (kSml only; otherwise p.smag for every cell;
/// the free-surface path passes p.smag_iface for its interface lanes, as collide_row's smag).
/// src and dst must not overlap.
template <class T, int R, bool kForce, bool kOvr, bool kTrt, bool kSml>
inline void collide_span(const T* __restrict src, const std::int64_t* so, T* __restrict dst,
                         const std::int64_t* dq, int nv, T gx, T gy, T gz,
                         const CollisionParams<T>& p, T* __restrict ts,
                         const T* __restrict fe, const T* __restrict tov,
                         const T* __restrict sml) {
  static_assert(!(kSml && R == kFixed), "per-cell Smagorinsky needs the stress (kNewtonStress)");
  constexpr T w0 = T(1) / T(3), w1 = T(1) / T(18), w2 = T(1) / T(36);
  // One base pointer per direction (loop-invariant; loads and stores are unit-stride in v).
#define BD_PTR(k) \
  const T* __restrict s##k = src + so[k]; \
  T* __restrict d##k = dst + dq[k];
  BD_PTR(0) BD_PTR(1) BD_PTR(2) BD_PTR(3) BD_PTR(4) BD_PTR(5) BD_PTR(6) BD_PTR(7) BD_PTR(8)
  BD_PTR(9) BD_PTR(10) BD_PTR(11) BD_PTR(12) BD_PTR(13) BD_PTR(14) BD_PTR(15) BD_PTR(16)
  BD_PTR(17) BD_PTR(18)
#undef BD_PTR
  const T omega_base = p.omega_base, tau_pl = p.tau_pl, sigma_y = p.sigma_y, tau_max = p.tau_max;
  const T magic = p.magic, smag = p.smag;
  const T tau_newton = T(1) / p.omega_base;
#pragma omp simd
  for (int v = 0; v < nv; ++v) {
    const T f0 = s0[v], f1 = s1[v], f2 = s2[v], f3 = s3[v],
            f4 = s4[v], f5 = s5[v], f6 = s6[v], f7 = s7[v],
            f8 = s8[v], f9 = s9[v], f10 = s10[v],
            f11 = s11[v], f12 = s12[v], f13 = s13[v],
            f14 = s14[v], f15 = s15[v], f16 = s16[v],
            f17 = s17[v], f18 = s18[v];
    // Moments. Pair sums (even) and differences (odd) of the opposite directions.
    const T a1 = f1 + f2, a3 = f3 + f4, a5 = f5 + f6, a7 = f7 + f8, a9 = f9 + f10,
            a11 = f11 + f12, a13 = f13 + f14, a15 = f15 + f16, a17 = f17 + f18;
    const T b1 = f1 - f2, b3 = f3 - f4, b5 = f5 - f6, b7 = f7 - f8, b9 = f9 - f10,
            b11 = f11 - f12, b13 = f13 - f14, b15 = f15 - f16, b17 = f17 - f18;
    const T drho = f0 + ((a1 + a3 + a5) + (a7 + a9 + a11) + (a13 + a15 + a17));
    const T jx = b1 + b7 + b9 + b11 + b13;
    const T jy = b3 + b7 - b9 + b15 + b17;
    const T jz = b5 + b11 - b13 + b15 - b17;
    const T rho = T(1) + drho;
    T Fx = rho * gx, Fy = rho * gy, Fz = rho * gz;
    if constexpr (kForce) {
      Fx += fe[3 * v];
      Fy += fe[3 * v + 1];
      Fz += fe[3 * v + 2];
    }
    const T inv = T(1) / rho;
    const T ux = (jx + T(0.5) * Fx) * inv, uy = (jy + T(0.5) * Fy) * inv,
            uz = (jz + T(0.5) * Fz) * inv;
    const T uu = ux * ux + uy * uy + uz * uz;
    const T uF = ux * Fx + uy * Fy + uz * Fz;
    // e.u and e.F of the pair representatives (q = 1, 3, ..., 17).
    const T e1 = ux, e3 = uy, e5 = uz, e7 = ux + uy, e9 = ux - uy, e11 = ux + uz, e13 = ux - uz,
            e15 = uy + uz, e17 = uy - uz;
    const T g1 = Fx, g3 = Fy, g5 = Fz, g7 = Fx + Fy, g9 = Fx - Fy, g11 = Fx + Fz, g13 = Fx - Fz,
            g15 = Fy + Fz, g17 = Fy - Fz;
    // Even / odd parts of the non-equilibrium: np = (f_i + f_ibar)/2 - feq+_i,
    // nm = (f_i - f_ibar)/2 - feq-_i, feq+ = w (drho + rho (4.5 eu^2 - 1.5 uu)), feq- = 3 w rho eu.
    const T base = drho - T(1.5) * rho * uu;  // w-free even equilibrium without the eu^2 term
    const T r45 = T(4.5) * rho, r3 = T(3) * rho;
#define BD_NP(k, wk) const T np##k = T(0.5) * a##k - wk * (base + r45 * e##k * e##k)
    BD_NP(1, w1); BD_NP(3, w1); BD_NP(5, w1);
    BD_NP(7, w2); BD_NP(9, w2); BD_NP(11, w2); BD_NP(13, w2); BD_NP(15, w2); BD_NP(17, w2);
#undef BD_NP
    const T neq0 = f0 - w0 * base;
    T wp;
    if constexpr (R == kFixed) {
      wp = omega_base;
    } else {
      // Pi' = sum e e f^neq + (u F + F u)/2 (Guo correction); sum over a pair = 2 e e np.
      T xx = T(2) * (np1 + np7 + np9 + np11 + np13) + ux * Fx;
      T yy = T(2) * (np3 + np7 + np9 + np15 + np17) + uy * Fy;
      T zz = T(2) * (np5 + np11 + np13 + np15 + np17) + uz * Fz;
      const T xy = T(2) * (np7 - np9) + T(0.5) * (ux * Fy + uy * Fx);
      const T xz = T(2) * (np11 - np13) + T(0.5) * (ux * Fz + uz * Fx);
      const T yz = T(2) * (np15 - np17) + T(0.5) * (uy * Fz + uz * Fy);
      const T tr = (xx + yy + zz) * (T(1) / T(3));
      xx -= tr;
      yy -= tr;
      zz -= tr;
      const T P = std::sqrt(T(0.5) * (xx * xx + yy * yy + zz * zz) + xy * xy + xz * xz + yz * yz);
      T tau0;
      if constexpr (R == kNewtonStress) {
        tau0 = tau_newton;
      } else if constexpr (R == kCapped) {
        const T t = tau_pl + sigma_y * ts[v] / P;  // inf at P = 0: capped below
        tau0 = P > T(0) && t < tau_max ? t : tau_max;
      } else {
        const T t = tau_pl * P / (P - sigma_y);
        tau0 = P > sigma_y ? t : tau_max;
      }
      // Smagorinsky (Hou et al. 1996): tau^2 - tau0 tau - 9 C_s^2 P / rho = 0.
      T sm = smag;
      if constexpr (kSml) sm = sml[v];
      const T tau_s = T(0.5) * (tau0 + std::sqrt(tau0 * tau0 + sm * P * inv));
      const T tau = sm > T(0) ? tau_s : tau0;
      if constexpr (R == kCapped) ts[v] = tau;
      wp = T(1) / tau;
    }
    if constexpr (kOvr) {
      const T o = tov[v];
      const T wo = T(1) / o;  // inf where there is no override: not selected
      wp = o > T(0) ? wo : wp;
    }
    T wm = wp;
    if constexpr (kTrt) wm = omega_minus(wp, magic);
    const T gp = T(1) - T(0.5) * wp, gm = T(1) - T(0.5) * wm;
    d0[v] = f0 - wp * neq0 + gp * w0 * (T(-3) * uF);
    const T uF3 = T(3) * uF;
    // Guo source, even part w (9 eu eF - 3 uF), odd part 3 w eF.
#define BD_PAIR(k, kb, wk)                                                     \
  {                                                                           \
    const T nm = T(0.5) * b##k - wk * r3 * e##k;                              \
    const T even = -wp * np##k + gp * (wk * (T(9) * e##k * g##k - uF3));     \
    const T odd = -wm * nm + gm * (wk * T(3) * g##k);                         \
    d##k[v] = f##k + (even + odd);                                      \
    d##kb[v] = f##kb + (even - odd);                                    \
  }
    BD_PAIR(1, 2, w1) BD_PAIR(3, 4, w1) BD_PAIR(5, 6, w1)
    BD_PAIR(7, 8, w2) BD_PAIR(9, 10, w2) BD_PAIR(11, 12, w2)
    BD_PAIR(13, 14, w2) BD_PAIR(15, 16, w2) BD_PAIR(17, 18, w2)
#undef BD_PAIR
  }
}

/// Dispatches collide_span on the run-time options (rheology of p, TRT or BGK, presence of fe,
/// tov and sml).
template <class T, int R, bool kSml>
inline void collide_span_o(const T* src, const std::int64_t* so, T* dst, const std::int64_t* dq,
                           int nv, T gx, T gy, T gz, const CollisionParams<T>& p, T* ts,
                           const T* fe, const T* tov, const T* sml) {
#define BD_CALL(F, O)                                                                         \
  (p.trt ? collide_span<T, R, F, O, true, kSml>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, \
                                                tov, sml)                                    \
         : collide_span<T, R, F, O, false, kSml>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, \
                                                 tov, sml))
  if (fe && tov) BD_CALL(true, true);
  else if (fe) BD_CALL(true, false);
  else if (tov) BD_CALL(false, true);
  else BD_CALL(false, false);
#undef BD_CALL
}

template <class T, int R>
inline void collide_span_r(const T* src, const std::int64_t* so, T* dst, const std::int64_t* dq,
                           int nv, T gx, T gy, T gz, const CollisionParams<T>& p, T* ts,
                           const T* fe, const T* tov, const T* sml) {
  if constexpr (R != kFixed) {
    if (sml) {
      collide_span_o<T, R, true>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
      return;
    }
  }
  collide_span_o<T, R, false>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, nullptr);
}

/// The whole dispatch: same arguments and results as collide_row (kernel.hpp) without velocity
/// targets; sml may be nullptr (every cell takes p.smag).
template <class T>
inline void collide_span_any(const T* src, const std::int64_t* so, T* dst, const std::int64_t* dq,
                             int nv, T gx, T gy, T gz, const CollisionParams<T>& p, T* ts,
                             const T* fe, const T* tov, const T* sml = nullptr) {
  if (p.kind == RheoKind::bingham_capped)
    collide_span_r<T, kCapped>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
  else if (p.kind == RheoKind::bingham_exact)
    collide_span_r<T, kExact>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
  else if (p.smag > T(0) || sml)
    collide_span_r<T, kNewtonStress>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
  else
    collide_span_r<T, kFixed>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
}

}  // namespace bd::lbm
