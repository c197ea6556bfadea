// What the lattice copies into ghost and wall cells before a sweep (lattice.hpp): the periodic
// ghosts (populations the step pulls across a periodic face, flags, fill levels and classes)
// and the pre-filled no-slip walls (the bounce-back value a liquid neighbour pulls). Lists are
// built at set-up; each step copies only what it reads.
#include <algorithm>

#include "lbm/lattice.hpp"

namespace bd::lbm {

using namespace d3q19;

template <class T>
void Lattice<T>::build_ghost_pairs() {
  ghost_dst_.clear();
  ghost_src_.clear();
  for (int k = -1; k <= nz_; ++k)
    for (int j = -1; j <= ny_; ++j)
      for (int i = -1; i <= nx_; ++i) {
        if (i >= 0 && i < nx_ && j >= 0 && j < ny_ && k >= 0 && k < nz_) continue;
        const std::int64_t c = index(i, j, k);
        const std::int64_t s = canon(c);
        if (s != c) {
          ghost_dst_.push_back(c);
          ghost_src_.push_back(s);
        }
      }
  for (int par = 0; par < 2; ++par) {
    ghost_pop_dst_[par].clear();
    ghost_pop_src_[par].clear();
  }
  for (int q = 0; q < Q; ++q)
    for (std::size_t p = 0; p < ghost_dst_.size(); ++p) {
      int i, j, k;
      coords(ghost_dst_[p], i, j, k);
      const int a = i + ex[q], b = j + ey[q], c = k + ez[q];
      if (a < -1 || a > nx_ || b < -1 || b > ny_ || c < -1 || c > nz_) continue;
      const bool real = a >= 0 && a < nx_ && b >= 0 && b < ny_ && c >= 0 && c < nz_;
      const int t = flags_[canon(index(a, b, c))] & kTypeMask;
      if (!real && !wall_type(t)) continue;
      if (!aa_) {
        ghost_pop_dst_[0].push_back(q * n_ + ghost_dst_[p]);
        ghost_pop_src_[0].push_back(q * n_ + ghost_src_[p]);
        continue;
      }
      // AA: only pulls by real cells (the scene has no free-slip cells). Before an even step the
      // copy moves f*_q that an edge cell pushed into the ghost layer over to the real cell
      // across the periodic face; before an odd step it fills the ghost's slot the edge cell
      // pulls from.
      if (!real) continue;
      for (int par = 0; par < 2; ++par) {
        ghost_pop_dst_[par].push_back(loc(ghost_dst_[p], q, par == 1));
        ghost_pop_src_[par].push_back(loc(ghost_src_[p], q, par == 1));
      }
    }
}

template <class T>
void Lattice<T>::fill_ghost_populations(T* f) {
  const int par = aa_ && odd_;
  const std::int64_t m = std::int64_t(ghost_pop_dst_[par].size());
  const std::int64_t* __restrict d = ghost_pop_dst_[par].data();
  const std::int64_t* __restrict s = ghost_pop_src_[par].data();
#pragma omp parallel for schedule(static) if (m > 8192)
  for (std::int64_t p = 0; p < m; ++p) f[d[p]] = f[s[p]];
}

template <class T>
void Lattice<T>::build_wall_links() {
  for (int par = 0; par < 2; ++par) wall_dst_[par].clear(), wall_src_[par].clear();
  wall_x_.clear(), wall_add_.clear(), wall_moving_.clear();
  const int nb = nbx_ * nby_ * nbz_;
  wall_start_.assign(nb + 1, 0);
  for (int b = 0; b < nb; ++b) {
    wall_start_[b] = std::int32_t(wall_x_.size());
    const int i0 = (b % nbx_) * BX, j0 = ((b / nbx_) % nby_) * BY, k0 = (b / (nbx_ * nby_)) * BZ;
    for (int k = k0; k < std::min(k0 + BZ, nz_); ++k)
      for (int j = j0; j < std::min(j0 + BY, ny_); ++j)
        for (int i = i0; i < std::min(i0 + BX, nx_); ++i) {
          const std::int64_t x = index(i, j, k);
          if (no_slip_wall(flags_[x])) continue;
          for (int q = 1; q < Q; ++q) {
            const std::int64_t sc = x - off_[q];
            const std::uint8_t f = flags_[sc];
            if (!no_slip_wall(f)) continue;
            const bool moving = f != kSolid;
            wall_x_.push_back(x);
            wall_add_.push_back(moving ? moving_wall_term(f - kMoving0, q) : T(0));
            wall_moving_.push_back(moving);
            for (int par = 0; par < (aa_ ? 2 : 1); ++par) {
              wall_dst_[par].push_back(loc(sc, q, par == 1));
              wall_src_[par].push_back(loc(x, opp(q), par == 1));
            }
          }
        }
  }
  wall_start_[nb] = std::int32_t(wall_x_.size());
}

template <class T>
void Lattice<T>::fill_wall_links() {
  if (wall_x_.empty()) return;
  const int na = int(active_.size());
#pragma omp parallel for schedule(dynamic, 16) if (na >= 64)
  for (int a = 0; a < na; ++a) fill_brick_walls(active_[a]);
}

template <class T>
void Lattice<T>::fill_brick_walls(int b) {
  const int par = aa_ && odd_;
  const std::int64_t* __restrict d = wall_dst_[par].data();
  const std::int64_t* __restrict sr = wall_src_[par].data();
  T* f = src_;
  for (int l = wall_start_[b]; l < wall_start_[b + 1]; ++l) {
    if (flags_[wall_x_[l]] != kLiquid) continue;
    // The same value the per-lane rule computes: f*_qbar(x), plus the moving-wall term.
    f[d[l]] = wall_moving_[l] ? f[sr[l]] + wall_add_[l] : f[sr[l]];
  }
}

template <class T>
void Lattice<T>::fill_ghost_flags() {
  for (std::size_t p = 0; p < ghost_dst_.size(); ++p) flags_[ghost_dst_[p]] = flags_[ghost_src_[p]];
}

template <class T>
void Lattice<T>::fill_ghost_surface() {
  if (!free_surface_) return;
  for (std::size_t p = 0; p < ghost_dst_.size(); ++p) {
    phi_[ghost_dst_[p]] = phi_[ghost_src_[p]];
    nbcls_[ghost_dst_[p]] = nbcls_[ghost_src_[p]];
  }
}

template <class T>
void Lattice<T>::fill_ghost_state() {
  fill_ghost_flags();
  fill_ghost_surface();
}

#define BD_LBM_BOUNDARY(T)                               \
  template void Lattice<T>::build_ghost_pairs();         \
  template void Lattice<T>::fill_ghost_populations(T*);  \
  template void Lattice<T>::build_wall_links();          \
  template void Lattice<T>::fill_wall_links();           \
  template void Lattice<T>::fill_brick_walls(int);       \
  template void Lattice<T>::fill_ghost_flags();          \
  template void Lattice<T>::fill_ghost_surface();        \
  template void Lattice<T>::fill_ghost_state();
BD_LBM_BOUNDARY(float)
BD_LBM_BOUNDARY(double)
#undef BD_LBM_BOUNDARY

}  // namespace bd::lbm
