// Grain-barrier contact at the barrier's nodes (paper Sec. 3.2, Eq. 3.5-3.7) with a rigid node
// grid, checked against statics and momentum balance (VERIFICATION.md "Coupled").
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "coupling/grain_node.hpp"
#include "dem/material.hpp"
#include "dem/system.hpp"

using namespace bd;

namespace {

// A flat square grid of nodes in the plane z = z0, spacing s, covering [-L, L]^2.
struct NodeGrid {
  std::vector<double> x, y, z, nx, ny, nz;
  NodeGrid(double L, double s, double z0) {
    for (double a = -L; a <= L + 1e-12; a += s)
      for (double b = -L; b <= L + 1e-12; b += s) {
        x.push_back(a), y.push_back(b), z.push_back(z0);
        nx.push_back(0), ny.push_back(0), nz.push_back(1);
      }
  }
  coupling::NodeView view() const {
    coupling::NodeView v;
    v.n = static_cast<int>(x.size());
    v.x = x.data(), v.y = y.data(), v.z = z.data();
    v.nx = nx.data(), v.ny = ny.data(), v.nz = nz.data();
    return v;
  }
};

coupling::GrainNodeParams params_for(const dem::Material& m, double r) {
  const dem::PairParams pp = dem::derive_pair(m, m, r, 1.0, true);
  coupling::GrainNodeParams p;
  p.E_star_Pa = pp.E_star_Pa;
  p.G_star_Pa = pp.G_star_Pa;
  p.A_s = pp.A_s;
  p.mu = pp.mu;
  return p;
}

dem::Material layer_material() {
  dem::Material m;
  m.E_Pa = 1e8;
  return m;
}

// 5 x 5 grains of radius r over [-0.8, 0.8]^2, each slightly into the plane z = 0 (deeper with
// x), one thread, velocity Verlet; not yet initialised.
dem::System grain_layer(const dem::Material& m, double r) {
  dem::Config cfg;
  cfg.threads = 1;
  cfg.integrator = "verlet";
  dem::System sys(cfg, {m});
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) sys.add_grain(Vec3(-0.8 + 0.4 * i, -0.8 + 0.4 * j, r - 0.02 - 0.004 * i), r);
  return sys;
}

// One call of two contacts on the same grains: `every` searched anew, `tested` applied with
// `grains_moved`; every force must agree to the last bit (same pairs in the same order).
// Returns the number of contacts.
int expect_forces_of_a_new_search(dem::System& sys, const NodeGrid& a, const NodeGrid& b,
                                  coupling::GrainNodeContact& every, coupling::GrainNodeContact& tested,
                                  bool grains_moved, int step) {
  auto& G = sys.grains();
  const int n = a.view().n;
  std::vector<double> fa(3 * n, 0.0), fb(3 * n, 0.0);
  sys.clear_external();
  every.search_now(coupling::GrainView::of(G), a.view());
  const auto ta = every.apply(G, a.view(), 1e-5, fa.data(), fa.data() + n, fa.data() + 2 * n, false);
  const std::vector<Vec3> ga = G.f_ext;
  sys.clear_external();
  const auto tb = tested.apply(G, b.view(), 1e-5, fb.data(), fb.data() + n, fb.data() + 2 * n, grains_moved);
  EXPECT_EQ(ta.n_contacts, tb.n_contacts) << "step " << step;
  EXPECT_EQ(ta.force_on_barrier_N, tb.force_on_barrier_N) << "step " << step;
  for (size_t i = 0; i < G.size(); ++i) EXPECT_EQ(ga[i], G.f_ext[i]) << "grain " << i << " step " << step;
  for (int i = 0; i < 3 * n; ++i) EXPECT_EQ(fa[i], fb[i]) << "node force " << i << " step " << step;
  return ta.n_contacts;
}

}  // namespace

// Grains resting against the barrier under gravity (VERIFICATION.md "Coupled": contact force =
// weight component along the slope, 3 %). A frictionless bed inclined at 25 deg (the channel
// frame: bed z = 0, gravity g (sin a, 0, -cos a)) carries the normal component; a vertical node
// net at x = 0 stops two rows of grains, so it must carry exactly m g sin a along x. Friction is
// zero everywhere so the bed takes no along-slope load and nothing can roll.
TEST(GrainNode, GrainsRestingAgainstNetCarryWeightAlongSlope) {
  dem::Material m;
  m.E_Pa = 1e8;
  m.restitution = 0.3;
  m.friction_mu = 0.0;
  const double theta = 25.0 * M_PI / 180.0, g0 = 9.81, r = 0.2;
  dem::Config cfg;
  cfg.threads = 1;  // tiny systems: threading costs more than it gives
  cfg.gravity_m_s2 = Vec3(g0 * std::sin(theta), 0, -g0 * std::cos(theta));
  cfg.integrator = "verlet";
  dem::System sys(cfg, {m});
  sys.add_wall(dem::make_plane(Vec3::Zero(), Vec3::UnitZ()));
  for (int row = 0; row < 2; ++row)
    for (int i = 0; i < 4; ++i) sys.add_grain(Vec3(-r - 0.01 - row * (2 * r + 0.02), -0.9 + 0.6 * i, r), r);
  sys.initialise();
  double mass = 0;
  for (size_t i = 0; i < sys.n_grains(); ++i) mass += sys.grains().m[i];
  // Net in the plane x = 0: nodes on a (y, z) grid of spacing 0.1 m, normal -x (towards the grains).
  std::vector<double> x, y, z, nx, ny, nz;
  for (double b = -1.5; b <= 1.5 + 1e-12; b += 0.1)
    for (double c = 0.0; c <= 1.5 + 1e-12; c += 0.1)
      x.push_back(0), y.push_back(b), z.push_back(c), nx.push_back(-1), ny.push_back(0), nz.push_back(0);
  coupling::NodeView v;
  v.n = static_cast<int>(x.size());
  v.x = x.data(), v.y = y.data(), v.z = z.data(), v.nx = nx.data(), v.ny = ny.data(), v.nz = nz.data();
  coupling::GrainNodeParams p = params_for(m, r);
  coupling::GrainNodeContact contact(v.n, r, p);
  const double dt = sys.dt();
  coupling::GrainNodeTotals tot;
  for (int k = 0; k < static_cast<int>(4.0 / dt); ++k) {
    sys.clear_external();
    tot = contact.apply(sys.grains(), v, dt, nullptr, nullptr, nullptr);
    sys.step(dt);
  }
  const double along = mass * g0 * std::sin(theta);
  EXPECT_NEAR(tot.force_on_barrier_N.x(), along, 0.03 * along);
  EXPECT_NEAR(-tot.normal_force_N, along, 0.03 * along);  // normal -x: pushed along +x
  EXPECT_NEAR(tot.force_on_barrier_N.z(), 0.0, 0.03 * along);
  EXPECT_LT(sys.diagnostics().kinetic_energy_J, 1e-6 * mass * g0 * r);
  EXPECT_EQ(sys.diagnostics().n_in, 8);
}

// Impulse balance (VERIFICATION.md "Coupled", 2 %): the time integral of the force on the
// barrier equals the momentum the grain loses, for an oblique impact without gravity.
TEST(GrainNode, ImpulseOnBarrierEqualsMomentumLost) {
  dem::Material m;
  m.E_Pa = 1e8;
  m.restitution = 0.6;
  dem::Config cfg;
  cfg.threads = 1;  // tiny systems: threading costs more than it gives
  cfg.gravity_m_s2 = Vec3::Zero();
  for (const char* integ : {"verlet", "gear"}) {
    cfg.integrator = integ;
    dem::System sys(cfg, {m});
    sys.add_grain(Vec3(0, 0, 0.35), 0.25, 0, Vec3(1.0, 0.5, -3.0));
    sys.initialise();
    NodeGrid net(1.5, 0.12, 0.0);
    coupling::GrainNodeContact contact(static_cast<int>(net.x.size()), 0.25, params_for(m, 0.25));
    const Vec3 p0 = sys.grains().m[0] * sys.grains().v[0];
    Vec3 impulse = Vec3::Zero();
    const double dt = sys.dt();
    for (int k = 0; k < static_cast<int>(0.5 / dt); ++k) {
      sys.clear_external();
      impulse += dt * contact.apply(sys.grains(), net.view(), dt, nullptr, nullptr, nullptr).force_on_barrier_N;
      sys.step(dt);
    }
    const Vec3 lost = p0 - sys.grains().m[0] * sys.grains().v[0];
    ASSERT_GT(lost.norm(), 0.5 * p0.norm()) << integ << ": the grain must have bounced";
    EXPECT_NEAR(impulse.z(), lost.z(), 0.02 * lost.norm()) << integ;
    EXPECT_NEAR(impulse.x(), lost.x(), 0.02 * lost.norm()) << integ;
    EXPECT_NEAR(impulse.y(), lost.y(), 0.02 * lost.norm()) << integ;
    EXPECT_GT(sys.grains().v[0].z(), 0.0) << integ;  // it rebounds
  }
}

// Grains smaller than the node spacing pass through the net (paper Sec. 3.2): a grain of radius
// 0.1 m falling through the centre of a 0.3 m opening meets no node.
TEST(GrainNode, SmallGrainPassesThroughOpening) {
  dem::Material m;
  dem::Config cfg;
  cfg.threads = 1;  // tiny systems: threading costs more than it gives
  cfg.gravity_m_s2 = Vec3(0, 0, -9.81);
  cfg.integrator = "verlet";
  dem::System sys(cfg, {m});
  sys.add_grain(Vec3(0.15, 0.15, 0.5), 0.1);
  sys.initialise();
  NodeGrid net(1.5, 0.3, 0.0);
  coupling::GrainNodeContact contact(static_cast<int>(net.x.size()), 0.1, params_for(m, 0.1));
  int contacts = 0;
  for (int k = 0; k < static_cast<int>(0.6 / sys.dt()); ++k) {
    sys.clear_external();
    contacts += contact.apply(sys.grains(), net.view(), sys.dt(), nullptr, nullptr, nullptr).n_contacts;
    sys.step(sys.dt());
  }
  EXPECT_EQ(contacts, 0);
  EXPECT_LT(sys.grains().x[0].z(), -0.5);
}

// Node normals of a flat CCW triangle pair are the plane normal.
TEST(GrainNode, NodeNormalsOfFlatMesh) {
  const double x[4] = {0, 1, 1, 0}, y[4] = {0, 0, 1, 1}, z[4] = {0, 0, 0, 0};
  double nx[4], ny[4], nz[4];
  coupling::node_normals(4, x, y, z, {{0, 1, 2}, {0, 2, 3}}, nx, ny, nz);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(nz[i], 1.0, 1e-15);
}

// The candidate pairs kept over a shell sub-cycle (apply with grains_moved = false) give the same
// forces as a full search at every call, while nodes move by up to several skins: the sub-cycle
// changes the work, not the answer. Reference: the full search; tolerance: exact (same pairs in
// the same order, so the same floating-point sums).
TEST(GrainNode, HeldGrainsReuseCandidatesWithTheSameForces) {
  const dem::Material m = layer_material();
  const double r = 0.2;
  dem::System sys = grain_layer(m, r);
  sys.initialise();
  for (size_t i = 0; i < sys.n_grains(); ++i) sys.grains().v[i] = Vec3(0.1 * i, -0.05, -0.2);
  NodeGrid a(1.2, 0.1, 0.0), b(1.2, 0.1, 0.0);
  const coupling::GrainNodeParams p = params_for(m, r);
  coupling::GrainNodeContact full(a.view().n, r, p), held(b.view().n, r, p);
  const int n = a.view().n;
  auto& G = sys.grains();
  for (int step = 0; step < 40; ++step) {
    // Nodes rise towards the grains, 40 steps of 1.5 mm: 60 mm in all, six skins of 10 mm.
    for (int i = 0; i < n; ++i) a.z[i] = b.z[i] = 0.0015 * step * (1.0 + 0.3 * std::sin(7.0 * a.x[i]));
    expect_forces_of_a_new_search(sys, a, b, full, held, step == 0, step);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(full.n_searches(), held.n_searches());
  EXPECT_GT(held.n_searches(), 1);  // the nodes left the skin, so the held contact searched again
  EXPECT_GT(full.apply(G, a.view(), 1e-5, nullptr, nullptr, nullptr).n_contacts, 0);
}

// Candidates kept across moving grains (apply with grains_moved = true: update_candidates()
// searches again only once grains and nodes have together travelled half the skin): the same
// forces as a search at every call, while the grains sink 1.2 mm and slide 0.8 mm per call and
// the nodes rise 0.5 mm, 80 mm of grain travel in all (eight skins of 10 mm). Reference: the
// search at every call; tolerance: exact (candidates ordered by grain and node, so a kept
// superset sums the same pairs in the same order). With the half-skin rule replaced by "never
// search again", the contacts of the later calls are missed and the check fails.
TEST(GrainNode, MovingGrainsKeepCandidatesWithTheSameForces) {
  const dem::Material m = layer_material();
  const double r = 0.2;
  dem::System sys = grain_layer(m, r);
  sys.initialise();
  auto& G = sys.grains();
  for (size_t i = 0; i < G.size(); ++i) G.x[i].z() += 0.04;  // start above the net
  for (size_t i = 0; i < G.size(); ++i) G.v[i] = Vec3(0.08, 0.0, -0.12);
  NodeGrid a(1.2, 0.1, 0.0), b(1.2, 0.1, 0.0);
  const coupling::GrainNodeParams p = params_for(m, r);
  coupling::GrainNodeContact every(a.view().n, r, p), kept(b.view().n, r, p);
  const int n = a.view().n;
  int touching = 0;
  for (int step = 0; step < 60; ++step) {
    for (size_t i = 0; i < G.size(); ++i) G.x[i] += Vec3(0.0008, 0.0, -0.0012 * (1.0 + 0.1 * std::sin(double(i))));
    for (int i = 0; i < n; ++i) a.z[i] = b.z[i] = 0.0005 * step * (1.0 + 0.3 * std::sin(7.0 * a.x[i]));
    touching += expect_forces_of_a_new_search(sys, a, b, every, kept, true, step) > 0;
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(touching, 30);
  EXPECT_LT(kept.n_searches(), every.n_searches() / 2);
  EXPECT_GT(kept.n_searches(), 4);  // eight skins of travel: searched again on the way
}

// The concurrent sub-cycle's use (sim, "Barrier and grains concurrently"): the candidates searched
// once by search_now(), then apply() without searching gives the forces of apply() searching
// itself; candidate_grains() spans every grain with a candidate; and a node that has left the
// skin since, which would need a search, stops the call with a NumericalError instead.
TEST(GrainNode, SearchedOnceThenHeldWithoutSearching) {
  const dem::Material m = layer_material();
  const double r = 0.2;
  dem::System sys = grain_layer(m, r);
  sys.add_grain(Vec3(5.0, 5.0, 3.0), r);  // far from the net: never a candidate
  sys.initialise();
  auto& G = sys.grains();
  NodeGrid a(1.2, 0.1, 0.0), b(1.2, 0.1, 0.0);
  const coupling::GrainNodeParams p = params_for(m, r);
  coupling::GrainNodeContact self(a.view().n, r, p), pre(b.view().n, r, p);
  const int n = a.view().n;
  std::vector<double> fa(3 * n, 0.0), fb(3 * n, 0.0);
  const auto ta = self.apply(G, a.view(), 1e-5, fa.data(), fa.data() + n, fa.data() + 2 * n, true);
  const std::vector<Vec3> ga = G.f_ext;
  sys.clear_external();
  pre.search_now(coupling::GrainView::of(G), b.view());
  const auto range = pre.candidate_grains();
  EXPECT_EQ(range[0], 0);
  EXPECT_EQ(range[1], 25);  // the far grain (index 25) is outside
  const auto tb = pre.apply(coupling::GrainView::of(G), b.view(), 1e-5, fb.data(), fb.data() + n, fb.data() + 2 * n,
                            false, false);
  ASSERT_GT(ta.n_contacts, 0);
  EXPECT_EQ(ta.n_contacts, tb.n_contacts);
  EXPECT_EQ(ta.force_on_barrier_N, tb.force_on_barrier_N);
  for (size_t i = 0; i < G.size(); ++i) EXPECT_EQ(ga[i], G.f_ext[i]);
  for (int i = 0; i < 3 * n; ++i) ASSERT_EQ(fa[i], fb[i]) << "node force " << i;
  EXPECT_EQ(self.n_searches(), pre.n_searches());
  b.z[7] += 2.0 * pre.skin_m();  // one node jumps by two skins
  try {
    pre.apply(coupling::GrainView::of(G), b.view(), 1e-5, nullptr, nullptr, nullptr, false, false);
    ADD_FAILURE() << "no NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.module(), "coupling");
    EXPECT_NE(e.cause().find("moved more than the contact skin"), std::string::npos) << e.cause();
  }
}

// Renumbered grains (dem::System::sort_grains, docs/dem.md "Spatial order"): the contact's
// springs (tangential elongation of each grain-node pair) must follow their grains. Two copies of
// the same grains and nodes, one renumbered half way; the grain forces by add_grain number and
// the node forces must stay equal up to the order of summation (1e-9 relative). Without the
// renumbering of the springs, the copies differ at the order of the tangential forces.
TEST(GrainNode, SpringsFollowRenumberedGrains) {
  dem::Material m;
  m.E_Pa = 1e8;
  m.friction_mu = 0.8;
  dem::Config cfg;
  cfg.threads = 1;
  cfg.integrator = "verlet";
  dem::System a_sys(cfg, {m}), b_sys(cfg, {m});
  const double r = 0.2;
  for (dem::System* s : {&a_sys, &b_sys}) {
    for (int j = 4; j >= 0; --j)  // y-major, so that the x-major sort moves them
      for (int i = 0; i < 5; ++i) s->add_grain(Vec3(-0.8 + 0.4 * i, -0.8 + 0.4 * j, r - 0.02 - 0.004 * i), r);
    s->initialise();
    for (size_t i = 0; i < s->n_grains(); ++i) s->grains().v[i] = Vec3(0.3 + 0.05 * i, -0.2, -0.1);
  }
  NodeGrid a(1.2, 0.1, 0.0), b(1.2, 0.1, 0.0);
  const coupling::GrainNodeParams p = params_for(m, r);
  coupling::GrainNodeContact ca(a.view().n, r, p), cb(b.view().n, r, p);
  const int n = a.view().n;
  std::vector<double> fa(3 * n), fb(3 * n);
  double worst_g = 0.0, worst_n = 0.0, scale = 0.0;
  for (int step = 0; step < 30; ++step) {
    for (int i = 0; i < n; ++i) a.z[i] = b.z[i] = 0.0005 * step;
    if (step == 15) {
      const std::vector<int> perm = b_sys.sort_grains();
      int moved = 0;
      for (size_t i = 0; i < perm.size(); ++i) moved += perm[i] != static_cast<int>(i);
      ASSERT_GT(moved, 10);
      cb.renumber(perm);
    }
    a_sys.clear_external();
    b_sys.clear_external();
    std::fill(fa.begin(), fa.end(), 0.0);
    std::fill(fb.begin(), fb.end(), 0.0);
    ca.apply(a_sys.grains(), a.view(), 1e-4, fa.data(), fa.data() + n, fa.data() + 2 * n, true);
    cb.apply(b_sys.grains(), b.view(), 1e-4, fb.data(), fb.data() + n, fb.data() + 2 * n, true);
    for (size_t id = 0; id < a_sys.n_grains(); ++id) {
      const Vec3& f1 = a_sys.grains().f_ext[id];
      const Vec3& f2 = b_sys.grains().f_ext[b_sys.index_of_id(static_cast<int>(id))];
      scale = std::max(scale, f1.norm());
      worst_g = std::max(worst_g, (f1 - f2).norm());
    }
    for (int i = 0; i < 3 * n; ++i) worst_n = std::max(worst_n, std::abs(fa[i] - fb[i]));
  }
  EXPECT_GT(ca.n_springs(), 10);  // tangential history in use
  EXPECT_GT(scale, 10.0);
  EXPECT_LT(worst_g, 1e-9 * scale);
  EXPECT_LT(worst_n, 1e-9 * scale);
}
