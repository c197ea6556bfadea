// Brick bookkeeping of the lattice (lattice.hpp): which bricks are active (hold liquid or
// interface cells) and fast (brick liquid, halo liquid, interface or no-slip wall), the work
// units of the step, and the interior rows of general bricks. Rebuilt at set-up and by the
// free-surface update.
#include <algorithm>
#include <cstring>

#include "lbm/lattice.hpp"

namespace bd::lbm {

template <class T>
void Lattice<T>::refresh_bricks() {
  const int nb = nbx_ * nby_ * nbz_;
  brick_active_.assign(nb, 0);
  brick_fast_.assign(nb, 0);
#pragma omp parallel for schedule(dynamic, 4) if (nb >= 256)
  for (int b = 0; b < nb; ++b) {
    const int bi = b % nbx_, bj = (b / nbx_) % nby_, bk = b / (nbx_ * nby_);
    const int i0 = bi * BX, j0 = bj * BY, k0 = bk * BZ;
    const int i1 = std::min(i0 + BX, nx_), j1 = std::min(j0 + BY, ny_), k1 = std::min(k0 + BZ, nz_);
    bool any = false, all = true;
    for (int k = k0 - 1; k <= k1; ++k)
      for (int j = j0 - 1; j <= j1; ++j)
        for (int i = i0 - 1; i <= i1; ++i) {
          const std::uint8_t f = flags_[index(i, j, k)];
          const bool inner = i >= i0 && i < i1 && j >= j0 && j < j1 && k >= k0 && k < k1;
          if (inner && fluidish(f)) any = true;
          // Inner cells liquid; halo liquid, interface or a no-slip wall (pre-filled,
          // fill_wall_links): a liquid cell pulls from either without a rule.
          if (f != kLiquid && (inner || !halo_ok(f))) all = false;
        }
    brick_active_[b] = any;
    brick_fast_[b] = any && all && !(outlet_xmax_ && i1 == nx_);
  }
  active_.clear();
  for (int b = 0; b < nb; ++b)
    if (brick_active_[b]) active_.push_back(b);
  build_units();
  refresh_interior_rows();
}

template <class T>
void Lattice<T>::build_units() {
  // Runs of fast bricks along x in one brick row become one unit: long rows keep the 38
  // population streams sequential for count * BX cells instead of one cache line each. Runs of
  // the same x-extent in consecutive brick rows of a layer are joined (up to kMaxUnitBricks
  // bricks, so that the dynamic schedule still has units to balance): a stream then runs on
  // through the next x-row, which follows in memory, instead of jumping to the next plane
  // after BY rows.
  constexpr int kMaxUnitBricks = 64;
  units_.clear();
  const int na = int(active_.size());
  for (int a = 0; a < na;) {  // pass 1: the maximal fast x-runs
    int e = a + 1;
    if (brick_fast_[active_[a]]) {
      while (e < na && active_[e] == active_[e - 1] + 1 && active_[e] % nbx_ != 0 &&
             brick_fast_[active_[e]])
        ++e;
      run_at_[active_[a]] = e - a;
    }
    a = e;
  }
  for (int a = 0; a < na;) {  // pass 2: join runs across brick rows
    const int b = active_[a];
    if (!brick_fast_[b]) {
      units_.push_back({a, 1, 1});
      ++a;
      continue;
    }
    const int cnt = run_at_[b] > 0 ? run_at_[b] : -run_at_[b];
    if (run_at_[b] > 0) {
      const int by = (b / nbx_) % nby_;
      int ny = 1;
      while (by + ny < nby_ && (ny + 1) * cnt <= kMaxUnitBricks &&
             run_at_[b + ny * nbx_] == cnt) {
        run_at_[b + ny * nbx_] = -cnt;  // joined: skipped when pass 2 reaches it
        ++ny;
      }
      units_.push_back({a, cnt, ny});
    }
    run_at_[b] = 0;  // scratch back to zero for the next build
    a += cnt;
  }
}

template <class T>
std::uint16_t Lattice<T>::interior_rows(int b) const {
  static_assert(BY * BZ <= 16, "row mask is 16 bits");
  const int i0 = (b % nbx_) * BX, j0 = ((b / nbx_) % nby_) * BY, k0 = (b / (nbx_ * nby_)) * BZ;
  const int i1 = std::min(i0 + BX, nx_), j1 = std::min(j0 + BY, ny_), k1 = std::min(k0 + BZ, nz_);
  // row_ok[k][j]: the row i0-1..i1 at (j0-1+j, k0-1+k) is liquid, interface or no-slip wall
  // throughout (walls hold the bounce-back values, fill_wall_links; a liquid cell pulls from an
  // interface cell without a rule); cells_liquid[k][j]: its cells i0..i1-1 are liquid (a row's
  // own lanes must be).
  bool row_ok[BZ + 2][BY + 2], cells_liquid[BZ + 2][BY + 2];
  // GCC/Clang vector extension: the 16 cells of a full-width row in one compare (the free-surface
  // update calls this for every general brick each step).
  using Bytes = std::uint8_t __attribute__((vector_size(BX)));
  for (int k = k0 - 1; k <= k1; ++k)
    for (int j = j0 - 1; j <= j1; ++j) {
      const std::uint8_t* f = flags_.data() + index(i0 - 1, j, k);
      bool ok = halo_ok(f[0]) && halo_ok(f[i1 - i0 + 1]), liq = true;
      if (i1 - i0 == BX) {
        Bytes x;
        std::memcpy(&x, f + 1, BX);
        // halo_ok: liquid, interface, kSolid or kMoving0 .. kMoving0 + 5 (exact flags).
        const Bytes lq = x == std::uint8_t(kLiquid);
        const Bytes wl = (x == std::uint8_t(kInterface)) | (x == std::uint8_t(kSolid)) |
                         (Bytes)(x - std::uint8_t(kMoving0) < 6);
        const Bytes bad = ~(lq | wl);
        static_assert(BX == 16, "two 64-bit words per row");
        std::uint64_t a[2], w[2];
        std::memcpy(a, &lq, BX);
        std::memcpy(w, &bad, BX);
        liq = (a[0] & a[1]) == ~std::uint64_t(0);
        ok = ok && (w[0] | w[1]) == 0;
      } else {
        for (int i = 1; i <= i1 - i0; ++i) {
          ok &= halo_ok(f[i]);
          liq &= f[i] == kLiquid;
        }
      }
      row_ok[k - k0 + 1][j - j0 + 1] = ok;
      cells_liquid[k - k0 + 1][j - j0 + 1] = liq;
    }
  std::uint16_t m = 0;
  for (int k = k0; k < k1; ++k)
    for (int j = j0; j < j1; ++j) {
      bool ok = cells_liquid[k - k0 + 1][j - j0 + 1];
      for (int dk = 0; dk < 3; ++dk)
        for (int dj = 0; dj < 3; ++dj) ok &= row_ok[k - k0 + dk][j - j0 + dj];
      if (ok) m |= std::uint16_t(1u << ((j - j0) + BY * (k - k0)));
    }
  return m;
}

template <class T>
void Lattice<T>::refresh_interior_rows() {
  brick_rows_.resize(std::size_t(nbx_) * nby_ * nbz_);
  const int na = int(active_.size());
#pragma omp parallel for schedule(dynamic, 8) if (na >= 64)
  for (int a = 0; a < na; ++a) brick_rows_[active_[a]] = interior_rows(active_[a]);
}

#define BD_LBM_BRICKS(T)                                   \
  template void Lattice<T>::refresh_bricks();              \
  template void Lattice<T>::build_units();                 \
  template std::uint16_t Lattice<T>::interior_rows(int) const; \
  template void Lattice<T>::refresh_interior_rows();
BD_LBM_BRICKS(float)
BD_LBM_BRICKS(double)
#undef BD_LBM_BRICKS

}  // namespace bd::lbm
