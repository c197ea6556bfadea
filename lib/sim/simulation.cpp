#include "sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <exception>
#include <limits>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/timer.hpp"
#include "coupling/fluid_grain.hpp"
#include "coupling/grain_node.hpp"
#include "dem/system.hpp"
#include "lbm/solver.hpp"
#include "shell/shell.hpp"
#include "sim/force_analysis.hpp"
#include "sim/probes.hpp"

namespace bd::sim {

namespace {

/// Working state of the loop (allocated once).
struct State {
  std::vector<Vec3> Ff, Tf;                 // fluid force/torque on each grain, held over an outer step
  long dem_steps_since_sort = 0;            // DEM steps since the grains were last renumbered
  std::vector<double> nfx, nfy, nfz;        // grain forces on barrier nodes, summed over sub-steps
  std::vector<double> nx, ny, nz;           // barrier node normals
  Vec3 impulse = Vec3::Zero();              // grain -> barrier impulse since the last sample
  double impulse_normal = 0, impulse_t = 0;  // normal impulse, time it covers
  double max_overlap_barrier = 0;
  double t = 0;
  int point_node = -1;
  bool point_node_loaded = false;           // the scene puts a point force on point_node
  bool barrier_in_contact = false;          // grains have touched the shell: contact sub-cycled from now on
  bool concurrent = false;                  // the sub-cycle and the DEM's forces on one thread each
  std::vector<Vec3> hx, hv, hw;             // grain x, v, w held for the concurrent sub-cycle
  int shell_steps_per_dem = 1;              // shell steps per DEM step once in contact (the last plan)
  int shell_steps_max = 0;                  // largest plan so far
  double h_contact = std::numeric_limits<double>::infinity();  // contacts' stable step, last DEM step
  double omega2_contact = 0;                // largest contact omega^2 added to a node, last DEM step
};

int n_barrier_nodes(const Model& m) {
  return m.shell ? m.shell->n_nodes() : static_cast<int>(m.rigid_x.size());
}

coupling::NodeView barrier_nodes(Model& m, State& s) {
  coupling::NodeView v;
  v.n = n_barrier_nodes(m);
  if (m.shell) {
    auto& sh = *m.shell;
    v.x = sh.x_m.data(), v.y = sh.y_m.data(), v.z = sh.z_m.data();
    // The velocity over the last shell step, (x_{n+1} - x_n)/dt, not the end-of-step velocity:
    // the contact's dashpot and trapping-spring increment then see the velocity consistent with
    // the positions, and the explicit limit 2 (sqrt(1 + zeta^2) - zeta)/omega that
    // plan_shell_steps assumes holds (on the end-of-step velocity a critically damped contact is
    // unstable from omega h = 0.48; docs/shell.md, "Contact forces in the explicit step").
    v.vx = sh.vhx_m_s.data(), v.vy = sh.vhy_m_s.data(), v.vz = sh.vhz_m_s.data();
    v.m = sh.mass_kg().data();
  } else {
    v.x = m.rigid_x.data(), v.y = m.rigid_y.data(), v.z = m.rigid_z.data();
  }
  coupling::node_normals(v.n, v.x, v.y, v.z, m.barrier_tri, s.nx.data(), s.ny.data(), s.nz.data());
  v.nx = s.nx.data(), v.ny = s.ny.data(), v.nz = s.nz.data();
  return v;
}

// Loads on the shell for its next step: the grain forces summed in nf* divided by `per`
// (the number of sub-steps they were summed over), plus the scene's pressure and point force
// (ramped). Clears the sums.
void load_barrier(Model& m, State& s, int per) {
  auto& sh = *m.shell;
  const int n = sh.n_nodes();
  const double inv = 1.0 / per;
  for (int i = 0; i < n; ++i) {
    sh.fx_ext_N[i] = s.nfx[i] * inv, sh.fy_ext_N[i] = s.nfy[i] * inv, sh.fz_ext_N[i] = s.nfz[i] * inv;
    s.nfx[i] = s.nfy[i] = s.nfz[i] = 0.0;
  }
  const auto& L = m.scene.loads;
  const double ramp = L.ramp_time_s > 0 ? std::min(1.0, s.t / L.ramp_time_s) : 1.0;
  if (L.pressure_Pa != 0) sh.add_pressure_forces(ramp * L.pressure_Pa, sh.fx_ext_N.data(), sh.fy_ext_N.data(), sh.fz_ext_N.data());
  if (s.point_node >= 0) {
    sh.fx_ext_N[s.point_node] += ramp * L.point_force_N[0];
    sh.fy_ext_N[s.point_node] += ramp * L.point_force_N[1];
    sh.fz_ext_N[s.point_node] += ramp * L.point_force_N[2];
  }
}

// The external forces of a DEM step start from the fluid's (held over the fluid step), or from
// zero: grains [b, e).
void start_external_forces(Model& m, State& s, bool fluid_held, std::size_t b, std::size_t e) {
  auto& G = m.grains->grains();
  for (std::size_t i = b; i < e; ++i) {
    G.f_ext[i] = fluid_held ? s.Ff[i] : Vec3::Zero();
    G.t_ext[i] = fluid_held ? s.Tf[i] : Vec3::Zero();
  }
}

// The barrier's part of one DEM step: the grain-node contacts evaluated at the barrier nodes as
// they are, with `shell_steps` > 0 sub-cycled: evaluated and the shell stepped `shell_steps` times
// within the DEM step (grains held at the state `g` shows), each evaluation adding its forces
// into g's f_ext / t_ext (contact_mean() then makes that the mean). Reads no grain array other
// than through `g`. The node normals (`nodes`) are refreshed by the caller. `searched`: the caller
// has brought the candidates up to date for this DEM step (GrainNodeContact::update_candidates)
// and `g` holds only theirs. Returns true when any grain touched the barrier.
bool barrier_contacts(Model& m, State& s, const coupling::NodeView& nodes, const coupling::GrainView& g,
                      int shell_steps, bool searched = false) {
  ScopedTimer tm("coupling.grain_barrier");
  bool touched = false;
  const int n = std::max(1, shell_steps);
  const double h = m.dt_dem_s / n;
  double h_contact = std::numeric_limits<double>::infinity(), omega2 = 0;
  for (int j = 0; j < n; ++j) {
    // The grains are held over the sub-cycle: the contact keeps its candidate pairs after the
    // first sub-step (grain_node.hpp).
    const auto tot =
        m.grain_node->apply(g, nodes, h, s.nfx.data(), s.nfy.data(), s.nfz.data(), j == 0 && !searched, !searched);
    h_contact = std::min(h_contact, tot.stable_dt_s);
    omega2 = std::max(omega2, tot.omega2_node_max);
    s.impulse += h * tot.force_on_barrier_N;
    s.impulse_normal += h * tot.normal_force_N;
    s.max_overlap_barrier = std::max(s.max_overlap_barrier, tot.max_overlap_over_radius);
    touched |= tot.force_on_barrier_N.squaredNorm() > 0;
    if (shell_steps > 0) {
      load_barrier(m, s, 1);
      { ScopedTimer ts("shell"); m.shell->advance(h); }
      // The view points into the shell's arrays, so it follows the nodes; the node normals
      // (only for the normal component of the barrier force) are refreshed once per DEM step.
    }
  }
  s.h_contact = h_contact, s.omega2_contact = omega2;
  return touched;
}

// After a sub-cycle of n > 1 evaluations: the grains get the mean contact force (the part of
// f_ext / t_ext beyond the fluid's).
void contact_mean(Model& m, State& s, int shell_steps, bool fluid_held, std::size_t begin = 0,
                  std::size_t end = std::numeric_limits<std::size_t>::max()) {
  const int n = std::max(1, shell_steps);
  if (n == 1) return;
  auto& G = m.grains->grains();
  end = std::min(end, G.size());
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 fa = fluid_held ? s.Ff[i] : Vec3::Zero(), ta = fluid_held ? s.Tf[i] : Vec3::Zero();
    G.f_ext[i] = fa + (G.f_ext[i] - fa) / n;
    G.t_ext[i] = ta + (G.t_ext[i] - ta) / n;
  }
}

// One DEM sub-step: fluid forces held, barrier contacts at the barrier nodes as they are (and
// the barrier's sub-cycle when `shell_steps` > 0, see barrier_contacts). Returns true when any
// grain touched the barrier.
//
// With s.concurrent the barrier's sub-cycle and the DEM's own forces run at the same time, one
// thread each, and every number is the one of the sequential order with a one-thread DEM:
// - the DEM's thread brings the grain-node candidates up to date for this step (searched again
//   when grains and nodes have travelled half the contact skin), starts the external forces of
//   the grains that hold them and copies their x, v and w (an index range: the grains are in
//   spatial order) into held arrays, which the sub-cycle reads while the predictor overwrites
//   the live ones;
// - then the sub-cycle adds its contact forces into f_ext / t_ext of those grains, while the
//   DEM's begin_step() predicts and evaluates the grain-grain and grain-wall forces (it reads no
//   f_ext / t_ext), then starts the external forces of every grain outside the range and
//   finishes them;
// - then the DEM's thread finishes the grains in the range.
// The grain arrays stay with the DEM's thread and only the lines of the grains at the net cross
// between the cores: with the copies and the whole finish on the barrier's thread they cost about
// 30 us per DEM step (measured, draft case), and a finish after the sub-cycle for every grain
// kept about 35 us per step on the critical path.
bool grains_substep(Model& m, State& s, coupling::NodeView& nodes, int shell_steps) {
  auto& G = m.grains->grains();
  const bool fluid_held = s.Ff.size() == G.size();
  bool touched = false;
  if (!(s.concurrent && m.grain_node && shell_steps > 0)) {
    start_external_forces(m, s, fluid_held, 0, G.size());
    if (m.grain_node) {
      if (shell_steps > 0) nodes = barrier_nodes(m, s);  // normals of the moving net
      touched = barrier_contacts(m, s, nodes, coupling::GrainView::of(G), shell_steps);
      contact_mean(m, s, shell_steps, fluid_held);
    }
    ScopedTimer tm("dem");
    m.grains->step(m.dt_dem_s);
  } else {
    ScopedTimer tc("coupling.concurrent");
    coupling::GrainView held = coupling::GrainView::of(G);
    held.x = s.hx.data(), held.v = s.hv.data(), held.w = s.hw.data();  // sized at the switch
    std::array<int, 2> range{0, 0};
    // The search reads the node positions only; the barrier's thread meanwhile rewrites `nodes`
    // and the normals it points to (same pointers), so the search gets its own copy of the view.
    const coupling::NodeView search_view = nodes;
    std::exception_ptr err[2];
    auto guarded = [&err](int k, auto&& f) {
      try {
        f();
      } catch (...) {
        if (!err[k]) err[k] = std::current_exception();
      }
    };
#pragma omp parallel num_threads(2)
    {
      omp_set_num_threads(1);  // this thread's nested regions (the shell's, the DEM's): one thread
      const int tid = omp_get_thread_num();
      const bool solo = omp_get_num_threads() == 1;  // a runtime that grants one thread: all in turn
      const bool grains_here = tid == 1 || solo, barrier_here = tid == 0;
      if (barrier_here) guarded(0, [&] { nodes = barrier_nodes(m, s); });  // normals of the moving net
      if (grains_here)
        guarded(1, [&] {
          ScopedTimer tm("dem");
          {
            ScopedTimer ts("coupling.grain_barrier");
            m.grain_node->update_candidates(coupling::GrainView::of(G), search_view);
          }
          range = m.grain_node->candidate_grains();
          start_external_forces(m, s, fluid_held, std::size_t(range[0]), std::size_t(range[1]));  // the rest below
          std::copy(G.x.begin() + range[0], G.x.begin() + range[1], s.hx.begin() + range[0]);
          std::copy(G.v.begin() + range[0], G.v.begin() + range[1], s.hv.begin() + range[0]);
          std::copy(G.w.begin() + range[0], G.w.begin() + range[1], s.hw.begin() + range[0]);
        });
#pragma omp barrier
      if (barrier_here && !err[1])
        guarded(0, [&] { touched = barrier_contacts(m, s, nodes, held, shell_steps, true); });
      if (grains_here && !err[1])
        guarded(1, [&] {
          ScopedTimer tm("dem");
          m.grains->begin_step(m.dt_dem_s);
          const long n = static_cast<long>(G.size());
          // f_ext outside the range is the fluid's alone (the mean would leave it as it is)
          start_external_forces(m, s, fluid_held, 0, std::size_t(range[0]));
          start_external_forces(m, s, fluid_held, std::size_t(range[1]), std::size_t(n));
          m.grains->finish_grains(0, range[0]);
          m.grains->finish_grains(range[1], n);
        });
#pragma omp barrier
      if (grains_here && !err[0] && !err[1])
        guarded(1, [&] {
          ScopedTimer tm("dem");
          contact_mean(m, s, shell_steps, fluid_held, std::size_t(range[0]), std::size_t(range[1]));
          m.grains->finish_grains(range[0], range[1]);
          m.grains->end_step();
        });
    }
    for (const auto& e : err)
      if (e) std::rethrow_exception(e);
  }
  ++s.dem_steps_since_sort;
  return touched;
}

// The coupled step (paper Fig. 1): fluid forces on grains, fluid step, grain sub-steps with
// wall and barrier contacts, barrier steps.
//
// Grain-shell contact is sub-cycled: once grains have touched the net, every DEM sub-step
// evaluates the grain-node contacts and steps the shell n times at the shell's explicit step
// (grains held within the DEM step, which get the mean contact force), so each node sees the
// contact force of its own position. Holding the nodes still over a whole fluid step and then
// applying the mean force (a staggered scheme; 15 g nodes of the 0.2 kg/m^2 paper net against
// 15-230 kg grains) diverged at first impact: the wet and the dry draft standard case both stopped
// within 0.02 s of first contact (exit 3 at t = 1.45-1.49 s) with the explicit and with the
// implicit shell; so did one shell step per DEM step (omega dt = 2.4 for a grain-node contact).
// Before the first contact (and for a barrier with no grains) the shell takes one step per outer
// step; while it is at rest and unloaded it is not stepped at all.
// Shell steps per DEM step once grains touch the net, from the contacts of the previous DEM step
// (a node of a few grams against Hertz contacts; their stiffness grows only as xi^(1/2) within
// one DEM step): the shell's explicit step with the contacts' stiffness added to the node that
// carries the most of it, omega^2 = omega_shell^2 + sum k / m_node, and each contact's own
// damped limit, whichever is smaller, times a margin of 0.7 for what the estimate misses: the
// shell re-measures omega_shell only every 0.02 s of simulated time while the impact stiffens
// the net (measured +12 % in the first 0.18 s of contact), and the contacts change within a
// DEM step. Without the margin the draft check on the hex barrier layout blew up 0.18 s after
// first contact at 2 sub-steps per DEM step (docs/coupling.md).
int plan_shell_steps(const Model& m, State& s) {
  constexpr double kMargin = 0.7;
  const double h_shell = m.shell->stable_dt_s(), w_shell = m.shell->omega_max_rad_s();
  const double h_shell_loaded = w_shell > 0 ? h_shell / std::sqrt(1.0 + s.omega2_contact / (w_shell * w_shell)) : h_shell;
  const double h = kMargin * std::min(h_shell_loaded, s.h_contact);
  const double n = std::ceil(m.dt_dem_s / h - 1e-9);
  if (!(n <= 4096))
    throw NumericalError("coupling", log::cat("grain-barrier contact needs a barrier step of ", h, " s (", n,
                                              " per DEM step of ", m.dt_dem_s, " s; limit 4096) at t = ", s.t,
                                              " s: a grain is crushing a node"));
  s.shell_steps_per_dem = std::max(1, static_cast<int>(n));
  s.shell_steps_max = std::max(s.shell_steps_max, s.shell_steps_per_dem);
  return s.shell_steps_per_dem;
}

void outer_step(Model& m, State& s) {
  // Renumber the grains in spatial order now and then (the debris mixes the slabs of the last
  // order); every module that keeps a grain index follows the permutation. Ff/Tf are set again
  // below before they are used.
  if (m.grains && m.grain_sort_interval_steps > 0 && s.dem_steps_since_sort >= m.grain_sort_interval_steps) {
    ScopedTimer tm("dem");
    const std::vector<int>& p = m.grains->sort_grains();
    if (m.fluid_grain) m.fluid_grain->renumber(p);
    if (m.grain_node) m.grain_node->renumber(p);
    s.dem_steps_since_sort = 0;
  }
  // Fluid-grain exchange in two halves: targets and drag set before the fluid step, the forces
  // the fluid actually received read back after it (the reaction is known only then).
  if (m.fluid_grain) { ScopedTimer tm("coupling.fluid_grain"); m.fluid_grain->prepare(m.grains->grains()); }
  if (m.fluid) { ScopedTimer tm("lbm"); m.fluid->step(); }
  if (m.fluid_grain) { ScopedTimer tm("coupling.fluid_grain"); m.fluid_grain->collect(m.grains->grains(), s.Ff, s.Tf); }
  const bool scene_loads = m.scene.loads.pressure_Pa != 0 || s.point_node_loaded;
  if (m.grains) {
    coupling::NodeView nodes = m.grain_node ? barrier_nodes(m, s) : coupling::NodeView{};
    for (int k = 0; k < m.n_sub; ++k) {
      const int shell_steps = m.shell && s.barrier_in_contact ? plan_shell_steps(m, s) : 0;
      const bool touched = grains_substep(m, s, nodes, shell_steps);
      if (m.shell && touched && !s.barrier_in_contact) {
        // First contact: from now on the shell moves with the grains. The contact between a
        // grain and a node of a few grams is far stiffer (relative to the node's mass) than
        // grain-grain contacts, so the shell steps at its own explicit step inside each DEM step.
        s.barrier_in_contact = true;
        const int n = plan_shell_steps(m, s);
        log::info("coupling: first grain-barrier contact at t = ", s.t, " s: the shell now takes ", n,
                  " step(s) of ", m.dt_dem_s / n, " s per DEM step (shell explicit step ", m.shell->stable_dt_s(),
                  " s, contacts' stable step ", s.h_contact, " s; re-planned every DEM step), grain-node contacts evaluated at each");
        for (int i = 0; i < static_cast<int>(s.nfx.size()); ++i) s.nfx[i] = s.nfy[i] = s.nfz[i] = 0.0;
        if (m.concurrent_barrier && m.threads == 2 && m.grain_node) {
          m.grains->set_threads(1);
          s.concurrent = true;
          const std::size_t ng = m.grains->grains().size();
          s.hx.assign(ng, Vec3::Zero()), s.hv.assign(ng, Vec3::Zero()), s.hw.assign(ng, Vec3::Zero());
          log::info("coupling: two threads: from now on the barrier's sub-cycle runs on one thread while the DEM "
                    "computes its grain forces on the other (the DEM on one thread; their timers overlap, "
                    "coupling.concurrent is their common wall time)");
        }
      }
    }
  }
  if (m.shell && !s.barrier_in_contact && (scene_loads || !m.grains)) {
    load_barrier(m, s, m.n_sub);
    ScopedTimer tm("shell");
    m.shell->advance(m.dt_outer_s);
  }
  s.impulse_t += m.dt_outer_s;
  s.t += m.dt_outer_s;
}

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

io::Result run(Model& m, const RunOptions& opt) {
  if (m.threads > 0) omp_set_num_threads(m.threads);  // every module's regions (build_model)
  const double wall0 = wall_seconds();
  TimerRegistry::global().clear();
  const auto& sc = m.scene;
  const double t_end = opt.end_time_s > 0 ? opt.end_time_s : sc.numerics.end_time_s;
  State s;
  const int nb = n_barrier_nodes(m);
  s.nfx.assign(nb, 0), s.nfy.assign(nb, 0), s.nfz.assign(nb, 0);
  s.nx.assign(nb, 0), s.ny.assign(nb, 0), s.nz.assign(nb, 0);
  if (m.shell) {  // node nearest the barrier centre for a point force
    const auto& M = m.shell->mesh();
    double cy = 0, cz = 0;
    for (int i = 0; i < nb; ++i) cy += M.Y_m[i] / nb, cz += M.Z_m[i] / nb;
    double best = std::numeric_limits<double>::max();
    for (int i = 0; i < nb; ++i) {
      const double d = std::hypot(M.Y_m[i] - cy, M.Z_m[i] - cz);
      if (d < best) best = d, s.point_node = i;
    }
    const auto& P = sc.loads.point_force_N;
    s.point_node_loaded = P[0] != 0 || P[1] != 0 || P[2] != 0;
  }
  io::Result res;
  Recorder rec(m, res);
  // Node mass scaling of the barrier (numerics.barrier_mass_scale): a resolution choice, recorded
  // beside the steps it sets (1: off).
  if (m.shell) res.meta.resolution.set("barrier_mass_scale", m.shell->mass_scale(), "1", "factor on the net nodes' inertia");
  const int every = std::max(1, static_cast<int>(std::lround(sc.output.interval_s / m.dt_outer_s)));
  const double dt_sample = every * m.dt_outer_s;
  if (sc.numerics.early_stop) log::info("run: ", settle_rule_text(sc.numerics.settle_window_s, sc.numerics.settle_tolerance));
  log::info("run: up to ", t_end, " s simulated, samples every ", dt_sample, " s");
  Progress progress("run", t_end);
  rec.sample(s.t, Vec3::Zero(), 0.0);
  long step = 0;
  bool settled_early = false;
  while (s.t < t_end - 1e-12) {
    check_interrupt();
    try {
      outer_step(m, s);
    } catch (const NumericalError& e) {
      // Every stop names the simulated time, also where the module that raised it has no clock.
      if (e.cause().find("t = ") != std::string::npos) throw;
      throw NumericalError(e.module(), e.cause() + " (at t = " + std::to_string(s.t) + " s)");
    }
    if (++step % every) continue;
    const Vec3 F = s.impulse / s.impulse_t;
    rec.sample(s.t, F, s.impulse_normal / s.impulse_t);
    s.impulse.setZero(), s.impulse_normal = 0, s.impulse_t = 0;
    rec.check_health(s.t);
    if (opt.progress) progress.update(s.t);
    if (sc.numerics.early_stop && rec.settled(sc.numerics.settle_window_s, sc.numerics.settle_tolerance)) {
      settled_early = true;
      log::info("run: settled at t = ", s.t, " s (", settle_rule_text(sc.numerics.settle_window_s, sc.numerics.settle_tolerance), ")");
      break;
    }
  }
  if (opt.progress) progress.finish(s.t);
  const double wall = wall_seconds() - wall0;
  rec.finish(s.t, settled_early, s.max_overlap_barrier);
  res.meta.created_utc = utc_now();
  res.meta.version = BD_VERSION;
  for (const auto& [name, e] : TimerRegistry::global().entries()) res.meta.timings.set(name + "_s", e.seconds, "s");
  res.meta.timings.set("total_s", wall, "s");
  if (s.barrier_in_contact) log::info("coupling: up to ", s.shell_steps_max, " shell step(s) per DEM step (last ", s.shell_steps_per_dem, ")");
  log::info("run: ", wall, " s wall for ", s.t, " s simulated\n", TimerRegistry::global().table(wall));
  return res;
}

}  // namespace bd::sim
