// Unit checks of the DEM building blocks: pair derivations, contact laws, neighbour list,
// conservation, walls, outflow, generation, input errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "core/error.hpp"
#include "core/log.hpp"
#include "dem/contact.hpp"
#include "dem/generate.hpp"
#include "dem/material.hpp"
#include "dem/neighbor.hpp"
#include "dem/system.hpp"

using bd::Vec3;
using namespace bd::dem;

namespace {
struct Quiet {
  Quiet() { bd::log::set_level(bd::log::Level::warn); }
} quiet;
}  // namespace

TEST(Material, ReducedModuliOfEqualMaterials) {
  Material m;
  m.E_Pa = 2e9;
  m.nu = 0.25;
  // 1/E* = 2 (1 - nu^2)/E for equal materials (Hertz); 1/G* = 4 (2 - nu)(1 + nu)/E (Mindlin).
  EXPECT_NEAR(reduced_modulus(m, m), 2e9 / (2 * (1 - 0.0625)), 1e-6);
  EXPECT_NEAR(reduced_shear_modulus(m, m), 2e9 / (4 * 1.75 * 1.25), 1e-6);
}

TEST(Material, RayleighStepFormula) {
  Material m;  // E = 1e8, nu = 0.3, rho = 3500
  const double G = 1e8 / 2.6;
  // VERIFICATION.md: dt_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
  EXPECT_NEAR(rayleigh_time_step(0.1, m), std::numbers::pi * 0.1 * std::sqrt(3500 / G) / (0.1631 * 0.3 + 0.8766), 1e-15);
  const auto p = plan_time_step({m}, 0.1, 10.0, 50.0, 0.2, -1.0);
  EXPECT_EQ(p.limited_by, "hertz");
  EXPECT_NEAR(p.dt_s, p.t_contact_s / 50.0, 1e-15);
  EXPECT_EQ(plan_time_step({m}, 0.1, 10.0, 50.0, 0.2, 1e-5).limited_by, "user");
}

TEST(Material, BrilliantovSeriesFirstOrder) {
  // For small beta the numerical e(beta) follows 1 - C1 beta to O(beta^2) (Schwager & Poeschel).
  const double b = 1e-3;
  EXPECT_NEAR((1.0 - brilliantov_restitution(b)) / b, 1.15344, 2e-3);
  EXPECT_NEAR(brilliantov_restitution(0.0), 1.0, 1e-6);  // elastic
  const double beta = brilliantov_beta_for_restitution(0.7);
  EXPECT_NEAR(brilliantov_restitution(beta), 0.7, 1e-8);
}

TEST(Material, PeakDampingRatioAndStabilityFloor) {
  // zeta at the largest overlap = A omega_max / 3 with omega_max t_c = 4.03 for any Hertz
  // collision (tangent stiffness 2 E* sqrt(R* delta_max); 4.03 = 1.369 x 2.944, rounded): 0.5 %.
  Material m;
  m.E_Pa = 2e9;
  m.restitution = 0.5;
  const double r = 0.1, mass = m.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const PairParams p = derive_pair(m, m, 0.175, 1.0, false);
  const double tc = hertz_contact_time(0.5 * mass, 0.5 * r, p.E_star_Pa, 10.0);
  const double z = brilliantov_peak_damping_ratio(p.A_s, 0.5 * mass, 0.5 * r, p.E_star_Pa, 10.0);
  EXPECT_NEAR(z, p.A_s * 4.03 / (3.0 * tc), 0.005 * z);
  // The standard-case grains (z = 0.81, zeta_t = 0.215): the dense impact of
  // tests/verification/dem/test_dense_impact.cpp blows up with Gear at 30 steps per contact and
  // runs at 40 (docs/dem.md Sec. 6), so the Gear floor must lie in (30, 45]; Verlet's below 10.
  const double ng = min_stable_steps_per_contact("gear", z, p.zeta_t);
  const double nv = min_stable_steps_per_contact("verlet", z, p.zeta_t);
  EXPECT_GT(ng, 30.0);
  EXPECT_LE(ng, 45.0);
  EXPECT_LT(nv, 10.0);
  // more damping never lowers the floor
  EXPECT_GE(min_stable_steps_per_contact("gear", 1.2 * z, p.zeta_t), ng);
  EXPECT_GE(min_stable_steps_per_contact("gear", 0.5, 0.0), min_stable_steps_per_contact("gear", 0.3, 0.0));
}

TEST(Contact, HertzNormalAndClamp) {
  const double F = hertz_brilliantov_normal(1e-4, 0.0, 0.05, 1e9, 0.0);
  EXPECT_NEAR(F, 4.0 / 3.0 * 1e9 * std::sqrt(0.05) * std::pow(1e-4, 1.5), 1e-9);
  EXPECT_EQ(hertz_brilliantov_normal(-1e-4, 0.0, 0.05, 1e9, 0.0), 0.0);
  EXPECT_EQ(hertz_brilliantov_normal(1e-4, -10.0, 0.05, 1e9, 1e-3), 0.0);  // would pull: clamped
}

TEST(Contact, SpringCoulombLimitAndRelease) {
  Vec3 zeta = Vec3::Zero();
  const Vec3 n = Vec3::UnitZ(), vt(1.0, 0, 0);
  Vec3 F = tangential_spring_coulomb(zeta, n, vt, 1e-3, 1e4, 0.0, 0.5, 100.0);
  EXPECT_NEAR(F.x(), -10.0, 1e-12);  // k zeta = 1e4 * 1e-3, below mu Fn = 50
  for (int k = 0; k < 10; ++k) F = tangential_spring_coulomb(zeta, n, vt, 1e-3, 1e4, 0.0, 0.5, 100.0);
  EXPECT_NEAR(F.norm(), 50.0, 1e-9);                // Coulomb limit
  EXPECT_NEAR(zeta.norm() * 1e4, 50.0, 1e-9);       // truncated spring
  F = tangential_spring_coulomb(zeta, n, vt, 1e-3, 1e4, 0.0, 0.5, 100.0, true);
  EXPECT_EQ(zeta.norm(), 0.0);                      // paper Sec. 3.2: released
  const Vec3 Fv = tangential_viscous_coulomb(vt, 100.0, 0.5, 10.0);
  EXPECT_NEAR(Fv.x(), -10.0, 1e-12);
  EXPECT_NEAR(tangential_viscous_coulomb(vt, 10.0, 0.5, 10.0).x(), -5.0, 1e-12);
}

TEST(Neighbor, MatchesBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 500;
  std::vector<Vec3> x(n);
  std::vector<double> r(n);
  std::vector<uint8_t> act(n, 1);
  for (int i = 0; i < n; ++i) {
    x[i] = Vec3(u(rng) * 3, u(rng) * 2, u(rng));
    r[i] = 0.02 + 0.05 * u(rng);
  }
  act[7] = 0;
  NeighborList nl;
  const double skin = 0.03;
  nl.build(x, r, act, skin);
  std::set<std::pair<int, int>> got, ref;
  for (int i = 0; i < n; ++i)
    for (int k = nl.row[i]; k < nl.row[i + 1]; ++k) got.insert({i, nl.col[k]});
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (act[i] && act[j] && (x[i] - x[j]).norm() < r[i] + r[j] + skin) ref.insert({i, j});
  EXPECT_EQ(got, ref);
  EXPECT_FALSE(nl.needs_rebuild(x, act, 0.0));
  x[3].x() += 0.6 * skin;
  EXPECT_TRUE(nl.needs_rebuild(x, act, 0.0));
  x[4].x() = std::nan("");
  EXPECT_THROW(nl.needs_rebuild(x, act, 0.0), bd::NumericalError);
}

namespace {
// Dense random gas in free space (no gravity, no walls): momentum and angular momentum of the
// grains must be conserved by the pair forces (Newton's third law, torque arms r - delta/2).
System gas(const std::string& integ, int threads) {
  Config c;
  c.gravity_m_s2 = Vec3::Zero();
  c.integrator = integ;
  c.threads = threads;
  Material m;
  m.restitution = 0.7;
  System s(c, {m});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        s.add_grain(Vec3(0.45 * i, 0.45 * j, 0.45 * k), 0.2 + 0.02 * u(rng), 0, Vec3(u(rng), u(rng), u(rng)),
                    Vec3(u(rng), u(rng), u(rng)));
  s.initialise();
  return s;
}
void momenta(const System& s, Vec3& p, Vec3& L) {
  const auto& g = s.grains();
  p.setZero();
  L.setZero();
  for (std::size_t i = 0; i < g.size(); ++i) {
    p += g.m[i] * g.v[i];
    L += g.m[i] * g.x[i].cross(g.v[i]) + g.w[i] / g.inv_I[i];
  }
}
}  // namespace

class Conservation : public ::testing::TestWithParam<std::string> {};
TEST_P(Conservation, MomentumAndAngularMomentum) {
  System s = gas(GetParam(), 1);
  Vec3 p0, L0, p1, L1;
  momenta(s, p0, L0);
  s.substeps(2000, s.dt());
  momenta(s, p1, L1);
  const auto d = s.diagnostics();
  EXPECT_GT(d.n_neighbor_builds, 1);
  // Pair forces cancel exactly up to round-off: 1e-10 relative to the momentum scale.
  const double scale = 216 * 0.2 * 0.2 * 0.2 * 3500 * 4.0;
  EXPECT_LT((p1 - p0).norm(), 1e-10 * scale);
  // Angular momentum: velocity Verlet conserves it to round-off; the Gear predictor-corrector is
  // not a symplectic/conserving scheme, its drift is a truncation error (required < 1e-8 rel.).
  EXPECT_LT((L1 - L0).norm(), (GetParam() == "verlet" ? 1e-10 : 1e-8) * scale * 3.0);
}
INSTANTIATE_TEST_SUITE_P(Integrators, Conservation, ::testing::Values("gear", "verlet"));

TEST(Threads, OneAndTwoThreadsAgree) {
  System a = gas("gear", 1), b = gas("gear", 2);
  a.substeps(200, a.dt());
  b.substeps(200, b.dt());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.n_grains(); ++i) worst = std::max(worst, (a.grains().x[i] - b.grains().x[i]).norm());
  // Only the summation order of forces differs: round-off level after 200 steps.
  EXPECT_LT(worst, 1e-9);
}

TEST(Walls, GrainRestsOnChannelBottomWithHertzOverlap) {
  Config c;
  c.threads = 1;
  Material m;
  m.restitution = 0.3;
  System s(c, {m});
  const double R = 0.2;
  s.add_grain(Vec3(5, 0, R + 0.01), R);
  ChannelSpec ch;
  ch.radius_m = 4.0;
  ch.x_begin_m = 0;
  ch.x_end_m = 10;
  s.add_channel(ch);
  s.substeps(static_cast<int>(3.0 / s.dt()), s.dt());
  // Static Hertz overlap under the weight, R* = r (wall primitive): m g = (4/3) E* sqrt(r) d^1.5.
  const double mass = s.grains().m[0];
  const double Es = reduced_modulus(m, m);
  const double d_ref = std::pow(mass * 9.81 / (4.0 / 3.0 * Es * std::sqrt(R)), 2.0 / 3.0);
  EXPECT_NEAR(R - s.grains().x[0].z(), d_ref, 0.01 * d_ref);
  EXPECT_NEAR(s.grains().x[0].y(), 0.0, 1e-9);
}

TEST(Walls, OutflowRemovesAndCounts) {
  Config c;
  c.gravity_m_s2 = Vec3::Zero();
  c.threads = 1;
  System s(c, {Material{}});
  ChannelSpec ch;
  ch.x_begin_m = 0;
  ch.x_end_m = 2;
  s.add_channel(ch);
  s.add_grain(Vec3(1.5, 0, 1), 0.1, 0, Vec3(5, 0, 0));
  s.add_grain(Vec3(1.0, 0, 1), 0.1, 0, Vec3(0, 0, 0));
  s.substeps(2000, 1e-4);  // 0.2 s: the first grain crosses x = 2 after 0.1 s
  const auto d = s.diagnostics();
  EXPECT_EQ(d.n_out, 1);
  EXPECT_EQ(d.n_in, 1);
  EXPECT_NEAR(d.mass_out_kg, s.grains().m[0], 1e-12);
  EXPECT_EQ(s.grains().active[0], 0);
}

TEST(Generate, NonOverlappingReproducibleAndEnriched) {
  GenerationConfig g;
  g.lo_m = Vec3(0, -3, 0);
  g.hi_m = Vec3(10, 3, 4);
  g.channel_radius_m = 4.0;
  g.channel_z_m = 4.0;
  g.target_count = 600;
  g.front_enrichment = 2.0;
  g.seed = 42;
  const auto a = generate_grains(g), b = generate_grains(g);
  ASSERT_EQ(a.x_m.size(), 600u);
  EXPECT_EQ(a.x_m, b.x_m);
  int front = 0;
  for (std::size_t i = 0; i < a.x_m.size(); ++i) {
    EXPECT_GE(a.r_m[i], 0.10);
    EXPECT_LE(a.r_m[i], 0.25);
    const Vec3 p = a.x_m[i];
    EXPECT_LE(std::hypot(p.y(), p.z() - 4.0), 4.0 - a.r_m[i] + 1e-12);
    for (std::size_t j = 0; j < i; ++j) ASSERT_GE((a.x_m[j] - p).norm(), a.r_m[i] + a.r_m[j]);
    front += p.x() > 5.0;
  }
  // density 1 + 2 s: expected front share (integral of 1+2s over [0.5,1]) / 2 = 0.625
  EXPECT_NEAR(front / 600.0, 0.625, 0.06);
  g.target_count = 0;
  g.target_volume_m3 = 5.0;
  const auto v = generate_grains(g);
  EXPECT_GE(v.volume_m3, 5.0);
  g.r_min_m = -1;
  EXPECT_THROW(generate_grains(g), bd::InputError);
}

TEST(Inputs, BadNamesAndMaterialsThrow) {
  Config c;
  c.integrator = "rk4";
  System s(c, {Material{}});
  s.add_grain(Vec3::Zero(), 0.1);
  EXPECT_THROW(s.initialise(), bd::InputError);
  Material bad;
  bad.nu = 0.7;
  System s2(Config{}, {bad});
  s2.add_grain(Vec3::Zero(), 0.1);
  EXPECT_THROW(s2.initialise(), bd::InputError);
  System s3(Config{}, {Material{}});
  EXPECT_THROW(s3.add_grain(Vec3::Zero(), -0.1), bd::InputError);
}

TEST(Numerics, OverlapBlowUpRaisesNumericalError) {
  Config c;
  c.gravity_m_s2 = Vec3::Zero();
  c.threads = 1;
  Material m;
  m.E_Pa = 1e4;  // far too soft for a 50 m/s impact
  System s(c, {m});
  s.add_grain(Vec3(-0.11, 0, 0), 0.1, 0, Vec3(25, 0, 0));
  s.add_grain(Vec3(0.11, 0, 0), 0.1, 0, Vec3(-25, 0, 0));
  EXPECT_THROW(s.substeps(2000, 1e-4), bd::NumericalError);
}

TEST(Example, GeneratedBlockFlowsOutOfOpenChannel) {
  // Grains-only chute, project convention: half-pipe R = 4 m along x, closed upstream end,
  // open downstream end, gravity tilted 15 deg toward +x. Mass bookkeeping must close exactly.
  GenerationConfig gc;
  gc.lo_m = Vec3(0.0, -4.0, 0.0);
  gc.hi_m = Vec3(3.0, 4.0, 2.0);
  gc.channel_radius_m = 4.0;
  gc.channel_z_m = 4.0;
  gc.target_count = 300;
  gc.front_enrichment = 1.0;
  gc.seed = 5;
  const auto gen = generate_grains(gc);
  Config c;
  const double th = 15.0 * std::numbers::pi / 180.0;
  c.gravity_m_s2 = 9.81 * Vec3(std::sin(th), 0.0, -std::cos(th));
  c.threads = 1;
  Material m;
  m.E_Pa = 1e8;
  System s(c, {m});
  double total = 0.0;
  for (std::size_t i = 0; i < gen.x_m.size(); ++i) s.add_grain(gen.x_m[i], gen.r_m[i]);
  ChannelSpec ch;
  ch.radius_m = 4.0;
  ch.x_begin_m = 0.0;
  ch.x_end_m = 4.0;
  s.add_channel(ch);
  s.initialise();
  for (std::size_t i = 0; i < s.n_grains(); ++i) total += s.grains().m[i];
  s.substeps(static_cast<int>(1.5 / s.dt()), s.dt());
  const auto d = s.diagnostics();
  double in = 0.0;
  for (std::size_t i = 0; i < s.n_grains(); ++i)
    if (s.grains().active[i]) in += s.grains().m[i];
  EXPECT_GT(d.n_out, 0);
  EXPECT_EQ(d.n_in + d.n_out, 300);
  EXPECT_NEAR(in + d.mass_out_kg, total, 1e-9 * total);
  EXPECT_LT(d.max_overlap_seen, 0.3);  // soft peer material (E = 1e8 Pa); finite and bounded
}
