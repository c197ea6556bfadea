#include "coupling/grain_node.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/contact.hpp"

namespace bd::coupling {

GrainNodeContact::GrainNodeContact(int n_nodes, double r_max_m, GrainNodeParams p)
    : p_(p), cell_m_(std::max(r_max_m, 1e-6)), slots_(n_nodes), node_cell_(n_nodes),
      // A twentieth of the largest radius: the nodes of the paper net move that far (12 mm) in
      // about 1 ms at impact speeds, i.e. one search per tens of shell sub-steps.
      skin_m_(0.05 * std::max(r_max_m, 1e-6)), xs_(n_nodes), ys_(n_nodes), zs_(n_nodes), k_node_(n_nodes, 0.0) {
  k_touched_.reserve(n_nodes);
}

double GrainNodeContact::node_travel2(const NodeView& nv) const {
  double d2 = 0.0;
  for (int i = 0; i < nv.n; ++i) {
    const double dx = nv.x[i] - xs_[i], dy = nv.y[i] - ys_[i], dz = nv.z[i] - zs_[i];
    const double e = dx * dx + dy * dy + dz * dz;
    d2 = e > d2 ? e : (e == e ? d2 : std::numeric_limits<double>::infinity());  // NaN: search
  }
  return d2;
}

bool GrainNodeContact::update_candidates(const GrainView& g, const NodeView& nv) {
  if (must_search_ || static_cast<int>(xg_.size()) != g.n) {
    search(g, nv);
    return true;
  }
  // Largest travel of a grain since the search (removed grains too: they do not move, or move
  // once, which costs one search). One flat pass over the coordinates; a NaN forces a search.
  const double* __restrict X = g.x->data();
  const double* __restrict S = xg_.data()->data();
  double d2 = 0.0;
  bool nan = false;
  for (int i = 0; i < g.n; ++i) {
    const double dx = X[3 * i] - S[3 * i], dy = X[3 * i + 1] - S[3 * i + 1], dz = X[3 * i + 2] - S[3 * i + 2];
    const double e = dx * dx + dy * dy + dz * dz;
    d2 = e > d2 ? e : d2;
    nan |= e != e;
  }
  if (nan) d2 = std::numeric_limits<double>::infinity();
  grain_travel_m_ = std::sqrt(d2);
  // Half the skin for the travel so far: the other half is left to the nodes of a sub-cycle
  // that holds the grains within the coming DEM step.
  if (grain_travel_m_ + std::sqrt(node_travel2(nv)) >= 0.5 * skin_m_) {
    search(g, nv);
    return true;
  }
  return false;
}

int GrainNodeContact::n_springs() const {
  int n = 0;
  for (const auto& s : slots_)
    for (const auto& k : s) n += (k.grain >= 0 && k.stamp == stamp_);
  return n;
}

GrainNodeContact::Slot* GrainNodeContact::find_or_make(int node, int grain) {
  auto& s = slots_[node];
  Slot* free_slot = nullptr;
  for (auto& k : s) {
    if (k.grain == grain) {
      if (k.stamp + 1 < stamp_) k.zeta.setZero();  // contact had ended: a new spring
      return &k;
    }
    // A slot not refreshed in the previous call belongs to a contact that has ended.
    if (!free_slot && (k.grain < 0 || k.stamp + 1 < stamp_)) free_slot = &k;
  }
  if (!free_slot) return nullptr;  // more than kSlots grains on one node: no spring for this one
  free_slot->grain = grain;
  free_slot->zeta.setZero();
  return free_slot;
}

void GrainNodeContact::search(const GrainView& g, const NodeView& nv) {
  ++n_searches_;
  must_search_ = false;
  cand_.clear();
  xg_.assign(g.x, g.x + g.n);
  grain_travel_m_ = 0.0;
  const int n = nv.n;
  // Bounding box of the nodes, grown by one cell.
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (int i = 0; i < n; ++i) {
    const double p[3] = {nv.x[i], nv.y[i], nv.z[i]};
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    xs_[i] = nv.x[i], ys_[i] = nv.y[i], zs_[i] = nv.z[i];
  }
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]) || hi[k] - lo[k] > 1e4) {
      int bad = -1;  // first node that is non-finite, else the one farthest from the first node
      double far = -1;
      for (int i = 0; i < n && bad < 0; ++i) {
        if (!std::isfinite(nv.x[i]) || !std::isfinite(nv.y[i]) || !std::isfinite(nv.z[i])) bad = i;
      }
      for (int i = 0; bad < 0 && i < n; ++i) {
        const double d = std::abs(nv.x[i] - nv.x[0]) + std::abs(nv.y[i] - nv.y[0]) + std::abs(nv.z[i] - nv.z[0]);
        if (d > far) far = d, bad = i;
      }
      throw NumericalError("shell", "barrier nodes non-finite or scattered over more than 10 km (axis " +
                                        std::to_string(k) + ") in the grain-barrier contact: node " +
                                        std::to_string(bad) + " at (" + std::to_string(nv.x[bad]) + ", " +
                                        std::to_string(nv.y[bad]) + ", " + std::to_string(nv.z[bad]) + ") m");
    }
  int dim[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] -= cell_m_;
    dim[k] = std::max(1, static_cast<int>((hi[k] + cell_m_ - lo[k]) / cell_m_) + 1);
  }
  const long ncell = static_cast<long>(dim[0]) * dim[1] * dim[2];
  auto cell_of = [&](double x, double y, double z) {
    const int i = std::clamp(static_cast<int>((x - lo[0]) / cell_m_), 0, dim[0] - 1);
    const int j = std::clamp(static_cast<int>((y - lo[1]) / cell_m_), 0, dim[1] - 1);
    const int k = std::clamp(static_cast<int>((z - lo[2]) / cell_m_), 0, dim[2] - 1);
    return (static_cast<long>(k) * dim[1] + j) * dim[0] + i;
  };
  cell_start_.assign(ncell + 1, 0);
  for (int i = 0; i < n; ++i) ++cell_start_[(node_cell_[i] = static_cast<int>(cell_of(nv.x[i], nv.y[i], nv.z[i]))) + 1];
  for (long c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_nodes_.resize(n);
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) cell_nodes_[cursor_[node_cell_[i]]++] = i;

  const int ng = g.n;
  for (int gi = 0; gi < ng; ++gi) {
    if (!g.active[gi]) continue;
    const Vec3& xg = g.x[gi];
    const double r = g.r[gi] + skin_m_;  // search radius
    if (xg.x() + r < lo[0] + cell_m_ || xg.x() - r > hi[0] || xg.y() + r < lo[1] + cell_m_ ||
        xg.y() - r > hi[1] || xg.z() + r < lo[2] + cell_m_ || xg.z() - r > hi[2])
      continue;
    const int i0 = std::max(0, static_cast<int>((xg.x() - r - lo[0]) / cell_m_));
    const int i1 = std::min(dim[0] - 1, static_cast<int>((xg.x() + r - lo[0]) / cell_m_));
    const int j0 = std::max(0, static_cast<int>((xg.y() - r - lo[1]) / cell_m_));
    const int j1 = std::min(dim[1] - 1, static_cast<int>((xg.y() + r - lo[1]) / cell_m_));
    const int k0 = std::max(0, static_cast<int>((xg.z() - r - lo[2]) / cell_m_));
    const int k1 = std::min(dim[2] - 1, static_cast<int>((xg.z() + r - lo[2]) / cell_m_));
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const long c = (static_cast<long>(k) * dim[1] + j) * dim[0] + i;
          for (int q = cell_start_[c]; q < cell_start_[c + 1]; ++q) {
            const int nd = cell_nodes_[q];
            const double dx = xg.x() - nv.x[nd], dy = xg.y() - nv.y[nd], dz = xg.z() - nv.z[nd];
            if (dx * dx + dy * dy + dz * dz < r * r) cand_.push_back({gi, nd});
          }
        }
  }
  // By grain, then node: the order does not depend on the hash grid, so candidates kept from
  // an earlier search (a superset of today's pairs in contact) give the sums of a new search.
  std::sort(cand_.begin(), cand_.end());
}

GrainNodeTotals GrainNodeContact::apply(const GrainView& g, const NodeView& nv, double dt, double* fx,
                                        double* fy, double* fz, bool grains_moved, bool may_search) {
  GrainNodeTotals tot;
  ++stamp_;
  if (nv.n == 0) return tot;
  if (grains_moved && may_search) {
    update_candidates(g, nv);
  } else if (must_search_ || grain_travel_m_ + std::sqrt(node_travel2(nv)) >= skin_m_) {
    // Grains held since the last check (their travel then is kept): only the nodes move.
    if (!may_search)
      throw NumericalError("coupling", "a barrier node moved more than the contact skin (" + std::to_string(skin_m_) +
                                           " m, less the grains' travel since the search) within one DEM step: "
                                           "the net is blowing up");
    search(g, nv);
  }
  for (const auto& pr : cand_) {
    const int gi = pr[0], nd = pr[1];
    const Vec3& xg = g.x[gi];
    const double r = g.r[gi];
    const Vec3 xn(nv.x[nd], nv.y[nd], nv.z[nd]);
    const Vec3 d = xg - xn;  // node -> grain centre
    const double dist2 = d.squaredNorm();
    if (dist2 >= r * r || dist2 == 0.0) continue;
    const double dist = std::sqrt(dist2);
    const Vec3 nrm = d / dist;  // normal on the grain, pointing away from the node
    const double xi = r - dist;  // Eq. 3.5
    const Vec3 vn = nv.vx ? Vec3(nv.vx[nd], nv.vy[nd], nv.vz[nd]) : Vec3::Zero();
    // Velocity of the grain's material point at the node, relative to the node.
    const Vec3 vrel = g.v[gi] + g.w[gi].cross(xn - xg) - vn;
    const double xi_rate = -vrel.dot(nrm);  // > 0 while approaching
    // Damping of the contact at most critical for the pair {grain, node}: the dashpot
    // c = (4/3) E* sqrt(R xi) A of Eq. 2.6 is made for grain pairs; against a node of a
    // few grams (the 0.2 kg/m^2 paper net at 0.3 m spacing: 15 g) it is ~30 times the
    // critical 2 sqrt(k m*), k = 2 E* sqrt(R xi), and drives the node unstable at any
    // practical step. Above critical the contact acts as a rigid link anyway.
    double A = p_.A_s;
    const double s_rxi = std::sqrt(r * xi);
    if (nv.m && nv.m[nd] > 0) {
      const double m_star = g.m[gi] * nv.m[nd] / (g.m[gi] + nv.m[nd]);
      const double k_n = 2.0 * p_.E_star_Pa * s_rxi;
      const double c_crit = 2.0 * std::sqrt(k_n * m_star);
      if (A > 0) A = std::min(A, c_crit / ((4.0 / 3.0) * p_.E_star_Pa * s_rxi));
      // Stability of this contact for the node's explicit step (central difference with
      // a dashpot of damping ratio zeta: omega h <= 2 (sqrt(1 + zeta^2) - zeta)).
      const double k_t = p_.tangential ? (p_.trap_stiffness_N_m >= 0 ? p_.trap_stiffness_N_m
                                                                     : dem::mindlin_tangential_stiffness(xi, r, p_.G_star_Pa))
                                       : 0.0;
      const double omega = std::sqrt(std::max(k_n, k_t) / m_star);
      const double zeta = (4.0 / 3.0) * p_.E_star_Pa * s_rxi * A / c_crit;
      tot.stable_dt_s = std::min(tot.stable_dt_s, 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta) / omega);
      if (k_node_[nd] == 0.0) k_touched_.push_back(nd);
      k_node_[nd] += std::max(k_n, k_t);
    }
    const double Fn = dem::hertz_brilliantov_normal(xi, xi_rate, r, p_.E_star_Pa, A);
    Vec3 F = Fn * nrm;  // on the grain
    if (p_.tangential && Fn > 0) {
      const Vec3 vt = vrel - vrel.dot(nrm) * nrm;
      if (Slot* s = find_or_make(nd, gi)) {
        s->stamp = stamp_;
        const double kt = p_.trap_stiffness_N_m >= 0
                              ? p_.trap_stiffness_N_m
                              : dem::mindlin_tangential_stiffness(xi, r, p_.G_star_Pa);
        const Vec3 Ft = dem::tangential_spring_coulomb(s->zeta, nrm, vt, dt, kt, 0.0, p_.mu, Fn, false);
        if (s->zeta.norm() > p_.trap_release_m) {
          s->grain = -1;  // Sec. 3.2: the spring is removed at its limit elongation
        } else {
          ++tot.n_trapped;
        }
        F += Ft;
      }
    }
    g.f_ext[gi] += F;
    g.t_ext[gi] += (xn - xg).cross(F);
    if (fx) fx[nd] -= F.x(), fy[nd] -= F.y(), fz[nd] -= F.z();
    tot.force_on_barrier_N -= F;
    if (nv.nx) tot.normal_force_N -= F.x() * nv.nx[nd] + F.y() * nv.ny[nd] + F.z() * nv.nz[nd];
    tot.max_overlap_over_radius = std::max(tot.max_overlap_over_radius, xi / r);
    ++tot.n_contacts;
  }
  for (int nd : k_touched_) {
    tot.omega2_node_max = std::max(tot.omega2_node_max, k_node_[nd] / nv.m[nd]);
    k_node_[nd] = 0.0;
  }
  k_touched_.clear();
  return tot;
}

void node_normals(int n, const double* x, const double* y, const double* z,
                  const std::vector<std::array<int, 3>>& tri, double* nx, double* ny, double* nz) {
  std::fill(nx, nx + n, 0.0);
  std::fill(ny, ny + n, 0.0);
  std::fill(nz, nz + n, 0.0);
  for (const auto& t : tri) {
    const Vec3 a(x[t[0]], y[t[0]], z[t[0]]), b(x[t[1]], y[t[1]], z[t[1]]), c(x[t[2]], y[t[2]], z[t[2]]);
    const Vec3 an = (b - a).cross(c - a);  // twice the area times the unit normal
    for (int k : t) nx[k] += an.x(), ny[k] += an.y(), nz[k] += an.z();
  }
  for (int i = 0; i < n; ++i) {
    const double l = std::sqrt(nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]);
    if (l > 0) nx[i] /= l, ny[i] /= l, nz[i] /= l;
  }
}

void GrainNodeContact::renumber(const std::vector<int>& new_of_old) {
  const int n = static_cast<int>(new_of_old.size());
  for (auto& node : slots_)
    for (Slot& sl : node)
      if (sl.grain >= 0 && sl.grain < n) sl.grain = new_of_old[sl.grain];
  must_search_ = true;
}

}  // namespace bd::coupling
