// Linked-cell construction of the Verlet list and transfer of contact history.
#include "dem/neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace bd::dem {

bool NeighborList::needs_rebuild(const std::vector<Vec3>& x, const std::vector<uint8_t>& active,
                                 double t_s, int threads) const {
  if (!built_ || x_ref_.size() != x.size()) return true;
  const double lim2 = 0.25 * skin_m_ * skin_m_;
  const long n = static_cast<long>(x.size());
  double worst = 0.0;
  long bad = -1;
#pragma omp parallel for reduction(max : worst, bad) schedule(static) num_threads(threads) if (n > 4096)
  for (long i = 0; i < n; ++i) {
    if (!active[i]) continue;
    const double d2 = (x[i] - x_ref_[i]).squaredNorm();
    if (!(d2 <= 1e30)) bad = std::max(bad, i);  // NaN or runaway
    else worst = std::max(worst, d2);
  }
  if (bad >= 0)
    throw NumericalError("dem", "non-finite position of grain " + std::to_string(bad) +
                                    " at t = " + std::to_string(t_s) + " s");
  return worst > lim2;
}

void NeighborList::build(const std::vector<Vec3>& x, const std::vector<double>& r,
                         const std::vector<uint8_t>& active, double skin_m) {
  // Outside a parallel region the worksharing directives below bind to a team of one thread.
  build_in_region(x, r, active, skin_m, 0, 1);
}

void NeighborList::bin(const std::vector<Vec3>& x, const std::vector<double>& r,
                       const std::vector<uint8_t>& active, double skin_m, int nthr) {
  const int n = static_cast<int>(x.size());
  std::swap(row, old_row_);
  std::swap(col, old_col_);
  std::swap(spring, old_spring_);
  had_old_ = built_ && static_cast<int>(old_row_.size()) == n + 1;
  row.assign(n + 1, 0);
  skin_m_ = skin_m;
  x_ref_ = x;
  if (static_cast<int>(part_col_.size()) < nthr) part_col_.resize(nthr);

  // bounding box and cell size
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  double rmax = 0.0;
  n_active_ = 0;
  for (int i = 0; i < n; ++i) {
    if (!active[i]) continue;
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
    rmax = std::max(rmax, r[i]);
    ++n_active_;
  }
  if (n_active_ == 0) {
    col.clear();
    spring.clear();
    built_ = true;
    ++n_builds_;
    return;
  }
  double h = 2.0 * rmax + skin_m;
  for (;;) {
    long total = 1;
    for (int d = 0; d < 3; ++d) {
      dims_[d] = static_cast<int>((hi[d] - lo[d]) / h) + 1;
      total *= dims_[d];
    }
    if (total <= std::max<long>(64, 8L * n_active_)) break;
    h *= 1.5;  // sparse or runaway grains: coarser cells keep the grid small
  }
  const long n_cells = static_cast<long>(dims_[0]) * dims_[1] * dims_[2];
  cell_start_.assign(n_cells + 1, 0);
  cell_of_.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    if (!active[i]) continue;
    int c[3];
    for (int d = 0; d < 3; ++d) c[d] = std::min(dims_[d] - 1, std::max(0, static_cast<int>((x[i][d] - lo[d]) / h)));
    cell_of_[i] = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
    ++cell_start_[cell_of_[i] + 1];
  }
  for (long c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n_active_);
  tmp_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i)
    if (active[i]) cell_items_[tmp_[cell_of_[i]]++] = i;
}

void NeighborList::build_in_region(const std::vector<Vec3>& x, const std::vector<double>& r,
                                   const std::vector<uint8_t>& active, double skin_m, int tid, int nthr) {
  const int n = static_cast<int>(x.size());
#pragma omp single
  bin(x, r, active, skin_m, nthr);
  if (n_active_ == 0) return;  // every thread read it after the single's barrier
  // Rows [i0, i1) of this thread: their columns (ascending) into its own part, row[i + 1] = count.
  const int i0 = static_cast<int>(static_cast<long>(n) * tid / nthr);
  const int i1 = static_cast<int>(static_cast<long>(n) * (tid + 1) / nthr);
  std::vector<int>& part = nthr == 1 ? col : part_col_[tid];  // one thread: straight into col
  part.clear();
  const int* __restrict cs = cell_start_.data();
  const int* __restrict items = cell_items_.data();
  for (int i = i0; i < i1; ++i) {
    if (!active[i]) continue;
    const std::size_t start = part.size();
    const int ci = cell_of_[i];
    const int cx0 = ci % dims_[0], cy0 = (ci / dims_[0]) % dims_[1], cz0 = ci / (dims_[0] * dims_[1]);
    for (int cz = std::max(0, cz0 - 1); cz <= std::min(dims_[2] - 1, cz0 + 1); ++cz)
      for (int cy = std::max(0, cy0 - 1); cy <= std::min(dims_[1] - 1, cy0 + 1); ++cy)
        for (int cx = std::max(0, cx0 - 1); cx <= std::min(dims_[0] - 1, cx0 + 1); ++cx) {
          const long cc = (static_cast<long>(cz) * dims_[1] + cy) * dims_[0] + cx;
          for (int k = cs[cc]; k < cs[cc + 1]; ++k) {
            const int j = items[k];
            if (j <= i) continue;
            const double cut = r[i] + r[j] + skin_m;
            if ((x[j] - x[i]).squaredNorm() < cut * cut) part.push_back(j);
          }
        }
    std::sort(part.begin() + start, part.end());
    row[i + 1] = static_cast<int>(part.size() - start);
  }
#pragma omp barrier
#pragma omp single
  {
    for (int i = 0; i < n; ++i) row[i + 1] += row[i];
    if (nthr > 1) col.resize(row[n]);
    spring.assign(row[n], Vec3::Zero());
  }
  if (nthr > 1) std::copy(part.begin(), part.end(), col.begin() + row[i0]);
  if (had_old_) {
    for (int i = i0; i < i1; ++i) {
      int a = old_row_[i];
      const int ae = old_row_[i + 1];
      for (int k = row[i]; k < row[i + 1] && a < ae; ++k) {
        while (a < ae && old_col_[a] < col[k]) ++a;
        if (a < ae && old_col_[a] == col[k]) spring[k] = old_spring_[a];
      }
    }
  }
#pragma omp single
  {
    built_ = true;
    ++n_builds_;
  }
}

}  // namespace bd::dem
