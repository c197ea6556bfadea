// Fluid-grain momentum exchange (SPEC Sec. 2; paper Sec. 3.1, Eq. 3.1-3.4).
//
// Resolved grains (radius >= drag_radius_cells * dx): the simplified immersed boundary of the
// paper. The fluid fills the whole domain, grain interiors included; every lattice cell whose
// centre lies inside a grain is given the grain's rigid-body velocity at the cell (Eq. 3.2) as a
// velocity target with weight relaxation x fill level. The LBM evaluates the forcing inside the
// collision from the pre-collision state of that step (no lag: lbm::Solver::set_velocity_target,
// Guo forcing of Eq. 3.3), the full correction of Eq. 3.1 at weight 1; the grain receives minus
// the force the fluid actually received, and its torque (Eq. 3.4, action = -reaction, so the
// total momentum is conserved). The viscosity inside grains is raised.
//
// Small grains (radius below drag_radius_cells * dx): the interior holds too few cells for the
// exchange to work, so a drag law replaces it: the Schiller-Naumann drag of a sphere on the
// relative velocity to the fluid at the grain centre (trilinear interpolant of the 8 surrounding
// cell centres), the opposite force spread over the same cells with the same weights; the drag
// coefficient is capped where the fluid step does not resolve the drag time (prepare()).
//
// Both: the interior-fluid model carries the weight of the displaced fluid itself, so buoyancy
// -rho_f V_sub g is added explicitly, V_sub the grain volume times the mean fill level of the
// cells it covers (partial immersion at the free surface). Interface cells weight the exchange by
// their fill level; gas cells take no part.
#pragma once
#include <exception>
#include <cstdint>
#include <vector>

#include "core/math.hpp"
#include "dem/grains.hpp"
#include "lbm/solver.hpp"

namespace bd::coupling {

struct FluidGrainParams {
  double drag_radius_cells = 1.5;   ///< below this radius/dx: drag law (SPEC Sec. 2)
  /// Dynamic viscosity imposed inside resolved grains (Pa s); <= 0: the viscosity at tau_max.
  double interior_viscosity_Pa_s = -1.0;
  double tau_max = 1.0;             ///< used when interior_viscosity_Pa_s <= 0
  /// Viscosity used by the drag law (Pa s): the plastic viscosity for Bingham fluids.
  double drag_viscosity_Pa_s = 50.0;
  /// Yield stress the drag law adds for a Bingham fluid (Pa); 0: Newtonian drag only.
  double drag_yield_stress_Pa = 0.0;
  bool buoyancy = true;
  /// Fraction of the momentum difference removed per fluid step (1: the paper's Eq. 3.1 as is).
  double relaxation = 1.0;
};

struct FluidGrainTotals {
  Vec3 force_on_grains_N = Vec3::Zero();  ///< sum over grains (exchange + buoyancy)
  Vec3 force_on_fluid_N = Vec3::Zero();   ///< sum over cells (exchange only: -exchange on grains)
  int n_resolved = 0, n_drag = 0;         ///< grains coupled each way this call (wet only)
  int n_drag_capped = 0;                  ///< drag grains whose drag time the step does not resolve
  int n_cells = 0;                        ///< cells forced
};

class FluidGrainCoupling {
 public:
  FluidGrainCoupling(lbm::Solver& fluid, FluidGrainParams p, const Vec3& gravity_m_s2);

  /// Before the fluid step: clears the previous call's targets, force densities and interior
  /// viscosities and sets those of this state: velocity targets for resolved grains, drag force
  /// densities (from the fluid velocity of the last step) for small grains, the raised
  /// viscosity inside resolved grains.
  void prepare(const dem::Grains& g);
  /// After the fluid step: writes the force (N) and torque (N m) on every grain into F and T
  /// (resized to the grain count): minus the target forces the fluid step applied in the cells of
  /// resolved grains, the drag of small grains, buoyancy. The caller adds F, T to the grains for
  /// the grain sub-steps of that fluid step. g must be the grains passed to prepare().
  FluidGrainTotals collect(const dem::Grains& g, std::vector<Vec3>& F, std::vector<Vec3>& T);
  /// The grains were renumbered (dem::System::sort_grains: grain i is now new_of_old[i]); moves
  /// the per-grain history kept between calls (the previous sampled fluid velocity). Call
  /// between a collect() and the next prepare().
  void renumber(const std::vector<int>& new_of_old);

  const FluidGrainParams& params() const { return p_; }
  double interior_viscosity_Pa_s() const { return mu_in_; }
  /// Schiller-Naumann drag force (N) on a sphere of radius r (m) moving with u_rel = u_f - u_g
  /// (m/s) through fluid of density rho (kg/m^3) and viscosity mu (Pa s):
  /// F = 3 pi mu d u_rel (1 + 0.15 Re^0.687), Re = rho |u_rel| d / mu (valid Re < 1000).
  static Vec3 drag_force(const Vec3& u_rel, double r_m, double rho, double mu);
  /// Drag force with the yield-stress term of a Bingham fluid (sigma_y in Pa) added:
  /// F = drag_force(u_rel) + kYieldDrag sigma_y d^2 u_rel / |u_rel| (docs/coupling.md).
  static Vec3 drag_force(const Vec3& u_rel, double r_m, double rho, double mu, double sigma_y);
  /// Force (over sigma_y d^2) that moves a sphere through a Bingham material at vanishing speed:
  /// the critical yield number sigma_y / (drho g d) = 0.143 / 3 of Beris et al. (1985), i.e. the
  /// submerged weight (pi/6) d^3 drho g at that yield number, = pi / (6 * 0.143 / 3).
  static constexpr double kYieldDrag = 3.14159265358979323846 / (2.0 * 0.143);

 private:
  lbm::Solver& fluid_;
  FluidGrainParams p_;
  Vec3 g_;
  double mu_in_;
  struct CellSlot {  // a cell touched by this call's exchange, its contributions summed
    std::int64_t cell;
    double load = 0;         // drag load: fraction of the cell's velocity its grains' drag removes per step
    Vec3 f = Vec3::Zero();   // drag force density (N/m^3)
    Vec3 uw = Vec3::Zero();  // sum of target weight x target velocity (m/s)
    double W = 0;            // sum of target weights
    bool drag = false;       // a drag-coupled grain spreads force here
    bool interior = false;   // inside a resolved grain: raise the viscosity
  };
  struct Target {
    std::int64_t cell;
    int grain;
    Vec3 u;         // rigid-body velocity at the cell centre (m/s)
    double w;       // weight (relaxation x fill)
    Vec3 lever;     // cell centre - grain centre (m)
    double share;   // this grain's share of the cell's applied force
  };
  struct DragGrain {  // a drag-coupled grain between the two passes of prepare()
    int grain, n;
    std::int64_t cell[8];
    double w[8];
    double fill[8];  // fill level of each cell (1 for liquid cells)
    double rho[8];   // density of each cell (kg/m^3)
    double beta;     // drag coefficient after the per-grain cap (N s/m)
    bool capped;     // the per-grain cap acted
    Vec3 u_rel;      // fluid minus grain velocity (m/s)
  };
  std::vector<DragGrain> drag_;
  std::vector<std::int64_t> forced_;   // cells given a force density
  // Scratch of prepare(): the force densities of forced_, the override cells, the target cells
  // with their velocities and weights (slot order).
  std::vector<Vec3> set_f_, set_u_;
  std::vector<std::int64_t> set_oc_, set_tc_;
  std::vector<double> set_w_;
  std::vector<int> slot_of_cell_;      // per lattice cell: its index in slots_, -1 elsewhere
  std::vector<CellSlot> slots_;        // cells touched by this call, in order of first touch
  std::vector<Target> targets_;        // this call's velocity targets, in grain order
  std::vector<Vec3> F_fixed_;          // drag + buoyancy per grain, set by prepare()
  // Per grain: the fluid velocity sampled by the drag path at the previous call (NaN: none, or
  // the grain was not drag-coupled then). The drag uses the mean of that and the current sample:
  // the explicit drag fed back into the over-relaxed lattice (tau - 1/2 of a few 1e-2 at draft)
  // excites a period-2 mode of a loaded cell that grows even at a small loop gain (measured: the
  // wet draft case against a rigid barrier, a bed cell beside the grain pile oscillating with
  // period 2 and growing to 0.3 lattice speed at t = 3.6 s); the two-step mean has a zero at that
  // frequency (docs/coupling.md).
  std::vector<Vec3> uf_prev_;
  std::vector<Vec3> renumber_scratch_;  // storage of renumber()
  FluidGrainTotals counts_;            // counts of prepare()
  // prepare()'s per-grain pass runs over chunks of grains on the threads; each chunk keeps its
  // own lists, joined in grain order afterwards, so the result does not depend on the threads.
  struct Chunk {
    std::vector<DragGrain> drag;
    std::vector<Target> targets;
    int n_drag = 0, n_cells = 0, n_resolved = 0;
    std::exception_ptr error;
  };
  std::vector<Chunk> chunks_;
  void exchange_of_grain(const dem::Grains& g, int gi, Chunk& out);
};

}  // namespace bd::coupling
