// The fields the coupling writes into the lattice and reads back: external force density,
// viscosity (tau) override, velocity targets with the force they applied, and setting a cell's
// state. Each field is allocated on first use; bricks keep the fast path with force and override
// fields (only velocity targets send a brick to the general path, counted per brick).
#include <algorithm>
#include <cstdint>

#include "lbm/lattice.hpp"

namespace bd::lbm {

using namespace d3q19;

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
  // millions every fluid step).
  for (auto c : tau_cells_) tau_ovr_[c] = T(0);
  tau_cells_.clear();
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
void Lattice<T>::set_velocity_target_lu(std::int64_t c, const Vec3& u, double weight) {
  if (tgt_.empty()) {
    tgt_.assign(4 * std::size_t(n_), T(0));
    tgt_force_.assign(3 * std::size_t(n_), T(0));
    brick_tgt_.assign(std::size_t(nbx_) * nby_ * nbz_, 0);
  }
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
void Lattice<T>::clear_velocity_targets() {
  for (std::size_t m = 0; m < tgt_cells_.size(); ++m) {
    const std::int64_t c = tgt_cells_[m];
    for (int a = 0; a < 4; ++a) tgt_[4 * c + a] = T(0);
    --brick_tgt_[tgt_bricks_[m]];
  }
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
  template void Lattice<T>::set_velocity_target_lu(std::int64_t, const Vec3&, double); \
  template void Lattice<T>::clear_velocity_targets();                           \
  template Vec3 Lattice<T>::applied_target_force_lu(std::int64_t) const;        \
  template void Lattice<T>::set_equilibrium_lu(std::int64_t, double, const Vec3&);
BD_LBM_FIELDS(float)
BD_LBM_FIELDS(double)
#undef BD_LBM_FIELDS

}  // namespace bd::lbm
