// The fluid of the standard impact load case alone (SPEC Sec. 3; issue 4 "stability first"):
// 8 m half-pipe at 15 deg, 32 m long (22 m + R), closed upstream end, open downstream end,
// 140 m^3 of the paper's Bingham debris (sigma_y = 500 Pa, mu_pl = 50 Pa s, 1500 kg/m^3,
// capped closure, cap 1000) released as a 10 m block, TRT Lambda = 1/4, float, Mach 0.17 at the
// expected speed of lib/sim (energy head of the block over R = 10 m). The block is voxelised as
// lib/sim does (whole cell rows and layers). Runs 20 s of physical time at draft (dx = D/42)
// and standard (dx = D/64) resolution. Results are in docs/lbm.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/log.hpp"
#include "lbm/solver.hpp"

using bd::Vec3;
using namespace bd::lbm;

namespace {

struct StandardFluid {
  FluidConfig cfg;
  double block_length_m = 0, block_depth_m = 0;
};

// Same rules as lib/sim/model.cpp (discretise_block, expected speed, channel frame).
StandardFluid standard_fluid(int cells_across) {
  const double D = 8.0, R = D / 2, V = 140.0, L_block = 10.0, R_rel = 10.0;
  const double slope = 15.0 * M_PI / 180.0, g = 9.81;
  const double dx = D / cells_across;
  StandardFluid s;
  // Block: depth in whole cell rows whose wet section times the length is closest to V, then
  // the length in whole cell layers.
  const int ny = int(std::ceil(2 * R / dx - 1e-9));
  double A = 0, best_err = 1e300, best_A = 0;
  int best_K = 1;
  for (int k = 0; (k + 0.5) * dx < R; ++k) {
    const double zc = (k + 0.5) * dx;
    int n = 0;
    for (int j = 0; j < ny; ++j) {
      const double yc = -R + (j + 0.5) * dx;
      if (yc * yc + (zc - R) * (zc - R) <= R * R) ++n;
    }
    A += n * dx * dx;
    const double err = std::abs(A * L_block - V);
    if (err < best_err) best_err = err, best_K = k + 1, best_A = A;
  }
  s.block_depth_m = best_K * dx;
  s.block_length_m = std::max(1, int(std::lround(V / (best_A * dx)))) * dx;
  FluidConfig& c = s.cfg;
  c.dx_m = dx;
  c.rho_kg_m3 = 1500;
  c.rheology = {"bingham_capped", 1e-3, 50.0, 500.0, 1000.0};
  c.collision = {"trt", 0.25};
  c.gravity_m_s2 = g * Vec3(std::sin(slope), 0, -std::cos(slope));
  c.u_max_expected_m_s = std::sqrt(2 * g * (s.block_depth_m + R_rel * std::sin(slope)));
  c.u_lattice_max = 0.17 / std::sqrt(3.0);
  c.precision = "float";
  c.free_surface = true;
  c.geometry.lo_m = Vec3(0, -R, 0);
  c.geometry.hi_m = Vec3(22.0 + R_rel, R, 1.5 * R);
  c.geometry.channel = HalfPipe{R};
  c.geometry.faces = {Face::wall, Face::open, Face::wall, Face::wall, Face::wall, Face::open};
  c.initial_fluid.push_back({Vec3(0, -R, 0), Vec3(s.block_length_m, R, s.block_depth_m)});
  return s;
}

// Front: the largest x of a cell at least half full.
double front_x(const Solver& s) {
  const auto d = s.dims();
  for (int i = d[0] - 1; i >= 0; --i)
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j) {
        const auto c = s.cell(i, j, k);
        if (s.fill(c) >= 0.5) return s.cell_centre_m(i, j, k).x();
      }
  return 0.0;
}

void run_standard(int cells_across) {
  bd::log::set_level(bd::log::Level::warn);
  StandardFluid sf = standard_fluid(cells_across);
  Solver s(sf.cfg);
  const double m0 = s.fluid_mass_kg();
  // Barrier position of the standard case: debris centre of mass + R = L_block/2 + 10 m.
  const double x_barrier = 0.5 * sf.block_length_m + 10.0;
  double t_a = -1, t_b = -1, worst_balance = 0;
  const double x_a = x_barrier - 2.0, x_b = x_barrier + 2.0;
  const int every = std::max(1, int(std::lround(0.02 / s.dt_s())));
  while (s.time_s() < 20.0) {
    ASSERT_NO_THROW(s.step()) << "t = " << s.time_s() << " s";
    if (s.n_steps() % every) continue;
    worst_balance = std::max(worst_balance,
                             std::abs(s.fluid_mass_kg() + s.outflow_mass_kg() - m0) / m0);
    if (t_b < 0) {
      const double xf = front_x(s);
      if (t_a < 0 && xf >= x_a) t_a = s.time_s();
      if (xf >= x_b) t_b = s.time_s();
    }
  }
  const double v_front = (x_b - x_a) / (t_b - t_a);
  std::printf("standard fluid D/%d: dx %.4f m, dt %.4g s, tau_pl %.5f, %lld steps; mass %.1f kg "
              "(%.2f m^3), balance error %.2e; outflow %.3f of the mass; front at the barrier "
              "(x = %.2f m) %.2f m/s\n",
              cells_across, sf.cfg.dx_m, s.dt_s(), s.units().tau(), (long long)s.n_steps(), m0,
              m0 / 1500.0, worst_balance, s.outflow_mass_kg() / m0, x_barrier, v_front);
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

TEST(StandardFluid, Draft20s) { run_standard(42); }
TEST(StandardFluid, Standard20s) { run_standard(64); }
