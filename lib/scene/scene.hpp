// The resolved scene: plain structs in SI units, filled from a TOML file through the schema
// (schema.cpp is the single source of keys, types, units, defaults, ranges and docs; SPEC Sec. 5).
// Every block is optional: a scene holds only what it needs, and the solver builds only the
// modules whose block is present. Field comments name the scene key; its unit, default, range
// and documentation live in the schema, not here.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace bd::scene {

using Vec3 = std::array<double, 3>;

/// [channel]: the half-pipe chute. Axis along +x at (y = 0, z = R); bottom at z = 0.
struct Channel {
  std::string shape;                 // channel.shape
  double diameter_m = 0;             // channel.diameter
  double slope_deg = 0;              // channel.slope (tilts gravity in the computational frame)
  std::optional<double> length_m;    // channel.length (default: 22 m + release distance)
  std::string upstream_end;          // channel.upstream_end: closed | open
  std::string downstream_end;        // channel.downstream_end: open | closed
};

/// [[walls.plane]]: an infinite plane; material lives on the side the normal points to.
struct Plane {
  Vec3 point_m{};   // walls.plane[].point
  Vec3 normal{};    // walls.plane[].normal (normalised on resolve)
};
/// [[walls.box]]: an axis-aligned closed box that contains material.
struct Box {
  Vec3 min_m{};  // walls.box[].min
  Vec3 max_m{};  // walls.box[].max
};
struct Walls {
  std::vector<Plane> planes;
  std::vector<Box> boxes;
};

/// [[fluid.region]]: an initial fluid box (used when fluid.initial = "boxes").
struct FluidRegion {
  Vec3 min_m{};
  Vec3 max_m{};
};

/// [fluid]: the Bingham (or Newtonian) LBM fluid (paper Eq. 2.1-2.4, 4.1).
struct Fluid {
  std::string rheology;              // fluid.rheology: bingham | newtonian
  std::string closure;               // fluid.closure: capped | exact
  double viscosity_cap = 0;          // fluid.viscosity_cap
  double density_kg_m3 = 0;          // fluid.density
  double viscosity_Pa_s = 0;         // fluid.viscosity (plastic viscosity for Bingham)
  double yield_stress_Pa = 0;        // fluid.yield_stress
  std::string initial;               // fluid.initial: channel_block | boxes
  double volume_m3 = 0;              // fluid.volume
  double block_length_m = 0;         // fluid.block_length
  std::vector<FluidRegion> regions;  // [[fluid.region]]
};

/// [grains]: DEM spheres (paper Eq. 2.5-2.7).
struct Grains {
  long count = 0;                       // grains.count
  double radius_min_m = 0;              // grains.radius_min
  double radius_max_m = 0;              // grains.radius_max
  double density_kg_m3 = 0;             // grains.density
  double youngs_modulus_Pa = 0;         // grains.youngs_modulus
  double poisson_ratio = 0;             // grains.poisson_ratio
  double restitution = 0;               // grains.restitution
  double restitution_speed_m_s = 0;     // grains.restitution_speed
  std::optional<double> damping_A_s;    // grains.damping_A (overrides restitution)
  double friction = 0;                  // grains.friction (tan psi)
  std::optional<double> tangential_damping_N_s_m;  // grains.tangential_damping (gamma)
  bool tangential_spring = false;       // grains.tangential_spring
  std::string placement;                // grains.placement: with_fluid | box
  double front_enrichment = 0;          // grains.front_enrichment
  std::optional<Vec3> region_min_m;     // grains.region_min (placement = box)
  std::optional<Vec3> region_max_m;     // grains.region_max (placement = box)
  Vec3 velocity_m_s{};                  // grains.velocity
  long seed = 0;                        // grains.seed
};

/// [barrier]: the flexible barrier, from a catalog entry or explicit shell data (Eq. 2.8-2.16, 4.2).
struct Barrier {
  std::string model;                         // barrier.model: shell | rigid
  std::optional<std::string> catalog_id;     // barrier.catalog_id
  std::optional<double> thickness_m;         // barrier.thickness (explicit shell)
  std::optional<double> youngs_modulus_Pa;   // barrier.youngs_modulus (explicit shell)
  std::optional<double> density_kg_m3;       // barrier.density (explicit shell)
  double poisson_ratio = 0;                  // barrier.poisson_ratio
  std::string shape;                         // barrier.shape: half_disk | disk | rectangle
  std::string mesh_layout;                   // barrier.mesh_layout: hex | coons (half_disk)
  std::optional<double> diameter_m;          // barrier.diameter (default: channel diameter)
  std::optional<double> width_m;             // barrier.width (rectangle)
  std::optional<double> height_m;            // barrier.height (rectangle)
  std::optional<double> node_spacing_m;      // barrier.node_spacing (default: net opening)
  double release_distance_m = 0;             // barrier.release_distance
  std::optional<double> position_x_m;        // barrier.position_x (overrides release distance)
  std::optional<double> rim_band_width_m;    // barrier.rim_band_width (default: one node spacing)
  double rim_stiffening = 0;                 // barrier.rim_stiffening
  std::string edge_curved;                   // barrier.edge_curved (disk, half_disk arc)
  std::string edge_straight;                 // barrier.edge_straight (half_disk top)
  std::string edge_bottom, edge_top, edge_left, edge_right;  // rectangle edges
  std::optional<double> trap_release_m;      // barrier.trap_release (default: spacing / 2)
  double damping_ratio = 0;                  // barrier.damping_ratio
  std::optional<double> partial_factor;      // barrier.partial_factor (default: catalog)
};

/// [loads]: gravity and loads on the barrier.
struct Loads {
  double gravity_m_s2 = 0;                    // loads.gravity (magnitude)
  std::optional<Vec3> gravity_vector_m_s2;    // loads.gravity_vector (overrides magnitude+slope)
  double pressure_Pa = 0;                     // loads.pressure (on the barrier, along its normal)
  Vec3 point_force_N{};                       // loads.point_force (at the barrier centre)
  double ramp_time_s = 0;                     // loads.ramp_time
};

/// [numerics]: resolution and numerical choices; `quality` fills what is not given.
struct Numerics {
  std::string quality;                    // numerics.quality: draft | standard | fine
  std::optional<double> dx_m;             // numerics.dx (default: from quality)
  std::string lattice;                    // numerics.lattice: D3Q19 | D3Q27
  std::string collision;                  // numerics.collision: trt | bgk
  double trt_magic = 0;                   // numerics.trt_magic
  std::string precision;                  // numerics.precision: float | double
  double tau_max = 0;                     // numerics.tau_max
  double mach_max = 0;                    // numerics.mach_max
  std::optional<double> expected_speed_m_s;  // numerics.expected_speed
  std::string dem_integrator;             // numerics.dem_integrator: gear | verlet
  std::optional<double> dem_dt_s;         // numerics.dem_dt
  std::optional<double> dem_dt_factor;    // numerics.dem_dt_factor (default: quality)
  std::string shell_integrator;           // numerics.shell_integrator
  double subgrid_cs = -1;                // numerics.subgrid_cs (< 0: auto rule of lib/lbm)
  double barrier_mass_scale = 1;          // numerics.barrier_mass_scale (inertia factor on the net's nodes)
  double end_time_s = 0;                  // numerics.end_time
  bool early_stop = false;                // numerics.early_stop
  double settle_window_s = 0;             // numerics.settle_window
  double settle_tolerance = 0;            // numerics.settle_tolerance
  double drag_radius_cells = 0;           // numerics.drag_radius_cells
  long threads = 0;                       // numerics.threads
};

/// [[probe]]: a named gauge.
struct Probe {
  std::string name;          // probe[].name
  std::string kind;          // probe[].kind
  std::string axis;          // probe[].axis
  double position_m = 0;     // probe[].position
  long index = 0;            // probe[].index
  Vec3 point_m{};            // probe[].point
};

/// [output]
struct Output {
  double interval_s = 0;                 // output.interval
  double force_smoothing_s = 0;          // output.force_smoothing
  std::vector<double> snapshot_times_s;  // output.snapshots
  bool vtk = false;                      // output.vtk
  bool hdf5 = false;                     // output.hdf5
  bool render = false;                   // output.render
  bool report = false;                   // output.report
};

/// The whole scene. `source` is the file it came from (for messages).
struct Scene {
  std::string source;
  std::string title;  // title (top-level key)
  std::optional<Channel> channel;
  std::optional<Walls> walls;
  std::optional<Fluid> fluid;
  std::optional<Grains> grains;
  std::optional<Barrier> barrier;
  Loads loads;        // always present (defaults apply when the block is absent)
  Numerics numerics;  // always present
  std::vector<Probe> probes;
  Output output;      // always present
};

}  // namespace bd::scene
