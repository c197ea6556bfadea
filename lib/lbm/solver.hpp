// Public face of the fluid module: a free-surface Bingham lattice-Boltzmann solver in SI
// (SPEC Sec. 2 "Fluid"; paper Eq. 2.1-2.4, 3.3, 4.1). Owns its lattice (float or double
// storage chosen at run time) and the SI <-> lattice converter.
#pragma once
#include <cstdint>
#include <memory>

#include "core/math.hpp"
#include "lbm/config.hpp"
#include "lbm/units.hpp"

namespace bd::lbm {

class LatticeBase;

/// Kind of a lattice cell as seen from outside.
enum class CellType { gas, interface, liquid, solid, outside };

class Solver {
 public:
  /// Builds the lattice from cfg (voxelises the geometry, places the initial fluid) and logs
  /// the derived dt, tau and sizes. Throws bd::InputError on bad input.
  explicit Solver(const FluidConfig& cfg);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// One lattice step of dt_s(). Checks for NaN / non-positive density every 64 steps and
  /// throws bd::NumericalError("lbm", ...) naming the cell and time.
  void step();
  /// Steps until time_s() >= t_s.
  void advance_to(double t_s);
  double time_s() const { return double(steps_) * conv_.dt_s(); }
  std::int64_t n_steps() const { return steps_; }
  double dt_s() const { return conv_.dt_s(); }
  const Converter& units() const { return conv_; }
  const FluidConfig& config() const { return cfg_; }

  // --- cells -------------------------------------------------------------------------------
  /// Lattice size in cells (nx, ny, nz).
  std::array<int, 3> dims() const;
  /// O(1) cell lookup: the cell containing x_m, or -1 outside the lattice box.
  std::int64_t cell_at(const Vec3& x_m) const;
  /// Cell id of integer lattice coordinates (0 <= i < nx, ...).
  std::int64_t cell(int i, int j, int k) const;
  /// Centre of cell (i, j, k) in m.
  Vec3 cell_centre_m(int i, int j, int k) const;
  CellType cell_type(std::int64_t c) const;
  /// Density (kg/m^3) and velocity (m/s) of a liquid or interface cell; 0 elsewhere.
  double density_kg_m3(std::int64_t c) const;
  Vec3 velocity_m_s(std::int64_t c) const;
  /// Same in lattice units (rho0 = dx = dt = 1).
  double density_lu(std::int64_t c) const;
  Vec3 velocity_lu(std::int64_t c) const;
  /// Gauge pressure p - p_atm (Pa) from the density (p = c_s^2 rho).
  double pressure_Pa(std::int64_t c) const;
  /// Fill level in [0, 1]: 1 liquid, m/rho interface, 0 gas/solid.
  double fill(std::int64_t c) const;
  /// Type, fill level, density (kg/m^3) and velocity (m/s) of cell c from one read of its
  /// populations: the values of cell_type, fill, density_kg_m3 and velocity_m_s (which read
  /// them once each), for point sampling in the coupling (trilinear stencils). c = -1 gives
  /// outside and zeros.
  struct CellSample {
    CellType type = CellType::outside;
    double fill = 0.0, density_kg_m3 = 0.0;
    Vec3 velocity_m_s = Vec3::Zero();
  };
  CellSample sample(std::int64_t c) const;

  /// Sets cell c to the equilibrium of density rho (kg/m^3) and velocity u (m/s), e.g. for
  /// initial conditions. Only meaningful for liquid or interface cells.
  void set_equilibrium(std::int64_t c, double rho_kg_m3, const Vec3& u_m_s);

  // --- coupling hooks -----------------------------------------------------------------------
  /// External force density (N/m^3) added to gravity in the Guo term from the next step on;
  /// stays until changed or cleared. The first call allocates the field (12-24 B per cell).
  void set_force_density(std::int64_t c, const Vec3& f_N_m3);
  void clear_force_densities();
  /// Per-cell dynamic viscosity override (Pa s), e.g. raised inside grains; replaces the
  /// rheology at that cell until cleared. The first call allocates the field.
  void set_viscosity_override(std::int64_t c, double mu_Pa_s);
  void clear_viscosity_overrides();
  /// Velocity target (m/s) with weight in [0, 1] for cell c, evaluated inside the collision
  /// from the pre-collision state (no lag; immersed boundary of the coupling): with
  /// u* = (j + F_other/2)/rho (F_other = gravity + external force density) the collision adds
  /// the force F_t = weight rho (u_target - u*) to its Guo term, so the momentum it hands to
  /// streaming moves the fraction `weight` of the way to rho u_target (Guo's velocity moves
  /// weight/2; the factor and its stability: kernel.hpp collide_row, docs/lbm.md "Velocity
  /// targets").
  /// Stays until cleared; weight <= 0 sets nothing. The first call allocates the field (28-56 B
  /// per cell); bricks without targets keep their fast path.
  void set_velocity_target(std::int64_t c, const Vec3& u_target_m_s, double weight);
  /// Removes all targets (only the cells set are touched).
  void clear_velocity_targets();
  /// One exchange's fields at once, threaded over the cells (the coupling sets thousands every
  /// fluid step): force densities f (N/m^3) at cells fc, the viscosity override mu_Pa_s at cells
  /// oc, velocity targets (u m/s, weight w) at cells tc. The cells of each list must be distinct
  /// and hold no such field (cleared since they were last set); the result is that of the
  /// per-cell calls above in list order.
  void set_exchange_fields(const std::vector<std::int64_t>& fc, const std::vector<Vec3>& f,
                           const std::vector<std::int64_t>& oc, double mu_Pa_s,
                           const std::vector<std::int64_t>& tc, const std::vector<Vec3>& u,
                           const std::vector<double>& w);
  /// Sets the force density of cells fc (distinct) back to zero, threaded.
  void clear_force_densities(const std::vector<std::int64_t>& fc);
  /// Target force (N, per cell) that the last step applied to the fluid in cell c; 0 for cells
  /// without a target in that step. The reaction on a body is minus this.
  Vec3 applied_target_force_N(std::int64_t c) const;
  /// Momentum (kg m/s) the populations hold after the last step, summed over fluid cells
  /// (j = rho u + F dt/2 per cell, u Guo's velocity). Conservation checks.
  Vec3 momentum_kg_m_s() const;

  // --- totals -------------------------------------------------------------------------------
  /// Mass of liquid + interface cells + pending excess (kg).
  double fluid_mass_kg() const;
  /// Mass that left through the open x+ end (kg).
  double outflow_mass_kg() const;
  /// Cell-steps on which the film speed limit acted (FluidConfig::film_u_lattice_limit) and
  /// the kinetic energy it removed (J); both 0 where it never acted.
  std::int64_t film_limited_cell_steps() const;
  double film_limited_energy_J() const;
  /// Same in lattice units (cells of density 1).
  double fluid_mass_lu() const;
  std::int64_t n_fluid_cells() const;
  std::int64_t n_interface_cells() const;
  std::int64_t n_active_bricks() const;
  /// Memory per stored cell (bytes), all fields.
  double bytes_per_cell() const;
  /// "aa" (in place, one population array) or "two_array" (FluidConfig::streaming).
  std::string streaming() const;
  /// Number of liquid-cell / gas-cell neighbour pairs (must be 0: interface separates them).
  int count_gas_liquid_contacts() const;

 private:
  FluidConfig cfg_;
  Converter conv_;
  std::unique_ptr<LatticeBase> lat_;
  std::vector<Vec3> lu_f_, lu_u_;  // scratch of set_exchange_fields: the values in lattice units
  std::int64_t steps_ = 0;
};

}  // namespace bd::lbm
