// Fused pull-streaming and collision over the active bricks (STYLE.md: stateless kernels over
// index ranges, OpenMP over bricks, no allocation, locks or maps). Boundary rules, applied when
// the upstream neighbour x - e_i is not fluid:
//  - solid: halfway bounce-back f_i(x) = f*_ibar(x) (+ 6 w_i e_i.u_w for a moving wall);
//  - free slip: specular reflection from the fluid cell beside the wall;
//  - gas (free surface, Koerner et al. 2005 Eq. 9): f_i = f_eq_i(rho_A, u) + f_eq_ibar(rho_A, u)
//    - f*_ibar with the atmospheric density rho_A = 1;
//  - open (no free surface): zero gradient, f_i(x) = f*_i(x).
// Interface cells also exchange mass with their neighbours (Koerner et al. 2005 Eq. 8):
// dm = sum_i w_x,nb (f_i,in - f*_ibar,out) with w = 1 for liquid and (phi_x + phi_nb)/2 for
// interface neighbours; the exchange is antisymmetric, so total mass is conserved exactly.
#include <algorithm>
#include <cstring>

#include <omp.h>

#include "lbm/lattice.hpp"
#include "lbm/row_kernel.hpp"

namespace bd::lbm {

using namespace d3q19;

template <class T>
void Lattice<T>::stream_collide() {
  const int na = int(active_.size()), nu = int(units_.size());
  double out = 0.0, lim_n = 0.0, lim_e = 0.0;
  const bool walls = !wall_x_.empty();
  if (free_surface_) {  // the collision of each interface cell lists it and its conversion
    // One list per thread of this sweep (sized at set-up; grown here only if the caller raised
    // the thread count since).
    const std::size_t nt = std::size_t(omp_get_max_threads());
    if (th_fill_.size() < nt) {
      th_fill_.resize(nt);
      th_empty_.resize(nt);
      th_iface_.resize(nt);
    }
    th_unit_.resize(th_fill_.size());
    for (std::size_t t = 0; t < th_fill_.size(); ++t) {
      th_fill_[t].clear();
      th_empty_[t].clear();
      th_iface_[t].clear();
      th_unit_[t].clear();
    }
  }
  // A threaded sweep keeps its results in unit order: the conversion lists are merged by unit
  // afterwards, and the outflow mass and the film limit's energy are summed per unit and then in
  // unit order (a reduction over the dynamic schedule's threads would add them in a different
  // order every run). On one thread: one running sum, as before.
  const bool per_unit = na >= 64 && omp_get_max_threads() > 1;
  const bool mark_units = free_surface_ && per_unit;
  if (per_unit) unit_sums_.assign(std::size_t(3) * nu, 0.0);
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : out, lim_n, lim_e) if (na >= 64)
  for (int u = 0; u < nu; ++u) {
    const int a0 = units_[u][0], cnt = units_[u][1], ny = units_[u][2];
    const int b0 = active_[a0];
    struct UnitSums {  // the unit's own sums, stored at every exit of the loop body
      double o = 0, n = 0, e = 0, *dst = nullptr;
      ~UnitSums() { if (dst) dst[0] = o, dst[1] = n, dst[2] = e; }
    } us;
    if (per_unit) us.dst = &unit_sums_[std::size_t(3) * u];
    double& o_ = per_unit ? us.o : out;
    double& n_ = per_unit ? us.n : lim_n;
    double& e_ = per_unit ? us.e : lim_e;
    if (mark_units) {
      const int tid = omp_get_thread_num();
      th_unit_[tid].push_back({u, std::int64_t(th_fill_[tid].size()), std::int64_t(th_empty_[tid].size())});
    }
    if (!aa_ && walls) {
      // Wall links of the unit's bricks (lattice.cpp, step): a link's wall slot is read only by
      // the pull of its cell, which lies in the brick, and src_ is not written in the sweep.
      for (int r = 0; r < ny; ++r)
        for (int x = 0; x < cnt; ++x) fill_brick_walls(b0 + r * nbx_ + x);
    }
    if (!brick_fast_[b0]) {
      o_ += collide_brick_general(b0, n_, e_);
      continue;
    }
    bool tgt = false;  // bricks holding velocity targets take the general path
    if (!brick_tgt_.empty())
      for (int r = 0; r < ny && !tgt; ++r)
        for (int x = 0; x < cnt; ++x) tgt |= brick_tgt_[b0 + r * nbx_ + x] != 0;
    if (!tgt) {
      collide_run_fast(b0, cnt, ny);
      continue;
    }
    // Row by row, in stretches free of targets.
    for (int r = 0; r < ny; ++r) {
      const int br = b0 + r * nbx_;
      for (int x = 0; x < cnt;) {
        if (brick_tgt_[br + x] == 0) {
          int e = x + 1;
          while (e < cnt && brick_tgt_[br + e] == 0) ++e;
          collide_run_fast(br + x, e - x, 1);
          x = e;
        } else {
          o_ += collide_brick_general(br + x, n_, e_);
          ++x;
        }
      }
    }
  }
  if (mark_units) merge_conversion_lists();
  if (per_unit) {
    out = lim_n = lim_e = 0.0;
    for (int u = 0; u < nu; ++u) {
      out += unit_sums_[3 * u], lim_n += unit_sums_[3 * u + 1], lim_e += unit_sums_[3 * u + 2];
    }
  }
  mass_out_ += out;
  film_limited_ += std::int64_t(lim_n);
  film_energy_lu_ += lim_e;
}

// The conversion lists in the order of a one-thread sweep (by work unit): the dynamic schedule
// decides which thread collides a unit, and the free-surface update adds the excess mass of the
// converted cells into shared neighbours in list order, so lists taken in thread order made two
// runs of the same scene on two threads differ in the last bits (and the chaotic flow then more).
// Each thread's units come in increasing order, so this is a merge; the cells of one unit keep
// their order. Afterwards thread 0's lists hold every cell and the others are empty.
template <class T>
void Lattice<T>::merge_conversion_lists() {
  const std::size_t nt = th_fill_.size();
  merged_fill_.clear();
  merged_empty_.clear();
  merge_pos_.assign(nt, 0);
  for (;;) {
    std::size_t best = nt;
    for (std::size_t t = 0; t < nt; ++t)
      if (merge_pos_[t] < th_unit_[t].size() &&
          (best == nt || th_unit_[t][merge_pos_[t]][0] < th_unit_[best][merge_pos_[best]][0]))
        best = t;
    if (best == nt) break;
    const auto& marks = th_unit_[best];
    const std::size_t k = merge_pos_[best]++;
    const bool last = k + 1 == marks.size();
    const std::int64_t f1 = last ? std::int64_t(th_fill_[best].size()) : marks[k + 1][1];
    const std::int64_t e1 = last ? std::int64_t(th_empty_[best].size()) : marks[k + 1][2];
    merged_fill_.insert(merged_fill_.end(), th_fill_[best].begin() + marks[k][1], th_fill_[best].begin() + f1);
    merged_empty_.insert(merged_empty_.end(), th_empty_[best].begin() + marks[k][2], th_empty_[best].begin() + e1);
  }
  for (std::size_t t = 0; t < nt; ++t) th_fill_[t].clear(), th_empty_[t].clear();
  th_fill_[0].swap(merged_fill_);
  th_empty_[0].swap(merged_empty_);
}

template <class T>
void Lattice<T>::collide_run_fast(int b, int nb, int ny) {
  const int i0 = (b % nbx_) * BX, j0 = ((b / nbx_) % nby_) * BY, k0 = (b / (nbx_ * nby_)) * BZ;
  const int i1 = std::min(i0 + nb * BX, nx_), j1 = std::min(j0 + ny * BY, ny_),
            k1 = std::min(k0 + BZ, nz_);
  for (int k = k0; k < k1; ++k)
    for (int j = j0; j < j1; ++j) collide_row_pull(index(i0, j, k), i1 - i0);
}

template <class T>
void Lattice<T>::collide_row_pull(std::int64_t c0, int nv) {
  T* ts = tau_state_.empty() ? nullptr : tau_state_.data() + c0;
  std::int64_t so[Q], dq[Q];
  for (int q = 0; q < Q; ++q) {
    so[q] = post(c0 - off_[q], q);  // pull: f_q(x) = f*_q(x - e_q)
    dq[q] = loc(c0, q, !odd_);      // where this collision's f*_q(x) goes
  }
  // Coupling fields (force 3 per cell, tau override 1 per cell, lane layout) are passed only
  // where this row holds a non-zero entry, so rows away from grains keep the kernel without
  // them.
  const T* fr = force_.empty() ? nullptr : force_.data() + 3 * c0;
  const T* tr = tau_ovr_.empty() ? nullptr : tau_ovr_.data() + c0;
  if (fr && std::all_of(fr, fr + 3 * nv, [](T x) { return x == T(0); })) fr = nullptr;
  if (tr && std::all_of(tr, tr + nv, [](T x) { return x == T(0); })) tr = nullptr;
  if constexpr (sizeof(T) == 4) {
    // Software prefetch of the row one row ahead (the next row of the plane in a long unit),
    // every line of its 19 load streams (docs/lbm.md "In-place streaming": float box 1.2-1.45x
    // in paired in-process runs, double 0.84-1.12x, so float only).
    for (int q = 0; q < Q; ++q) {
      const T* p = src_ + so[q] + sx_;
      for (int v = 0; v < nv; v += 16) __builtin_prefetch(p + v, 1, 3);
      __builtin_prefetch(p + nv - 1, 1, 3);
    }
  }
  if (aa_)  // every lane reads and writes the same 19 locations of the one array
    collide_span_any<T, true>(src_, so, dst_, dq, nv, gx_, gy_, gz_, cp_, ts, fr, tr);
  else
    collide_span_any<T>(src_, so, dst_, dq, nv, gx_, gy_, gz_, cp_, ts, fr, tr);
}

template <class T>
double Lattice<T>::collide_brick_general(int b, double& lim_n, double& lim_e) {
  const int i0 = (b % nbx_) * BX, j0 = ((b / nbx_) % nby_) * BY, k0 = (b / (nbx_ * nby_)) * BZ;
  const int i1 = std::min(i0 + BX, nx_), j1 = std::min(j0 + BY, ny_), k1 = std::min(k0 + BZ, nz_);
  const int nv = i1 - i0;
  // No __restrict: with AA streaming src_ == dst_ (each lane's reads and writes are its own
  // locations, read before they are written).
  const T* s = src_;
  T* d = dst_;
  T* ts = tau_state_.empty() ? nullptr : tau_state_.data();
  const bool fs = free_surface_;
  const bool has_f = !force_.empty(), has_t = !tau_ovr_.empty();
  const bool has_g = !brick_tgt_.empty() && brick_tgt_[b] > 0;
  const bool smag_lanes = fs && cp_.smag_iface != cp_.smag;  // interface lanes differ
  T fr[Q][BX];
  T fe[3 * BX], tov[BX], tsr[BX], tg[4 * BX], ftg[3 * BX], sml[BX];
  double dmr[BX];
  T drop[BX];  // density of droplet lanes (0 = not a droplet)
  std::uint8_t nbk[BX];  // interface lanes: neighbour kinds, bits kNbGas | kNbFluid | kNbLiquid
  constexpr std::uint8_t kNbGas = 1, kNbFluid = 2, kNbLiquid = 4;
  const int tid = fs ? omp_get_thread_num() : 0;
  bool lane[BX];
  double out_total = 0.0;  // mass that left through open faces
  const std::uint16_t rows = has_g ? 0 : brick_rows_[b];
  for (int k = k0; k < k1; ++k)
    for (int j = j0; j < j1; ++j) {
      const std::int64_t c0 = index(i0, j, k);
      {
        // Prefetch the next row's populations (the pull below waits on these cache misses:
        // a brick row is one or two cache lines per direction, too short for the hardware
        // prefetcher to follow 19 streams).
        const std::int64_t cn = j + 1 < j1 ? c0 + sx_ : index(i0, j0, k + 1);
        for (int q = 0; q < Q; ++q) {
          const T* p = s + post(cn - off_[q], q);
          __builtin_prefetch(p);
          __builtin_prefetch(p + BX - 1);
          // The cell's own outgoing populations (bounce-back, mass exchange).
          __builtin_prefetch(s + post(cn, q));
          __builtin_prefetch(s + post(cn, q) + BX - 1);
        }
        if (ts) __builtin_prefetch(ts + cn), __builtin_prefetch(ts + cn + BX - 1);
        if (fs) {
          __builtin_prefetch(mass_.data() + cn);
          __builtin_prefetch(mass_.data() + cn + BX - 1);
          __builtin_prefetch(phi_.data() + cn);
          // An interface lane of the next row reads the fill and class of its neighbours in the
          // eight rows around it: prefetched where that row holds interface cells.
          bool nif = false;
          for (int v = 0; v < nv; ++v) nif |= flags_[cn + v] == kInterface;
          if (nif)
            for (int dk = -1; dk <= 1; ++dk)
              for (int dj = -1; dj <= 1; ++dj) {
                const std::int64_t r = cn + dj * sx_ + dk * sx_ * sy_;
                __builtin_prefetch(phi_.data() + r - 1);
                __builtin_prefetch(phi_.data() + r + BX);
                __builtin_prefetch(nbcls_.data() + r - 1);
                __builtin_prefetch(nbcls_.data() + r + BX);
              }
        }
      }
      if (rows & (1u << ((j - j0) + BY * (k - k0)))) {
        collide_row_pull(c0, nv);  // interior row: no lane needs a boundary rule
        continue;
      }
      bool any = false;
      for (int v = 0; v < BX; ++v) {
        const std::uint8_t fl = v < nv ? flags_[c0 + v] : std::uint8_t(kGas);
        lane[v] = fl == kLiquid || fl == kInterface;
        any |= lane[v];
      }
      if (!any) continue;
      // Plain pull of the whole row (contiguous per direction); lanes whose upstream
      // neighbour is not fluid are patched below.
      for (int q = 0; q < Q; ++q) {
        const T* __restrict p = s + post(c0 - off_[q], q);
        if (nv == BX) {
#pragma omp simd
          for (int v = 0; v < BX; ++v) fr[q][v] = p[v];
        } else {
          for (int v = 0; v < nv; ++v) fr[q][v] = p[v];
          for (int v = nv; v < BX; ++v) fr[q][v] = T(0);
        }
      }
      // Lanes whose every upstream neighbour is fluid (interface or liquid) or a no-slip solid
      // (flag - 1 <= 2; the solid holds the bounce-back value, fill_wall_links) keep the plain
      // pull; checked for the whole row at once (byte compares that vectorise).
      std::uint8_t plain[BX];
      if (nv == BX) {
        // GCC/Clang vector extension: 16 flag bytes per compare (SSE2 on any x86-64).
        using Bytes = std::uint8_t __attribute__((vector_size(BX)));
        Bytes acc = Bytes{} == Bytes{};  // all lanes true (0xff)
        for (int q = 1; q < Q; ++q) {
          Bytes x;
          std::memcpy(&x, flags_.data() + c0 - off_[q], BX);
          acc &= (Bytes)(x - 1 <= 2);
        }
        std::memcpy(plain, &acc, BX);
      } else {
        for (int v = 0; v < BX; ++v) {
          unsigned all = v < nv;
          for (int q = 1; q < Q && all; ++q)
            all &= unsigned(std::uint8_t(flags_[c0 + v - off_[q]] - 1) <= 2);
          plain[v] = std::uint8_t(all);
        }
      }
      bool any_drop = false;
      for (int v = 0; v < BX; ++v) {
        drop[v] = 0;
        dmr[v] = 0.0;
        if (!lane[v]) {
          for (int q = 0; q < Q; ++q) fr[q][v] = T(0);  // padding lane: rest state
          continue;
        }
        const std::int64_t c = c0 + v;
        const bool iface = flags_[c] == kInterface;
        // A liquid lane with the plain pull needs no rule (walls are pre-filled; the per-lane
        // rule below would give the same value).
        if (!iface && plain[v]) continue;
        const T phic = fs ? phi_[c] : T(1);
        const int cls_c = iface ? nbcls_[c] : 0;
        std::uint8_t kinds = 0;
        bool attached = false;  // an interface neighbour touches liquid
        // Own velocity for the gas-side reconstruction, from the post-collision populations.
        T ux0 = 0, uy0 = 0, uz0 = 0;
        if (iface) {
          T r = 1;
          for (int q = 0; q < Q; ++q) {
            const T val = s[post(c, q)];
            r += val;
            ux0 += T(ex[q]) * val;
            uy0 += T(ey[q]) * val;
            uz0 += T(ez[q]) * val;
          }
          ux0 /= r;
          uy0 /= r;
          uz0 /= r;
        }
        double dm = 0.0;
        // "normal" reconstruction: interface normal n = -grad(phi) by central differences
        // (points to the gas); solid and open neighbours count with the cell's own fill.
        const bool nrec = normal_rec_ && iface;
        T nx = 0, ny = 0, nz = 0;
        if (nrec) {
          auto ph = [&](std::int64_t m) {
            const int tt = flags_[m] & kTypeMask;
            return tt == kGas ? T(0) : tt == kLiquid ? T(1) : tt == kInterface ? phi_[m] : phic;
          };
          nx = T(0.5) * (ph(c - 1) - ph(c + 1));
          ny = T(0.5) * (ph(c - sx_) - ph(c + sx_));
          nz = T(0.5) * (ph(c - sx_ * sy_) - ph(c + sx_ * sy_));
        }
        for (int q = 1; q < Q; ++q) {
          const std::int64_t nb = c - off_[q];
          const std::uint8_t t = flags_[nb];
          const int qb = opp(q);
          const T out = s[post(c, qb)];
          kinds |= t == kGas ? kNbGas : t == kLiquid ? kNbFluid | kNbLiquid
                                      : t == kInterface ? kNbFluid : 0;
          if (t == kLiquid) {
            if (iface) dm += double(fr[q][v]) - double(out);
          } else if (t == kInterface) {
            if (iface) {
              attached |= nbcls_[nb] != 1;
              // Thuerey (2007) Table 4.1: mass leaves cells without liquid neighbours and
              // enters cells without gas neighbours; antisymmetric, so mass stays conserved.
              const int cx = cls_c, cn = nbcls_[nb];
              const double in = double(fr[q][v]), o = double(out);
              const double dq = cx == cn ? in - o : (cx == 2 || cn == 1) ? in : -o;
              dm += 0.5 * (double(phic) + double(phi_[nb])) * dq;
            }
          }
          if (t == kLiquid || t == kInterface) {
            // The neighbour x - e_q lies on the gas side when n . (-e_q) >= 0: its population
            // is replaced by the atmospheric one (after the mass exchange above used it).
            if (nrec && -(nx * T(ex[q]) + ny * T(ey[q]) + nz * T(ez[q])) >= T(0))
              fr[q][v] = feq_shifted<T>(q, T(1), ux0, uy0, uz0) +
                         feq_shifted<T>(qb, T(1), ux0, uy0, uz0) - out;
          } else if (t == kGas) {
            fr[q][v] = feq_shifted<T>(q, T(1), ux0, uy0, uz0) +
                       feq_shifted<T>(qb, T(1), ux0, uy0, uz0) - out;
          } else if (t == kSolid) {
            fr[q][v] = out;
          } else if (t == kSlip) {
            // Specular reflection: flip the velocity components along which the wall lies.
            const int e[3] = {ex[q], ey[q], ez[q]};
            int r[3] = {e[0], e[1], e[2]}, keep[3] = {e[0], e[1], e[2]};
            bool flipped = false;
            for (int a = 0; a < 3; ++a) {
              if (e[a] == 0) continue;
              const std::int64_t axis_nb = c - e[a] * (a == 0 ? 1 : a == 1 ? sx_ : sx_ * sy_);
              const int ta = flags_[axis_nb] & kTypeMask;
              if (ta == kSolid || ta == kSlip || ta >= kMoving0) {
                r[a] = -e[a];
                keep[a] = 0;
                flipped = true;
              }
            }
            const int qr = dir_of_[(r[0] + 1) + 3 * (r[1] + 1) + 9 * (r[2] + 1)];
            const std::int64_t sc = c - (keep[0] + sx_ * (keep[1] + sy_ * keep[2]));
            const std::uint8_t ts2 = flags_[sc];
            if (flipped && sc != c && (ts2 == kLiquid || ts2 == kInterface)) {
              const T in = s[post(sc, qr)];
              fr[q][v] = in;
              if (iface) {
                const double wgt = ts2 == kLiquid ? 1.0 : 0.5 * (double(phic) + double(phi_[sc]));
                dm += wgt * (double(in) - double(out));
              }
            } else {
              fr[q][v] = out;
            }
          } else if (t >= kMoving0) {
            fr[q][v] = out + moving_wall_term(t - kMoving0, q);
          } else {  // kOpen: zero gradient; what crosses the face leaves the domain
            const T in = s[post(c, q)];
            fr[q][v] = in;
            if (iface) dm += double(in) - double(out);
            out_total += double(out) - double(in);
          }
        }
        dmr[v] = iface ? dm : 0.0;
        nbk[v] = kinds;
        // The density of an interface cell: the collision, the droplet rule and the film limit
        // below keep it, so the free-surface update reads it from here.
        T r = 1;
        if (iface) {
          for (int q = 0; q < Q; ++q) r += fr[q][v];
          rho_if_[c] = r;
        }
        if (iface && cls_c == 1) {  // no liquid neighbour: a film, sheet or droplet
          T jx = 0, jy = 0, jz = 0;
          for (int q = 0; q < Q; ++q) {
            const T f = fr[q][v];
            jx += T(ex[q]) * f;
            jy += T(ey[q]) * f;
            jz += T(ez[q]) * f;
          }
          // A droplet (its interface neighbours have no liquid neighbour either) cannot move on
          // the lattice: under gravity it would gain speed in place without bound. Its weight is
          // cancelled instead (docs/lbm.md "Standard case").
          if (!attached) {
            drop[v] = r;
            any_drop = true;
          }
          // Film speed limit (docs/lbm.md "Film speed limit"): faster than film_u2_ (squared
          // lattice speed), it collides from the equilibrium of its own density at the limit
          // speed along its own direction.
          const double u2 = double(jx * jx + jy * jy + jz * jz) / double(r * r);
          if (film_u2_ > 0 && u2 > film_u2_) {
            const T sc = T(std::sqrt(film_u2_ / u2)) / r;
            for (int q = 0; q < Q; ++q) fr[q][v] = feq_shifted<T>(q, r, jx * sc, jy * sc, jz * sc);
            lim_n += 1.0;
            lim_e += 0.5 * double(mass_[c]) * (u2 - film_u2_);  // the cell's mass, not its density
          }
        }
      }
      for (int v = 0; v < BX; ++v) {
        const std::int64_t c = c0 + v;
        const bool ok = lane[v];
        fe[3 * v] = (has_f && ok ? force_[3 * c] : T(0)) - drop[v] * gx_;
        fe[3 * v + 1] = (has_f && ok ? force_[3 * c + 1] : T(0)) - drop[v] * gy_;
        fe[3 * v + 2] = (has_f && ok ? force_[3 * c + 2] : T(0)) - drop[v] * gz_;
        tov[v] = has_t && ok ? tau_ovr_[c] : T(0);
        tsr[v] = ts && ok ? ts[c] : cp_.tau_max;
        if (has_g) {
          for (int a = 0; a < 4; ++a) tg[4 * v + a] = ok ? tgt_[4 * c + a] : T(0);
        }
      }
      // Interface lanes take their own subgrid constant (docs/lbm.md, "Thin sheets past the
      // barrier").
      if (smag_lanes)
        for (int v = 0; v < BX; ++v)
          sml[v] = lane[v] && flags_[c0 + v] == kInterface ? cp_.smag_iface : cp_.smag;
      if (!has_g) {
        // Patched row straight into the other array (non-fluid lanes hold the rest state;
        // writing them is harmless: gas and solid populations are never read).
        std::int64_t so[Q], dq[Q];
        for (int q = 0; q < Q; ++q) {
          so[q] = q * BX;
          dq[q] = loc(c0, q, !odd_);
        }
        collide_span_any<T>(&fr[0][0], so, d, dq, nv, gx_, gy_, gz_, cp_, ts ? tsr : nullptr,
                            has_f || any_drop ? fe : nullptr, has_t ? tov : nullptr,
                            smag_lanes ? sml : nullptr);
      } else {
        collide_row<T, BX>(fr, gx_, gy_, gz_, cp_, ts ? tsr : nullptr,
                           has_f || any_drop ? fe : nullptr, has_t ? tov : nullptr, tg, ftg,
                           smag_lanes ? sml : nullptr);
        for (int v = 0; v < nv; ++v)
          if (lane[v] && tg[4 * v + 3] > T(0))
            for (int a = 0; a < 3; ++a) tgt_force_[3 * (c0 + v) + a] = ftg[3 * v + a];
      }
      for (int q = 0; q < Q && has_g; ++q) {
        T* __restrict p = d + loc(c0, q, !odd_);
        // Non-fluid lanes hold the rest state; writing them is harmless (gas and solid
        // populations are never read) and keeps the store unmasked.
        if (nv == BX) {
#pragma omp simd
          for (int v = 0; v < BX; ++v) p[v] = fr[q][v];
        } else {
          for (int v = 0; v < nv; ++v) p[v] = fr[q][v];
        }
      }
      for (int v = 0; v < nv; ++v) {
        if (!lane[v]) continue;
        const std::int64_t c = c0 + v;
        if (ts) ts[c] = tsr[v];
        if (fs && flags_[c] == kInterface) {
          // The cell's mass and density are final for this step: list it and its conversion
          // for the free-surface update (free_surface.cpp, step 1).
          const double m = mass_[c] += dmr[v], rho = rho_if_[c];
          th_iface_[tid].push_back(c);
          const std::uint8_t k = nbk[v];
          if (m > (1.0 + kappa_) * rho || !(k & kNbGas))
            th_fill_[tid].push_back(c);
          else if (m < -kappa_ * rho || !(k & kNbFluid) || (!(k & kNbLiquid) && m < kDryFill * rho))
            th_empty_[tid].push_back(c);
        }
      }
    }
  return out_total;
}

template void Lattice<float>::stream_collide();
template void Lattice<double>::stream_collide();

}  // namespace bd::lbm
