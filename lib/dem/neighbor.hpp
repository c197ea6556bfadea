// Verlet neighbour list built with linked cells, with per-pair contact history (tangential
// spring) carried across rebuilds. Rebuilt only when some grain moved more than skin/2.
#pragma once
#include <cstdint>
#include <vector>

#include "core/math.hpp"

namespace bd::dem {

/// Half neighbour list in CSR form: pairs (i, col[k]) for k in [row[i], row[i+1]), i < col[k],
/// columns ascending. `spring` holds the tangential spring elongation [m] of each pair; it
/// survives rebuilds for pairs that stay listed. Owned by dem::System.
class NeighborList {
 public:
  /// Builds the list of active grains whose gap is below skin_m. Allocates only when the list
  /// grows beyond its capacity (not per step).
  void build(const std::vector<Vec3>& x, const std::vector<double>& r,
             const std::vector<uint8_t>& active, double skin_m);
  /// The same list, built by all nthr threads of the calling OpenMP parallel region (each calls
  /// it with its own tid): the cell binning on one thread, the rows and the transfer of the
  /// springs split in equal index ranges. The list does not depend on the thread count.
  void build_in_region(const std::vector<Vec3>& x, const std::vector<double>& r,
                       const std::vector<uint8_t>& active, double skin_m, int tid, int nthr);
  /// True when an active grain moved more than skin/2 since the last build (or never built).
  /// Throws NumericalError on a non-finite position (grain index in the message).
  bool needs_rebuild(const std::vector<Vec3>& x, const std::vector<uint8_t>& active,
                     double t_s, int threads = 1) const;
  /// Renames the grains of a built list: grain i becomes new_of_old[i]. Each pair is stored
  /// again under its smaller new index with its spring negated when the pair's orientation
  /// flips (the spring is the elongation of the first grain relative to the second), rows
  /// sorted again; x_ref is permuted with the grains. The listed pairs do not change.
  void permute(const std::vector<int>& new_of_old);
  void invalidate() { built_ = false; }
  bool built() const { return built_; }
  double skin_m() const { return skin_m_; }
  /// Positions at the last build [m] (for the displacement check fused into the integrators).
  const std::vector<Vec3>& x_ref() const { return x_ref_; }
  std::size_t n_pairs() const { return col.size(); }
  long n_builds() const { return n_builds_; }

  std::vector<int> row;      ///< size n+1
  std::vector<int> col;      ///< partner j of each pair
  std::vector<Vec3> spring;  ///< tangential spring elongation of each pair [m]

 private:
  std::vector<int> old_row_, old_col_;
  std::vector<Vec3> old_spring_;
  std::vector<Vec3> x_ref_;
  std::vector<int> cell_of_, cell_start_, cell_items_;
  std::vector<int> tmp_;
  std::vector<std::vector<int>> part_col_;  // per thread: the columns of its rows (build_in_region)
  // Serial part of a build: swaps the old list out, records x_ref_, bins the active grains.
  void bin(const std::vector<Vec3>& x, const std::vector<double>& r, const std::vector<uint8_t>& active,
           double skin_m, int nthr);
  int dims_[3] = {1, 1, 1};
  int n_active_ = 0;
  bool had_old_ = false;
  double skin_m_ = 0.0;
  bool built_ = false;
  long n_builds_ = 0;
};

}  // namespace bd::dem
