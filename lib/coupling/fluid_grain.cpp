#include "coupling/fluid_grain.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "core/log.hpp"

namespace bd::coupling {

FluidGrainCoupling::FluidGrainCoupling(lbm::Solver& fluid, FluidGrainParams p, const Vec3& g)
    : fluid_(fluid), p_(p), g_(g) {
  const auto& u = fluid_.units();
  const auto d = fluid_.dims();
  const auto n_ids = static_cast<size_t>(fluid_.cell(d[0] - 1, d[1] - 1, d[2] - 1)) + 1;  // ids up to the last cell
  slot_of_cell_.assign(n_ids, -1);
  // mu = rho c_s^2 (tau - 1/2) dx^2 / dt (paper Eq. 2.4 in SI), c_s^2 = 1/3.
  mu_in_ = p_.interior_viscosity_Pa_s > 0
               ? p_.interior_viscosity_Pa_s
               : u.rho0_kg_m3() * (p_.tau_max - 0.5) / 3.0 * u.dx_m() * u.dx_m() / u.dt_s();
  log::info("coupling: fluid-grain immersed boundary for r >= ", p_.drag_radius_cells, " dx = ",
            p_.drag_radius_cells * u.dx_m(), " m (interior viscosity ", mu_in_,
            " Pa s), Schiller-Naumann drag below",
            p_.drag_yield_stress_Pa > 0 ? log::cat(" plus the Bingham yield term ", kYieldDrag, " sigma_y d^2 (sigma_y = ",
                                                    p_.drag_yield_stress_Pa, " Pa)")
                                        : std::string(),
            "; buoyancy ", p_.buoyancy ? "added explicitly" : "off");
  // The drag path needs no step limit: prepare() caps the drag coefficient where the fluid step
  // does not resolve the drag time (an uncapped drag held over the step diverged for
  // 3 pi mu d dt / (rho dx^3) above about 1: measured, mu = 50 Pa s on a 0.05 m lattice at
  // dt = 5 ms).
}

Vec3 FluidGrainCoupling::drag_force(const Vec3& u_rel, double r, double rho, double mu) {
  const double d = 2 * r, speed = u_rel.norm();
  const double Re = rho * speed * d / mu;
  return 3.0 * M_PI * mu * d * (1.0 + 0.15 * std::pow(Re, 0.687)) * u_rel;
}

Vec3 FluidGrainCoupling::drag_force(const Vec3& u_rel, double r, double rho, double mu, double sigma_y) {
  const double speed = u_rel.norm();
  Vec3 F = drag_force(u_rel, r, rho, mu);
  if (sigma_y > 0 && speed > 0) F += (kYieldDrag * sigma_y * 4 * r * r / speed) * u_rel;
  return F;
}

// prepare()'s pass for one grain: samples the fluid around it and lists its drag or its velocity
// targets in `out`; writes only the grain's own F_fixed_ and uf_prev_ entries.
void FluidGrainCoupling::exchange_of_grain(const dem::Grains& g, int gi, Chunk& out) {
  const auto& u = fluid_.units();
  const double dx = u.dx_m(), V_cell = dx * dx * dx;
  const auto dims = fluid_.dims();
  const Vec3 o = fluid_.cell_centre_m(0, 0, 0);
  const Vec3 uf_prev = uf_prev_[gi];
  uf_prev_[gi].setConstant(std::nan(""));  // set again below if the grain is drag-coupled now
  if (!g.active[gi]) return;
  const Vec3& xc = g.x[gi];
  const double r = g.r[gi];
  const double V = 4.0 / 3.0 * M_PI * r * r * r;
  if (r < p_.drag_radius_cells * dx) {
    // Unresolved grain: the fluid velocity at the grain centre is the trilinear interpolant of
    // the 8 surrounding cell centres (solid cells dropped, weights renormalised over fluid
    // cells), and the reaction is spread back with the same weights, so the exchange is
    // conservative and its effect on the sampled velocity is known exactly (below).
    const double gx = (xc.x() - o.x()) / dx, gy = (xc.y() - o.y()) / dx, gz = (xc.z() - o.z()) / dx;
    const int bi = static_cast<int>(std::floor(gx)), bj = static_cast<int>(std::floor(gy)),
              bk = static_cast<int>(std::floor(gz));
    const double ax = gx - bi, ay = gy - bj, az = gz - bk;
    std::array<std::int64_t, 8> cells;
    std::array<double, 8> wts, rhos, fills;
    std::array<Vec3, 8> vels;
    int nk = 0;
    double w_open = 0, phi = 0, w_fluid = 0;
    for (int corner = 0; corner < 8; ++corner) {
      const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
      const int i = bi + di, j = bj + dj, k = bk + dk;
      if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2]) continue;
      const double w = (di ? ax : 1 - ax) * (dj ? ay : 1 - ay) * (dk ? az : 1 - az);
      const std::int64_t c = fluid_.cell(i, j, k);
      const auto cs = fluid_.sample(c);  // type, fill, density and velocity from one read
      const auto type = cs.type;
      if (type == lbm::CellType::solid || type == lbm::CellType::outside) continue;
      w_open += w;
      const double f = cs.fill;
      phi += w * f;
      if (type == lbm::CellType::gas || f <= 0) continue;
      cells[nk] = c, wts[nk] = w, fills[nk] = f, rhos[nk] = cs.density_kg_m3, vels[nk] = cs.velocity_m_s, ++nk;
      w_fluid += w;
    }
    if (nk == 0 || w_open <= 0 || w_fluid <= 0) return;
    phi /= w_open;  // immersed fraction of the grain
    Vec3 uf = Vec3::Zero();
    double rho = 0, sum_w2 = 0;
    for (int q = 0; q < nk; ++q) {
      wts[q] /= w_fluid;
      uf += wts[q] * vels[q];
      rho += wts[q] * rhos[q];
      sum_w2 += wts[q] * wts[q];
    }
    if (!(rho > 0)) rho = u.rho0_kg_m3();
    if (!uf.allFinite())
      throw NumericalError("lbm", log::cat("non-finite fluid velocity next to grain ", gi, " at (", xc.x(), ", ", xc.y(),
                                           ", ", xc.z(), ") m at t = ", fluid_.time_s(), " s"));
    // Drag sees the mean of this and the previous step's sampled velocity (see uf_prev_).
    const Vec3 uf_now = uf;
    if (uf_prev.allFinite()) uf = 0.5 * (uf + uf_prev);
    uf_prev_[gi] = uf_now;
    const Vec3 u_rel = uf - g.v[gi];
    // Drag coefficient beta (F = beta u_rel, Schiller-Naumann). The force is held over the
    // fluid step, so the pair {grain, sampled fluid} sees the explicit update
    // u_rel <- u_rel (1 - beta dt / m_red), m_red = m_g m_f / (m_g + m_f), m_f = rho V_cell /
    // sum w^2 the fluid mass the spread force moves the sampled velocity with; it overshoots for
    // beta dt > m_red and diverges above 2 m_red. beta is therefore capped at m_red / dt (the
    // force that removes the relative velocity in one step): exact drag wherever the step
    // resolves the drag time m_red / beta, the grain locked to the fluid where it does not.
    // Several grains can load one cell; the second pass below caps their sum.
    const double speed = u_rel.norm();
    // Bingham fluid: the yield term kYieldDrag sigma_y d^2 / |u_rel| grows without bound as the
    // slip vanishes; the cap below then locks the grain to the fluid (a grain held in a plug).
    double beta = phi * drag_force(Vec3(std::max(speed, 1e-12), 0, 0), r, rho, p_.drag_viscosity_Pa_s,
                                   p_.drag_yield_stress_Pa).x() / std::max(speed, 1e-12);
    const double m_g = g.m[gi], m_f = rho * V_cell / sum_w2;
    const double m_red = m_g * m_f / (m_g + m_f);
    const double beta_cap = m_red / u.dt_s();
    DragGrain dg;
    dg.capped = beta > beta_cap;
    if (dg.capped) beta = beta_cap;
    dg.grain = gi, dg.n = nk, dg.beta = beta, dg.u_rel = u_rel;
    for (int q = 0; q < nk; ++q) dg.cell[q] = cells[q], dg.w[q] = wts[q], dg.fill[q] = fills[q], dg.rho[q] = rhos[q];
    out.drag.push_back(dg);
    if (p_.buoyancy) F_fixed_[gi] -= u.rho0_kg_m3() * V * phi * g_;
    ++out.n_drag;
    out.n_cells += nk;
    return;
  }
  // Resolved: cells whose centre lies inside the sphere.
  const int i0 = std::max(0, static_cast<int>(std::floor((xc.x() - r - o.x()) / dx)));
  const int i1 = std::min(dims[0] - 1, static_cast<int>(std::ceil((xc.x() + r - o.x()) / dx)));
  const int j0 = std::max(0, static_cast<int>(std::floor((xc.y() - r - o.y()) / dx)));
  const int j1 = std::min(dims[1] - 1, static_cast<int>(std::ceil((xc.y() + r - o.y()) / dx)));
  const int k0 = std::max(0, static_cast<int>(std::floor((xc.z() - r - o.z()) / dx)));
  const int k1 = std::min(dims[2] - 1, static_cast<int>(std::ceil((xc.z() + r - o.z()) / dx)));
  double fill_sum = 0;
  int inside = 0;
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec3 xj = fluid_.cell_centre_m(i, j, k);
        if ((xj - xc).squaredNorm() >= r * r) continue;
        ++inside;
        const std::int64_t c = fluid_.cell(i, j, k);
        const double phi = fluid_.fill(c);
        if (phi <= 0) continue;
        fill_sum += phi;
        const Vec3 ug = g.v[gi] + g.w[gi].cross(xj - xc);  // Eq. 3.2
        out.targets.push_back({c, gi, ug, p_.relaxation * phi, xj - xc, 1.0});
        ++out.n_cells;
      }
  if (inside == 0) return;
  if (fill_sum > 0) ++out.n_resolved;
  if (p_.buoyancy && fill_sum > 0) F_fixed_[gi] -= u.rho0_kg_m3() * V * (fill_sum / inside) * g_;
}

void FluidGrainCoupling::prepare(const dem::Grains& g) {
  counts_ = FluidGrainTotals{};
  const int n = static_cast<int>(g.size());
  F_fixed_.assign(n, Vec3::Zero());
  if (uf_prev_.size() != static_cast<size_t>(n)) uf_prev_.assign(n, Vec3::Constant(std::nan("")));
  // Drag velocities are read first: the solver's velocity of a cell depends on the force
  // density of its last collision, so the previous call's forces are replaced only afterwards.
  targets_.clear();
  const auto& u = fluid_.units();
  const double dx = u.dx_m(), V_cell = dx * dx * dx;
  // The per-grain pass on the threads, in chunks of grains each with its own lists, joined in
  // grain order: the lists, and every sum formed from them below, are those of one pass in grain
  // order whatever the threads (the loads of shared cells are summed after the join).
  constexpr int kChunk = 64;
  const int nchunks = (n + kChunk - 1) / kChunk;
  if (static_cast<int>(chunks_.size()) < nchunks) chunks_.resize(nchunks);
  for (int c = 0; c < nchunks; ++c) {
    Chunk& ch = chunks_[c];
    ch.drag.clear(), ch.targets.clear();
    ch.n_drag = ch.n_cells = ch.n_resolved = 0;
    ch.error = nullptr;
  }
#pragma omp parallel for schedule(dynamic, 1) if (n >= 4 * kChunk)
  for (int c = 0; c < nchunks; ++c) {
    Chunk& ch = chunks_[c];
    try {
      for (int gi = c * kChunk; gi < std::min(n, (c + 1) * kChunk); ++gi) exchange_of_grain(g, gi, ch);
    } catch (...) {
      ch.error = std::current_exception();
    }
  }
  for (int c = 0; c < nchunks; ++c)
    if (chunks_[c].error) std::rethrow_exception(chunks_[c].error);  // the first grain's, as in one pass
  for (int c = 0; c < nchunks; ++c) {
    const Chunk& ch = chunks_[c];
    drag_.insert(drag_.end(), ch.drag.begin(), ch.drag.end());
    targets_.insert(targets_.end(), ch.targets.begin(), ch.targets.end());
    counts_.n_drag += ch.n_drag;
    counts_.n_cells += ch.n_cells;
    counts_.n_resolved += ch.n_resolved;
  }
  // Several grains may force one cell (small grains sharing a cell, touching grains): each cell
  // touched this call gets one slot (slot_of_cell_, -1 elsewhere), in which its contributions
  // are summed in list order, i.e. grain order.
  const auto slot = [this](std::int64_t c) {
    int& s = slot_of_cell_[c];
    if (s < 0) {
      s = static_cast<int>(slots_.size());
      slots_.push_back(CellSlot{c});
    }
    return s;
  };
  // Load of each drag-coupled cell: the fraction of the cell's own fluid velocity the drag on it
  // removes per step, summed over its grains in grain order.
  for (const auto& dg : drag_)
    for (int q = 0; q < dg.n; ++q) slots_[slot(dg.cell[q])].load += dg.w[q] * dg.beta * u.dt_s() / (dg.rho[q] * V_cell);
  // Drag, second pass: the cells' own velocities must not overshoot either. A cell loaded by
  // several grains loses the fraction L = sum_g w_g beta_g dt / (rho V_cell) of its relative
  // velocity per step; where L > phi (the cell's fill level: 1 in the liquid) every grain acting
  // on it has its beta scaled by phi / L (the smallest over its cells), so that no cell's fluid
  // is driven past its grains' velocity, and a part-filled interface cell takes at most the
  // momentum that would bring the fluid it holds, phi rho V_cell, to the grains' velocity.
  for (const auto& dg : drag_) {
    double Lmax = 1.0;
    for (int q = 0; q < dg.n; ++q) Lmax = std::max(Lmax, slots_[slot_of_cell_[dg.cell[q]]].load / dg.fill[q]);
    if (dg.capped || Lmax > 1.0) ++counts_.n_drag_capped;
    const Vec3 Fd = (dg.beta / Lmax) * dg.u_rel;
    F_fixed_[dg.grain] += Fd;
    for (int q = 0; q < dg.n; ++q) {
      CellSlot& cs = slots_[slot_of_cell_[dg.cell[q]]];
      cs.f += -dg.w[q] * Fd / V_cell;
      cs.drag = true;
    }
    counts_.force_on_fluid_N -= Fd;
  }
  drag_.clear();
  // A cell inside several grains gets the weighted mean of their velocities, the weights summed
  // in grain order (at most 1); each grain takes the share w_i / sum w of the cell's reaction.
  for (const auto& t : targets_) {
    CellSlot& cs = slots_[slot(t.cell)];
    cs.interior = true;
    cs.W += t.w;
    cs.uw += t.w * t.u;
  }
  // The fields go to the fluid as lists in slot order (one cell per slot, so each list's cells
  // are distinct), written by the threads: the writes scatter over lattice-sized fields.
  fluid_.clear_force_densities(forced_);
  forced_.clear();
  fluid_.clear_viscosity_overrides();
  fluid_.clear_velocity_targets();
  set_f_.clear(), set_oc_.clear(), set_tc_.clear(), set_u_.clear(), set_w_.clear();
  for (const CellSlot& cs : slots_) {
    if (cs.drag) {
      forced_.push_back(cs.cell);
      set_f_.push_back(cs.f);
    }
    if (cs.interior) set_oc_.push_back(cs.cell);
    if (cs.W > 0) {
      set_tc_.push_back(cs.cell);
      set_u_.push_back(cs.uw / cs.W);
      set_w_.push_back(std::min(1.0, cs.W));
    }
  }
  fluid_.set_exchange_fields(forced_, set_f_, set_oc_, mu_in_, set_tc_, set_u_, set_w_);
  const long nt = static_cast<long>(targets_.size()), ns = static_cast<long>(slots_.size());
  Target* tg = targets_.data();
  const CellSlot* sl = slots_.data();
  int* sc = slot_of_cell_.data();
#pragma omp parallel for schedule(static) if (nt >= 2048)
  for (long k = 0; k < nt; ++k) {
    const double W = sl[sc[tg[k].cell]].W;
    if (W > 0) tg[k].share = tg[k].w / W;
  }
#pragma omp parallel for schedule(static) if (ns >= 2048)
  for (long k = 0; k < ns; ++k) sc[sl[k].cell] = -1;
  slots_.clear();
}

FluidGrainTotals FluidGrainCoupling::collect(const dem::Grains& g, std::vector<Vec3>& F, std::vector<Vec3>& T) {
  FluidGrainTotals tot = counts_;
  const int n = static_cast<int>(g.size());
  F.assign(n, Vec3::Zero());
  T.assign(n, Vec3::Zero());
  for (int gi = 0; gi < n && gi < static_cast<int>(F_fixed_.size()); ++gi) F[gi] = F_fixed_[gi];
  for (const auto& t : targets_) {
    if (t.grain >= n) continue;
    const Vec3 Ff = t.share * fluid_.applied_target_force_N(t.cell);  // on the fluid
    F[t.grain] -= Ff;                                                // reaction (Eq. 3.4)
    T[t.grain] -= t.lever.cross(Ff);
    tot.force_on_fluid_N += Ff;
  }
  // Buoyancy is not part of the exchange: force_on_grains includes it, force_on_fluid not.
  for (int gi = 0; gi < n; ++gi) {
    if (!F[gi].allFinite() || !T[gi].allFinite())
      throw NumericalError("coupling", log::cat("non-finite fluid force on grain ", gi, " at (", g.x[gi].x(), ", ",
                                                g.x[gi].y(), ", ", g.x[gi].z(), ") m, r = ", g.r[gi], " m"));
    tot.force_on_grains_N += F[gi];
  }
  return tot;
}

void FluidGrainCoupling::renumber(const std::vector<int>& new_of_old) {
  if (uf_prev_.size() != new_of_old.size()) return;  // no history yet (or another grain set)
  dem::renumber_array(uf_prev_, new_of_old, renumber_scratch_);
}

}  // namespace bd::coupling
