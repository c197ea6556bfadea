// Every scene key: type, unit, default, range, documentation and the Scene field it fills.
// This file is the single source of truth for the scene format (SPEC Sec. 5); docs/scene-format.md
// is generated from it. Defaults that the paper leaves open carry their reason in the doc text.
#include <type_traits>

#include "scene/schema.hpp"

namespace bd::scene {

namespace {

// Assign a converted Value to a Scene field of any supported type.
void assign(double& f, const Value& v) {
  f = std::holds_alternative<long>(v) ? static_cast<double>(std::get<long>(v)) : std::get<double>(v);
}
void assign(long& f, const Value& v) { f = std::get<long>(v); }
void assign(bool& f, const Value& v) { f = std::get<bool>(v); }
void assign(std::string& f, const Value& v) { f = std::get<std::string>(v); }
void assign(Vec3& f, const Value& v) { f = std::get<Vec3>(v); }
void assign(std::vector<double>& f, const Value& v) { f = std::get<std::vector<double>>(v); }
template <class T>
void assign(std::optional<T>& f, const Value& v) {
  T t{};
  assign(t, v);
  f = t;
}

}  // namespace

/// Fluent definition of one key (used only while building the schema).
class KeyBuilder {
 public:
  KeyBuilder(Schema& s, std::string path, Type type, std::string unit) : s_(s) {
    s_.keys_.push_back(KeySpec{});
    k().path = std::move(path);
    k().type = type;
    k().unit = std::move(unit);
  }
  KeyBuilder& def(Value v) { k().default_value = std::move(v); return *this; }
  KeyBuilder& derived(std::string note) { k().default_note = std::move(note); return *this; }
  KeyBuilder& required() { k().required = true; return *this; }
  KeyBuilder& gt(double x) { k().lo = x; k().lo_open = true; return *this; }
  KeyBuilder& ge(double x) { k().lo = x; k().lo_open = false; return *this; }
  KeyBuilder& lt(double x) { k().hi = x; k().hi_open = true; return *this; }
  KeyBuilder& le(double x) { k().hi = x; k().hi_open = false; return *this; }
  KeyBuilder& one_of(std::vector<std::string> c) { k().choices = std::move(c); return *this; }
  KeyBuilder& doc(std::string d) { k().doc = std::move(d); return *this; }
  KeyBuilder& set(std::function<void(Scene&, const Value&)> f) { k().set = std::move(f); return *this; }

 private:
  KeySpec& k() { return s_.keys_.back(); }
  Schema& s_;
};

// SET(expr): a setter writing the value into `s.expr` (the Scene field named in the key doc).
#define SET(expr) set([](Scene& s, const Value& v) { assign(s.expr, v); })

void define_scene_schema(Schema& S) {
  auto table = [&](std::string path, std::string doc, bool array, bool always,
                   std::function<void(Scene&)> create) {
    S.tables_.push_back(TableSpec{std::move(path), std::move(doc), array, always, std::move(create)});
  };
  auto key = [&](std::string path, Type t, std::string unit = "") {
    return KeyBuilder(S, std::move(path), t, std::move(unit));
  };
  using T = Type;

  key("title", T::string).def(std::string("")).doc("Free text shown in the report.").SET(title);

  // ---------------------------------------------------------------- channel
  table("channel", "The half-pipe chute (SPEC Sec. 3). Axis along +x at (y = 0, z = R), bottom at "
        "z = 0; the computational frame is aligned with the channel and gravity is tilted by the slope.",
        false, false, [](Scene& s) { s.channel.emplace(); });
  key("channel.shape", T::string).def(std::string("half_pipe")).one_of({"half_pipe"})
      .doc("Cross-section: a semicircle of the given diameter.").SET(channel->shape);
  key("channel.diameter", T::real, "m").def(8.0).gt(0).le(100)
      .doc("Channel width W (paper Sec. 4: 8 m).").SET(channel->diameter_m);
  key("channel.slope", T::real, "deg").def(15.0).ge(0).lt(90)
      .doc("Inclination; gravity is g (sin a, 0, -cos a) in the channel frame (paper: 15 deg).")
      .SET(channel->slope_deg);
  key("channel.length", T::real, "m").gt(0).le(1000)
      .derived("22 m + barrier.release_distance (paper Sec. 4)")
      .doc("Channel length from the closed upstream end.").SET(channel->length_m);
  key("channel.upstream_end", T::string).def(std::string("closed")).one_of({"closed", "open"})
      .doc("Upstream end at x = 0.").SET(channel->upstream_end);
  key("channel.downstream_end", T::string).def(std::string("open")).one_of({"open", "closed"})
      .doc("Downstream end; material leaving an open end is removed and counted.")
      .SET(channel->downstream_end);

  // ---------------------------------------------------------------- walls
  table("walls", "Rigid walls other than the channel: planes and boxes.", false, false,
        [](Scene& s) { s.walls.emplace(); });
  table("walls.plane[]", "An infinite plane; material is on the side the normal points to.", true,
        false, [](Scene& s) { if (!s.walls) s.walls.emplace(); s.walls->planes.emplace_back(); });
  key("walls.plane[].point", T::vec3, "m").required().doc("A point on the plane.")
      .SET(walls->planes.back().point_m);
  key("walls.plane[].normal", T::vec3).required().doc("Normal towards the material (normalised).")
      .SET(walls->planes.back().normal);
  table("walls.box[]", "An axis-aligned box that contains the material (six inward walls).", true,
        false, [](Scene& s) { if (!s.walls) s.walls.emplace(); s.walls->boxes.emplace_back(); });
  key("walls.box[].min", T::vec3, "m").required().doc("Lower corner.").SET(walls->boxes.back().min_m);
  key("walls.box[].max", T::vec3, "m").required().doc("Upper corner.").SET(walls->boxes.back().max_m);

  // ---------------------------------------------------------------- fluid
  table("fluid", "The fluid phase: free-surface LBM with Bingham or Newtonian rheology (paper "
        "Eq. 2.1-2.4, 4.1). Fluid passes through the barrier (no fluid-shell coupling, as in the paper).",
        false, false, [](Scene& s) { s.fluid.emplace(); });
  key("fluid.rheology", T::string).def(std::string("bingham")).one_of({"bingham", "newtonian"})
      .doc("Constitutive law.").SET(fluid->rheology);
  key("fluid.closure", T::string).def(std::string("capped")).one_of({"capped", "exact"})
      .doc("Bingham closure: the paper's capped apparent viscosity (shear rate of the previous "
           "step), or the exact local closure (yielded shear rate in closed form from |sigma| - "
           "sigma_y, no lag; the plug relaxes with the capped viscosity).").SET(fluid->closure);
  key("fluid.viscosity_cap", T::real).def(1000.0).ge(1).le(1e7)
      .doc("Largest apparent viscosity as a multiple of the plastic viscosity (the plug); the "
           "relaxation time is also bounded by numerics.tau_max.").SET(fluid->viscosity_cap);
  key("fluid.density", T::real, "kg/m^3").def(1500.0).gt(0).le(5000)
      .doc("Fluid density rho_f (paper Sec. 4: 1500).").SET(fluid->density_kg_m3);
  key("fluid.viscosity", T::real, "Pa s").def(50.0).gt(0).le(1e5)
      .doc("Plastic viscosity mu_pl for Bingham, dynamic viscosity for Newtonian (paper: 50).")
      .SET(fluid->viscosity_Pa_s);
  key("fluid.yield_stress", T::real, "Pa").def(500.0).ge(0).le(1e5)
      .doc("Bingham yield stress sigma_y (paper: 500). Ignored for Newtonian.")
      .SET(fluid->yield_stress_Pa);
  key("fluid.initial", T::string).def(std::string("channel_block")).one_of({"channel_block", "boxes"})
      .doc("channel_block: a block against the closed upstream end, filled to the depth that "
           "holds fluid.volume; boxes: the [[fluid.region]] boxes.").SET(fluid->initial);
  key("fluid.volume", T::real, "m^3").def(140.0).gt(0).le(1e5)
      .doc("Fluid volume of the channel block (SPEC Sec. 3: 140).").SET(fluid->volume_m3);
  key("fluid.block_length", T::real, "m").def(10.0).gt(0).le(500)
      .doc("Length of the released block along the channel (SPEC Sec. 3: 10).")
      .SET(fluid->block_length_m);
  table("fluid.region[]", "An initial fluid box (fluid.initial = \"boxes\").", true, false,
        [](Scene& s) { if (!s.fluid) s.fluid.emplace(); s.fluid->regions.emplace_back(); });
  key("fluid.region[].min", T::vec3, "m").required().doc("Lower corner.").SET(fluid->regions.back().min_m);
  key("fluid.region[].max", T::vec3, "m").required().doc("Upper corner.").SET(fluid->regions.back().max_m);

  // ---------------------------------------------------------------- grains
  table("grains", "DEM spheres (paper Eq. 2.5-2.7): Hertz-Brilliantov normal force, viscous "
        "Coulomb-limited tangential force, optional tangential spring.", false, false,
        [](Scene& s) { s.grains.emplace(); });
  key("grains.count", T::integer).def(1300L).ge(0).le(10000000)
      .doc("Number of grains (SPEC Sec. 3: 1300).").SET(grains->count);
  key("grains.radius_min", T::real, "m").def(0.10).gt(0).le(10)
      .doc("Smallest radius of the uniform radius distribution.").SET(grains->radius_min_m);
  key("grains.radius_max", T::real, "m").def(0.25).gt(0).le(10)
      .doc("Largest radius of the uniform radius distribution.").SET(grains->radius_max_m);
  key("grains.density", T::real, "kg/m^3").def(3500.0).gt(0).le(20000)
      .doc("Grain density rho_g (SPEC Sec. 3: 3500).").SET(grains->density_kg_m3);
  key("grains.youngs_modulus", T::real, "Pa").def(2.0e9).gt(0).le(1e12)
      .doc("Grain Young's modulus E_g (left open by the paper). 2 GPa keeps the Hertz overlap of "
           "two 0.10 m grains meeting at 8 m/s below 5 % of the radius; the run reports the "
           "largest overlap seen.").SET(grains->youngs_modulus_Pa);
  key("grains.poisson_ratio", T::real).def(0.3).ge(0).lt(0.5)
      .doc("Grain Poisson ratio nu_g.").SET(grains->poisson_ratio);
  key("grains.restitution", T::real).def(0.5).gt(0).le(1)
      .doc("Normal restitution at grains.restitution_speed, from which the Brilliantov damping A "
           "is derived (illustrative value for wet rock).").SET(grains->restitution);
  key("grains.restitution_speed", T::real, "m/s").def(1.0).gt(0).le(100)
      .doc("Impact speed at which grains.restitution holds (restitution of viscoelastic "
           "spheres depends on speed).").SET(grains->restitution_speed_m_s);
  key("grains.damping_A", T::real, "s").ge(0).le(1).derived("from grains.restitution")
      .doc("Brilliantov damping constant A of Eq. 2.6; overrides the restitution when given.")
      .SET(grains->damping_A_s);
  key("grains.friction", T::real).def(0.5).ge(0).le(10)
      .doc("Coulomb friction coefficient tan(psi) of Eq. 2.7.").SET(grains->friction);
  key("grains.tangential_damping", T::real, "N s/m").ge(0)
      .derived("critical damping of the smallest grain's tangential spring")
      .doc("Shear damping gamma of Eq. 2.7.").SET(grains->tangential_damping_N_s_m);
  key("grains.tangential_spring", T::boolean).def(true)
      .doc("Add a tangential spring with Coulomb limit (static friction; needed for piles at rest).")
      .SET(grains->tangential_spring);
  key("grains.placement", T::string).def(std::string("with_fluid")).one_of({"with_fluid", "box"})
      .doc("with_fluid: random in the released block (or the channel block region when there is "
           "no fluid); box: random in grains.region_min..region_max.").SET(grains->placement);
  key("grains.front_enrichment", T::real).def(0.5).ge(0).le(10)
      .doc("Grain-number gradient towards the flow front: the placement density grows linearly "
           "along +x as 1 + 2 f s, s from 0 at the back to 1 at the front (0: uniform; 0.5: twice "
           "as dense at the front; SPEC Sec. 3: front enriched).").SET(grains->front_enrichment);
  key("grains.region_min", T::vec3, "m").derived("placement = box only")
      .doc("Lower corner of the placement box.").SET(grains->region_min_m);
  key("grains.region_max", T::vec3, "m").derived("placement = box only")
      .doc("Upper corner of the placement box.").SET(grains->region_max_m);
  key("grains.velocity", T::vec3, "m/s").def(Vec3{0, 0, 0}).ge(-1000).le(1000)
      .doc("Initial velocity of every grain.").SET(grains->velocity_m_s);
  key("grains.seed", T::integer).def(1L).ge(0)
      .doc("Random seed of the placement (same seed, same grains).").SET(grains->seed);

  // ---------------------------------------------------------------- barrier
  table("barrier", "The flexible barrier: a Kirchhoff-Love shell on Loop subdivision surfaces "
        "(paper Eq. 2.8-2.16), equivalent to a cable net (Eq. 4.2). Give a catalog id, or the three "
        "explicit shell values thickness, youngs_modulus and density.", false, false,
        [](Scene& s) { s.barrier.emplace(); });
  key("barrier.model", T::string).def(std::string("shell")).one_of({"shell", "rigid"})
      .doc("shell: flexible FEM barrier; rigid: an immovable wall of the same shape.")
      .SET(barrier->model);
  key("barrier.catalog_id", T::string).derived("explicit shell data instead")
      .doc("Entry of catalogs/barriers.toml; the equivalent shell is derived from its cable data.")
      .SET(barrier->catalog_id);
  key("barrier.thickness", T::real, "m").gt(0).le(1).derived("from the catalog entry")
      .doc("Shell thickness h_s.").SET(barrier->thickness_m);
  key("barrier.youngs_modulus", T::real, "Pa").gt(0).le(1e12).derived("from the catalog entry")
      .doc("Shell Young's modulus E_s (Eq. 4.2 from the net).").SET(barrier->youngs_modulus_Pa);
  key("barrier.density", T::real, "kg/m^3").gt(0).le(1e5).derived("from the catalog entry")
      .doc("Shell density: the net's mass per area over h_s.").SET(barrier->density_kg_m3);
  key("barrier.poisson_ratio", T::real).def(0.3).ge(0).lt(0.5)
      .doc("Shell Poisson ratio nu_s (left open by the paper; 0.3 as for steel).")
      .SET(barrier->poisson_ratio);
  key("barrier.shape", T::string).def(std::string("half_disk")).one_of({"half_disk", "disk", "rectangle"})
      .doc("half_disk spans the half-pipe cross-section (paper Fig. 4).").SET(barrier->shape);
  key("barrier.mesh_layout", T::string).def(std::string("hex")).one_of({"hex", "coons"})
      .doc("Triangulation of a half_disk: hex (the lower half of a disk's hexagonal lattice, every "
           "free-edge node regular) or coons (a square lattice mapped as a Coons patch; its lattice corner "
           "mid straight edge squeezes two elements and sets a 4x smaller explicit step, docs/shell.md).")
      .SET(barrier->mesh_layout);
  key("barrier.diameter", T::real, "m").gt(0).le(100).derived("channel.diameter")
      .doc("Diameter of a disk or half-disk barrier.").SET(barrier->diameter_m);
  key("barrier.width", T::real, "m").gt(0).le(100).derived("rectangle only")
      .doc("Width of a rectangular barrier (along y).").SET(barrier->width_m);
  key("barrier.height", T::real, "m").gt(0).le(100).derived("rectangle only")
      .doc("Height of a rectangular barrier (along z).").SET(barrier->height_m);
  key("barrier.node_spacing", T::real, "m").gt(0).le(10).derived("the net opening (catalog spacing)")
      .doc("Target FEM node spacing; also the contact-point spacing, so grains smaller than it "
           "can pass (paper Sec. 3.2).").SET(barrier->node_spacing_m);
  key("barrier.release_distance", T::real, "m").def(10.0).gt(0).le(500)
      .doc("Distance R along the axis from the debris centre of mass to the barrier (paper: 10-20). "
           "The released debris front must end two node spacings upstream of the barrier (about 5.8 m "
           "in the standard case), else the run is refused.")
      .SET(barrier->release_distance_m);
  key("barrier.position_x", T::real, "m").ge(0).derived("debris centre of mass + release_distance")
      .doc("Absolute barrier position along the channel axis.").SET(barrier->position_x_m);
  key("barrier.rim_band_width", T::real, "m").gt(0).le(10).derived("one node spacing")
      .doc("Width of the stiffened band along the free top edge (paper Fig. 4).")
      .SET(barrier->rim_band_width_m);
  key("barrier.rim_stiffening", T::real).def(10.0).ge(1).le(1000)
      .doc("Stiffness factor of the rim band (paper Sec. 4: up to 10x).").SET(barrier->rim_stiffening);
  const std::vector<std::string> edge = {"pinned", "clamped", "free"};
  key("barrier.edge_curved", T::string).def(std::string("pinned")).one_of(edge)
      .doc("Arc of a disk or half-disk (paper: pinned).").SET(barrier->edge_curved);
  key("barrier.edge_straight", T::string).def(std::string("free")).one_of(edge)
      .doc("Straight top edge of a half-disk (paper: free).").SET(barrier->edge_straight);
  key("barrier.edge_bottom", T::string).def(std::string("pinned")).one_of(edge)
      .doc("Rectangle bottom edge.").SET(barrier->edge_bottom);
  key("barrier.edge_top", T::string).def(std::string("free")).one_of(edge)
      .doc("Rectangle top edge.").SET(barrier->edge_top);
  key("barrier.edge_left", T::string).def(std::string("pinned")).one_of(edge)
      .doc("Rectangle left edge (y min).").SET(barrier->edge_left);
  key("barrier.edge_right", T::string).def(std::string("pinned")).one_of(edge)
      .doc("Rectangle right edge (y max).").SET(barrier->edge_right);
  key("barrier.trap_release", T::real, "m").gt(0).le(10).derived("half the node spacing")
      .doc("Elongation at which the tangential trapping spring of a grain-node contact is released "
           "(paper Eq. 3.6-3.7; the paper leaves the value open).").SET(barrier->trap_release_m);
  key("barrier.damping_ratio", T::real).def(0.0).ge(0).le(1)
      .doc("Rayleigh mass-proportional damping as a ratio of critical at the first mode (0: none).")
      .SET(barrier->damping_ratio);
  key("barrier.partial_factor", T::real).ge(1).le(10).derived("from the catalog entry")
      .doc("Partial factor on the cable resistance used by the verdict.").SET(barrier->partial_factor);

  // ---------------------------------------------------------------- loads
  table("loads", "Gravity and external loads on the barrier.", false, true,
        [](Scene&) {});
  key("loads.gravity", T::real, "m/s^2").def(9.81).ge(0).le(100)
      .doc("Magnitude of gravity, tilted by channel.slope.").SET(loads.gravity_m_s2);
  key("loads.gravity_vector", T::vec3, "m/s^2").ge(-100).le(100).derived("loads.gravity and channel.slope")
      .doc("Explicit gravity vector in the computational frame.").SET(loads.gravity_vector_m_s2);
  key("loads.pressure", T::real, "Pa").def(0.0).ge(-1e8).le(1e8)
      .doc("Uniform pressure on the barrier along its reference normal (+x).").SET(loads.pressure_Pa);
  key("loads.point_force", T::vec3, "N").def(Vec3{0, 0, 0}).ge(-1e9).le(1e9)
      .doc("Force on the barrier node nearest its centre.").SET(loads.point_force_N);
  key("loads.ramp_time", T::real, "s").def(0.0).ge(0).le(1e3)
      .doc("Barrier loads rise linearly over this time (0: applied at once).").SET(loads.ramp_time_s);

  // ---------------------------------------------------------------- numerics
  table("numerics", "Resolution and numerical choices. numerics.quality fills every value that is "
        "not given; the chosen values are printed at the start of a run.", false, true,
        [](Scene&) {});
  key("numerics.quality", T::string).def(std::string("standard")).one_of({"draft", "standard", "fine"})
      .doc("Preset of dx, node spacing and time-step factors (docs/quality.md).").SET(numerics.quality);
  key("numerics.dx", T::real, "m").gt(0).le(10).derived("numerics.quality")
      .doc("Lattice spacing of the fluid.").SET(numerics.dx_m);
  key("numerics.lattice", T::string).def(std::string("D3Q19")).one_of({"D3Q19", "D3Q27"})
      .doc("Velocity set.").SET(numerics.lattice);
  key("numerics.collision", T::string).def(std::string("trt")).one_of({"trt", "bgk"})
      .doc("Collision operator; TRT is the stable choice near tau = 1/2.").SET(numerics.collision);
  key("numerics.trt_magic", T::real).def(0.25).gt(0).le(1)
      .doc("TRT magic parameter Lambda (3/16 exact walls for Poiseuille, 1/4 stability).")
      .SET(numerics.trt_magic);
  key("numerics.precision", T::string).def(std::string("float")).one_of({"float", "double"})
      .doc("Storage precision of the populations (float stores f - w rho0).").SET(numerics.precision);
  key("numerics.tau_max", T::real).def(1.0).gt(0.5).le(100)
      .doc("Upper bound of the relaxation time; caps the apparent Bingham viscosity (the paper "
           "authors' band is [0.5001, 1]).").SET(numerics.tau_max);
  key("numerics.mach_max", T::real).def(0.17).gt(0).le(0.3)
      .doc("Largest lattice Mach number u/c_s allowed at numerics.expected_speed; sets dt "
           "(0.17: a lattice speed of 0.1, the usual LBM bound).")
      .SET(numerics.mach_max);
  key("numerics.expected_speed", T::real, "m/s").gt(0).le(1000)
      .derived("sqrt(2 g H) of the released block")
      .doc("Largest expected flow speed, used for the LBM time step and the DEM contact time.")
      .SET(numerics.expected_speed_m_s);
  key("numerics.dem_integrator", T::string).def(std::string("gear")).one_of({"gear", "verlet"})
      .doc("Grain integrator: Gear predictor-corrector (paper) or velocity Verlet.")
      .SET(numerics.dem_integrator);
  key("numerics.dem_dt", T::real, "s").gt(0).le(1).derived("dem_dt_factor x min(Hertz contact time, Rayleigh time)")
      .doc("DEM time step.").SET(numerics.dem_dt_s);
  key("numerics.dem_dt_factor", T::real).gt(0).le(0.5).derived("numerics.quality")
      .doc("DEM step as a fraction of the Hertz contact time at the expected speed (also bounded "
           "by the Rayleigh step).").SET(numerics.dem_dt_factor);
  key("numerics.shell_integrator", T::string).def(std::string("auto"))
      .one_of({"auto", "central_difference", "generalized_alpha", "newmark"})
      .doc("Shell time integration: auto (explicit while it needs few "
           "sub-steps per coupled step, implicit generalised-alpha otherwise; docs/shell.md), "
           "central_difference (explicit, automatic sub-steps), generalized_alpha (implicit, damps "
           "unresolved high modes) or newmark (implicit average acceleration).").SET(numerics.shell_integrator);
  key("numerics.barrier_mass_scale", T::real).def(1.0).ge(1).le(1e4)
      .doc("Node mass scaling of the barrier: factor s on the shell's lumped nodal masses as they enter "
           "inertia (shell steps, stable-step estimate, grain-node contacts); the net's weight and the "
           "reported kinetic energy keep the physical mass. Raises the shell's explicit step and each "
           "grain-node contact's stable step by sqrt(s), so the contact sub-cycle takes fewer steps; "
           "the net weighs ~1e-5 of the debris, so its inertia hardly enters the loads. 1: off. "
           "Measured effect on the results: docs/quality.md, \"Node mass scaling\".")
      .SET(numerics.barrier_mass_scale);
  key("numerics.subgrid_cs", T::real).def(-1.0).ge(-1).le(1)
      .doc("Smagorinsky constant C_s of the fluid's subgrid viscosity (C_s dx)^2 |S|; interface "
           "cells take 3 C_s. -1: auto, 0.1 where the free-surface fluid's tau - 1/2 is below 0.01 "
           "and off otherwise (docs/lbm.md); 0: off; > 0: this C_s at every resolution, e.g. to "
           "keep the model fixed along a dx ladder (docs/quality.md).")
      .SET(numerics.subgrid_cs);
  key("numerics.end_time", T::real, "s").def(20.0).gt(0).le(1e4)
      .doc("Cap on simulated time (SPEC Sec. 3: 20 s).").SET(numerics.end_time_s);
  key("numerics.early_stop", T::boolean).def(true)
      .doc("Stop once barrier force and kinetic energy have settled (rule printed).")
      .SET(numerics.early_stop);
  key("numerics.settle_window", T::real, "s").def(2.0).gt(0).le(100)
      .doc("Window over which settling is judged.").SET(numerics.settle_window_s);
  key("numerics.settle_tolerance", T::real).def(0.02).gt(0).le(1)
      .doc("Relative change of force and kinetic energy over the window that counts as settled.")
      .SET(numerics.settle_tolerance);
  key("numerics.drag_radius_cells", T::real).def(1.5).ge(0).le(10)
      .doc("Grains with radius below this many lattice cells use drag-law coupling instead of "
           "the immersed boundary (SPEC Sec. 2).").SET(numerics.drag_radius_cells);
  key("numerics.threads", T::integer).def(0L).ge(0).le(1024)
      .doc("OpenMP threads (0: all cores).").SET(numerics.threads);

  // ---------------------------------------------------------------- probes
  table("probe[]", "A named gauge recorded every output interval.", true, false,
        [](Scene& s) { s.probes.emplace_back(); });
  key("probe[].name", T::string).required().doc("Name used in forces.csv and summary.json.")
      .SET(probes.back().name);
  key("probe[].kind", T::string).required()
      .one_of({"front", "section", "grain", "barrier_node", "barrier_force"})
      .doc("front: fluid front position along axis; section: flow depth and mean velocity at "
           "position; grain: velocity of grain index; barrier_node: displacement of the node "
           "nearest point; barrier_force: total grain force on the barrier.")
      .SET(probes.back().kind);
  key("probe[].axis", T::string).def(std::string("x")).one_of({"x", "y", "z"})
      .doc("Axis of a front probe.").SET(probes.back().axis);
  key("probe[].position", T::real, "m").def(0.0).ge(-1e4).le(1e4)
      .doc("Section position along the channel axis.").SET(probes.back().position_m);
  key("probe[].index", T::integer).def(0L).ge(0).doc("Grain index, in the order the grains were generated (that of the grain snapshots).").SET(probes.back().index);
  key("probe[].point", T::vec3, "m").def(Vec3{0, 0, 0}).ge(-1e4).le(1e4)
      .doc("Point for a barrier_node probe.").SET(probes.back().point_m);

  // ---------------------------------------------------------------- output
  table("output", "What a run writes besides summary.json and forces.csv.", false, true, [](Scene&) {});
  key("output.interval", T::real, "s").def(0.02).gt(0).le(100)
      .doc("Sampling interval of time series and probes.").SET(output.interval_s);
  key("output.snapshots", T::real_list, "s").def(std::vector<double>{}).ge(0)
      .doc("Times of field snapshots (empty: before, during and after impact).")
      .SET(output.snapshot_times_s);
  key("output.force_smoothing", T::real, "s").def(0.1).ge(0).le(100)
      .doc("Period at which the smoothing spline of F(t) passes half the power (0: no smoothing); "
           "see docs/force-analysis.md.").SET(output.force_smoothing_s);
  key("output.vtk", T::boolean).def(true).doc("Write vtk/ (ParaView).").SET(output.vtk);
  key("output.hdf5", T::boolean).def(true).doc("Write result.h5.").SET(output.hdf5);
  key("output.render", T::boolean).def(true).doc("Write images/.").SET(output.render);
  key("output.report", T::boolean).def(true).doc("Write report.pdf and report.html.").SET(output.report);
}

#undef SET

Schema::Schema() { define_scene_schema(*this); }

}  // namespace bd::scene
