// Stateless cell kernel: moments, rheology, TRT/BGK collision with Guo forcing, on one cell's
// 19 populations held in registers. Populations are stored shifted by their rest value
// (f~ = f - w_i, rest density 1) so that float storage keeps the small deviations accurate.
// Sources: Guo, Zheng & Shi 2002 (paper Eq. 3.3, ref. [34]); TRT: Ginzburg, Verhaeghe &
// d'Humieres 2008; Bingham: paper Eq. 4.1 with the local shear rate of the non-equilibrium
// moments (Krueger et al. 2017, Sec. 10.7), closures in docs/lbm.md.
#pragma once
#include <cmath>

#include "lbm/d3q19.hpp"

namespace bd::lbm {

/// Rheology kinds of RheologyConfig::name, resolved once at set-up.
enum class RheoKind : int { newtonian = 0, bingham_capped = 1, bingham_exact = 2 };

/// Lattice-unit parameters of the collision, derived by the lattice from the SI config.
template <class T>
struct CollisionParams {
  RheoKind kind = RheoKind::newtonian;
  bool trt = true;
  T omega_base = 1;  ///< 1/tau of the Newtonian (or plastic) viscosity
  T tau_pl = 1;      ///< plastic tau (Bingham)
  T sigma_y = 0;     ///< yield stress, lattice units
  T tau_max = 1;     ///< cap / plug tau (Bingham)
  T magic = T(3) / T(16);
  T smag = 0;      ///< 36 C_s^2 of the Smagorinsky model (0 = off), see collide_row
  T smag_iface = 0;  ///< the same for interface cells (free surface), see collide_row
};

/// Outputs of one cell collision (lattice units): density and velocity u = (j + F/2)/rho.
template <class T>
struct CellMoments {
  T rho, ux, uy, uz;
};

/// omega- from omega+ for TRT with Lambda = (tau+ - 1/2)(tau- - 1/2); valid for omega+ -> 0.
template <class T>
inline T omega_minus(T wp, T magic) {
  return T(2) * (T(2) - wp) / ((T(2) - wp) + T(4) * magic * wp);
}

/// Relaxation rate omega+ = 1/tau+ of the viscous moments for the given stress magnitude P
/// = sqrt(Pi':Pi'/2) of the deviatoric non-equilibrium moment (P ~ rho c_s^2 tau gamma_dot).
/// tau_state: previous tau at the node (bingham_capped only; updated in place).
template <class T>
inline T omega_plus(const CollisionParams<T>& p, T P, T& tau_state) {
  switch (p.kind) {
    case RheoKind::newtonian:
      return p.omega_base;
    case RheoKind::bingham_capped: {
      // Paper closure: gamma_dot = P / (rho c_s^2 tau_old), mu = mu_pl + sigma_y / gamma_dot,
      // so tau = tau_pl + sigma_y tau_old / P, capped at tau_max.
      T tau = P > T(0) ? p.tau_pl + p.sigma_y * tau_state / P : p.tau_max;
      tau = tau < p.tau_max ? tau : p.tau_max;
      tau_state = tau;
      return T(1) / tau;
    }
    case RheoKind::bingham_exact:
    default:
      // Closed form: yielded gamma_dot = (P - sigma_y)/(rho c_s^2 tau_pl) gives
      // tau = tau_pl P / (P - sigma_y); unyielded (P <= sigma_y) relaxes with the plug tau.
      return P > p.sigma_y ? (P - p.sigma_y) / (p.tau_pl * P) : T(1) / p.tau_max;
  }
}

/// Collides one cell in place. f: the 19 shifted populations after streaming; g: gravity
/// (lattice acceleration, force rho g); Fe: external force per cell (lattice units, coupling);
/// tau_override > 0 replaces the rheology (coupling); tau_state: per-node tau memory
/// (bingham_capped). Returns the cell's moments.
template <class T>
inline CellMoments<T> collide(T* f, T gx, T gy, T gz, T Fex, T Fey, T Fez,
                              const CollisionParams<T>& p, T tau_override, T& tau_state) {
  using namespace d3q19;
  T drho = 0, jx = 0, jy = 0, jz = 0;
  for (int i = 0; i < Q; ++i) {
    drho += f[i];
    jx += T(ex[i]) * f[i];
    jy += T(ey[i]) * f[i];
    jz += T(ez[i]) * f[i];
  }
  const T rho = T(1) + drho;
  const T Fx = rho * gx + Fex, Fy = rho * gy + Fey, Fz = rho * gz + Fez;
  const T inv = T(1) / rho;
  const T ux = (jx + T(0.5) * Fx) * inv, uy = (jy + T(0.5) * Fy) * inv,
          uz = (jz + T(0.5) * Fz) * inv;
  const T uu = ux * ux + uy * uy + uz * uz;
  const T uF = ux * Fx + uy * Fy + uz * Fz;
  T neq[Q];
  for (int i = 0; i < Q; ++i) {
    const T eu = T(ex[i]) * ux + T(ey[i]) * uy + T(ez[i]) * uz;
    const T feq = T(w[i]) * (drho + rho * (T(3) * eu + T(4.5) * eu * eu - T(1.5) * uu));
    neq[i] = f[i] - feq;
  }
  T wp;
  if (tau_override > T(0)) {
    wp = T(1) / tau_override;
  } else if (p.kind == RheoKind::newtonian) {
    wp = p.omega_base;
  } else {
    // Pi' = sum e e f^neq + (u F + F u)/2 (Guo correction), deviatoric part.
    T xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
    for (int i = 1; i < Q; ++i) {
      const T a = T(ex[i]), b = T(ey[i]), c = T(ez[i]);
      xx += a * a * neq[i];
      yy += b * b * neq[i];
      zz += c * c * neq[i];
      xy += a * b * neq[i];
      xz += a * c * neq[i];
      yz += b * c * neq[i];
    }
    xx += ux * Fx;
    yy += uy * Fy;
    zz += uz * Fz;
    xy += T(0.5) * (ux * Fy + uy * Fx);
    xz += T(0.5) * (ux * Fz + uz * Fx);
    yz += T(0.5) * (uy * Fz + uz * Fy);
    const T tr = (xx + yy + zz) / T(3);
    xx -= tr;
    yy -= tr;
    zz -= tr;
    const T P = std::sqrt(T(0.5) * (xx * xx + yy * yy + zz * zz) + xy * xy + xz * xz + yz * yz);
    wp = omega_plus(p, P, tau_state);
  }
  const T wm = p.trt ? omega_minus(wp, p.magic) : wp;
  const T gp = T(1) - T(0.5) * wp, gm = T(1) - T(0.5) * wm;
  f[0] += -wp * neq[0] + gp * T(w[0]) * (T(-3) * uF);
  for (int k = 1; k < Q; k += 2) {
    const int i = k, j = k + 1;
    const T eu = T(ex[i]) * ux + T(ey[i]) * uy + T(ez[i]) * uz;
    const T eF = T(ex[i]) * Fx + T(ey[i]) * Fy + T(ez[i]) * Fz;
    const T sp = T(w[i]) * (T(9) * eu * eF - T(3) * uF);  // even part of the Guo source
    const T sm = T(w[i]) * (T(3) * eF);                   // odd part
    const T np = T(0.5) * (neq[i] + neq[j]), nm = T(0.5) * (neq[i] - neq[j]);
    const T even = -wp * np + gp * sp, odd = -wm * nm + gm * sm;
    f[i] += even + odd;
    f[j] += even - odd;
  }
  return {rho, ux, uy, uz};
}

/// Shifted equilibrium f~eq_i = f_eq_i - w_i (second order, rest density 1).
template <class T>
inline T feq_shifted(int i, T rho, T ux, T uy, T uz) {
  using namespace d3q19;
  const T eu = T(ex[i]) * ux + T(ey[i]) * uy + T(ez[i]) * uz;
  const T uu = ux * ux + uy * uy + uz * uz;
  return T(w[i]) * ((rho - T(1)) + rho * (T(3) * eu + T(4.5) * eu * eu - T(1.5) * uu));
}

}  // namespace bd::lbm

namespace bd::lbm {

/// Row version of collide() for V cells side by side (structure of arrays in registers, loops
/// over the lanes innermost so that they vectorise). tau_state: V contiguous node taus or
/// nullptr; fe: external force per lane (3 x V, lane-major: fe[3 v + a]) or nullptr; tov: tau
/// override per lane (0 = none) or nullptr.
/// tg: velocity target per lane (4 x V, lane-major: ux, uy, uz, weight; weight 0 = none) or
/// nullptr; ft: receives the target force of each lane (3 x V, 0 where weight is 0), required
/// with tg. The target force is evaluated in this collision from the pre-collision state (no
/// lag): u* = (j + F_other/2)/rho, F_t = weight rho (u_target - u*). The momentum the collision
/// hands to streaming, j_post - F_other/2 = rho u* + F_t, moves the fraction `weight` of the way
/// to rho u_target (weight 1: it equals rho u_target); Guo's velocity u = u* + F_t/(2 rho) moves
/// weight/2 of the way. The full Guo-velocity correction 2 rho (u_target - u*) is not used: it
/// reflects the momentum error (factor 1 - 2 weight per step, -1 at weight 1) and with a free body
/// taking the reaction the factor becomes 1 - 2 weight (1 + m_fluid/m_body), unstable (measured:
/// growth 1.3 per step for a grain 2.5 times denser than the fluid). With the factor 1 used here
/// the error factor is 1 - weight (1 + m_fluid/m_body): 0 for a fixed body, inside (-1, 1) for
/// weight 1 and any body denser than the fluid. F_t is added to the Guo force of the collision
/// (docs/lbm.md "Velocity targets").
/// smag: 36 C_s^2 per lane or nullptr (then every lane uses p.smag); the free-surface path passes
/// p.smag_iface for its interface lanes.
template <class T, int V>
inline void collide_row(T (&f)[d3q19::Q][V], T gx, T gy, T gz, const CollisionParams<T>& p,
                        T* tau_state, const T* fe = nullptr, const T* tov = nullptr,
                        const T* tg = nullptr, T* ft = nullptr, const T* smag = nullptr) {
  using namespace d3q19;
  T rho[V], ux[V], uy[V], uz[V], wp[V], wm[V], uF[V], uu[V], Fx[V], Fy[V], Fz[V];
  T neq[Q][V];
  // Moments, forces and velocities in separate lane loops without conditionals inside: GCC 12
  // left the single loop with the optional force and target reads scalar (docs/lbm.md, "Rows
  // with velocity targets"). Per lane the operations and their order are those of one loop.
#pragma omp simd
  for (int v = 0; v < V; ++v) {
    T d = 0, jx = 0, jy = 0, jz = 0;
    for (int q = 0; q < Q; ++q) {
      d += f[q][v];
      jx += T(ex[q]) * f[q][v];
      jy += T(ey[q]) * f[q][v];
      jz += T(ez[q]) * f[q][v];
    }
    rho[v] = T(1) + d;
    ux[v] = jx;  // momentum until the velocity loop below
    uy[v] = jy;
    uz[v] = jz;
  }
  if (fe) {
#pragma omp simd
    for (int v = 0; v < V; ++v) {
      Fx[v] = rho[v] * gx + fe[3 * v];
      Fy[v] = rho[v] * gy + fe[3 * v + 1];
      Fz[v] = rho[v] * gz + fe[3 * v + 2];
    }
  } else {
    // + 0 as the one-loop form added it (it turns a -0 product into +0): bit for bit the same.
#pragma omp simd
    for (int v = 0; v < V; ++v) {
      Fx[v] = rho[v] * gx + T(0);
      Fy[v] = rho[v] * gy + T(0);
      Fz[v] = rho[v] * gz + T(0);
    }
  }
#pragma omp simd
  for (int v = 0; v < V; ++v) {
    const T inv = T(1) / rho[v];
    ux[v] = (ux[v] + T(0.5) * Fx[v]) * inv;
    uy[v] = (uy[v] + T(0.5) * Fy[v]) * inv;
    uz[v] = (uz[v] + T(0.5) * Fz[v]) * inv;
  }
  if (tg) {
#pragma omp simd
    for (int v = 0; v < V; ++v) {
      const T r = rho[v], inv = T(1) / r;
      const T wt = tg[4 * v + 3];
      const T tx = wt * r * (tg[4 * v] - ux[v]);
      const T ty = wt * r * (tg[4 * v + 1] - uy[v]);
      const T tz = wt * r * (tg[4 * v + 2] - uz[v]);
      ft[3 * v] = tx;
      ft[3 * v + 1] = ty;
      ft[3 * v + 2] = tz;
      Fx[v] += tx;
      Fy[v] += ty;
      Fz[v] += tz;
      ux[v] += T(0.5) * tx * inv;
      uy[v] += T(0.5) * ty * inv;
      uz[v] += T(0.5) * tz * inv;
    }
  }
#pragma omp simd
  for (int v = 0; v < V; ++v) {
    uu[v] = ux[v] * ux[v] + uy[v] * uy[v] + uz[v] * uz[v];
    uF[v] = ux[v] * Fx[v] + uy[v] * Fy[v] + uz[v] * Fz[v];
  }
  for (int q = 0; q < Q; ++q) {
#pragma omp simd
    for (int v = 0; v < V; ++v) {
      const T eu = T(ex[q]) * ux[v] + T(ey[q]) * uy[v] + T(ez[q]) * uz[v];
      const T feq =
          T(w[q]) * ((rho[v] - T(1)) + rho[v] * (T(3) * eu + T(4.5) * eu * eu - T(1.5) * uu[v]));
      neq[q][v] = f[q][v] - feq;
    }
  }
  if (p.kind == RheoKind::newtonian && p.smag == T(0) && !smag) {
    for (int v = 0; v < V; ++v) wp[v] = p.omega_base;
  } else {
    // Strain-rate magnitude, base relaxation time by rheology, Smagorinsky: one lane loop each,
    // with the optional arrays read outside them (as the moments above: GCC 12 left the single
    // loop with its conditional reads and rheology branches scalar). Same operations per lane.
    T P[V], tau0[V], sm[V];
#pragma omp simd
    for (int v = 0; v < V; ++v) {
      T xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
      for (int q = 1; q < Q; ++q) {
        const T a = T(ex[q]), b = T(ey[q]), c = T(ez[q]);
        xx += a * a * neq[q][v];
        yy += b * b * neq[q][v];
        zz += c * c * neq[q][v];
        xy += a * b * neq[q][v];
        xz += a * c * neq[q][v];
        yz += b * c * neq[q][v];
      }
      xx += ux[v] * Fx[v];
      yy += uy[v] * Fy[v];
      zz += uz[v] * Fz[v];
      xy += T(0.5) * (ux[v] * Fy[v] + uy[v] * Fx[v]);
      xz += T(0.5) * (ux[v] * Fz[v] + uz[v] * Fx[v]);
      yz += T(0.5) * (uy[v] * Fz[v] + uz[v] * Fy[v]);
      const T tr = (xx + yy + zz) / T(3);
      xx -= tr;
      yy -= tr;
      zz -= tr;
      P[v] = std::sqrt(T(0.5) * (xx * xx + yy * yy + zz * zz) + xy * xy + xz * xz + yz * yz);
    }
    if (p.kind == RheoKind::newtonian) {
      for (int v = 0; v < V; ++v) tau0[v] = T(1) / p.omega_base;
    } else if (p.kind == RheoKind::bingham_capped) {
      if (tau_state)
        for (int v = 0; v < V; ++v) tau0[v] = tau_state[v];  // the previous step's tau (told)
      else
        for (int v = 0; v < V; ++v) tau0[v] = p.tau_max;
#pragma omp simd
      for (int v = 0; v < V; ++v) {
        const T told = tau0[v];
        const T tau = P[v] > T(0) ? p.tau_pl + p.sigma_y * told / P[v] : p.tau_max;
        tau0[v] = tau < p.tau_max ? tau : p.tau_max;
      }
    } else {
#pragma omp simd
      for (int v = 0; v < V; ++v) tau0[v] = P[v] > p.sigma_y ? p.tau_pl * P[v] / (P[v] - p.sigma_y) : p.tau_max;
    }
    // Smagorinsky: tau = tau0 + 3 C_s^2 gamma_dot with gamma_dot = P / (rho c_s^2 tau) of the
    // total tau, i.e. tau^2 - tau0 tau - 9 C_s^2 P / rho = 0 (Hou et al. 1996, Eq. 15 form).
    if (smag)
      for (int v = 0; v < V; ++v) sm[v] = smag[v];
    else
      for (int v = 0; v < V; ++v) sm[v] = p.smag;
    T tau[V];
#pragma omp simd
    for (int v = 0; v < V; ++v) {
      const T t0 = tau0[v];
      tau[v] = sm[v] > T(0) ? T(0.5) * (t0 + std::sqrt(t0 * t0 + sm[v] * P[v] / rho[v])) : t0;
      wp[v] = T(1) / tau[v];
    }
    if (p.kind == RheoKind::bingham_capped && tau_state)
      for (int v = 0; v < V; ++v) tau_state[v] = tau[v];
  }
  if (tov)
    for (int v = 0; v < V; ++v)
      if (tov[v] > T(0)) wp[v] = T(1) / tov[v];
#pragma omp simd
  for (int v = 0; v < V; ++v) wm[v] = p.trt ? omega_minus(wp[v], p.magic) : wp[v];
#pragma omp simd
  for (int v = 0; v < V; ++v)
    f[0][v] += -wp[v] * neq[0][v] + (T(1) - T(0.5) * wp[v]) * T(w[0]) * (T(-3) * uF[v]);
  for (int k = 1; k < Q; k += 2) {
    const int i = k, j = k + 1;
#pragma omp simd
    for (int v = 0; v < V; ++v) {
      const T eu = T(ex[i]) * ux[v] + T(ey[i]) * uy[v] + T(ez[i]) * uz[v];
      const T eF = T(ex[i]) * Fx[v] + T(ey[i]) * Fy[v] + T(ez[i]) * Fz[v];
      const T sp = T(w[i]) * (T(9) * eu * eF - T(3) * uF[v]);
      const T sm = T(w[i]) * (T(3) * eF);
      const T np = T(0.5) * (neq[i][v] + neq[j][v]), nm = T(0.5) * (neq[i][v] - neq[j][v]);
      const T even = -wp[v] * np + (T(1) - T(0.5) * wp[v]) * sp;
      const T odd = -wm[v] * nm + (T(1) - T(0.5) * wm[v]) * sm;
      f[i][v] += even + odd;
      f[j][v] += even - odd;
    }
  }
}

}  // namespace bd::lbm
