// Grain-barrier contact (SPEC Sec. 2; paper Sec. 3.2, Eq. 3.5-3.7). The contact points are the
// barrier's mesh nodes, so grains smaller than the node spacing can pass between them, as they
// pass through the openings of a cable net. A grain of radius r and a node at distance |d| from
// its centre overlap by xi = r - |d| (Eq. 3.5); the normal force is the Hertz-Brilliantov law of
// Eq. 2.6 with the grain's radius as R* (a grain pressing on a locally flat obstacle, as for the
// DEM walls); the tangential "trapping" spring of Eq. 3.6-3.7 is created at first contact,
// limited by Coulomb friction, and released once its elongation exceeds a limit. Forces go to
// both the grain (f_ext, t_ext) and the node. Works on plain node arrays, so the same code
// serves a flexible shell and a rigid barrier (fixed nodes).
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/math.hpp"
#include "dem/grains.hpp"

namespace bd::coupling {

/// Contact parameters, SI. Derived by the caller from the grain material (dem::derive_pair with
/// the wall reference pair) and the barrier's node spacing.
struct GrainNodeParams {
  double E_star_Pa = 1e9;       ///< reduced modulus of grain and node
  double G_star_Pa = 4e8;       ///< reduced shear modulus (Mindlin trapping stiffness)
  double A_s = 0.0;             ///< Brilliantov damping constant of Eq. 2.6
  double mu = 0.5;              ///< tan(psi), Coulomb limit of Eq. 3.7
  /// Trapping spring stiffness k of Eq. 3.7 (N/m); < 0: Mindlin 8 G* sqrt(R* xi) per contact.
  double trap_stiffness_N_m = -1.0;
  /// Limit elongation |zeta| at which the spring is released (m) (paper Sec. 3.2 leaves the value
  /// open; default set by the caller to half the node spacing).
  double trap_release_m = 0.15;
  bool tangential = true;       ///< false: normal force only
};

/// Current node state as plain arrays (length n): positions, velocities and unit surface
/// normals of the deformed barrier (the normal's sign picks the "downstream" side).
struct NodeView {
  int n = 0;
  const double *x = nullptr, *y = nullptr, *z = nullptr;
  const double *vx = nullptr, *vy = nullptr, *vz = nullptr;  ///< null: nodes at rest
  const double *nx = nullptr, *ny = nullptr, *nz = nullptr;
  const double* m = nullptr;  ///< lumped node masses (kg); null: nodes infinitely heavy (rigid)
};

/// The grain state a contact call reads and the external-force arrays it adds to (length n):
/// a dem::Grains (of()), or copies of x, v, w held by a caller while the DEM moves the grains
/// (the coupled loop's concurrent sub-cycle, docs/coupling.md).
struct GrainView {
  int n = 0;
  const Vec3 *x = nullptr, *v = nullptr, *w = nullptr;
  const double *r = nullptr, *m = nullptr;
  const std::uint8_t* active = nullptr;
  Vec3 *f_ext = nullptr, *t_ext = nullptr;
  static GrainView of(dem::Grains& g) {
    return {static_cast<int>(g.size()), g.x.data(), g.v.data(), g.w.data(), g.r.data(), g.m.data(),
            g.active.data(), g.f_ext.data(), g.t_ext.data()};
  }
};

/// Sums over the contacts of one call.
struct GrainNodeTotals {
  Vec3 force_on_barrier_N = Vec3::Zero();  ///< sum of the forces the grains exert on the nodes
  double normal_force_N = 0.0;   ///< sum of those forces projected on the nodes' normals
  double max_overlap_over_radius = 0.0;
  /// Largest explicit step (s) at which every contact of this call is stable on its node alone:
  /// min over contacts of 2 (sqrt(1 + zeta^2) - zeta) / omega, omega^2 = max(k_n, k_t) / m_node,
  /// k_n = dF_n/dxi = 2 E* sqrt(R xi), zeta the contact's damping ratio; +inf without contacts or
  /// without node masses (rigid barrier).
  double stable_dt_s = std::numeric_limits<double>::infinity();
  /// Largest over nodes of (sum of the node's contact stiffnesses max(k_n, k_t)) / node mass
  /// (rad^2/s^2): what the contacts add to the node's own omega^2 in the shell; 0 without contacts.
  double omega2_node_max = 0.0;
  int n_contacts = 0;
  int n_trapped = 0;             ///< contacts whose spring holds (not released this call)
};

class GrainNodeContact {
 public:
  /// `n_nodes`: barrier node count (fixed); `r_max_m`: largest grain radius (cell size).
  GrainNodeContact(int n_nodes, double r_max_m, GrainNodeParams p);

  /// Evaluates every grain-node contact at the current state, integrates the trapping springs
  /// over dt_s, ADDS the grain forces/torques to g.f_ext / g.t_ext and the node forces to
  /// (fx, fy, fz) (may be null for a rigid barrier). No allocation after the first calls.
  /// The pairs are searched among candidates found with a skin s (see skin_m()): a pair farther
  /// apart than r + s at the search cannot touch while the largest grain travel plus the largest
  /// node travel since the search stays below s. With `grains_moved` true (the default) the
  /// grains may have moved since the last call: update_candidates() first. False promises that
  /// they have not (the shell sub-cycle holds them): the candidates are kept until the grains'
  /// travel measured at the last check plus the nodes' travel reaches the skin. The candidates
  /// are ordered by grain, then node, so kept and new candidates give the same sums.
  /// With `may_search` false the call must not search (the caller brought the candidates up to
  /// date with update_candidates() or search_now() and holds only the candidates' state): a search
  /// it would need (the nodes' travel reaching the skin less the grains') is a NumericalError,
  /// since within one DEM step only a blown-up net moves so far.
  GrainNodeTotals apply(const GrainView& g, const NodeView& nodes, double dt_s, double* fx, double* fy,
                        double* fz, bool grains_moved = true, bool may_search = true);
  GrainNodeTotals apply(dem::Grains& g, const NodeView& nodes, double dt_s, double* fx, double* fy,
                        double* fz, bool grains_moved = true) {
    return apply(GrainView::of(g), nodes, dt_s, fx, fy, fz, grains_moved);
  }

  /// Searches the candidate pairs now.
  void search_now(const GrainView& g, const NodeView& nodes) { search(g, nodes); }
  /// The grains have moved (a new DEM step): searches the candidates again when the largest
  /// grain travel plus the largest node travel since the last search reaches half the skin (the
  /// other half is left to the nodes of a sub-cycle that then holds the grains), or when no
  /// search is valid. What apply() with grains_moved does first. Returns true when it searched.
  bool update_candidates(const GrainView& g, const NodeView& nodes);
  /// Grains [first, last) hold every candidate of the last search (first == last: none).
  std::array<int, 2> candidate_grains() const {
    return cand_.empty() ? std::array<int, 2>{0, 0} : std::array<int, 2>{cand_.front()[0], cand_.back()[0] + 1};
  }
  /// The grains were renumbered (dem::System::sort_grains: grain i is now new_of_old[i]): the
  /// springs follow their grains and the next apply() searches its candidates again.
  void renumber(const std::vector<int>& new_of_old);

  /// Skin of the candidate search (m): a node-grain pair farther apart than r + skin at the
  /// search cannot touch before a node has moved by the skin.
  double skin_m() const { return skin_m_; }
  /// Candidate searches so far (for tests and diagnostics).
  long n_searches() const { return n_searches_; }

  const GrainNodeParams& params() const { return p_; }
  /// Active springs (for tests and diagnostics).
  int n_springs() const;

 private:
  static constexpr int kSlots = 8;  ///< contacts a node can hold at once
  struct Slot {
    int grain = -1;
    unsigned stamp = 0;
    Vec3 zeta = Vec3::Zero();
  };
  Slot* find_or_make(int node, int grain);

  GrainNodeParams p_;
  double cell_m_;
  unsigned stamp_ = 0;
  std::vector<std::array<Slot, kSlots>> slots_;
  // Node hash grid (counting sort, rebuilt each call; storage reused).
  std::vector<int> cell_start_, cell_nodes_, node_cell_, cursor_;
  void search(const GrainView& g, const NodeView& nv);
  double node_travel2(const NodeView& nv) const;  ///< largest squared node travel since the search
  double skin_m_;
  long n_searches_ = 0;
  bool must_search_ = true;  ///< the candidates are stale (first call, renumbered grains)
  std::vector<std::array<int, 2>> cand_;     ///< (grain, node) candidate pairs, search order
  std::vector<double> xs_, ys_, zs_;         ///< node positions at the last search
  std::vector<Vec3> xg_;                     ///< grain positions at the last search
  double grain_travel_m_ = 0.0;              ///< largest grain travel since the search, last checked
  std::vector<double> k_node_;  ///< summed contact stiffness per node in this call (0 elsewhere)
  std::vector<int> k_touched_;  ///< nodes with a non-zero k_node_
};

/// Area-weighted unit normals at the nodes of a triangle mesh (tri: corner indices, CCW), written
/// into nx, ny, nz (length n). Used for the normal component of the barrier force.
void node_normals(int n, const double* x, const double* y, const double* z,
                  const std::vector<std::array<int, 3>>& tri, double* nx, double* ny, double* nz);

}  // namespace bd::coupling
