// Grains renumbered during a coupled run (sim: Model::grain_sort_interval_steps; docs/dem.md
// "Spatial order"). Every module that keeps a grain index between steps follows the
// permutation: the DEM's own state, the fluid-grain coupling's previous fluid velocity of each
// drag-coupled grain, the grain-node springs; the snapshots keep the generation order. So a run
// renumbered at every fluid step and one never renumbered after the build must give the same
// flow up to the order of force summation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/log.hpp"
#include "paper_net_draft.hpp"

using namespace bd;

namespace {
io::Result run_with_interval(long interval, double t_end) {
  sim::Model m = sim::build_model(regtest::paper_net_draft(1, "[0.0, 0.3]"), regtest::catalog(), 1);
  m.grain_sort_interval_steps = interval;
  return regtest::run_to(m, t_end);
}
}  // namespace

TEST(GrainOrder, RenumberingDuringTheRunLeavesTheFlowUnchanged) {
  log::ScopedLevel quiet(log::Level::warn);
  const double t_end = 0.32;  // wet block released, grains drag-coupled to the fluid
  const io::Result a = run_with_interval(0, t_end), b = run_with_interval(1, t_end);
  ASSERT_EQ(a.grain_snapshots.size(), 2u);
  ASSERT_EQ(a.grain_snapshots.size(), b.grain_snapshots.size());
  const auto& pa = a.grain_snapshots.back().positions_m;
  const auto& pb = b.grain_snapshots.back().positions_m;
  ASSERT_EQ(pa.size(), pb.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < pa.size(); ++k) worst = std::max(worst, std::abs(pa[k] - pb[k]));
  std::printf("largest position difference at t = %.2f s: %.3g m\n", a.grain_snapshots.back().t_s, worst);
  EXPECT_LT(worst, 1e-6);
}
