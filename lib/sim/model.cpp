#include "sim/model.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/units.hpp"
#include "coupling/fluid_grain.hpp"
#include "coupling/grain_node.hpp"
#include "dem/generate.hpp"
#include "dem/material.hpp"
#include "dem/system.hpp"
#include "lbm/solver.hpp"
#include "scene/geometry.hpp"
#include "shell/shell.hpp"

namespace bd::sim {

Model::Model() = default;
Model::~Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

// The lattice holds whole cells: choose the fill depth as a cell-row boundary and the block
// length as whole cell layers so that the voxelised block (cells whose centres lie inside the
// half-pipe, below the depth and before the length) holds the requested volume to within half a
// cell layer, dx / (2 L) relative. Cell centres at lo + (i + 1/2) dx with lo = (0, -R, 0).
void discretise_block(Model& m, double V) {
  const double dx = m.dx_m, R = m.channel_radius_m;
  const int ny = static_cast<int>(std::ceil(2 * R / dx - 1e-9));
  double A = 0, best_err = 1e300;
  int best_K = 1;
  double best_A = 0;
  for (int k = 0; (k + 0.5) * dx < R; ++k) {
    const double zc = (k + 0.5) * dx;
    int n = 0;
    for (int j = 0; j < ny; ++j) {
      const double yc = -R + (j + 0.5) * dx;
      if (yc * yc + (zc - R) * (zc - R) <= R * R) ++n;
    }
    A += n * dx * dx;
    const double err = std::abs(A * m.block_length_m - V);
    if (err < best_err) best_err = err, best_K = k + 1, best_A = A;
  }
  const int nx = std::max(1, static_cast<int>(std::lround(V / (best_A * dx))));
  m.block_depth_m = best_K * dx;
  m.block_length_m = nx * dx;
}

// Gravity in the channel frame: magnitude g tilted by the slope, unless given as a vector.
Vec3 gravity_of(const scene::Scene& s) {
  if (s.loads.gravity_vector_m_s2) {
    const auto& v = *s.loads.gravity_vector_m_s2;
    return Vec3(v[0], v[1], v[2]);
  }
  const double a = units::deg_to_rad(s.channel ? s.channel->slope_deg : 0.0);
  return s.loads.gravity_m_s2 * Vec3(std::sin(a), 0.0, -std::cos(a));
}

void build_grains(Model& m, const scene::Scene& s) {
  const auto& gs = *s.grains;
  dem::Material mat;
  mat.name = "grain";
  mat.E_Pa = gs.youngs_modulus_Pa;
  mat.nu = gs.poisson_ratio;
  mat.density_kg_m3 = gs.density_kg_m3;
  mat.restitution = gs.restitution;
  mat.damping_A_s = gs.damping_A_s.value_or(-1.0);
  mat.friction_mu = gs.friction;
  mat.tangential_damping_kg_s = gs.tangential_damping_N_s_m.value_or(-1.0);
  dem::Config cfg;
  cfg.gravity_m_s2 = m.gravity_m_s2;
  cfg.integrator = s.numerics.dem_integrator;
  cfg.tangential_model = gs.tangential_spring ? "spring" : "viscous";
  cfg.v_ref_m_s = gs.restitution_speed_m_s;
  cfg.v_max_m_s = m.expected_speed_m_s;
  cfg.steps_per_contact = 1.0 / s.numerics.dem_dt_factor.value_or(m.quality.dem_dt_factor);
  cfg.dt_s = s.numerics.dem_dt_s.value_or(-1.0);
  cfg.threads = m.threads;
  m.grains = std::make_unique<dem::System>(cfg, std::vector<dem::Material>{mat});

  if (s.channel) {
    dem::ChannelSpec c;
    c.radius_m = m.channel_radius_m;
    c.x_begin_m = 0.0;
    c.x_end_m = m.channel_length_m;
    c.closed_begin = s.channel->upstream_end == "closed";
    c.closed_end = s.channel->downstream_end == "closed";
    m.grains->add_channel(c);
  }
  if (s.walls) {
    for (const auto& p : s.walls->planes)
      m.grains->add_wall(dem::make_plane(Vec3(p.point_m[0], p.point_m[1], p.point_m[2]),
                                         Vec3(p.normal[0], p.normal[1], p.normal[2]).normalized()));
    for (const auto& b : s.walls->boxes) {
      dem::BoxSpec bs;
      bs.lo_m = Vec3(b.min_m[0], b.min_m[1], b.min_m[2]);
      bs.hi_m = Vec3(b.max_m[0], b.max_m[1], b.max_m[2]);
      bs.open_top = true;
      m.grains->add_box(bs);
    }
  }

  dem::GenerationConfig g;
  g.r_min_m = gs.radius_min_m;
  g.r_max_m = gs.radius_max_m;
  g.distribution = gs.radius_min_m == gs.radius_max_m ? "constant" : "uniform";
  g.target_count = gs.count;
  g.front_enrichment = 2.0 * gs.front_enrichment;
  g.front_direction = Vec3::UnitX();
  g.seed = static_cast<std::uint64_t>(gs.seed);
  if (gs.placement == "box") {
    g.lo_m = Vec3((*gs.region_min_m)[0], (*gs.region_min_m)[1], (*gs.region_min_m)[2]);
    g.hi_m = Vec3((*gs.region_max_m)[0], (*gs.region_max_m)[1], (*gs.region_max_m)[2]);
    if (s.channel) {  // keep the grains inside the half-pipe
      g.channel_radius_m = m.channel_radius_m;
      g.channel_z_m = m.channel_radius_m;
    }
  } else {  // in the released block, inside the half-pipe, below the fill depth
    const double R = m.channel_radius_m;
    g.lo_m = Vec3(0.0, -R, 0.0);
    g.hi_m = Vec3(m.block_length_m, R, m.block_depth_m);
    g.channel_radius_m = R;
    g.channel_y_m = 0.0;
    g.channel_z_m = R;
  }
  if (gs.count > 0) {
    dem::GeneratedGrains gen;
    try {
      gen = dem::generate_grains(g);
    } catch (const InputError& e) {
      throw InputError({InputIssue{s.source, "grains.count", std::to_string(gs.count),
                                   std::string("cannot be placed without overlap in the grain region (") + e.what() +
                                       "); lower the count or enlarge the region"}});
    }
    const Vec3 v0(gs.velocity_m_s[0], gs.velocity_m_s[1], gs.velocity_m_s[2]);
    for (size_t i = 0; i < gen.r_m.size(); ++i) m.grains->add_grain(gen.x_m[i], gen.r_m[i], 0, v0);
  }
  m.grains->initialise();
  // Number the grains in spatial order (the generator places them largest first at random
  // points): the DEM's threads then own compact slabs, which made its two-thread step 40 %
  // cheaper in the coupled draft run (docs/dem.md, "Spatial order"). The run renumbers them again
  // every grain_sort_interval_steps DEM steps; grain probes and snapshots keep the generation
  // order (System::ids()).
  m.grains->sort_grains();
  const auto& G = m.grains->grains();
  m.n_grains = static_cast<long>(G.size());
  for (size_t i = 0; i < G.size(); ++i) {
    m.grain_mass_kg += G.m[i];
    m.grain_volume_m3 += units::sphere_volume(G.r[i]);
  }
  m.dt_dem_s = m.grains->dt();
}

void build_fluid(Model& m, const scene::Scene& s) {
  const auto& fs = *s.fluid;
  lbm::FluidConfig c;
  c.dx_m = m.dx_m;
  c.rho_kg_m3 = fs.density_kg_m3;
  if (fs.rheology == "newtonian") {
    c.rheology.name = "newtonian";
    c.rheology.mu_Pa_s = fs.viscosity_Pa_s;
  } else {
    c.rheology.name = fs.closure == "exact" ? "bingham_exact" : "bingham_capped";
    c.rheology.mu_pl_Pa_s = fs.viscosity_Pa_s;
    c.rheology.sigma_y_Pa = fs.yield_stress_Pa;
    c.rheology.cap = fs.viscosity_cap;
  }
  c.collision.name = s.numerics.collision;
  c.collision.magic = s.numerics.trt_magic;
  c.gravity_m_s2 = m.gravity_m_s2;
  c.u_max_expected_m_s = m.expected_speed_m_s;
  c.u_lattice_max = s.numerics.mach_max / std::sqrt(3.0);
  c.tau_max = s.numerics.tau_max;
  c.smagorinsky_cs = s.numerics.subgrid_cs;  // < 0: the fluid's auto rule
  c.precision = s.numerics.precision;
  c.free_surface = true;
  auto& geo = c.geometry;
  using F = lbm::Face;
  if (s.channel) {
    const double R = m.channel_radius_m;
    // Head room above the channel rim for run-up at the barrier.
    geo.lo_m = Vec3(0.0, -R, 0.0);
    geo.hi_m = Vec3(m.channel_length_m, R, R + 0.5 * R);
    geo.faces = {s.channel->upstream_end == "closed" ? F::wall : F::open,
                 s.channel->downstream_end == "closed" ? F::wall : F::open,
                 F::wall, F::wall, F::wall, F::open};
    geo.channel = lbm::HalfPipe{R};
  } else if (s.walls && !s.walls->boxes.empty()) {
    const auto& b = s.walls->boxes.front();
    geo.lo_m = Vec3(b.min_m[0], b.min_m[1], b.min_m[2]);
    geo.hi_m = Vec3(b.max_m[0], b.max_m[1], b.max_m[2]);
    geo.faces = {F::wall, F::wall, F::wall, F::wall, F::wall, F::open};
  } else {
    throw InputError({InputIssue{s.source, "fluid", "", "needs a [channel] or a [[walls.box]] to hold it"}});
  }
  if (fs.initial == "boxes") {
    for (const auto& r : fs.regions)
      c.initial_fluid.push_back({Vec3(r.min_m[0], r.min_m[1], r.min_m[2]), Vec3(r.max_m[0], r.max_m[1], r.max_m[2])});
  } else {
    c.initial_fluid.push_back({Vec3(0.0, -m.channel_radius_m, 0.0), Vec3(m.block_length_m, m.channel_radius_m, m.block_depth_m)});
  }
  m.fluid = std::make_unique<lbm::Solver>(c);
  m.fluid_mass_kg = m.fluid->fluid_mass_kg();
  m.fluid_volume_m3 = m.fluid_mass_kg / fs.density_kg_m3;
}

void build_barrier(Model& m, const scene::Scene& s) {
  const auto& b = *s.barrier;
  const double R = m.channel_radius_m;
  shell::ShellConfig c;
  c.mesh.shape = b.shape;
  c.mesh.half_disk_layout = b.mesh_layout;
  c.mesh.diameter_m = b.diameter_m.value_or(2 * R);
  c.mesh.width_m = b.width_m.value_or(1.0);
  c.mesh.height_m = b.height_m.value_or(1.0);
  m.node_spacing_m = b.node_spacing_m ? *b.node_spacing_m : m.entry->spacing_m;
  c.mesh.spacing_m = m.node_spacing_m;
  if (b.shape == "half_disk") c.mesh.origin_m = Vec3(m.barrier_x_m, 0.0, s.channel ? R : c.mesh.diameter_m / 2);
  else if (b.shape == "disk") c.mesh.origin_m = Vec3(m.barrier_x_m, 0.0, s.channel ? R : 0.0);
  else c.mesh.origin_m = Vec3(m.barrier_x_m, 0.0, c.mesh.height_m / 2);
  c.mesh.normal = Vec3::UnitX();
  c.mesh.up = Vec3::UnitZ();
  c.mesh.edge_curved = b.edge_curved;
  c.mesh.edge_straight = b.edge_straight;
  c.mesh.edge_bottom = b.edge_bottom;
  c.mesh.edge_top = b.edge_top;
  c.mesh.edge_left = b.edge_left;
  c.mesh.edge_right = b.edge_right;
  c.mesh.rim_band_width_m = b.rim_band_width_m.value_or(m.node_spacing_m);
  m.rim_band_width_m = c.mesh.rim_band_width_m;
  if (m.entry) {
    m.shell_thickness_m = m.entry->shell_thickness_m;
    m.shell_modulus_Pa = m.entry->shell_modulus_Pa();
    m.shell_density_kg_m3 = m.entry->shell_density_kg_m3();
    m.net_capacity_N_m = m.entry->net_capacity_N_m();
    m.rim_capacity_N = m.entry->rim_capacity_N();
  }
  if (b.thickness_m) m.shell_thickness_m = *b.thickness_m;
  if (b.youngs_modulus_Pa) m.shell_modulus_Pa = *b.youngs_modulus_Pa;
  if (b.density_kg_m3) m.shell_density_kg_m3 = *b.density_kg_m3;
  c.material.thickness_m = m.shell_thickness_m;
  c.material.E_Pa = m.shell_modulus_Pa;
  c.material.nu = b.poisson_ratio;
  c.material.density_kg_m3 = m.shell_density_kg_m3;
  c.material.rim_stiffening = b.rim_stiffening;
  c.material.mass_scale = s.numerics.barrier_mass_scale;
  if (b.damping_ratio > 0) {
    c.damping.model = "rayleigh";
    c.damping.damping_ratio = b.damping_ratio;
  }
  c.integrator.name = s.numerics.shell_integrator;
  m.rigid_barrier = b.model == "rigid";
  const shell::Mesh mesh = shell::build_mesh(c.mesh);
  m.barrier_tri = mesh.tri;
  m.barrier_rim = mesh.rim;
  m.barrier_fixed = mesh.fixed;
  if (m.rigid_barrier) {
    m.rigid_x = mesh.X_m, m.rigid_y = mesh.Y_m, m.rigid_z = mesh.Z_m;
  } else {
    m.shell = std::make_unique<shell::Shell>(c);
  }
}

}  // namespace

Model build_model(const scene::Scene& s, const scene::Catalog& catalog, int threads) {
  Model m;
  m.scene = s;
  m.threads = threads;
  // The shell and the fluid size their OpenMP regions from the runtime's thread count, the DEM
  // from its own config: the run's count is set here (and again in run()) so that a caller
  // asking for one thread gets one in every module, not only through the command line.
  if (threads > 0) omp_set_num_threads(threads);
  m.quality = quality_preset(s.numerics.quality);
  m.gravity_m_s2 = gravity_of(s);
  m.slope_deg = s.channel ? s.channel->slope_deg : 0.0;
  const double g = m.gravity_m_s2.norm();

  if (s.barrier && s.barrier->catalog_id) {
    const auto* e = catalog.find(*s.barrier->catalog_id);
    if (!e) throw InputError({InputIssue{s.source, "barrier.catalog_id", *s.barrier->catalog_id, "not in " + catalog.source()}});
    m.entry = *e;
  }
  // Channel and released block.
  if (s.channel) {
    m.channel_radius_m = s.channel->diameter_m / 2;
    const double R_rel = s.barrier ? s.barrier->release_distance_m : 10.0;
    m.channel_length_m = s.channel->length_m.value_or(22.0 + R_rel);
    const double V = s.fluid ? s.fluid->volume_m3 : 140.0;
    m.block_length_m = s.fluid ? s.fluid->block_length_m : 10.0;
    m.block_depth_m = scene::half_pipe_depth(m.channel_radius_m, V / m.block_length_m);
  }
  // Expected speed: the energy head of the released block over the release distance.
  const double head = m.block_depth_m + (s.barrier ? s.barrier->release_distance_m : 0.0) *
                                            std::sin(units::deg_to_rad(m.slope_deg));
  m.expected_speed_m_s = s.numerics.expected_speed_m_s.value_or(std::max(1.0, std::sqrt(2.0 * g * std::max(head, 0.1))));
  if (s.fluid) m.dx_m = s.numerics.dx_m.value_or(s.channel ? s.channel->diameter_m / m.quality.cells_across : 0.05);
  if (s.fluid && s.channel && s.fluid->initial == "channel_block") discretise_block(m, s.fluid->volume_m3);

  m.plan.push_back("quality " + m.quality.name + ", " + std::to_string(threads) + " thread(s)");
  m.plan.push_back(fmt("gravity (%.3f, %.3f, %.3f) m/s^2; expected speed %.2f m/s", m.gravity_m_s2.x(),
                       m.gravity_m_s2.y(), m.gravity_m_s2.z(), m.expected_speed_m_s));
  if (s.channel)
    m.plan.push_back(fmt("channel: half-pipe D = %.2f m, slope %.1f deg, length %.2f m; released block %.2f m long",
                         s.channel->diameter_m, m.slope_deg, m.channel_length_m, m.block_length_m) +
                     fmt(", %.3f m deep", m.block_depth_m));

  if (s.fluid) build_fluid(m, s);
  if (s.grains) build_grains(m, s);

  // Debris centre of mass and barrier position (SPEC Sec. 3: barrier at x_C + R).
  double mx = 0, mt = 0;
  if (m.fluid) mx += m.fluid_mass_kg * 0.5 * m.block_length_m, mt += m.fluid_mass_kg;
  if (m.grains) {
    const auto& G = m.grains->grains();
    for (size_t i = 0; i < G.size(); ++i) mx += G.m[i] * G.x[i].x(), mt += G.m[i];
  }
  m.debris_com_x_m = mt > 0 ? mx / mt : 0.0;
  if (s.barrier) {
    m.barrier_x_m = s.barrier->position_x_m.value_or(m.debris_com_x_m + s.barrier->release_distance_m);
    // The released debris must start clear of the net: its front (the block's downstream end, or
    // the farthest grain surface) at least two node spacings upstream of the barrier. Closer, the
    // net starts inside or against the debris and the impact is not the released-flow case the
    // analysis assumes (measured: R = 5 m put the net 0.3 m from the front, t_S = 0).
    double front = m.fluid ? m.block_length_m : 0.0;
    if (m.grains) {
      const auto& G = m.grains->grains();
      for (size_t i = 0; i < G.size(); ++i) front = std::max(front, G.x[i].x() + G.r[i]);
    }
    const double clearance =
        2.0 * (s.barrier->node_spacing_m ? *s.barrier->node_spacing_m : m.entry ? m.entry->spacing_m : 0.0);
    if ((m.fluid || m.grains) && m.barrier_x_m < front + clearance) {
      const bool given = s.barrier->position_x_m.has_value();
      const double need = given ? front + clearance : front + clearance - m.debris_com_x_m;
      throw InputError({InputIssue{
          s.source, given ? "barrier.position_x" : "barrier.release_distance",
          fmt("%g", given ? *s.barrier->position_x_m : s.barrier->release_distance_m),
          fmt("at least %.2f m: the released debris reaches x = %.2f m and the barrier must stand two node "
              "spacings (%.2f m) downstream of it", need, front, clearance)}});
    }
    build_barrier(m, s);
    m.plan.push_back(fmt("barrier at x = %.3f m (debris centre of mass %.3f m + R = %.2f m); node spacing %.3f m",
                         m.barrier_x_m, m.debris_com_x_m, s.barrier->release_distance_m, m.node_spacing_m));
  }
  if (m.grains && (m.shell || m.rigid_barrier)) {
    const auto& G = m.grains->grains();
    const dem::PairParams pp = m.grains->pair(0, 0, true);
    coupling::GrainNodeParams p;
    p.E_star_Pa = pp.E_star_Pa;
    p.G_star_Pa = pp.G_star_Pa;
    p.A_s = pp.A_s;
    p.mu = pp.mu;
    p.trap_release_m = s.barrier->trap_release_m.value_or(0.5 * m.node_spacing_m);
    double rmax = 0;
    for (double r : G.r) rmax = std::max(rmax, r);
    const int n_nodes = m.shell ? m.shell->n_nodes() : static_cast<int>(m.rigid_x.size());
    m.grain_node = std::make_unique<coupling::GrainNodeContact>(n_nodes, std::max(rmax, 1e-3), p);
  }
  if (m.grains && m.fluid) {
    coupling::FluidGrainParams p;
    p.drag_radius_cells = s.numerics.drag_radius_cells;
    p.tau_max = s.numerics.tau_max;
    p.drag_viscosity_Pa_s = s.fluid->viscosity_Pa_s;
    if (s.fluid->rheology == "bingham") p.drag_yield_stress_Pa = s.fluid->yield_stress_Pa;
    m.fluid_grain = std::make_unique<coupling::FluidGrainCoupling>(*m.fluid, p, m.gravity_m_s2);
  }

  // Time steps: the fluid step is the outer step; the DEM sub-steps inside it.
  m.dt_outer_s = m.fluid ? m.fluid->dt_s() : (m.grains ? std::min(1e-3, 50 * m.dt_dem_s) : 1e-3);
  if (m.grains) {
    m.n_sub = std::max(1, static_cast<int>(std::ceil(m.dt_outer_s / m.dt_dem_s - 1e-9)));
    m.dt_dem_s = m.dt_outer_s / m.n_sub;
  }
  m.plan.push_back(fmt("time step: outer %.4g s, DEM %.4g s x %.0f sub-steps", m.dt_outer_s, m.dt_dem_s, m.n_sub) +
                   (m.fluid ? " (outer = fluid step)" : " (no fluid: outer = 1 ms or 50 DEM steps)"));
  if (m.shell) {
    const double ms = s.numerics.barrier_mass_scale;
    double net_kg = 0;
    for (double mk : m.shell->physical_mass_kg()) net_kg += mk;
    m.plan.push_back(ms == 1.0 ? fmt("barrier node mass scaling: off (numerics.barrier_mass_scale = 1; net %.3g kg)", net_kg)
                               : fmt("barrier node mass scaling x%g on the nodes' inertia (net %.3g kg, inertial %.3g kg; "
                                     "its weight and reported kinetic energy from the physical mass): shell and "
                                     "grain-node stable steps x%.3g", ms, net_kg, ms * net_kg, std::sqrt(ms)));
  }
  if (m.shell && m.grains)
    m.plan.push_back("barrier: shell at rest until the first grain contact, then one shell step (" +
                     s.numerics.shell_integrator + ") per DEM sub-step with that sub-step's contact forces");
  for (const auto& line : m.plan) log::info("plan: ", line);
  return m;
}

}  // namespace bd::sim
