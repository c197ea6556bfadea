// The standard load case (SPEC Sec. 3) resolved into a model, without running it: the derived
// geometry and inventory must match the specification.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "core/error.hpp"
#include "dem/system.hpp"
#include "lbm/solver.hpp"
#include "scene/catalog.hpp"
#include "scene/geometry.hpp"
#include "scene/load.hpp"
#include "shell/shell.hpp"
#include "sim/design_checks.hpp"
#include "sim/model.hpp"

using namespace bd;

TEST(StandardCase, ModelMatchesSpecification) {
  const std::string root = BD_SOURCE_DIR;
  const auto cat = scene::Catalog::load(root + "/catalogs/barriers.toml");
  const auto sc = scene::load_scene(root + "/catalogs/cases/standard.toml", {"numerics.quality=draft"}, &cat);
  const sim::Model m = sim::build_model(sc, cat, 1);
  // Channel: W = 8 m, length 22 m + R = 32 m, slope 15 deg (SPEC Sec. 3).
  EXPECT_DOUBLE_EQ(m.channel_radius_m, 4.0);
  EXPECT_DOUBLE_EQ(m.channel_length_m, 32.0);
  EXPECT_NEAR(m.gravity_m_s2.x(), 9.81 * std::sin(15 * M_PI / 180), 1e-12);
  EXPECT_NEAR(m.gravity_m_s2.z(), -9.81 * std::cos(15 * M_PI / 180), 1e-12);
  // Released block: about 10 m long, filled to about the depth that holds 140 m^3 in the exact
  // half-pipe. The depth is rounded to a cell row and the length then set in whole cell layers
  // so that the voxelised volume is right (below): the volume wins over the exact 10 m, which
  // moves by up to half a row's volume over the cross-section, a few per cent.
  EXPECT_NEAR(m.block_length_m, 10.0, 0.05 * 10.0);
  EXPECT_NEAR(scene::half_pipe_area(4.0, m.block_depth_m) * m.block_length_m, 140.0, 0.05 * 140.0);
  // Fluid volume: the voxelised block (sum of fill levels x dx^3) holds 140 m^3 to within half a
  // cell layer of the block length, dx / (2 L) = 1 % at dx = D/42 (lib/sim/model.cpp).
  double V = 0;
  const auto d = m.fluid->dims();
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) V += m.fluid->fill(m.fluid->cell(i, j, k));
  V *= std::pow(m.dx_m, 3);
  EXPECT_NEAR(V, 140.0, 0.5 * m.dx_m / m.block_length_m * 140.0 + 1e-9);
  // The mass is larger than volume x density by the hydrostatic initial density (lattice
  // compressibility, rho = rho0 (1 + 3 g_lu depth_lu)): report it, it is a known model error
  // (docs/coupling.md), bounded here so that it cannot grow unnoticed.
  RecordProperty("fluid_mass_over_spec", std::to_string(m.fluid_mass_kg / (140 * 1500.0)));
  EXPECT_LT(m.fluid_mass_kg / (V * 1500.0), 1.02);
  // 1300 grains, radii uniform in [0.10, 0.25] m: expected volume 1300 (4/3) pi E[r^3] with
  // E[r^3] = (0.25^4 - 0.10^4) / (4 * 0.15) = 34.5 m^3; sampling scatter is about 2 %.
  EXPECT_EQ(m.n_grains, 1300);
  EXPECT_NEAR(m.grain_volume_m3, 34.5, 0.05 * 34.5);
  // Grain content by Eq. 5.2 (SPEC: about 0.20 with 140 m^3 of fluid).
  EXPECT_NEAR(sim::grain_content(m.grain_volume_m3, 140.0), 0.20, 0.01);
  // Every grain inside the half-pipe and the released block.
  const auto& G = m.grains->grains();
  for (size_t i = 0; i < G.size(); ++i) {
    EXPECT_LE(std::hypot(G.x[i].y(), G.x[i].z() - 4.0), 4.0 - G.r[i] + 1e-9) << i;
    EXPECT_GE(G.x[i].x(), G.r[i] - 1e-9) << i;
    EXPECT_LE(G.x[i].x(), m.block_length_m - G.r[i] + 1e-9) << i;
    EXPECT_LE(G.x[i].z(), m.block_depth_m + 1e-9) << i;
  }
  // Front enrichment moves the debris centre of mass downstream of the block centre, and the
  // barrier stands R = 10 m beyond it (SPEC Sec. 3).
  EXPECT_GT(m.debris_com_x_m, 5.0);
  EXPECT_LT(m.debris_com_x_m, m.block_length_m);
  EXPECT_NEAR(m.barrier_x_m, m.debris_com_x_m + 10.0, 1e-12);
  // Barrier: the paper's net as a half-disk of diameter 8 m, E_s from Eq. 4.2.
  ASSERT_TRUE(m.shell);
  EXPECT_NEAR(m.shell_modulus_Pa, 2.534e8, 0.001 * 2.534e8);
  EXPECT_DOUBLE_EQ(m.node_spacing_m, 0.3);
  double xmin = 1e9, xmax = -1e9;
  for (double x : m.shell->mesh().X_m) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
  EXPECT_NEAR(xmin, m.barrier_x_m, 1e-9);
  EXPECT_NEAR(xmax, m.barrier_x_m, 1e-9);
  // One outer step is the fluid step and holds whole DEM sub-steps.
  EXPECT_NEAR(m.n_sub * m.dt_dem_s, m.dt_outer_s, 1e-12 * m.dt_outer_s);
  EXPECT_NEAR(m.dt_outer_s, m.fluid->dt_s(), 1e-15);
}

// A barrier inside or against the released debris is refused before anything runs: the debris
// front (block end or farthest grain surface) must lie two node spacings upstream of the net.
// At R = 5 m the net stood 0.3 m from the front (measured, fourth session); R = 10 m (the
// standard case) is far from the limit.
TEST(StandardCase, BarrierAgainstTheReleasedDebrisIsRefused) {
  const std::string root = BD_SOURCE_DIR;
  const auto cat = scene::Catalog::load(root + "/catalogs/barriers.toml");
  const auto close = scene::load_scene(root + "/catalogs/cases/standard.toml",
                                       {"numerics.quality=draft", "barrier.release_distance=5"}, &cat);
  try {
    (void)sim::build_model(close, cat, 1);
    FAIL() << "R = 5 m was accepted";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("barrier.release_distance"), std::string::npos) << w;
    EXPECT_NE(w.find("at least"), std::string::npos) << w;
  }
  const auto ok = scene::load_scene(root + "/catalogs/cases/standard.toml",
                                    {"numerics.quality=draft", "barrier.release_distance=7"}, &cat);
  EXPECT_NO_THROW((void)sim::build_model(ok, cat, 1));
}

// The thread count given to build_model() is the one every module's OpenMP regions use (the shell
// and the fluid read the runtime's count): before the twelfth session only the command line set
// it, so a library caller asking for one thread (the hard-case tests) ran the shell and the fluid
// on all cores, and two such tests side by side oversubscribed the machine.
TEST(StandardCase, BuildModelSetsTheRunsThreadCount) {
  const std::string root = BD_SOURCE_DIR;
  const auto cat = scene::Catalog::load(root + "/catalogs/barriers.toml");
  const auto sc = scene::load_scene(root + "/catalogs/cases/standard.toml", {"numerics.quality=draft"}, &cat);
  const int before = omp_get_max_threads();
  omp_set_num_threads(3);
  {
    const sim::Model m = sim::build_model(sc, cat, 1);
    EXPECT_EQ(omp_get_max_threads(), 1);
    int team = 0;
#pragma omp parallel
#pragma omp single
    team = omp_get_num_threads();
    EXPECT_EQ(team, 1);
  }
  omp_set_num_threads(before);
}
