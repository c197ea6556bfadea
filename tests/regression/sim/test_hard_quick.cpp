// Quick subset of the hard-case suite (issue 8; the full runs are tests/long/sim/test_hard_cases.cpp):
// every scene of catalogs/hard/ validates, and every run-time watchdog trips on a state built to
// trip it, with a bd::NumericalError that names the module and the cause (what `run` turns into
// exit 3). Each state is a few hundred cells or grains: the whole file takes about a second.
// A watchdog that does not exist yet is written as a DISABLED_ test with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "dem/system.hpp"
#include "lbm/solver.hpp"
#include "scene/catalog.hpp"
#include "scene/load.hpp"
#include "shell/shell.hpp"
#include "sim/model.hpp"
#include "sim/probes.hpp"
#include "sim/simulation.hpp"

using namespace bd;

namespace {

const std::string kRoot = BD_SOURCE_DIR;

const scene::Catalog& catalog() {
  static const scene::Catalog c = scene::Catalog::load(kRoot + "/catalogs/barriers.toml");
  return c;
}

sim::Model model_of(const std::string& scene_rel, const std::vector<std::string>& sets) {
  auto all = sets;
  all.push_back("numerics.threads=1");
  const auto sc = scene::load_scene(kRoot + "/" + scene_rel, all, &catalog());
  return sim::build_model(sc, catalog(), 1);
}

// Runs f and returns the NumericalError it throws; fails the test when it throws nothing.
template <class F>
NumericalError numerical_error_of(F&& f) {
  try {
    f();
  } catch (const NumericalError& e) {
    return e;
  }
  ADD_FAILURE() << "no bd::NumericalError thrown";
  return NumericalError("", "");
}

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

// Every shipped hard scene parses and validates (the same checks as `barrierdesign validate`),
// so that none can rot; the long suite runs them.
TEST(HardScenes, AllValidate) {
  namespace fs = std::filesystem;
  int n = 0;
  for (const auto& f : fs::directory_iterator(fs::path(kRoot) / "catalogs/hard")) {
    if (f.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(scene::load_scene(f.path().string(), {}, &catalog())) << f.path();
    ++n;
  }
  EXPECT_EQ(n, 11) << "catalogs/hard/ should hold the 11 scenes of docs/hard-cases.md";
}

// NaN in a grain: the DEM's neighbour check names the grain.
TEST(Watchdog, NanGrainPositionNamesDemAndGrain) {
  log::ScopedLevel quiet(log::Level::warn);
  sim::Model m = model_of("catalogs/examples/grains_rigid_barrier.toml", {"grains.count=10"});
  auto& G = m.grains->grains();
  G.x[3].x() = std::numeric_limits<double>::quiet_NaN();
  const auto e = numerical_error_of([&] { m.grains->step(m.dt_dem_s); });
  EXPECT_EQ(e.module(), "dem");
  EXPECT_TRUE(has(e.cause(), "non-finite position of grain 3")) << e.cause();
}

// Overlap blow-up: two grains placed with 60 % of the radius overlapping (limit 0.5).
TEST(Watchdog, OverlapBlowUpNamesDem) {
  log::ScopedLevel quiet(log::Level::warn);
  sim::Model m = model_of("catalogs/examples/grains_rigid_barrier.toml", {"grains.count=10"});
  auto& G = m.grains->grains();
  const double r = std::min(G.r[0], G.r[1]);
  G.x[1] = G.x[0] + Vec3(G.r[0] + G.r[1] - 0.6 * r, 0.0, 0.0);
  const auto e = numerical_error_of([&] { m.grains->step(m.dt_dem_s); });
  EXPECT_EQ(e.module(), "dem");
  EXPECT_TRUE(has(e.cause(), "overlap blow-up")) << e.cause();
}

// Mach exceedance: the dam-break column (dx = 0.05 m, 10 Pa s so that tau stays in band, fluid
// step planned for 1.4 m/s) under gravity tilted to 36 m/s^2 along the tank: the block
// accelerates along the floor and its lattice speed passes the abort limit 0.4 (Ma 0.69) before
// it reaches the far wall. The full loop must stop at the speed watch (every 64 fluid steps;
// output at 1 s so that the mass watch does not look first) naming the LBM, the speed and the cell.
// Found while writing this: the margin is thin. At 30-40 m/s^2 the watch sees 0.401-0.417 at
// step 64; at 50 m/s^2, or with the column set moving at once at lattice speed 0.45-0.9, or with
// the step planned for too low an expected speed (`barrierdesign run
// catalogs/examples/dam_break.toml --set numerics.dx=0.05 --set fluid.viscosity=10
// --set numerics.expected_speed=0.6 --set output.interval=1`, stops at 0.52 s), the lattice goes
// from in-band to NaN density between two watches, and the stop names "density -nan" at a cell
// instead of the speed (still exit 3, lbm, a cell).
TEST(Watchdog, MachExceedanceNamesLbmAndCell) {
  log::ScopedLevel quiet(log::Level::error);
  sim::Model m = model_of("catalogs/examples/dam_break.toml",
                          {"numerics.dx=0.05", "fluid.viscosity=10", "numerics.expected_speed=1.4",
                           "loads.gravity_vector=[36.0, 0.0, -9.81]", "output.interval=1.0", "output.vtk=false",
                           "output.hdf5=false", "output.render=false", "output.report=false"});
  sim::RunOptions opt;
  opt.progress = false;
  const auto e = numerical_error_of([&] { sim::run(m, opt); });
  EXPECT_EQ(e.module(), "lbm");
  EXPECT_TRUE(has(e.cause(), "lattice speed") && has(e.cause(), "above the limit") && has(e.cause(), "cell ("))
      << e.cause();
}

// tau below the stable band, on input: water-like debris (0.01 Pa s) on the standard case at
// draft gives tau - 1/2 ~ 1e-6, far below the TRT floor 0.505 (lib/lbm/units.cpp). It must be
// refused before running (bd::InputError, exit 2) with the key, the value and the band.
TEST(Watchdog, TauBelowBandRefusedOnInput) {
  log::ScopedLevel quiet(log::Level::error);
  try {
    sim::Model m = model_of("catalogs/hard/water_like.toml", {"fluid.viscosity=0.01"});
    ADD_FAILURE() << "water-like viscosity accepted at draft";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(has(msg, "tau") && has(msg, "below the stable band") && has(msg, "dx")) << msg;
  }
}

// Fluid mass drift: 5 % of density added to every liquid cell of the dam break after the
// recorder took the initial mass; the health check (1 % limit) must name the LBM.
TEST(Watchdog, FluidMassDriftNamesLbm) {
  log::ScopedLevel quiet(log::Level::warn);
  sim::Model m = model_of("catalogs/examples/dam_break.toml", {"numerics.dx=0.05", "fluid.viscosity=10"});
  io::Result r;
  sim::Recorder rec(m, r);
  EXPECT_NO_THROW(rec.check_health(0.0));
  auto& f = *m.fluid;
  const auto d = f.dims();
  int changed = 0;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const auto c = f.cell(i, j, k);
        if (f.cell_type(c) != lbm::CellType::liquid) continue;
        f.set_equilibrium(c, 1.05 * f.density_kg_m3(c), Vec3::Zero());
        ++changed;
      }
  ASSERT_GT(changed, 0);
  const auto e = numerical_error_of([&] { rec.check_health(0.1); });
  EXPECT_EQ(e.module(), "lbm");
  EXPECT_TRUE(has(e.cause(), "fluid mass changed")) << e.cause();
}

// NaN in the barrier: a non-finite node position must stop the shell step naming the node.
TEST(Watchdog, NanShellNodeNamesShell) {
  log::ScopedLevel quiet(log::Level::warn);
  sim::Model m = model_of("catalogs/examples/barrier_pressure.toml", {});
  auto& sh = *m.shell;
  int node = -1;
  for (int i = 0; i < sh.n_nodes() && node < 0; ++i)
    if (!m.barrier_fixed[i]) node = i;
  ASSERT_GE(node, 0);
  sh.x_m[node] = std::numeric_limits<double>::quiet_NaN();
  const auto e = numerical_error_of([&] { sh.advance(m.dt_outer_s); });
  EXPECT_EQ(e.module(), "shell");
  EXPECT_TRUE(has(e.cause(), "non-finite")) << e.cause();
}

// DEM step exceedance (the grains' CFL): a grain moving a large part of its radius in one step
// can jump deep into a contact unseen. lib/dem reports |v| dt > 0.5 r (dem::Config::
// step_travel_limit: half a radius per step reaches the overlap blow-up limit 0.5 in one step).
// Both cases: ten grains of the small rigid-barrier scene, grain 0 given `radii` radii per step
// along x, then one DEM step.
static void step_grain_at(double radii) {
  sim::Model m = model_of("catalogs/examples/grains_rigid_barrier.toml", {"grains.count=10"});
  auto& G = m.grains->grains();
  G.v[0] = Vec3(radii * G.r[0] / m.dt_dem_s, 0.0, 0.0);
  m.grains->step(m.dt_dem_s);
}

TEST(Watchdog, GrainStepExceedanceNamesDem) {
  log::ScopedLevel quiet(log::Level::warn);
  const auto e = numerical_error_of([] { step_grain_at(2.0); });
  EXPECT_EQ(e.module(), "dem");
  EXPECT_TRUE(has(e.cause(), "radii in one step")) << e.cause();
}

// The same watchdog stays quiet below its limit: 0.3 radii per step is fast but legal.
TEST(Watchdog, GrainStepBelowLimitRuns) {
  log::ScopedLevel quiet(log::Level::warn);
  EXPECT_NO_THROW(step_grain_at(0.3));
}
