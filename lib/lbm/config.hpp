// Plain SI configuration of the fluid solver (SPEC Sec. 2 "Fluid"; issue 4). The scene mapping
// fills these; every numerical parameter (dt, tau, lattice forces) is derived by lbm::Converter.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/math.hpp"

namespace bd::lbm {

/// Rheology by name (paper Eq. 2.4 and 4.1).
///  - "newtonian": mu_Pa_s.
///  - "bingham_capped": the paper's closure: apparent viscosity mu_pl + sigma_y/gamma_dot with
///    gamma_dot from the previous step's tau at that node, capped at cap * mu_pl.
///  - "bingham_exact": closed-form yielded shear rate from |sigma| - sigma_y (no lag, no cap in
///    yielded cells); unyielded cells relax with the plug viscosity cap * mu_pl.
struct RheologyConfig {
  std::string name = "newtonian";
  double mu_Pa_s = 1.0e-3;     ///< Newtonian dynamic viscosity (Pa s)
  double mu_pl_Pa_s = 50.0;    ///< Bingham plastic viscosity (Pa s); paper Sec. 4: 50
  double sigma_y_Pa = 500.0;   ///< Bingham yield stress (Pa); paper Sec. 4: 500
  double cap = 1000.0;         ///< largest apparent viscosity / mu_pl (dimensionless)
};

/// Collision operator by name: "trt" (default) or "bgk".
struct CollisionConfig {
  std::string name = "trt";
  /// TRT magic parameter Lambda = (tau+ - 1/2)(tau- - 1/2): 3/16 puts halfway bounce-back walls
  /// exactly at mid-link for Poiseuille flow (Ginzburg 2008), 1/4 is the most stable choice.
  double magic = 3.0 / 16.0;
};

/// Axis-aligned box [lo_m, hi_m] (m).
struct Box {
  Vec3 lo_m = Vec3::Zero();
  Vec3 hi_m = Vec3::Zero();
};

/// What lies beyond a face of the lattice bounding box.
///  wall: no-slip halfway bounce-back (optionally moving with wall_velocity_m_s);
///  free_slip: specular reflection; periodic: wraps to the opposite face;
///  open: atmosphere (free surface) / outflow — fluid reaching the last layer is removed and
///  counted in Solver::outflow_mass_kg().
enum class Face { wall, free_slip, periodic, open };

/// Project channel convention: half-pipe of radius R, axis along x at (y = 0, z = R), bottom at
/// z = 0; cells with z < R outside the circle are solid, above z = R the section is open.
struct HalfPipe {
  double radius_m = 4.0;
};

/// The lattice bounding box and its solids. Cell centres at lo_m + (i + 1/2) dx.
struct GeometryConfig {
  Vec3 lo_m = Vec3::Zero();
  Vec3 hi_m = Vec3::Ones();
  /// Face order: x-, x+, y-, y+, z-, z+.
  std::array<Face, 6> faces = {Face::wall, Face::wall, Face::wall,
                               Face::wall, Face::wall, Face::wall};
  /// Tangential velocity of a moving 'wall' face (m/s), used for Couette flow.
  std::array<Vec3, 6> wall_velocity_m_s = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                                           Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::optional<HalfPipe> channel;  ///< half-pipe solid, if any
  std::vector<Box> solid_boxes;     ///< extra solid boxes (obstacles, end walls)
  /// Wall model of the voxelised solids (channel, boxes): "bounce_back" or "free_slip".
  std::string solid_model = "bounce_back";
};

/// Everything the fluid solver needs, in SI.
struct FluidConfig {
  double dx_m = 0.1;                ///< lattice spacing (m)
  double rho_kg_m3 = 1500.0;        ///< fluid density (kg/m^3); paper Sec. 4: 1500
  RheologyConfig rheology;
  CollisionConfig collision;
  Vec3 gravity_m_s2 = Vec3(0, 0, -9.81);
  double u_max_expected_m_s = 10.0; ///< largest speed expected; sets dt by the Mach limit
  double u_lattice_max = 0.1;       ///< largest lattice speed allowed (Mach = u / c_s)
  double dt_s = 0.0;                ///< > 0: use this dt instead of deriving it (checked)
  double tau_max = 1.0;             ///< dt is lowered until the base tau is at most this
  /// Smagorinsky subgrid model (Smagorinsky 1963; LBM form Hou et al. 1996): eddy viscosity
  /// (C_s dx)^2 |S| added to the rheology's, from the local non-equilibrium stress. < 0: auto,
  /// C_s = 0.1 for free-surface runs whose base tau - 1/2 is below 0.01 (there the bare scheme
  /// diverged in the standard case, docs/lbm.md), off otherwise; 0: off; > 0: this C_s.
  double smagorinsky_cs = -1.0;
  /// C_s in interface cells (the one-cell surface layer, whose missing populations are rebuilt).
  /// < 0: auto, 3 x the bulk C_s (0.3 where the bulk auto rule gives 0.1): thin sheets of
  /// low-fill interface cells past the barrier otherwise ran away (docs/lbm.md "Thin
  /// sheets past the barrier"); >= 0: this C_s. Liquid cells keep smagorinsky_cs.
  double smagorinsky_cs_interface = -1.0;
  /// |u| (lattice) above which the run stops with a NumericalError naming the cell (Mach watch,
  /// checked with the density every 64 steps). The equilibrium is wrong far above Ma ~ 0.3.
  double u_lattice_abort = 0.4;
  /// Lattice speed above which an interface cell without a liquid neighbour (a film or sheet
  /// thinner than one cell) is limited: its incoming populations are replaced by the
  /// equilibrium of its density at this speed along its own direction before it collides
  /// (docs/lbm.md "Film speed limit"). < 0: auto, 2 x u_lattice_max for free-surface runs;
  /// 0: off. Every cell-step it acts on is counted (Solver::film_limited_cell_steps).
  double film_u_lattice_limit = -1.0;
  std::string precision = "float";  ///< "float" (shifted by rest weights) or "double"
  /// Population streaming: "auto" (in-place AA streaming with one population array where every
  /// boundary rule of the scene is local: no free surface, no free-slip or open cells; two
  /// arrays otherwise), "two_array" (always two arrays), "aa" (in place; an error where the
  /// scene does not allow it). Both give the same numbers (docs/lbm.md "In-place streaming").
  std::string streaming = "auto";
  bool free_surface = false;        ///< mass-tracking free surface (Koerner et al. 2005)
  /// Fill-level band for cell conversion: filled at m > (1+k) rho, emptied at m < -k rho.
  double conversion_tolerance = 1e-3;
  /// Populations an interface cell rebuilds at atmospheric density (docs/lbm.md "Free
  /// surface"): "gas_side" (default) only those arriving from gas neighbours; "normal" also
  /// those arriving from fluid neighbours that lie on the gas side of the interface plane,
  /// n . (x_nb - x) >= 0 with n = -grad(fill) (Koerner et al. 2005; waLBerla's
  /// NormalBasedKeepCenter). "normal" runs the coupled draft check past 3.45 s but makes the
  /// fluid-only standard case diverge at 2.7 s (measured, docs/lbm.md), so it is not the default.
  std::string surface_reconstruction = "gas_side";
  GeometryConfig geometry;
  /// Initial fluid boxes; without free surface the whole non-solid domain is liquid.
  std::vector<Box> initial_fluid;
  /// Initialise the fluid with the hydrostatic density of its depth below the box top.
  bool hydrostatic_init = true;
};

}  // namespace bd::lbm
