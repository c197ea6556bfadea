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

#define BD_SPAN_NAME collide_span
#define BD_R __restrict
#define BD_INPLACE 0
#include "lbm/collide_span.inc"
#undef BD_SPAN_NAME
#undef BD_R
#undef BD_INPLACE
#define BD_SPAN_NAME collide_span_inplace
#define BD_R
#define BD_INPLACE 1
#include "lbm/collide_span.inc"
#undef BD_SPAN_NAME
#undef BD_R
#undef BD_INPLACE

/// Dispatches collide_span on the run-time options (rheology of p, TRT or BGK, presence of fe,
/// tov and sml).
template <class T, int R, bool kSml, bool kIP>
inline void collide_span_o(const T* src, const std::int64_t* so, T* dst, const std::int64_t* dq,
                           int nv, T gx, T gy, T gz, const CollisionParams<T>& p, T* ts,
                           const T* fe, const T* tov, const T* sml) {
#define BD_CALL1(F, O, K)                                                                   \
  (p.trt ? K<T, R, F, O, true, kSml>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml)     \
         : K<T, R, F, O, false, kSml>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml))
#define BD_CALL(F, O)                                  \
  do {                                                 \
    if constexpr (kIP) BD_CALL1(F, O, collide_span_inplace); \
    else BD_CALL1(F, O, collide_span);                 \
  } while (0)
  if (fe && tov) BD_CALL(true, true);
  else if (fe) BD_CALL(true, false);
  else if (tov) BD_CALL(false, true);
  else BD_CALL(false, false);
#undef BD_CALL
#undef BD_CALL1
}

template <class T, int R, bool kIP>
inline void collide_span_r(const T* src, const std::int64_t* so, T* dst, const std::int64_t* dq,
                           int nv, T gx, T gy, T gz, const CollisionParams<T>& p, T* ts,
                           const T* fe, const T* tov, const T* sml) {
  if constexpr (R != kFixed) {
    if (sml) {
      collide_span_o<T, R, true, kIP>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
      return;
    }
  }
  collide_span_o<T, R, false, kIP>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, nullptr);
}

/// The whole dispatch: same arguments and results as collide_row (kernel.hpp) without velocity
/// targets; sml may be nullptr (every cell takes p.smag). kIP: in place (collide_span_inplace).
template <class T, bool kIP = false>
inline void collide_span_any(const T* src, const std::int64_t* so, T* dst, const std::int64_t* dq,
                             int nv, T gx, T gy, T gz, const CollisionParams<T>& p, T* ts,
                             const T* fe, const T* tov, const T* sml = nullptr) {
  if (p.kind == RheoKind::bingham_capped)
    collide_span_r<T, kCapped, kIP>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
  else if (p.kind == RheoKind::bingham_exact)
    collide_span_r<T, kExact, kIP>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
  else if (p.smag > T(0) || sml)
    collide_span_r<T, kNewtonStress, kIP>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
  else
    collide_span_r<T, kFixed, kIP>(src, so, dst, dq, nv, gx, gy, gz, p, ts, fe, tov, sml);
}

}  // namespace bd::lbm
