// Storage and time step of the lattice, templated on the storage precision (float or double),
// instantiated in the .cpp files (STYLE.md: shallow templates). Internal to lbm/; the public
// face is lbm::Solver (solver.hpp).
//
// Layout: the bounding box of the domain is stored densely with one ghost layer, structure of
// arrays f[q * n_cells + cell]: two copies with pull streaming, or one with in-place AA
// streaming where every boundary rule of the scene is local (see loc()). The real cells are
// grouped into bricks of 16 x 4 x 4; only bricks that hold liquid or interface cells are processed, and a
// brick whose cells are liquid and whose halo is liquid, interface or no-slip wall (walls hold
// the bounce-back values, fill_wall_links) takes a branch-free path.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lbm/config.hpp"
#include "lbm/kernel.hpp"
#include "lbm/units.hpp"

namespace bd::lbm {

/// Cell flags (low 4 bits: type; high bits used transiently by the free-surface conversion).
enum CellFlag : std::uint8_t {
  kGas = 0,
  kInterface = 1,
  kLiquid = 2,
  kSolid = 3,      ///< no-slip halfway bounce-back
  kSlip = 4,       ///< free-slip (specular) wall
  kOpen = 5,       ///< open boundary: zero-gradient populations, mass leaving counted (x+ outlet)
  kMoving0 = 8,    ///< moving wall of face k is kMoving0 + k (k = 0..5)
  kTypeMask = 0x0f,
  kToFluid = 0x10,
  kToGas = 0x20,
  kNew = 0x40,
};

/// Precision-independent interface used by Solver.
class LatticeBase {
 public:
  virtual ~LatticeBase() = default;
  virtual void step() = 0;
  virtual std::array<int, 3> dims() const = 0;
  virtual std::int64_t index(int i, int j, int k) const = 0;
  virtual std::uint8_t flag(std::int64_t c) const = 0;
  virtual double rho_lu(std::int64_t c) const = 0;
  virtual Vec3 u_lu(std::int64_t c) const = 0;  ///< (j + F/2)/rho: gravity, external, target
  virtual double fill(std::int64_t c) const = 0;
  /// rho, u (as u_lu) and fill of cell c in one pass over its populations (0 outside fluid).
  virtual void sample_lu(std::int64_t c, double& rho, Vec3& u, double& fill) const = 0;
  virtual double mass_lu() const = 0;           ///< liquid + interface + pending excess
  virtual double outflow_mass_lu() const = 0;
  virtual std::int64_t film_limited_cell_steps() const = 0;  ///< see FluidConfig::film_u_lattice_limit
  virtual double film_limited_energy_lu() const = 0;          ///< kinetic energy it removed
  virtual std::int64_t n_fluid_cells() const = 0;  ///< liquid + interface
  virtual std::int64_t n_interface_cells() const = 0;
  virtual std::int64_t n_active_bricks() const = 0;
  virtual double bytes_per_cell() const = 0;
  /// True with in-place AA streaming (one population array), false with two arrays.
  virtual bool in_place_streaming() const = 0;
  virtual void enable_external_force() = 0;
  virtual void set_force_lu(std::int64_t c, const Vec3& F) = 0;
  virtual void clear_forces() = 0;
  virtual void enable_tau_override() = 0;
  virtual void set_tau_override(std::int64_t c, double tau) = 0;
  virtual void clear_tau_overrides() = 0;
  virtual void set_velocity_target_lu(std::int64_t c, const Vec3& u, double weight) = 0;
  virtual void clear_velocity_targets() = 0;
  /// The same fields for a list of cells at once, threaded over the cells: the cells of a list
  /// distinct and holding no such field since the last clear; the values and lists then equal
  /// those of the per-cell calls in list order.
  virtual void set_forces_lu(const std::int64_t* c, const Vec3* F, std::size_t n) = 0;
  virtual void clear_forces_at(const std::int64_t* c, std::size_t n) = 0;
  virtual void set_tau_overrides(const std::int64_t* c, std::size_t n, double tau) = 0;
  virtual void set_velocity_targets_lu(const std::int64_t* c, const Vec3* u, const double* w, std::size_t n) = 0;
  /// Target force applied to cell c in the last collision (lattice units; 0 if not targeted).
  virtual Vec3 applied_target_force_lu(std::int64_t c) const = 0;
  /// Momentum the populations hold after the last step (sum over fluid cells, lattice units).
  virtual Vec3 momentum_lu() const = 0;
  virtual void check_finite(double t_s) const = 0;
  virtual int count_gas_liquid_contacts() const = 0;
  /// Overwrites the populations of cell c with the equilibrium of (rho, u) (initial states).
  virtual void set_equilibrium_lu(std::int64_t c, double rho, const Vec3& u) = 0;
};

std::unique_ptr<LatticeBase> make_lattice(const FluidConfig& cfg, const Converter& conv);

template <class T>
class Lattice final : public LatticeBase {
 public:
  static constexpr int BX = 16, BY = 4, BZ = 4;
  Lattice(const FluidConfig& cfg, const Converter& conv);

  void step() override;
  std::array<int, 3> dims() const override { return {nx_, ny_, nz_}; }
  std::int64_t index(int i, int j, int k) const override {
    return (i + 1) + sx_ * ((j + 1) + std::int64_t(sy_) * (k + 1));
  }
  std::uint8_t flag(std::int64_t c) const override { return flags_[c]; }
  double rho_lu(std::int64_t c) const override;
  Vec3 u_lu(std::int64_t c) const override;
  double fill(std::int64_t c) const override;
  void sample_lu(std::int64_t c, double& rho, Vec3& u, double& fill) const override;
  double mass_lu() const override;
  double outflow_mass_lu() const override { return mass_out_; }
  std::int64_t film_limited_cell_steps() const override { return film_limited_; }
  double film_limited_energy_lu() const override { return film_energy_lu_; }
  std::int64_t n_fluid_cells() const override;
  std::int64_t n_interface_cells() const override;
  std::int64_t n_active_bricks() const override { return std::int64_t(active_.size()); }
  double bytes_per_cell() const override;
  bool in_place_streaming() const override { return aa_; }
  void enable_external_force() override;
  void set_force_lu(std::int64_t c, const Vec3& F) override;
  void clear_forces() override;
  void enable_tau_override() override;
  void set_tau_override(std::int64_t c, double tau) override;
  void clear_tau_overrides() override;
  void set_velocity_target_lu(std::int64_t c, const Vec3& u, double weight) override;
  void clear_velocity_targets() override;
  void set_forces_lu(const std::int64_t* c, const Vec3* F, std::size_t n) override;
  void clear_forces_at(const std::int64_t* c, std::size_t n) override;
  void set_tau_overrides(const std::int64_t* c, std::size_t n, double tau) override;
  void set_velocity_targets_lu(const std::int64_t* c, const Vec3* u, const double* w, std::size_t n) override;
  Vec3 applied_target_force_lu(std::int64_t c) const override;
  Vec3 momentum_lu() const override;
  void check_finite(double t_s) const override;
  int count_gas_liquid_contacts() const override;
  void set_equilibrium_lu(std::int64_t c, double rho, const Vec3& u) override;

 private:
  // set-up (lattice.cpp)
  void build_flags(const FluidConfig& cfg, const Converter& conv);
  void init_fluid(const FluidConfig& cfg, const Converter& conv);
  void choose_streaming(const FluidConfig& cfg);  // aa_, the population arrays
  void build_ghost_pairs();  // boundary.cpp
  void refresh_bricks();  // bricks.cpp
  void build_units();  // units_ from active_ and brick_fast_ (bricks.cpp)
  // step parts
  void fill_ghost_populations(T* f);          // boundary.cpp
  void fill_ghost_flags();                    // boundary.cpp: periodic ghosts take their source's flag
  void fill_ghost_surface();                  // boundary.cpp: fill and class (free surface)
  void fill_ghost_state();                    // boundary.cpp: both
  void build_wall_links();                    // boundary.cpp: wall_* below, by brick
  void fill_wall_links();                     // boundary.cpp: bounce-back values into the walls
  void fill_brick_walls(int b);               // boundary.cpp: the same for the links of brick b
  void stream_collide();                      // stream.cpp
  // stream.cpp: the rectangle of nb x ny fast bricks from b (x-neighbours, then brick rows)
  void collide_run_fast(int b, int nb, int ny);
  // stream.cpp; returns the mass it let out, adds film-limited cells and their kinetic energy
  double collide_brick_general(int b, double& lim_n, double& lim_e);
  void collide_row_pull(std::int64_t c0, int nv);  // stream.cpp: one interior row, plain pull
  std::uint16_t interior_rows(int b) const;   // bricks.cpp: liquid rows of b, stencil halo_ok
  void refresh_interior_rows();               // bricks.cpp: brick_rows_ of the active bricks
  void free_surface_update();                 // free_surface.cpp
  std::int64_t canon(std::int64_t c) const;   // ghost -> real cell through periodic faces
  void coords(std::int64_t c, int& i, int& j, int& k) const;
  double rho_of(const T* f, std::int64_t c) const;
  // Where the population f*_q(c) of the last collision lies (the state between steps; during a
  // step, where the step reads it). Two arrays: q n + c of src_. In-place AA streaming (one
  // array; Bailey et al. 2009): an even step reads a cell's 19 populations from its own slots
  // and writes f*_q to its own slot opp(q); an odd step reads f_q(x) = f*_q(x - e_q) from slot
  // opp(q) of x - e_q and writes f*_q(x) to slot q of x + e_q. odd_next: the next step is odd.
  std::int64_t loc(std::int64_t c, int q, bool odd_next) const {
    if (!aa_) return q * n_ + c;
    return odd_next ? std::int64_t(d3q19::opp(q)) * n_ + c : q * n_ + c + off_[q];
  }
  std::int64_t post(std::int64_t c, int q) const { return loc(c, q, odd_); }
  // Halfway bounce-back term of a wall moving with wall_u_lu_[face] for the population q that
  // a cell pulls from it: 6 w_q e_q . u_w (lattice units).
  T moving_wall_term(int face, int q) const {
    const Vec3& uw = wall_u_lu_[face];
    return T(6.0 * d3q19::w[q] *
             (d3q19::ex[q] * uw.x() + d3q19::ey[q] * uw.y() + d3q19::ez[q] * uw.z()));
  }
  static bool wall_type(int t) {  // t = flag & kTypeMask: a cell that never holds fluid
    return t == kSolid || t == kSlip || t >= kMoving0;
  }
  // Brick of the real cell (i, j, k).
  int brick_of(int i, int j, int k) const { return i / BX + nbx_ * (j / BY + nby_ * (k / BZ)); }
  static bool no_slip_wall(std::uint8_t f) {  // exact flag: kNew-marked cells are not walls
    return f == kSolid || (f >= kMoving0 && f < kMoving0 + 6);
  }
  // A cell a liquid cell may pull from with the plain pull (no boundary rule): liquid, interface
  // (exact flags) or a no-slip wall (pre-filled, fill_wall_links).
  static bool halo_ok(std::uint8_t f) { return f == kLiquid || f == kInterface || no_slip_wall(f); }
  bool fluidish(std::uint8_t fl) const {
    const int t = fl & kTypeMask;
    return t == kLiquid || t == kInterface;
  }

  int nx_, ny_, nz_;
  std::int64_t sx_, sy_, sz_, n_;
  int nbx_, nby_, nbz_;
  std::int64_t off_[d3q19::Q];  // index offset of e_i
  int dir_of_[27];              // direction index of (ex+1) + 3 (ey+1) + 9 (ez+1)
  std::vector<T> fa_, fb_;      // populations, shifted by w_i (fb_ empty with AA streaming)
  T* src_ = nullptr;            // AA streaming: src_ == dst_ == fa_
  T* dst_ = nullptr;
  bool aa_ = false;             // in-place AA streaming (FluidConfig::streaming)
  bool odd_ = false;            // AA: the next step is an odd one
  std::vector<std::uint8_t> flags_;
  std::vector<double> mass_;   // interface mass (free surface)
  std::vector<T> phi_;         // fill level of the previous step (free surface)
  // Density of each interface cell after this step's collision (written by the collision, and
  // by the conversions for cells that become interface), so the free-surface update does not
  // gather the 19 populations again (free surface).
  std::vector<T> rho_if_;
  // Neighbourhood class of interface cells for the mass exchange (Thuerey 2007, Table 4.1):
  // 0 standard, 1 no liquid neighbour, 2 no gas neighbour. Set with the fill levels.
  std::vector<std::uint8_t> nbcls_;
  std::uint8_t classify(std::int64_t c) const;
  std::vector<T> tau_state_;   // bingham_capped node memory
  std::vector<T> force_;       // external force per cell, 3 per cell (optional)
  std::vector<T> tau_ovr_;     // tau override (optional), 0 = none
  std::vector<std::int64_t> tau_cells_;  // cells with a non-zero tau_ovr_
  // Velocity targets (optional, allocated on first use): 4 per cell (ux, uy, uz, weight),
  // weight 0 = none; the target force applied in the last collision, 3 per cell; the cells
  // targeted now and those that received a target force in the last collision (cheap clears);
  // per brick the number of targeted cells (such bricks leave the fast path).
  std::vector<T> tgt_, tgt_force_;
  std::vector<std::int64_t> tgt_cells_, tgt_applied_;
  std::vector<int> tgt_bricks_;  // brick of each entry of tgt_cells_
  std::vector<std::size_t> tgt_sel_;  // scratch of set_velocity_targets_lu: the entries set
  std::vector<int> brick_tgt_;
  int brick_of(std::int64_t c) const;
  void enable_velocity_targets();  // allocates the target fields and brick counts on first use
  std::vector<std::int64_t> ghost_dst_, ghost_src_;
  // Periodic ghost populations the step reads, as array offsets q n + cell (sorted by q): a
  // ghost g takes direction q only where g + e_q is a real cell (the pull) or a wall (the
  // free-slip reflection reads across the wall's axis neighbour); a face ghost needs 5 of 19.
  // [0]: two arrays, or AA before an even step; [1]: AA before an odd step
  std::vector<std::int64_t> ghost_pop_dst_[2], ghost_pop_src_[2];
  std::vector<std::uint8_t> brick_active_, brick_fast_;
  // Per brick, bit (j - j0) + BY (k - k0) set when that x-row is liquid and every cell its
  // D3Q19 stencil reads is liquid, interface or a no-slip wall (pre-filled, fill_wall_links):
  // such rows of a general brick take the plain pull (no per-lane checks).
  std::vector<std::uint16_t> brick_rows_;
  // Wall links (halfway bounce-back by pre-filled walls): for each real cell x and direction q
  // whose upstream cell s = x - e_q is a no-slip or moving wall, the population a pull of x
  // reads from s, post(s, q), is set to the bounce-back value post(x, qbar) (+ the moving-wall
  // term), where x is liquid: with two arrays by the sweep just before the brick of x, in place
  // before the sweep. Rows and bricks beside walls then take the plain pull. Grouped by the brick
  // of x (wall_start_), so only active bricks' links are visited.
  // post offsets; [0]: two arrays, or AA before an even step; [1]: AA before an odd step
  std::vector<std::int64_t> wall_dst_[2], wall_src_[2];
  std::vector<std::int64_t> wall_x_;               // the cell x of each link (filled if liquid)
  std::vector<T> wall_add_;                        // moving-wall term (0 for a resting wall)
  std::vector<std::uint8_t> wall_moving_;
  std::vector<std::int32_t> wall_start_;           // CSR over bricks
  std::vector<int> active_;
  // Work units of the step: {first active index, count, brick rows}. A fast unit is a rectangle
  // of count x-neighbour bricks by `brick rows` y-neighbours (one brick layer), all fast,
  // collided as rows of count * BX cells, plane by plane, so that each of the 38 population
  // streams runs through rows * BY consecutive x-rows before it jumps to the next plane. A
  // general unit is one brick (count 1, rows 1).
  std::vector<std::array<int, 3>> units_;
  std::vector<int> run_at_;  // build_units scratch: per brick, length of the fast x-run it starts
  CollisionParams<T> cp_;
  T gx_, gy_, gz_;
  std::array<Vec3, 6> wall_u_lu_;
  std::array<Face, 6> faces_;
  bool free_surface_;
  bool outlet_xmax_ = false;
  bool normal_rec_ = false;  // FluidConfig::surface_reconstruction == "normal"
  double kappa_;  // conversion band of the free surface (free_surface.cpp)
  // Fill level below which an interface cell without liquid neighbours empties.
  static constexpr double kDryFill = 0.1;
  double u_abort_ = 0.4;  // Mach watch (check_finite)
  double film_u2_ = 0.0;  // squared film speed limit (lattice); 0: off
  std::int64_t film_limited_ = 0;  // cell-steps the film limit acted on
  double film_energy_lu_ = 0.0;    // kinetic energy it removed (lattice units)
  double mass_out_ = 0.0;
  double pool_ = 0.0;
  // conversion scratch (reserved once; cleared each step, no per-step allocation after warm-up)
  std::vector<std::vector<std::int64_t>> th_fill_, th_empty_, th_iface_;
  // Per thread of the sweep, one entry per work unit it collided: {unit, start of the unit's
  // cells in th_fill_, in th_empty_}; merge_conversion_lists() orders the lists by unit with them.
  std::vector<std::vector<std::array<std::int64_t, 3>>> th_unit_;
  std::vector<std::int64_t> merged_fill_, merged_empty_;
  std::vector<std::size_t> merge_pos_;
  std::vector<double> unit_sums_;  // per work unit: outflow mass, film-limit count and energy (threaded sweep)
  void merge_conversion_lists();
  std::vector<std::int64_t> new_iface_, nb_scratch_;
};

}  // namespace bd::lbm
