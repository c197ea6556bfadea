// Spatial renumbering of the grains (System::sort_grains) and of the neighbour list with them.
// Why: with the grains numbered in generation or file order, a thread's index range is scattered
// over the whole domain, so most listed pairs join grains of different threads and the force
// scatter moves cache lines between the cores every step (docs/dem.md, "Spatial order").
#include <algorithm>
#include <cmath>
#include <string>

#include "dem/system.hpp"

namespace bd::dem {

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
  for (int k = 0; k < n; ++k) new_of_old_[sort_key_[k].second] = k;
  const std::vector<int>& p = new_of_old_;

  Grains& g = g_;
  for (auto* a : {&g.x, &g.v, &g.w, &g.f, &g.t, &g.f_ext, &g.t_ext, &g.a, &g.x3, &g.x4, &g.x5, &g.wd, &g.w2, &g.w3})
    renumber_array(*a, p, sort_v3_);
  for (auto* a : {&g.r, &g.m, &g.inv_m, &g.inv_I}) renumber_array(*a, p, sort_d_);
  renumber_array(g.mat, p, sort_u8_);
  renumber_array(g.active, p, sort_u8_);
  renumber_array(id_, p, sort_i_);
  // flat 3-per-grain arrays and the wall springs [wall * n + i]
  for (auto* a : {&inv_m3_, &inv_I3_}) {
    sort_d_.resize(a->size());
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) sort_d_[3 * p[i] + c] = (*a)[3 * i + c];
    a->swap(sort_d_);
  }
  sort_v3_.resize(n);
  for (std::size_t iw = 0; iw < walls_.size(); ++iw) {
    Vec3* sp = wall_spring_.data() + iw * n;
    for (int i = 0; i < n; ++i) sort_v3_[p[i]] = sp[i];
    std::copy(sort_v3_.begin(), sort_v3_.end(), sp);
  }
  nl_.permute(new_of_old_);
  for (int k = 0; k < n; ++k) index_of_id_[id_[k]] = k;
  if (nl_.built()) list_changed();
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
  // old_spring_ now holds the springs before the renaming, which nothing reads again (the next
  // build swaps the list out first): scratch for x_ref.
  if (x_ref_.size() == new_of_old.size()) renumber_array(x_ref_, new_of_old, old_spring_);
  else built_ = false;
}

}  // namespace bd::dem
