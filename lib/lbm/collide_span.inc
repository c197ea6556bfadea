// Body of collide_span / collide_span_inplace (row_kernel.hpp includes it twice, with and without
// __restrict on the population pointers). Not a stand-alone header.
/// Collides cells v = 0..nv-1: reads populations src[so[q] + v], writes dst[dq[q] + v].
/// ts: node tau (kCapped only, required there; ts[v] read and written); fe: external force 3
/// per cell, lane-major (fe[3 v + a]; kForce only); tov: tau override (> 0 replaces the
/// rheology; kOvr only); sml: 36 C_s^2 per cell (kSml only; otherwise p.smag for every cell;
/// the free-surface path passes p.smag_iface for its interface lanes, as collide_row's smag).
/// collide_span: src and dst must not overlap. collide_span_inplace: the same arithmetic for
/// in-place (AA) streaming, where every lane reads and writes the same 19 locations (no other
/// lane touches them): src == dst and dq[q] == so[opp(q)] (dq is not read); no no-alias promise,
/// so the compiler keeps the loaded populations instead of reading them again after a store.
template <class T, int R, bool kForce, bool kOvr, bool kTrt, bool kSml>
inline void BD_SPAN_NAME(const T* BD_R src, const std::int64_t* so, T* BD_R dst,
                         const std::int64_t* dq, int nv, T gx, T gy, T gz,
                         const CollisionParams<T>& p, T* __restrict ts,
                         const T* __restrict fe, const T* __restrict tov,
                         const T* __restrict sml) {
  static_assert(!(kSml && R == kFixed), "per-cell Smagorinsky needs the stress (kNewtonStress)");
  constexpr T w0 = T(1) / T(3), w1 = T(1) / T(18), w2 = T(1) / T(36);
  // One base pointer per direction (loop-invariant; loads and stores are unit-stride in v).
#if BD_INPLACE
  // In place: dq[q] == so[opp(q)], so 19 pointers serve the loads and the stores (half the
  // registers of the two-array variant); BD_DST(k, kb) is the store pointer of direction k.
  (void)src;
#define BD_PTR(k) T* s##k = dst + so[k];
#define BD_DST(k, kb) s##kb
#else
#define BD_PTR(k) \
  const T* BD_R s##k = src + so[k]; \
  T* BD_R d##k = dst + dq[k];
#define BD_DST(k, kb) d##k
#endif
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
    BD_DST(0, 0)[v] = f0 - wp * neq0 + gp * w0 * (T(-3) * uF);
    const T uF3 = T(3) * uF;
    // Guo source, even part w (9 eu eF - 3 uF), odd part 3 w eF.
#define BD_PAIR(k, kb, wk)                                                     \
  {                                                                           \
    const T nm = T(0.5) * b##k - wk * r3 * e##k;                              \
    const T even = -wp * np##k + gp * (wk * (T(9) * e##k * g##k - uF3));     \
    const T odd = -wm * nm + gm * (wk * T(3) * g##k);                         \
    BD_DST(k, kb)[v] = f##k + (even + odd);                             \
    BD_DST(kb, k)[v] = f##kb + (even - odd);                            \
  }
    BD_PAIR(1, 2, w1) BD_PAIR(3, 4, w1) BD_PAIR(5, 6, w1)
    BD_PAIR(7, 8, w2) BD_PAIR(9, 10, w2) BD_PAIR(11, 12, w2)
    BD_PAIR(13, 14, w2) BD_PAIR(15, 16, w2) BD_PAIR(17, 18, w2)
#undef BD_PAIR
#undef BD_DST
  }
}

