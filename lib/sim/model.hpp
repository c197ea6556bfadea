// The model of one run: the scene resolved into the modules it needs (SPEC Sec. 5: the solver
// builds only the modules whose block is present), with every derived number in one place.
// Owns the solvers and the couplings; lib/sim/simulation.cpp steps them.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "scene/catalog.hpp"
#include "scene/scene.hpp"
#include "sim/quality.hpp"

namespace bd::lbm { class Solver; }
namespace bd::dem { class System; }
namespace bd::shell { class Shell; }
namespace bd::coupling { class FluidGrainCoupling; class GrainNodeContact; }

namespace bd::sim {

struct Model {
  Model();
  ~Model();
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;

  scene::Scene scene;
  std::optional<scene::CatalogEntry> entry;  ///< catalog entry of the barrier, if any
  QualityPreset quality;
  int threads = 1;  ///< OpenMP threads of every module (build_model() and run() set the runtime's count)

  // Geometry and load case (SI, channel frame: x along the axis, bed z = 0).
  Vec3 gravity_m_s2 = Vec3(0, 0, -9.81);
  double slope_deg = 0;
  double channel_radius_m = 0, channel_length_m = 0;
  double block_length_m = 0, block_depth_m = 0;  ///< released block (fluid and grains)
  double debris_com_x_m = 0;                     ///< centre of mass of the debris at release
  double barrier_x_m = 0;                        ///< barrier plane position
  double expected_speed_m_s = 0;
  double dx_m = 0;                               ///< lattice spacing (0 without fluid)
  double node_spacing_m = 0;                     ///< barrier node spacing (0 without barrier)

  // Debris inventory at release.
  double fluid_volume_m3 = 0, fluid_mass_kg = 0;
  double grain_volume_m3 = 0, grain_mass_kg = 0;
  long n_grains = 0;

  // Barrier data (shell or rigid).
  bool rigid_barrier = false;
  double shell_thickness_m = 0, shell_modulus_Pa = 0, shell_density_kg_m3 = 0;
  double rim_band_width_m = 0;
  double net_capacity_N_m = 0, rim_capacity_N = 0;  ///< 0 without catalog data
  std::vector<double> rigid_x, rigid_y, rigid_z;    ///< node positions of a rigid barrier
  std::vector<std::array<int, 3>> barrier_tri;      ///< triangles (for normals and output)
  std::vector<std::uint8_t> barrier_rim, barrier_fixed;

  // Time stepping: one outer step (the fluid step, or 1 ms without fluid) holds n_sub DEM steps.
  double dt_outer_s = 0, dt_dem_s = 0;
  int n_sub = 1;
  /// The grains are renumbered in spatial order when the model is built and then at the first
  /// outer step after every this many DEM steps (0: only at build; docs/dem.md "Spatial order").
  long grain_sort_interval_steps = 1000;
  /// On exactly two threads, once grains touch a shell barrier: the barrier's contact sub-cycle
  /// on one thread while the DEM computes its grain-grain forces on the other, each module on one
  /// thread (docs/coupling.md "Barrier and grains concurrently"); the same arithmetic as the
  /// sequential loop with a one-thread DEM. false: the modules one after the other.
  bool concurrent_barrier = true;

  std::unique_ptr<lbm::Solver> fluid;
  std::unique_ptr<dem::System> grains;
  std::unique_ptr<shell::Shell> shell;
  std::unique_ptr<coupling::FluidGrainCoupling> fluid_grain;
  std::unique_ptr<coupling::GrainNodeContact> grain_node;

  /// Lines describing what was built and why (printed at the start, stored in the result).
  std::vector<std::string> plan;
};

/// Builds the model of a validated scene; throws bd::InputError for inconsistent input
/// (e.g. grains that do not fit their region).
Model build_model(const scene::Scene& s, const scene::Catalog& catalog, int threads);

}  // namespace bd::sim
