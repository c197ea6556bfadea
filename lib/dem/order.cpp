// Spatial renumbering of the grains (System::sort_grains) and of the neighbour list with them.
// Why: with the grains numbered in generation or file order, a thread's index range is scattered
// over the whole domain, so most listed pairs join grains of different threads and the force
// scatter moves cache lines between the cores every step (docs/dem.md, "Spatial order").
#include <algorithm>
#include <cmath>
#include <string>

#include "dem/system.hpp"

namespace bd::dem {

namespace {
template <class T>
void permute_array(std::vector<T>& a, const std::vector<int>& old_of_new, std::vector<T>& scratch) {
  const std::size_t n = old_of_new.size();
  scratch.resize(n);
  for (std::size_t k = 0; k < n; ++k) scratch[k] = a[old_of_new[k]];
  a.swap(scratch);
}
}  // namespace

const std::vector<int>& System::sort_grains() {
  initialise();
  const int n = static_cast<int>(g_.size());
  new_of_old_.resize(n);
  if (n == 0) return new_of_old_;
  // Cells of edge 2 r_max + skin (the neighbour list's) over the active grains' bounding box,
  // x-major: the x slabs follow the channel, so consecutive index ranges are slabs of the flow.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  double rmax = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!g_.active[i]) continue;
    lo = lo.cwiseMin(g_.x[i]);
    hi = hi.cwiseMax(g_.x[i]);
    rmax = std::max(rmax, g_.r[i]);
  }
  const double h = 2.0 * rmax + skin_m_;
  std::int64_t dims[3] = {1, 1, 1};
  if (rmax > 0.0)
    for (int c = 0; c < 3; ++c)
      dims[c] = std::clamp<std::int64_t>(static_cast<std::int64_t>((hi[c] - lo[c]) / h) + 1, 1, 1 << 20);
  sort_key_.resize(n);
  const std::int64_t last = dims[0] * dims[1] * dims[2];
  for (int i = 0; i < n; ++i) {
    std::int64_t key = last;  // removed grains after all cells
    if (g_.active[i]) {
      std::int64_t ic[3];
      for (int c = 0; c < 3; ++c)
        ic[c] = std::clamp<std::int64_t>(static_cast<std::int64_t>((g_.x[i][c] - lo[c]) / h), 0, dims[c] - 1);
      key = (ic[0] * dims[1] + ic[1]) * dims[2] + ic[2];
    }
    sort_key_[i] = {key, i};
  }
  std::sort(sort_key_.begin(), sort_key_.end());  // ties by old index: deterministic
  std::vector<int>& old_of_new = index_of_id_;    // reused below; rebuilt from id_ at the end
  old_of_new.resize(n);
  for (int k = 0; k < n; ++k) {
    old_of_new[k] = sort_key_[k].second;
    new_of_old_[sort_key_[k].second] = k;
  }

  Grains& g = g_;
  for (auto* a : {&g.x, &g.v, &g.w, &g.f, &g.t, &g.f_ext, &g.t_ext, &g.a, &g.x3, &g.x4, &g.x5, &g.wd, &g.w2, &g.w3})
    permute_array(*a, old_of_new, sort_v3_);
  for (auto* a : {&g.r, &g.m, &g.inv_m, &g.inv_I}) permute_array(*a, old_of_new, sort_d_);
  {
    std::vector<uint8_t> tmp;
    permute_array(g.mat, old_of_new, tmp);
    permute_array(g.active, old_of_new, tmp);
  }
  {
    std::vector<int> tmp;
    permute_array(id_, old_of_new, tmp);
  }
  // flat 3-per-grain arrays and the wall springs [wall * n + i]
  sort_d_.resize(3 * static_cast<std::size_t>(n));
  for (auto* a : {&inv_m3_, &inv_I3_}) {
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) sort_d_[3 * k + c] = (*a)[3 * old_of_new[k] + c];
    a->swap(sort_d_);
    sort_d_.resize(3 * static_cast<std::size_t>(n));
  }
  sort_v3_.resize(n);
  for (std::size_t iw = 0; iw < walls_.size(); ++iw) {
    Vec3* sp = wall_spring_.data() + iw * n;
    for (int k = 0; k < n; ++k) sort_v3_[k] = sp[old_of_new[k]];
    std::copy(sort_v3_.begin(), sort_v3_.end(), sp);
  }
  nl_.permute(new_of_old_);
  for (int k = 0; k < n; ++k) index_of_id_[id_[k]] = k;
  if (nl_.built()) compute_splits();
  ++n_sorts_;
  return new_of_old_;
}

std::string System::grain_name(long i) const {
  std::string s = std::to_string(i);
  if (i >= 0 && i < static_cast<long>(id_.size()) && id_[i] != i) s += " (added as " + std::to_string(id_[i]) + ")";
  return s;
}

void NeighborList::permute(const std::vector<int>& new_of_old) {
  if (!built_) return;
  const int n = static_cast<int>(row.size()) - 1;
  if (n != static_cast<int>(new_of_old.size())) {  // not a list of these grains: build afresh
    built_ = false;
    return;
  }
  // counting sort of the pairs by their smaller new index
  old_row_.assign(n + 1, 0);
  for (int i = 0; i < n; ++i)
    for (int k = row[i]; k < row[i + 1]; ++k) ++old_row_[std::min(new_of_old[i], new_of_old[col[k]]) + 1];
  for (int i = 0; i < n; ++i) old_row_[i + 1] += old_row_[i];
  const std::size_t m = col.size();
  old_col_.resize(m);
  old_spring_.resize(m);
  tmp_.assign(old_row_.begin(), old_row_.end() - 1);  // cursor per new row
  for (int i = 0; i < n; ++i) {
    const int a = new_of_old[i];
    for (int k = row[i]; k < row[i + 1]; ++k) {
      const int b = new_of_old[col[k]];
      if (a < b) {
        const int pos = tmp_[a]++;
        old_col_[pos] = b;
        old_spring_[pos] = spring[k];
      } else {
        const int pos = tmp_[b]++;
        old_col_[pos] = a;
        old_spring_[pos] = -spring[k];
      }
    }
  }
  // columns ascending within each row (the spring transfer at the next build relies on it)
  for (int i = 0; i < n; ++i)
    for (int k = old_row_[i] + 1; k < old_row_[i + 1]; ++k) {
      const int c = old_col_[k];
      const Vec3 s = old_spring_[k];
      int q = k;
      for (; q > old_row_[i] && old_col_[q - 1] > c; --q) {
        old_col_[q] = old_col_[q - 1];
        old_spring_[q] = old_spring_[q - 1];
      }
      old_col_[q] = c;
      old_spring_[q] = s;
    }
  std::swap(row, old_row_);
  std::swap(col, old_col_);
  std::swap(spring, old_spring_);
  std::vector<Vec3> xr(x_ref_.size());
  for (int i = 0; i < n && static_cast<std::size_t>(i) < x_ref_.size(); ++i) xr[new_of_old[i]] = x_ref_[i];
  x_ref_.swap(xr);
}

}  // namespace bd::dem
