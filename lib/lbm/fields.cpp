// The fields the coupling writes into the lattice and reads back: external force density,
// viscosity (tau) override, velocity targets with the force they applied, and setting a cell's
// state. Each field is allocated on first use; bricks keep the fast path with force and override
// fields (only velocity targets send a brick to the general path, counted per brick).
#include <algorithm>
#include <cstdint>

#include <omp.h>

#include "lbm/lattice.hpp"

namespace bd::lbm {

using namespace d3q19;

namespace {
constexpr long kBulkThreads = 2048;  // fewer cells: one thread (a region costs a few us)
}  // namespace

template <class T>
void Lattice<T>::enable_external_force() {
  if (force_.empty()) force_.assign(3 * std::size_t(n_), T(0));
  refresh_bricks();
}
template <class T>
void Lattice<T>::set_force_lu(std::int64_t c, const Vec3& F) {
  if (force_.empty()) enable_external_force();
  force_[3 * c] = T(F.x());
  force_[3 * c + 1] = T(F.y());
  force_[3 * c + 2] = T(F.z());
}
template <class T>
void Lattice<T>::clear_forces() {
  std::fill(force_.begin(), force_.end(), T(0));
}
template <class T>
void Lattice<T>::enable_tau_override() {
  if (tau_ovr_.empty()) tau_ovr_.assign(std::size_t(n_), T(0));
  refresh_bricks();
}
template <class T>
void Lattice<T>::set_tau_override(std::int64_t c, double tau) {
  if (tau_ovr_.empty()) enable_tau_override();
  if (tau_ovr_[c] == T(0)) tau_cells_.push_back(c);
  tau_ovr_[c] = T(tau);
}
template <class T>
void Lattice<T>::clear_tau_overrides() {
  // Only the cells set since the last clear (the coupling sets a few thousand of a lattice of
  // millions every fluid step); threaded, as the coupling's bulk calls below.
  const long n = long(tau_cells_.size());
  const std::int64_t* cells = tau_cells_.data();
#pragma omp parallel for schedule(static) if (n >= kBulkThreads)
  for (long m = 0; m < n; ++m) tau_ovr_[cells[m]] = T(0);
  tau_cells_.clear();
}

// The bulk field calls of the coupling (thousands of cells scattered over a lattice-sized field
// every fluid step: the time goes in cache misses, which two threads overlap). The cells of one
// call are distinct, so the threads write distinct entries; the lists are appended in input
// order and the brick counts kept serially, so everything equals the per-cell calls.
template <class T>
void Lattice<T>::set_forces_lu(const std::int64_t* c, const Vec3* F, std::size_t n) {
  if (n == 0) return;
  if (force_.empty()) enable_external_force();
  T* f = force_.data();
#pragma omp parallel for schedule(static) if (n >= std::size_t(kBulkThreads))
  for (long m = 0; m < long(n); ++m) {
    f[3 * c[m]] = T(F[m].x());
    f[3 * c[m] + 1] = T(F[m].y());
    f[3 * c[m] + 2] = T(F[m].z());
  }
}
template <class T>
void Lattice<T>::clear_forces_at(const std::int64_t* c, std::size_t n) {
  if (n == 0 || force_.empty()) return;
  T* f = force_.data();
#pragma omp parallel for schedule(static) if (n >= std::size_t(kBulkThreads))
  for (long m = 0; m < long(n); ++m) f[3 * c[m]] = f[3 * c[m] + 1] = f[3 * c[m] + 2] = T(0);
}
template <class T>
void Lattice<T>::set_tau_overrides(const std::int64_t* c, std::size_t n, double tau) {
  if (n == 0) return;
  if (tau_ovr_.empty()) enable_tau_override();
  tau_cells_.insert(tau_cells_.end(), c, c + n);  // none of them held an override
  const T t = T(tau);
  T* o = tau_ovr_.data();
#pragma omp parallel for schedule(static) if (n >= std::size_t(kBulkThreads))
  for (long m = 0; m < long(n); ++m) o[c[m]] = t;
}

template <class T>
int Lattice<T>::brick_of(std::int64_t c) const {
  if (std::uint64_t(n_) <= std::uint64_t(UINT32_MAX)) {
    // 32-bit divisions (coords() divides in 64 bits; the coupling asks this for every target
    // cell each fluid step): the same i, j, k, since every cell id is below 2^32 here.
    const std::uint32_t cu = std::uint32_t(c), sx = std::uint32_t(sx_), sy = std::uint32_t(sy_);
    const std::uint32_t row = cu / sx;
    const int i = int(cu - row * sx) - 1, j = int(row % sy) - 1, k = int(row / sy) - 1;
    return brick_of(i, j, k);
  }
  int i, j, k;
  coords(c, i, j, k);
  return brick_of(i, j, k);
}

template <class T>
void Lattice<T>::enable_velocity_targets() {
  if (!tgt_.empty()) return;
  tgt_.assign(4 * std::size_t(n_), T(0));
  tgt_force_.assign(3 * std::size_t(n_), T(0));
  brick_tgt_.assign(std::size_t(nbx_) * nby_ * nbz_, 0);
}

template <class T>
void Lattice<T>::set_velocity_target_lu(std::int64_t c, const Vec3& u, double weight) {
  enable_velocity_targets();
  const double w = std::clamp(weight, 0.0, 1.0);
  if (!(w > 0.0)) return;
  if (tgt_[4 * c + 3] == T(0)) {
    const int b = brick_of(c);
    tgt_cells_.push_back(c);
    tgt_bricks_.push_back(b);
    ++brick_tgt_[b];
  }
  tgt_[4 * c] = T(u.x());
  tgt_[4 * c + 1] = T(u.y());
  tgt_[4 * c + 2] = T(u.z());
  tgt_[4 * c + 3] = T(w);
}

template <class T>
void Lattice<T>::set_velocity_targets_lu(const std::int64_t* c, const Vec3* u, const double* w, std::size_t n) {
  if (n == 0) return;
  enable_velocity_targets();
  // The entries with a weight (weight <= 0 sets nothing), listed in input order; none of the
  // cells holds a target since the last clear.
  tgt_sel_.clear();
  for (std::size_t m = 0; m < n; ++m)
    if (std::clamp(w[m], 0.0, 1.0) > 0.0) tgt_sel_.push_back(m);
  const std::size_t m0 = tgt_cells_.size(), ns = tgt_sel_.size();
  tgt_cells_.resize(m0 + ns);
  tgt_bricks_.resize(m0 + ns);
  std::int64_t* cells = tgt_cells_.data() + m0;
  int* bricks = tgt_bricks_.data() + m0;
  const std::size_t* sel = tgt_sel_.data();
  T* g = tgt_.data();
#pragma omp parallel for schedule(static) if (ns >= std::size_t(kBulkThreads))
  for (long k = 0; k < long(ns); ++k) {
    const std::size_t m = sel[k];
    const std::int64_t cc = c[m];
    cells[k] = cc;
    bricks[k] = brick_of(cc);
    g[4 * cc] = T(u[m].x());
    g[4 * cc + 1] = T(u[m].y());
    g[4 * cc + 2] = T(u[m].z());
    g[4 * cc + 3] = T(std::clamp(w[m], 0.0, 1.0));
  }
  for (std::size_t k = 0; k < ns; ++k) ++brick_tgt_[bricks[k]];
}

template <class T>
void Lattice<T>::clear_velocity_targets() {
  const long n = long(tgt_cells_.size());
  const std::int64_t* cells = tgt_cells_.data();
  T* g = tgt_.data();
#pragma omp parallel for schedule(static) if (n >= kBulkThreads)
  for (long m = 0; m < n; ++m)
    for (int a = 0; a < 4; ++a) g[4 * cells[m] + a] = T(0);
  for (long m = 0; m < n; ++m) --brick_tgt_[tgt_bricks_[m]];
  tgt_cells_.clear();
  tgt_bricks_.clear();
}

template <class T>
Vec3 Lattice<T>::applied_target_force_lu(std::int64_t c) const {
  if (tgt_force_.empty()) return Vec3::Zero();
  return Vec3(tgt_force_[3 * c], tgt_force_[3 * c + 1], tgt_force_[3 * c + 2]);
}

template <class T>
void Lattice<T>::set_equilibrium_lu(std::int64_t c, double rho, const Vec3& u) {
  for (int q = 0; q < Q; ++q) src_[post(c, q)] = T(feq_shifted<double>(q, rho, u.x(), u.y(), u.z()));
  if (free_surface_ && (flags_[c] == kInterface || flags_[c] == kLiquid))
    mass_[c] = double(phi_[c]) * rho;
}

#define BD_LBM_FIELDS(T)                                                        \
  template void Lattice<T>::enable_external_force();                            \
  template void Lattice<T>::set_force_lu(std::int64_t, const Vec3&);            \
  template void Lattice<T>::clear_forces();                                     \
  template void Lattice<T>::enable_tau_override();                              \
  template void Lattice<T>::set_tau_override(std::int64_t, double);             \
  template void Lattice<T>::clear_tau_overrides();                              \
  template int Lattice<T>::brick_of(std::int64_t) const;                        \
  template void Lattice<T>::enable_velocity_targets();                          \
  template void Lattice<T>::set_velocity_target_lu(std::int64_t, const Vec3&, double); \
  template void Lattice<T>::clear_velocity_targets();                           \
  template void Lattice<T>::set_forces_lu(const std::int64_t*, const Vec3*, std::size_t); \
  template void Lattice<T>::clear_forces_at(const std::int64_t*, std::size_t);  \
  template void Lattice<T>::set_tau_overrides(const std::int64_t*, std::size_t, double); \
  template void Lattice<T>::set_velocity_targets_lu(const std::int64_t*, const Vec3*, const double*, std::size_t); \
  template Vec3 Lattice<T>::applied_target_force_lu(std::int64_t) const;        \
  template void Lattice<T>::set_equilibrium_lu(std::int64_t, double, const Vec3&);
BD_LBM_FIELDS(float)
BD_LBM_FIELDS(double)
#undef BD_LBM_FIELDS

}  // namespace bd::lbm
