// The vectorised row collision (row_kernel.hpp collide_span) against the lane-loop reference
// collide_row (kernel.hpp) for every option it compiles separately, including the per-cell
// Smagorinsky constant of interface lanes (CollisionParams::smag_iface).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "lbm/kernel.hpp"
#include "lbm/row_kernel.hpp"

using namespace bd;
using namespace bd::lbm;

namespace {

struct Case {
  std::string name;
  RheoKind kind;
  bool trt, force, override_tau;
  double smag;
  bool lane_smag = false;  // per-lane constant: odd lanes 9x p.smag (or 0.36 where p.smag = 0)
};

class RowKernel : public ::testing::TestWithParam<Case> {};

}  // namespace

// Same model, different operation order: in double the populations agree to round-off. Bound:
// populations are O(0.1), about 200 operations per cell at 1.1e-16 relative -> a few 1e-15;
// 1e-13 leaves a margin and still catches any wrong term (a term's size here is >= 1e-6).
TEST_P(RowKernel, MatchesLaneLoopReference) {
  constexpr int V = 16;
  const Case k = GetParam();
  CollisionParams<double> p;
  p.kind = k.kind;
  p.trt = k.trt;
  p.omega_base = 1.0 / 0.52;
  p.tau_pl = 0.52;
  p.sigma_y = 2e-4;  // of the order of the stress magnitudes below: yielded and plug lanes
  p.tau_max = 0.5 + 1000 * 0.02;
  p.magic = 0.25;
  p.smag = k.smag;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double ref[d3q19::Q][V], src[d3q19::Q * V], dst[d3q19::Q * V];
  double ts_ref[V], ts_new[V], fe[3 * V], tov[V], sml[V];
  for (int v = 0; v < V; ++v) {
    const double rho = 1.0 + 0.02 * U(rng), ux = 0.05 * U(rng), uy = 0.05 * U(rng),
                 uz = 0.05 * U(rng);
    for (int q = 0; q < d3q19::Q; ++q) {
      const double f = feq_shifted<double>(q, rho, ux, uy, uz) + 1e-3 * d3q19::w[q] * U(rng);
      ref[q][v] = f;
      src[q * V + v] = f;
    }
    ts_ref[v] = ts_new[v] = 0.5 + 2.0 * (1.0 + U(rng));
    for (int a = 0; a < 3; ++a) fe[3 * v + a] = 1e-4 * U(rng);
    tov[v] = v % 3 == 0 ? 0.7 + 0.1 * U(rng) : 0.0;  // some lanes without override
    sml[v] = v % 2 == 1 ? (k.smag > 0 ? 9 * k.smag : 0.36) : k.smag;
  }
  const double gx = 1e-5, gy = -2e-5, gz = -3e-5;
  collide_row<double, V>(ref, gx, gy, gz, p, k.kind == RheoKind::bingham_capped ? ts_ref : nullptr,
                         k.force ? fe : nullptr, k.override_tau ? tov : nullptr, nullptr,
                         nullptr, k.lane_smag ? sml : nullptr);
  std::int64_t so[d3q19::Q], dq[d3q19::Q];
  for (int q = 0; q < d3q19::Q; ++q) so[q] = dq[q] = q * V;
  collide_span_any<double>(src, so, dst, dq, V, gx, gy, gz, p,
                           k.kind == RheoKind::bingham_capped ? ts_new : nullptr,
                           k.force ? fe : nullptr, k.override_tau ? tov : nullptr,
                           k.lane_smag ? sml : nullptr);
  double worst = 0.0, change = 0.0;
  for (int q = 0; q < d3q19::Q; ++q)
    for (int v = 0; v < V; ++v) {
      worst = std::max(worst, std::abs(dst[q * V + v] - ref[q][v]));
      change = std::max(change, std::abs(dst[q * V + v] - src[q * V + v]));
    }
  EXPECT_LT(worst, 1e-13) << k.name;
  EXPECT_GT(change, 1e-6) << k.name << ": the collision changed nothing";
  if (k.kind == RheoKind::bingham_capped) {
    for (int v = 0; v < V; ++v) EXPECT_NEAR(ts_new[v], ts_ref[v], 1e-12 * ts_ref[v]) << v;
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllOptions, RowKernel,
    ::testing::Values(Case{"newtonian_trt", RheoKind::newtonian, true, false, false, 0.0},
                      Case{"newtonian_bgk_force", RheoKind::newtonian, false, true, false, 0.0},
                      Case{"newtonian_smagorinsky", RheoKind::newtonian, true, false, false, 0.36},
                      Case{"capped", RheoKind::bingham_capped, true, false, false, 0.0},
                      Case{"capped_smag_force_override", RheoKind::bingham_capped, true, true,
                           true, 0.36},
                      Case{"exact_override", RheoKind::bingham_exact, true, false, true, 0.0},
                      Case{"exact_bgk_force", RheoKind::bingham_exact, false, true, false, 0.0},
                      // Interface lanes with their own constant (smag_iface): bulk off, and
                      // bulk on with a capped Bingham fluid, force and override.
                      Case{"newtonian_lane_smag", RheoKind::newtonian, true, false, false, 0.0,
                           true},
                      Case{"capped_lane_smag_force_override", RheoKind::bingham_capped, true,
                           true, true, 0.36, true}),
    [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });
