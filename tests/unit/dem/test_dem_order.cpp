// Spatial renumbering of the grains (System::sort_grains, docs/dem.md "Spatial order"): the
// permutation must carry every per-grain state, the Gear history and the contact springs, so
// that a sorted and an unsorted copy of the same system move alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/log.hpp"
#include "dem/system.hpp"

using bd::Vec3;
using namespace bd::dem;

namespace {
// 300 grains dropped into a box in an order unrelated to position (a shuffled lattice), with
// the Coulomb-limited tangential spring, then settled for 1 s, so that grain-grain and
// grain-wall springs carry static friction when the copies are compared.
System pile(const std::string& integ, int threads) {
  bd::log::ScopedLevel quiet(bd::log::Level::warn);
  Config c;
  c.integrator = integ;
  c.threads = threads;
  c.tangential_model = "spring";
  Material m;
  m.E_Pa = 1.0e8;
  m.restitution = 0.5;
  m.friction_mu = 0.5;
  System s(c, {m});
  std::vector<Vec3> at;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 5; ++k) at.emplace_back(0.22 + 0.42 * i, 0.22 + 0.42 * j, 0.22 + 0.42 * k);
  std::mt19937_64 rng(5);
  std::shuffle(at.begin(), at.end(), rng);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Vec3& x : at) s.add_grain(x, 0.18 + 0.02 * u(rng), 0, Vec3(0.3 * u(rng), 0.3 * u(rng), 0.0));
  BoxSpec b;
  b.lo_m = Vec3::Zero();
  b.hi_m = Vec3(4.3, 2.6, 4.0);
  s.add_box(b);
  s.initialise();
  const int n = static_cast<int>(1.0 / s.dt()) + 1;  // 1 s: fallen and nearly at rest
  s.substeps(n, s.dt());
  return s;
}

// Largest difference of a per-grain field between `a` (unsorted) and `b`, grain by grain (ids).
template <class F>
double worst(const System& a, const System& b, F field) {
  double w = 0.0;
  for (std::size_t id = 0; id < a.n_grains(); ++id)
    w = std::max(w, (field(a.grains(), id) - field(b.grains(), b.index_of_id(static_cast<int>(id)))).norm());
  return w;
}
}  // namespace

TEST(SpatialOrder, PermutationIsConsistentAndSpatial) {
  bd::log::ScopedLevel quiet(bd::log::Level::warn);
  System s = pile("gear", 1);
  const std::vector<Vec3> x_before = s.grains().x;
  const std::vector<int> p = s.sort_grains();
  const int n = static_cast<int>(s.n_grains());
  std::vector<int> seen(n, 0);
  for (int i = 0; i < n; ++i) {
    ASSERT_GE(p[i], 0);
    ASSERT_LT(p[i], n);
    ++seen[p[i]];
    EXPECT_EQ(s.ids()[p[i]], i);  // the grain added as i (never sorted before) is now at p[i]
    EXPECT_EQ(s.index_of_id(i), p[i]);
    EXPECT_EQ(s.grains().x[p[i]], x_before[i]);  // moved, not changed
  }
  EXPECT_EQ(*std::min_element(seen.begin(), seen.end()), 1);
  // x-major cells: the first half of the indices lies (on average) well below the second in x
  double x_lo = 0.0, x_hi = 0.0;
  for (int i = 0; i < n / 2; ++i) x_lo += s.grains().x[i].x();
  for (int i = n / 2; i < n; ++i) x_hi += s.grains().x[i].x();
  EXPECT_LT(x_lo / (n / 2), x_hi / (n - n / 2) - 0.5);
  EXPECT_EQ(s.n_sorts(), 1);
}

class SpatialOrderMotion : public ::testing::TestWithParam<std::tuple<std::string, int>> {};
TEST_P(SpatialOrderMotion, SortedCopyMovesLikeTheUnsorted) {
  const auto [integ, threads] = GetParam();
  System a = pile(integ, threads), b = pile(integ, threads);
  ASSERT_GT(a.diagnostics().n_contacts, 300);  // a settled pile: springs in use
  b.sort_grains();
  // Straight after the sort: the same state, bit for bit, by id (positions, velocities, Gear).
  EXPECT_EQ(worst(a, b, [](const Grains& g, std::size_t i) { return g.x[i]; }), 0.0);
  EXPECT_EQ(worst(a, b, [](const Grains& g, std::size_t i) { return g.x5[i]; }), 0.0);
  EXPECT_EQ(worst(a, b, [](const Grains& g, std::size_t i) { return g.w3[i]; }), 0.0);
  // One step: forces and torques from the permuted neighbour list and springs. A lost or
  // wrongly signed spring changes its pair's tangential force by up to 2 mu F_n, i.e. of the
  // order of a grain's weight (some 600 N; a wrong sign measured 3-9 kN here); the summation
  // order alone gives round-off: below 1e-9 N.
  a.step(a.dt());
  b.step(b.dt());
  EXPECT_LT(worst(a, b, [](const Grains& g, std::size_t i) { return g.f[i]; }), 1e-9);
  EXPECT_LT(worst(a, b, [](const Grains& g, std::size_t i) { return g.t[i]; }), 1e-9);
  // A thousand steps further (with neighbour-list rebuilds and a second sort half way):
  // round-off grows, but the settled pile does not amplify it beyond 1e-9 m.
  a.substeps(500, a.dt());
  b.substeps(500, b.dt());
  b.sort_grains();
  a.substeps(500, a.dt());
  b.substeps(500, b.dt());
  EXPECT_LT(worst(a, b, [](const Grains& g, std::size_t i) { return g.x[i]; }), 1e-9);
  EXPECT_LT(worst(a, b, [](const Grains& g, std::size_t i) { return g.v[i]; }), 1e-6);
  EXPECT_EQ(a.diagnostics().n_contacts, b.diagnostics().n_contacts);
}
INSTANTIATE_TEST_SUITE_P(IntegratorsThreads, SpatialOrderMotion,
                         ::testing::Values(std::make_tuple(std::string("gear"), 1), std::make_tuple(std::string("verlet"), 1),
                                           std::make_tuple(std::string("gear"), 2)));

// step() in halves (System::begin_step / finish_grains / end_step, used by the coupled loop to
// run the barrier's sub-cycle beside the DEM's forces): the same numbers as step(), whatever the
// order of the finished ranges; begin_step reads no external force, so one set after it counts.
TEST(SplitStep, HalvesInAnyRangeOrderGiveTheStepBitForBit) {
  for (const std::string integ : {"gear", "verlet"}) {
    System a = pile(integ, 1), b = pile(integ, 1);
    const long n = static_cast<long>(a.n_grains());
    for (int k = 0; k < 200; ++k) {
      const Vec3 push(0.0, 0.0, 5.0 * (k % 7));  // an external force that changes every step
      a.clear_external();
      for (long i = 0; i < n; i += 3) a.grains().f_ext[i] = push;
      a.step(a.dt());
      b.clear_external();
      b.begin_step(b.dt());
      for (long i = 0; i < n; i += 3) b.grains().f_ext[i] = push;  // set after the forces
      const long lo = (37 * k) % n, hi = std::min(n, lo + 41);
      b.finish_grains(hi, n);
      b.finish_grains(lo, hi);
      b.finish_grains(0, lo);
      b.end_step();
    }
    long differ = 0;
    for (long i = 0; i < n; ++i)
      differ += a.grains().x[i] != b.grains().x[i] || a.grains().v[i] != b.grains().v[i] ||
                a.grains().w[i] != b.grains().w[i];
    EXPECT_EQ(differ, 0) << integ;
    EXPECT_EQ(a.time_s(), b.time_s());
    EXPECT_GT(a.diagnostics().n_contacts, 300) << integ;
    // set_threads: a two-thread system switched to one thread steps on (different summation
    // order, so not compared bit for bit); begin_step refuses more than one thread.
    System c = pile(integ, 2);
    EXPECT_THROW(c.begin_step(c.dt()), std::logic_error);
    c.set_threads(1);
    EXPECT_EQ(c.n_threads(), 1);
    EXPECT_NO_THROW({ c.begin_step(c.dt()); c.finish_step(); });
  }
}
