// Free-surface cell conversion by mass tracking (Koerner et al. 2005, Sec. 3; Thuerey 2007,
// Sec. 4.3). After stream-collide has updated the interface masses m:
//  1. interface cells with m > (1 + k) rho, or without gas neighbours, fill; those with
//     m < -k rho, or without any fluid neighbour (isolated), empty (k: conversion band);
//  2. gas neighbours of filled cells become interface cells initialised with the equilibrium of
//     the mean density and velocity of their fluid neighbours; liquid neighbours of emptied
//     cells become interface cells keeping their mass m = rho;
//  3. the excess mass (m - rho of filled, m of emptied cells) goes in equal parts to the
//     neighbouring interface cells, or to a pool spread over all interface cells next step;
// The open x+ face is a zero-gradient outflow handled in stream-collide (stream.cpp), which
// counts the mass crossing it.
// The candidates of step 1 are listed by the collision of each interface cell (stream.cpp,
// per thread); the passes over them are serial (few cells, tens per step in the dam break),
// except the initialisation of new interface cells; the brick scans are parallel.
#include <algorithm>

#include "lbm/lattice.hpp"

namespace bd::lbm {

using namespace d3q19;

template <class T>
void Lattice<T>::free_surface_update() {
  const int nt = int(th_fill_.size());
  T* d = dst_;
  const std::int64_t n = n_;
  // 1. The candidates were listed by the collision of each interface cell (stream.cpp), from its
  // new mass and density and its neighbours' flags:
  //  - fill: m > (1 + k) rho, or no gas neighbour;
  //  - empty: m < -k rho, or no fluid neighbour (isolated), or a nearly empty cell without a
  //    liquid neighbour (m < kDryFill rho: films, sheets and spray left alone keep a full cell's
  //    momentum and accelerate under gravity in place).
  // Neighbour c + e_q, periodic ghosts mapped to their source cell (canon costs three integer
  // divisions: skipped where the lattice has no periodic face).
  const bool periodic = !ghost_dst_.empty();
  auto nbr = [&](std::int64_t c, int q) {
    return periodic ? canon(c + off_[q]) : c + off_[q];
  };
  // 2a. Mark.
  for (int t = 0; t < nt; ++t)
    for (std::int64_t c : th_fill_[t]) flags_[c] |= kToFluid;
  for (int t = 0; t < nt; ++t)
    for (std::int64_t c : th_empty_[t]) flags_[c] |= kToGas;
  // 2b. Filled cells: gas neighbours -> new interface; neighbours about to empty stay.
  new_iface_.clear();
  for (int t = 0; t < nt; ++t)
    for (std::int64_t c : th_fill_[t])
      for (int q = 1; q < Q; ++q) {
        const std::int64_t m = nbr(c, q);
        const std::uint8_t f = flags_[m];
        if (f == kGas) {
          int ii, jj, kk;
          coords(m, ii, jj, kk);
          if (ii < 0 || ii >= nx_ || jj < 0 || jj >= ny_ || kk < 0 || kk >= nz_) continue;
          flags_[m] = kInterface | kNew;
          new_iface_.push_back(m);
        } else if ((f & kTypeMask) == kInterface && (f & kToGas)) {
          flags_[m] = f & ~kToGas;
        }
      }
  // Each new cell writes only its own state and reads neighbours that are not new: parallel.
  const std::int64_t n_new = std::int64_t(new_iface_.size());
#pragma omp parallel for schedule(static) if (n_new >= 16)
  for (std::int64_t e = 0; e < n_new; ++e) {
    const std::int64_t m = new_iface_[e];
    double rs = 0, jx = 0, jy = 0, jz = 0;
    int cnt = 0;
    for (int q = 1; q < Q; ++q) {
      // The real neighbour: a periodic ghost holds the copy of its source made at the start of
      // the last step, and its flags lack this update's kNew marks.
      const std::int64_t o = nbr(m, q);
      const std::uint8_t f = flags_[o];
      const int t = f & kTypeMask;
      if ((t != kLiquid && t != kInterface) || (f & kNew)) continue;
      double r = 1, ux = 0, uy = 0, uz = 0;
      for (int p = 0; p < Q; ++p) {
        const double v = d[p * n + o];
        r += v;
        ux += ex[p] * v;
        uy += ey[p] * v;
        uz += ez[p] * v;
      }
      rs += r;
      jx += ux / r;
      jy += uy / r;
      jz += uz / r;
      ++cnt;
    }
    const double r = cnt ? rs / cnt : 1.0;
    const double ux = cnt ? jx / cnt : 0, uy = cnt ? jy / cnt : 0, uz = cnt ? jz / cnt : 0;
    for (int p = 0; p < Q; ++p) d[p * n + m] = T(feq_shifted<double>(p, r, ux, uy, uz));
    mass_[m] = 0.0;
    phi_[m] = T(0);
    rho_if_[m] = T(r);
    if (!tau_state_.empty()) tau_state_[m] = cp_.tau_max;
  }
  // A liquid cell m turning interface, or an interface cell turning gas, ends the fast state of
  // the bricks whose cells or halo hold it (the brick of m and, at a brick face, the neighbouring
  // bricks).
  auto unfast_around = [&](std::int64_t m) {
    int ii, jj, kk;
    coords(m, ii, jj, kk);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int i = ii + di, j = jj + dj, k = kk + dk;
          if (i < 0 || i >= nx_ || j < 0 || j >= ny_ || k < 0 || k >= nz_) continue;
          brick_fast_[brick_of(i, j, k)] = 0;
        }
  };
  // 2c. Emptied cells: liquid neighbours -> interface with their full mass.
  for (int t = 0; t < nt; ++t)
    for (std::int64_t c : th_empty_[t]) {
      if (!(flags_[c] & kToGas)) continue;
      for (int q = 1; q < Q; ++q) {
        const std::int64_t m = nbr(c, q);
        if (flags_[m] == kLiquid) {
          flags_[m] = kInterface;
          mass_[m] = rho_of(d, m);
          rho_if_[m] = T(mass_[m]);
          unfast_around(m);
        }
      }
    }
  // 3. Excess mass to plain interface neighbours (not converting), else to the pool.
  auto distribute = [&](std::int64_t c, double excess) {
    int cnt = 0;
    for (int q = 1; q < Q; ++q) {
      const std::uint8_t f = flags_[nbr(c, q)];
      cnt += (f & kTypeMask) == kInterface && !(f & (kToFluid | kToGas));
    }
    if (cnt == 0) {
      pool_ += excess;
      return;
    }
    const double part = excess / cnt;
    for (int q = 1; q < Q; ++q) {
      const std::int64_t m = nbr(c, q);
      const std::uint8_t f = flags_[m];
      if ((f & kTypeMask) == kInterface && !(f & (kToFluid | kToGas))) mass_[m] += part;
    }
  };
  for (int t = 0; t < nt; ++t)
    for (std::int64_t c : th_fill_[t]) {
      const double rho = rho_of(d, c);
      distribute(c, mass_[c] - rho);
      mass_[c] = rho;
    }
  for (int t = 0; t < nt; ++t)
    for (std::int64_t c : th_empty_[t]) {
      if (!(flags_[c] & kToGas)) continue;
      distribute(c, mass_[c]);
      mass_[c] = 0.0;
    }
  // Finalise the flags of converted cells.
  for (int t = 0; t < nt; ++t) {
    for (std::int64_t c : th_fill_[t]) flags_[c] = kLiquid;
    for (std::int64_t c : th_empty_[t])
      if (flags_[c] & kToGas) {
        flags_[c] = kGas;
        unfast_around(c);  // a fast brick's halo may hold interface cells, not gas
      }
  }
  for (std::int64_t m : new_iface_) flags_[m] = kInterface;
  // Pool: spread equally over the interface cells that still are interface cells.
  if (pool_ != 0.0) {
    std::int64_t cnt = 0;
    for (int t = 0; t < nt; ++t)
      for (std::int64_t c : th_iface_[t]) cnt += flags_[c] == kInterface;
    if (cnt > 0) {
      const double part = pool_ / double(cnt);
      for (int t = 0; t < nt; ++t)
        for (std::int64_t c : th_iface_[t])
          if (flags_[c] == kInterface) mass_[c] += part;
      pool_ = 0.0;
    }
  }
  // The flags are final here: periodic ghosts take them now, since the classification and the
  // interior rows below read the neighbours' flags (phi and the classes follow at the end).
  fill_ghost_flags();
  // Bricks touched by new interface cells become active; fill levels of the next step.
  for (std::int64_t m : new_iface_) {
    int ii, jj, kk;
    coords(m, ii, jj, kk);
    brick_active_[brick_of(ii, jj, kk)] = 1;
  }
  const int nb = nbx_ * nby_ * nbz_;
  active_.clear();
  for (int b = 0; b < nb; ++b)
    if (brick_active_[b]) active_.push_back(b);
  const int na2 = int(active_.size());
#pragma omp parallel for schedule(dynamic, 4) if (na2 >= 64)
  for (int a = 0; a < na2; ++a) {
    const int b = active_[a];
    // A fast brick (liquid; halo liquid, interface or wall) changes only where a liquid cell of it
    // or of its halo became interface (2c) or an interface cell of its halo emptied; both
    // cleared its fast flag: the others keep phi = 1, every row interior and the fast flag.
    // Periodic lattices recompute every brick (the ghost copies of converted cells lie in the
    // halo of bricks at the far face).
    if (brick_fast_[b] && !periodic) continue;
    const int i0 = (b % nbx_) * BX, j0 = ((b / nbx_) % nby_) * BY, k0 = (b / (nbx_ * nby_)) * BZ;
    const int i1 = std::min(i0 + BX, nx_), j1 = std::min(j0 + BY, ny_), k1 = std::min(k0 + BZ, nz_);
    bool any = false;
    for (int k = k0; k < k1; ++k)
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i) {
          const std::int64_t c = index(i, j, k);
          const std::uint8_t f = flags_[c];
          if (f == kLiquid) {
            any = true;
            phi_[c] = T(1);
          } else if (f == kInterface) {
            any = true;
            phi_[c] = T(mass_[c] / rho_if_[c]);
            nbcls_[c] = classify(c);
          } else {
            phi_[c] = T(0);
          }
        }
    // Every row interior <=> the brick is liquid and its halo liquid, interface or no-slip wall
    // (the rows' stencils cover the halo), which is the fast-path condition.
    const std::uint16_t rows = any ? interior_rows(b) : std::uint16_t(0);
    std::uint16_t full = 0;
    for (int k = k0; k < k1; ++k)
      for (int j = j0; j < j1; ++j) full |= std::uint16_t(1u << ((j - j0) + BY * (k - k0)));
    brick_rows_[b] = rows;
    brick_active_[b] = any;
    brick_fast_[b] = any && rows == full && !(outlet_xmax_ && i1 == nx_);
  }
  active_.clear();
  for (int b = 0; b < nb; ++b)
    if (brick_active_[b]) active_.push_back(b);
  build_units();
  fill_ghost_surface();  // the flags went across after the conversions
}

template void Lattice<float>::free_surface_update();
template void Lattice<double>::free_surface_update();

}  // namespace bd::lbm
