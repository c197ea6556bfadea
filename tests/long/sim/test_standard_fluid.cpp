// The fluid of the standard impact load case alone (SPEC Sec. 3; issue 4 "stability first"),
// built the way the product builds it: catalogs/examples/debris_channel.toml (8 m half-pipe at
// 15 deg, 32 m long, closed upstream and open downstream end, 140 m^3 of the paper's Bingham
// debris released as a 10 m block) through sim::build_model, so the voxelised block, the
// expected speed and the lattice choices are those of lib/sim. Runs 20 s of physical time at
// draft (dx = D/42) and standard (dx = D/64). Results are in docs/lbm.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/log.hpp"
#include "lbm/solver.hpp"
#include "scene/catalog.hpp"
#include "scene/load.hpp"
#include "sim/model.hpp"

using namespace bd;

namespace {

// Front: the largest x of a cell at least half full.
double front_x(const lbm::Solver& s) {
  const auto d = s.dims();
  for (int i = d[0] - 1; i >= 0; --i)
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j) {
        const auto c = s.cell(i, j, k);
        if (s.fill(c) >= 0.5) return s.cell_centre_m(i, j, k).x();
      }
  return 0.0;
}

void run_standard(const std::string& quality) {
  log::ScopedLevel quiet(log::Level::warn);
  const std::string root = BD_SOURCE_DIR;
  const auto cat = scene::Catalog::load(root + "/catalogs/barriers.toml");
  const auto sc = scene::load_scene(root + "/catalogs/examples/debris_channel.toml",
                                    {"numerics.quality=\"" + quality + "\""}, &cat);
  sim::Model m = sim::build_model(sc, cat, 1);
  ASSERT_TRUE(m.fluid);
  lbm::Solver& s = *m.fluid;
  const double m0 = s.fluid_mass_kg();
  // Barrier position of the standard case: debris centre of mass + R = L_block/2 + 10 m.
  const double x_barrier = 0.5 * m.block_length_m + 10.0;
  double t_a = -1, t_b = -1, worst_balance = 0;
  const double x_a = x_barrier - 2.0, x_b = x_barrier + 2.0;
  const int every = std::max(1, int(std::lround(0.02 / s.dt_s())));
  while (s.time_s() < 20.0) {
    ASSERT_NO_THROW(s.step()) << "t = " << s.time_s() << " s";
    if (s.n_steps() % every) continue;
    worst_balance = std::max(worst_balance, std::abs(s.fluid_mass_kg() + s.outflow_mass_kg() - m0) / m0);
    if (t_b < 0) {
      const double xf = front_x(s);
      if (t_a < 0 && xf >= x_a) t_a = s.time_s();
      if (xf >= x_b) t_b = s.time_s();
    }
  }
  const double v_front = (x_b - x_a) / (t_b - t_a);
  std::printf("standard fluid (%s): dx %.4f m, dt %.4g s, tau_pl %.5f, %lld steps; mass %.1f kg "
              "(%.2f m^3), balance error %.2e; outflow %.3f of the mass; front at the barrier "
              "(x = %.2f m) %.2f m/s; film speed limit %lld cell-steps, %.3g J\n",
              quality.c_str(), s.units().dx_m(), s.dt_s(), s.units().tau(), (long long)s.n_steps(), m0,
              m0 / 1500.0, worst_balance, s.outflow_mass_kg() / m0, x_barrier, v_front,
              (long long)s.film_limited_cell_steps(), s.film_limited_energy_J());
  // Issue 4: mass conserved to < 1 % over 20 s (liquid + interface + excess + outflow). The
  // float scheme itself keeps it near 1e-8 (docs/lbm.md).
  EXPECT_LT(worst_balance, 1e-2);
  // Paper Sec. 4 / issue 4: impact speed of order 5-10 m/s at the barrier 10 m downstream.
  ASSERT_GT(t_a, 0);
  ASSERT_GT(t_b, t_a);
  EXPECT_GT(v_front, 5.0);
  EXPECT_LT(v_front, 10.0);
}

}  // namespace

TEST(StandardFluid, Draft20s) { run_standard("draft"); }
TEST(StandardFluid, Standard20s) { run_standard("standard"); }
