// The barrier's contact sub-cycle beside the DEM's own forces (sim: Model::concurrent_barrier,
// two threads; docs/coupling.md "Barrier and grains concurrently"). The sub-cycle reads copies
// of the grains' x, v and w taken before the DEM predicts, and adds its mean contact forces into
// f_ext / t_ext, which the DEM reads only when it finishes the step; so the concurrent run must
// give the numbers of the sequential run with a one-thread DEM bit for bit. A sub-cycle that read
// the live grain arrays (moved by the predictor meanwhile), or a DEM that summed f_ext before the
// sub-cycle had finished, would differ from the first contact on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/log.hpp"
#include "dem/system.hpp"
#include "paper_net_draft.hpp"

using namespace bd;

namespace {
io::Result run_draft(bool concurrent, double t_end) {
  sim::Model m = sim::build_model(
      regtest::paper_net_draft(2, "[0.0, " + std::to_string(t_end - 0.05) + "]"), regtest::catalog(), 2);
  // Both runs with a one-thread DEM from the start (the concurrent run switches to it at first
  // contact), so that before the contact they are the same run; the fluid keeps two threads.
  m.grains->set_threads(1);
  m.concurrent_barrier = concurrent;
  return regtest::run_to(m, t_end);
}
}  // namespace

TEST(ConcurrentBarrier, GivesTheSequentialNumbersBitForBit) {
  log::ScopedLevel quiet(log::Level::warn);
  const double t_end = 1.2;  // first contact at 1.06 s (draft): about 4 000 sub-cycled DEM steps compared
  const io::Result seq = run_draft(false, t_end), con = run_draft(true, t_end);
  const double t_contact = con.summary.get("first_contact_s", -1.0);
  ASSERT_GT(t_contact, 0.0) << "no grain reached the barrier before " << t_end << " s";
  ASSERT_LT(t_contact, t_end - 0.1);
  EXPECT_GT(con.meta.timings.get("coupling.concurrent_s", 0.0), 0.0) << "the concurrent path did not run";
  EXPECT_EQ(seq.meta.timings.get("coupling.concurrent_s", 0.0), 0.0);
  ASSERT_EQ(seq.series.n_times(), con.series.n_times());
  int differ = 0;
  double first_t = -1, peak = 0;
  for (std::size_t k = 0; k < seq.series.n_times(); ++k) {
    differ += seq.series.force_axial_N[k] != con.series.force_axial_N[k];
    differ += seq.series.rim_energy_J[k] != con.series.rim_energy_J[k];
    differ += seq.series.kinetic_energy_grains_J[k] != con.series.kinetic_energy_grains_J[k];
    if (first_t < 0 && (seq.series.kinetic_energy_grains_J[k] != con.series.kinetic_energy_grains_J[k] ||
                        seq.series.force_axial_N[k] != con.series.force_axial_N[k]))
      first_t = seq.series.t_s[k];
    peak = std::max(peak, seq.series.force_axial_N[k]);
  }
  ASSERT_EQ(seq.grain_snapshots.size(), 2u);
  ASSERT_EQ(con.grain_snapshots.size(), 2u);
  const auto &ps = seq.grain_snapshots.back().positions_m, &pc = con.grain_snapshots.back().positions_m;
  ASSERT_EQ(ps.size(), pc.size());
  for (std::size_t k = 0; k < ps.size(); ++k) differ += ps[k] != pc[k];
  ASSERT_FALSE(seq.barrier_snapshots.empty());
  const auto &bs = seq.barrier_snapshots.back().positions_m, &bc = con.barrier_snapshots.back().positions_m;
  ASSERT_EQ(bs.size(), bc.size());
  for (std::size_t k = 0; k < bs.size(); ++k) differ += bs[k] != bc[k];
  std::printf("first contact %.3f s; largest barrier force sample to %.2f s: %.6g N; %d values differ "
              "(first at %.4f s)\n", t_contact, t_end, peak, differ, first_t);
  EXPECT_GT(peak, 1e3);  // the net carried load in the compared window
  EXPECT_EQ(differ, 0);
}

// The barrier stands at the debris centre of mass + R, which takes the fluid mass from the
// lattice: summed by a threaded reduction over a dynamic schedule, it came out one rounding
// different from run to run on two threads, and with it every node of the net (lib/lbm/lattice.cpp,
// mass_lu). Now one thread or two place it identically.
TEST(ConcurrentBarrier, BarrierPlacedAlikeOnOneAndTwoThreads) {
  log::ScopedLevel quiet(log::Level::warn);
  const auto sc = regtest::paper_net_draft(1, "[]");
  const sim::Model one = sim::build_model(sc, regtest::catalog(), 1), two = sim::build_model(sc, regtest::catalog(), 2);
  EXPECT_EQ(one.fluid_mass_kg, two.fluid_mass_kg);
  EXPECT_EQ(one.barrier_x_m, two.barrier_x_m);
  std::printf("fluid mass %.17g kg, barrier at x = %.17g m\n", two.fluid_mass_kg, two.barrier_x_m);
}
