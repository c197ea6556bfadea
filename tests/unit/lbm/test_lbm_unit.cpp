// Unit checks of the fluid module: converter, collision invariants, geometry, API.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "../../verification/lbm/cases.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "lbm/kernel.hpp"
#include "lbm/solver.hpp"
#include "lbm/units.hpp"

using namespace bd;
using namespace bd::lbm;

TEST(Converter, MachLimitSetsDtAndTau) {
  FluidConfig c;  // paper debris: mu_pl = 50 Pa s, rho = 1500, dx = 0.1 m, u_max = 10 m/s
  c.rheology.name = "bingham_capped";
  Converter u(c);
  // dt = u_lattice_max dx / u_max = 0.1 * 0.1 / 10 = 1e-3 s (exact arithmetic of the rule)
  EXPECT_NEAR(u.dt_s(), 1e-3, 1e-15);
  // tau = 1/2 + 3 nu dt / dx^2 (paper Eq. 2.4) with nu = 50 / 1500
  EXPECT_NEAR(u.tau(), 0.5 + 3.0 * (50.0 / 1500.0) * 1e-3 / 0.01, 1e-12);
  EXPECT_NEAR(u.velocity_to_si(u.velocity_to_lu(3.0)), 3.0, 1e-12);
}

TEST(Converter, TauLimitLowersDtForViscousFluid) {
  FluidConfig c;
  c.rheology.name = "newtonian";
  c.rheology.mu_Pa_s = 5000.0;  // very viscous: Mach dt would give tau >> 1
  Converter u(c);
  EXPECT_NEAR(u.tau(), c.tau_max, 1e-12);
  EXPECT_STREQ(u.dt_reason(), "tau limit");
}

TEST(Converter, RejectsTauBelowBand) {
  FluidConfig c;
  c.rheology.name = "newtonian";
  c.rheology.mu_Pa_s = 1e-3;  // water at dx = 0.1 m: tau - 1/2 ~ 1e-8
  c.rho_kg_m3 = 1000;
  EXPECT_THROW(Converter{c}, InputError);
  c.rheology.name = "nonsense";
  EXPECT_THROW(Converter{c}, InputError);
}

TEST(Converter, RejectsUnknownSurfaceReconstruction) {
  FluidConfig c;
  c.rheology.name = "bingham_capped";  // paper debris at dx = 0.1 m: tau_pl = 0.51, valid
  EXPECT_NO_THROW(Converter{c});
  c.surface_reconstruction = "normal";
  EXPECT_NO_THROW(Converter{c});
  c.surface_reconstruction = "both";
  try {
    Converter{c};
    ADD_FAILURE() << "no InputError for surface_reconstruction = both";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("surface_reconstruction"), std::string::npos) << e.what();
  }
}

TEST(Kernel, CollisionConservesMassAndAddsForceMomentum) {
  // Guo forcing (paper Eq. 3.3): collision keeps mass and adds exactly F to the momentum.
  double f[19];
  for (int q = 0; q < 19; ++q) f[q] = 0.01 * std::sin(1.0 + q);
  double m0 = 0, j0[3] = {0, 0, 0};
  for (int q = 0; q < 19; ++q) {
    m0 += f[q];
    j0[0] += d3q19::ex[q] * f[q];
    j0[1] += d3q19::ey[q] * f[q];
    j0[2] += d3q19::ez[q] * f[q];
  }
  for (int kind = 0; kind < 3; ++kind) {
    double g[19];
    std::copy(f, f + 19, g);
    CollisionParams<double> p;
    p.kind = RheoKind(kind);
    p.omega_base = 1.0 / 0.7;
    p.tau_pl = 0.7;
    p.sigma_y = 1e-4;
    p.tau_max = 50;
    double ts = 10;
    collide(g, 0.0, 0.0, 0.0, 1e-4, -2e-4, 3e-4, p, 0.0, ts);
    double m = 0, j[3] = {0, 0, 0};
    for (int q = 0; q < 19; ++q) {
      m += g[q];
      j[0] += d3q19::ex[q] * g[q];
      j[1] += d3q19::ey[q] * g[q];
      j[2] += d3q19::ez[q] * g[q];
    }
    EXPECT_NEAR(m, m0, 1e-15);  // round-off of 19 sums
    EXPECT_NEAR(j[0] - j0[0], 1e-4, 1e-15);
    EXPECT_NEAR(j[1] - j0[1], -2e-4, 1e-15);
    EXPECT_NEAR(j[2] - j0[2], 3e-4, 1e-15);
  }
}

TEST(Kernel, ExactBinghamClosureSatisfiesBinghamLaw) {
  // For P > sigma_y the closed form gives tau with rho c_s^2 tau gamma = P and
  // mu gamma = sigma_y + mu_pl gamma (paper Eq. 4.1), mu = rho c_s^2 (tau - 1/2), rho = 1.
  CollisionParams<double> p;
  p.kind = RheoKind::bingham_exact;
  p.tau_pl = 0.6;
  p.sigma_y = 1e-3;
  p.tau_max = 100;
  double ts = 0;
  for (double P : {1.5e-3, 3e-3, 1e-2}) {
    const double tau = 1.0 / omega_plus(p, P, ts);
    const double gamma = P / (tau / 3.0);
    const double mu = (tau - 0.5) / 3.0, mu_pl = (p.tau_pl - 0.5) / 3.0;
    EXPECT_NEAR(mu * gamma, p.sigma_y + mu_pl * gamma, 1e-14);
  }
  EXPECT_NEAR(1.0 / omega_plus(p, 0.5e-3, ts), p.tau_max, 1e-12);  // unyielded: plug tau
}

TEST(Kernel, TrtOmegaMinusMatchesMagic) {
  for (double tau : {0.51, 0.8, 2.0}) {
    const double wm = omega_minus(1.0 / tau, 0.1875);
    EXPECT_NEAR((tau - 0.5) * (1.0 / wm - 0.5), 0.1875, 1e-12);  // Lambda definition
  }
}

TEST(Kernel, PerLaneSubgridConstantMatchesTheScalarOne) {
  // The free-surface path passes its interface lanes their own Smagorinsky constant
  // (FluidConfig::smagorinsky_cs_interface). A row with per-lane constants {0, 36 C^2} must give,
  // lane by lane, the tau and populations of a row run with that constant for every lane.
  constexpr int V = 2;
  double f0[19][V];
  for (int q = 0; q < 19; ++q)
    for (int v = 0; v < V; ++v) f0[q][v] = 0.02 * std::sin(1.0 + 3 * q);  // sheared state
  CollisionParams<double> p;
  p.kind = RheoKind::bingham_capped;
  p.tau_pl = 0.505;
  p.sigma_y = 0.0;
  p.tau_max = 5.0;
  const double lanes[V] = {0.0, 36.0 * 0.3 * 0.3};
  double f[19][V], ts[V] = {0.505, 0.505};
  std::copy(&f0[0][0], &f0[0][0] + 19 * V, &f[0][0]);
  collide_row<double, V>(f, 0.0, 0.0, -1e-4, p, ts, nullptr, nullptr, nullptr, nullptr, lanes);
  EXPECT_GT(ts[1], ts[0] + 1e-3);  // the subgrid term raised tau on lane 1 only
  for (int v = 0; v < V; ++v) {
    CollisionParams<double> pv = p;
    pv.smag = lanes[v];
    double g[19][V], tv[V] = {0.505, 0.505};
    std::copy(&f0[0][0], &f0[0][0] + 19 * V, &g[0][0]);
    collide_row<double, V>(g, 0.0, 0.0, -1e-4, pv, tv);
    EXPECT_DOUBLE_EQ(ts[v], tv[v]) << "lane " << v;
    for (int q = 0; q < 19; ++q) EXPECT_DOUBLE_EQ(f[q][v], g[q][v]) << "lane " << v << " q " << q;
  }
}

FluidConfig channel_config() {
  FluidConfig c;
  c.dx_m = 0.25;
  c.rho_kg_m3 = 1500;
  c.u_max_expected_m_s = 5;  // tau_pl = 0.508, inside the TRT band
  c.rheology.name = "bingham_exact";
  c.free_surface = true;
  c.geometry.lo_m = Vec3(0, -2, 0);
  c.geometry.hi_m = Vec3(8, 2, 4);
  c.geometry.channel = HalfPipe{2.0};
  c.geometry.faces = {Face::wall, Face::open, Face::wall, Face::wall, Face::wall, Face::open};
  c.initial_fluid.push_back({Vec3(0, -2, 0), Vec3(2, 2, 1.5)});
  return c;
}

TEST(Geometry, HalfPipeVoxelisationAndLookup) {
  Solver s(channel_config());
  EXPECT_EQ(s.dims()[0], 32);
  EXPECT_EQ(s.dims()[1], 16);
  EXPECT_EQ(s.dims()[2], 16);
  // Axis at (y = 0, z = R = 2): the bottom centre is wet, the lower corner is solid,
  // above z = R the section is open (gas).
  EXPECT_EQ(s.cell_type(s.cell_at(Vec3(0.1, 0.1, 0.1))), CellType::liquid);
  EXPECT_EQ(s.cell_type(s.cell_at(Vec3(0.1, -1.9, 0.1))), CellType::solid);
  EXPECT_EQ(s.cell_type(s.cell_at(Vec3(5.0, 1.9, 3.0))), CellType::gas);
  EXPECT_EQ(s.cell_at(Vec3(9.0, 0, 0)), -1);
  EXPECT_EQ(s.cell_at(Vec3(0.3, 0.1, 0.1)), s.cell(1, 8, 0));
  EXPECT_EQ(s.count_gas_liquid_contacts(), 0);
  // Fluid volume: the part of the box [0,2] x half-disk below z = 1.5, in cells.
  EXPECT_GT(s.n_fluid_cells(), 0);
  EXPECT_LT(s.bytes_per_cell(), 250.0);  // issue 4: <= 250 B per stored cell in float
}

TEST(Watch, LatticeSpeedAboveTheLimitStopsTheRun) {
  // The Mach watch: with a limit far below the speeds of this dam break (gravity 1e-3 lattice
  // per step gives |u| ~ 0.06 after 64 steps) the first check throws a NumericalError that
  // names the cause and the cell.
  FluidConfig c = channel_config();
  c.u_lattice_abort = 1e-3;
  Solver s(c);
  try {
    for (int n = 0; n < 64; ++n) s.step();
    FAIL() << "no NumericalError";
  } catch (const bd::NumericalError& e) {
    EXPECT_EQ(e.module(), "lbm");
    EXPECT_NE(e.cause().find("lattice speed"), std::string::npos) << e.cause();
    EXPECT_NE(e.cause().find("cell ("), std::string::npos) << e.cause();
  }
}

namespace {
// A periodic box in lattice units (dx = dt = 1 m or s, rho = 1), Newtonian mu = 0.1, no gravity,
// in the given precision.
FluidConfig periodic_unit_box(const Vec3& hi, const char* precision) {
  FluidConfig c;
  c.dx_m = 1;
  c.dt_s = 1;
  c.rho_kg_m3 = 1;
  c.rheology.name = "newtonian";
  c.rheology.mu_Pa_s = 0.1;
  c.u_max_expected_m_s = 0.1;
  c.gravity_m_s2 = Vec3::Zero();
  c.precision = precision;
  c.geometry.hi_m = hi;
  c.geometry.faces.fill(Face::periodic);
  return c;
}
}  // namespace

TEST(Api, ForceAndViscosityOverrideAreApplied) {
  const FluidConfig c = periodic_unit_box(Vec3(4, 4, 4), "double");
  Solver s(c);
  // A uniform force density f on a periodic box accelerates it by f/rho per unit time.
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) s.set_force_density(s.cell(i, j, k), Vec3(1e-5, 0, 0));
  for (int n = 0; n < 10; ++n) s.step();
  // The query reports the velocity of the last (10th) collision, at t = 9: Guo's
  // u = (j + f/2)/rho with j = 9 f exactly (uniform force), i.e. 9.5 f; round-off tolerance
  EXPECT_NEAR(s.velocity_m_s(s.cell(1, 2, 3)).x(), 9.5e-5, 1e-15);
  s.set_viscosity_override(s.cell(0, 0, 0), 1.0);
  s.step();
  EXPECT_NEAR(s.fluid_mass_kg(), 64.0, 1e-12);
}

// Velocity targets (docs/lbm.md "Velocity targets"): F_t = w rho (u_target - u*) from the
// pre-collision state of the same collision, recorded and read back; the populations' momentum
// changes by exactly the applied force; clearing removes the target from the next step on.
TEST(Api, VelocityTargetForceIsAppliedAndRecorded) {
  const FluidConfig c = periodic_unit_box(Vec3(32, 4, 4), "double");  // two bricks of 16 x 4 x 4
  Solver s(c);
  const auto tc = s.cell(3, 1, 2);
  const Vec3 ut(0.01, -0.02, 0.005);
  s.set_velocity_target(tc, ut, 0.5);
  s.step();
  // Fluid at rest, rho = 1: F_t = 0.5 (u_t - 0) per cell and step (round-off tolerance).
  EXPECT_NEAR((s.applied_target_force_N(tc) - 0.5 * ut).norm(), 0.0, 1e-15);
  EXPECT_NEAR((s.momentum_kg_m_s() - s.applied_target_force_N(tc)).norm(), 0.0, 1e-15);
  // Guo's velocity of the cell moved w/2 of the way: u = u* + F_t/2 = 0.25 u_t.
  EXPECT_NEAR((s.velocity_m_s(tc) - 0.25 * ut).norm(), 0.0, 1e-15);
  EXPECT_EQ(s.applied_target_force_N(s.cell(4, 1, 2)).norm(), 0.0);
  const Vec3 P1 = s.momentum_kg_m_s();
  s.clear_velocity_targets();
  s.step();
  EXPECT_EQ(s.applied_target_force_N(tc).norm(), 0.0);
  EXPECT_NEAR((s.momentum_kg_m_s() - P1).norm(), 0.0, 1e-15);  // no force: momentum kept
  EXPECT_NEAR(s.fluid_mass_kg(), 32.0 * 16.0, 1e-11);          // mass kept (round-off)
}

// The coupling's bulk call (Solver::set_exchange_fields, threaded over the cells) against the
// per-cell calls in the same list order: every cell's density, velocity and applied target force
// must be the same bits after a few steps, also after the fields were cleared and another set of
// cells was given fields (the bulk clears). Lists of more than 2048 cells take the threaded
// path; weights <= 0 set nothing, weights > 1 are clamped, in both. Reference: bit equality.
TEST(Api, ExchangeFieldsInBulkEqualThePerCellCalls) {
  FluidConfig c = periodic_unit_box(Vec3(64, 32, 16), "float");  // the coupled cases' precision
  c.gravity_m_s2 = Vec3(1e-5, 0, -2e-5);
  Solver a(c), b(c);
  std::vector<std::int64_t> fc, oc, tc, fc_prev;
  std::vector<Vec3> f, u;
  std::vector<double> w;
  auto fill_lists = [&](int shift) {
    fc.clear(), oc.clear(), tc.clear(), f.clear(), u.clear(), w.clear();
    for (int k = 0; k < 16; ++k)
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 64; ++i) {
          const int h = (i * 7 + j * 13 + k * 29 + shift) % 16;  // distinct cells per list
          const std::int64_t cell = a.cell(i, j, k);
          if (h < 3) fc.push_back(cell), f.emplace_back(1e-4 * (h + 1), -2e-4 * j / 32.0, 3e-5 * k);
          if (h >= 2 && h < 7) oc.push_back(cell);
          if (h >= 6 && h < 11) {
            tc.push_back(cell);
            u.emplace_back(0.01 * (i % 5) / 5.0, -0.004, 0.002 * (h - 6));
            w.push_back(h == 6 ? 0.0 : h == 10 ? 1.5 : 0.2 * (h - 6));
          }
        }
  };
  auto per_cell = [&](double mu) {
    for (auto cell : fc_prev) a.set_force_density(cell, Vec3::Zero());
    a.clear_viscosity_overrides();
    a.clear_velocity_targets();
    for (std::size_t m = 0; m < fc.size(); ++m) a.set_force_density(fc[m], f[m]);
    for (auto cell : oc) a.set_viscosity_override(cell, mu);
    for (std::size_t m = 0; m < tc.size(); ++m) a.set_velocity_target(tc[m], u[m], w[m]);
  };
  auto bulk = [&](double mu) {
    b.clear_force_densities(fc_prev);
    b.clear_viscosity_overrides();
    b.clear_velocity_targets();
    b.set_exchange_fields(fc, f, oc, mu, tc, u, w);
  };
  auto same = [&](const char* when) {
    long diff = 0;
    for (int k = 0; k < 16; ++k)
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 64; ++i) {
          const std::int64_t cell = a.cell(i, j, k);
          diff += a.density_kg_m3(cell) != b.density_kg_m3(cell);
          diff += a.velocity_m_s(cell) != b.velocity_m_s(cell);
          diff += a.applied_target_force_N(cell) != b.applied_target_force_N(cell);
        }
    EXPECT_EQ(diff, 0) << when;
  };
  fill_lists(0);
  ASSERT_GT(fc.size(), 2048u);
  ASSERT_GT(oc.size(), 2048u);
  ASSERT_GT(tc.size(), 2048u);
  per_cell(0.3), bulk(0.3);
  for (int n = 0; n < 3; ++n) a.step(), b.step();
  same("first set of fields");
  fc_prev = fc;
  fill_lists(5);  // other cells: the last call's fields are cleared first
  per_cell(0.2), bulk(0.2);
  for (int n = 0; n < 3; ++n) a.step(), b.step();
  same("after clearing and a second set");
  std::size_t m = 0;
  while (m < w.size() && !(w[m] > 0)) ++m;
  ASSERT_LT(m, w.size());
  EXPECT_GT(b.applied_target_force_N(tc[m]).norm(), 0.0);  // the targets acted
}

// Periodic ghosts carry only the directions a step reads (docs/lbm.md, "Brick-row units and
// periodic ghosts"): the pull across the periodic face and the free-slip reflection, which
// reads a ghost's population across a wall's axis neighbour. A flow that does not depend on x
// in a box periodic in x must stay the same in every x-column: a ghost population left out or
// stale would make the columns beside the periodic faces differ. Free-slip walls in y, no-slip
// walls in z; a shear profile in y and z plus a body force along x; nx = 20 puts the faces in
// a full and in a partial brick. Reference: exact x-invariance; tolerance 1e-12 of the largest
// speed (round-off of the same per-cell arithmetic).
TEST(Periodic, XInvariantFlowStaysTheSameInEveryColumn) {
  log::set_level(log::Level::warn);
  FluidConfig c = lbmtest::lattice_config(0.6, "trt", 3.0 / 16.0, "double");
  c.gravity_m_s2 = Vec3(1e-5, 0, 0);
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3(20, 12, 10);
  c.geometry.faces = {Face::periodic, Face::periodic, Face::free_slip,
                      Face::free_slip, Face::wall,    Face::wall};
  Solver s(c);
  const auto d = s.dims();
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const double y = (j + 0.5) / d[1], z = (k + 0.5) / d[2];
        s.set_equilibrium(s.cell(i, j, k), 1.0,
                          Vec3(0.02 * std::cos(M_PI * y), 0.01 * std::sin(M_PI * z),
                               0.01 * std::sin(2 * M_PI * y) * std::sin(M_PI * z)));
      }
  for (int n = 0; n < 300; ++n) s.step();
  double umax = 0, diff = 0;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j) {
      const Vec3 ref = s.velocity_lu(s.cell(7, j, k));
      umax = std::max(umax, ref.norm());
      for (int i = 0; i < d[0]; ++i) diff = std::max(diff, (s.velocity_lu(s.cell(i, j, k)) - ref).norm());
    }
  std::printf("x-invariance: largest column difference %.3e of the largest speed %.3e\n",
              diff / umax, umax);
  EXPECT_GT(umax, 1e-3);  // the flow is not at rest
  EXPECT_LT(diff, 1e-12 * umax);
}

// In-place AA streaming (docs/lbm.md "In-place streaming") stores the same post-collision
// populations at other places of one array, so it must give bit for bit the numbers of the
// two-array pull. A box periodic in x and y, a no-slip wall at z = 0 and a moving lid at z = nz
// (bounce-back with the wall term), capped Bingham (node tau state), a body force, a per-cell
// force, a viscosity override and a velocity target, an initial shear and swirl; nx = 20 puts
// the periodic faces in a full and a partial brick. Both schemes run 37 steps (ending on an odd
// step) and 38, float and double. Reference: exact equality of density and velocity in every
// cell, of the fluid mass and of the momentum (same arithmetic in the same order).
namespace {
FluidConfig aa_scene(const std::string& prec, const std::string& streaming) {
  FluidConfig c = lbmtest::lattice_config(0.8, "trt", 3.0 / 16.0, prec);
  c.streaming = streaming;
  c.rheology.name = "bingham_capped";
  c.rheology.sigma_y_Pa = 2e-5;
  c.gravity_m_s2 = Vec3(2e-5, 0, -1e-5);
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3(20, 9, 10);
  c.geometry.faces = {Face::periodic, Face::periodic, Face::periodic,
                      Face::periodic, Face::wall,     Face::wall};
  c.geometry.wall_velocity_m_s[5] = Vec3(0.02, 0.005, 0);
  return c;
}

void aa_prepare(Solver& s) {
  const auto d = s.dims();
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const double x = (i + 0.5) / d[0], y = (j + 0.5) / d[1], z = (k + 0.5) / d[2];
        s.set_equilibrium(s.cell(i, j, k), 1.0 + 0.01 * std::sin(2 * M_PI * x),
                          Vec3(0.02 * z + 0.01 * std::sin(2 * M_PI * y),
                               0.01 * std::cos(2 * M_PI * x), 0.005 * std::sin(2 * M_PI * x) * z));
      }
  s.set_force_density(s.cell(3, 4, 5), Vec3(1e-4, -2e-4, 5e-5));
  s.set_force_density(s.cell(19, 0, 9), Vec3(-1e-4, 0, 1e-4));
  s.set_viscosity_override(s.cell(10, 2, 3), 0.5);
  s.set_velocity_target(s.cell(15, 8, 0), Vec3(0.01, 0.0, 0.0), 0.5);
}
}  // namespace

TEST(Streaming, InPlaceAaGivesTheTwoArrayNumbersBitForBit) {
  log::set_level(log::Level::warn);
  for (const std::string prec : {"double", "float"})
    for (const int steps : {37, 38}) {
      Solver a(aa_scene(prec, "aa")), b(aa_scene(prec, "two_array"));
      ASSERT_EQ(a.streaming(), "aa");
      ASSERT_EQ(b.streaming(), "two_array");
      EXPECT_LT(a.bytes_per_cell(), b.bytes_per_cell());  // one population array instead of two
      aa_prepare(a);
      aa_prepare(b);
      for (int n = 0; n < steps; ++n) {
        a.step();
        b.step();
      }
      const auto d = a.dims();
      long long differ = 0;
      double umax = 0;
      for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
          for (int i = 0; i < d[0]; ++i) {
            const auto c = a.cell(i, j, k);
            const Vec3 ua = a.velocity_lu(c), ub = b.velocity_lu(c);
            umax = std::max(umax, ub.norm());
            differ += a.density_lu(c) != b.density_lu(c) || ua != ub;
          }
      EXPECT_EQ(differ, 0) << prec << ", " << steps << " steps";
      EXPECT_GT(umax, 5e-3);  // not at rest
      EXPECT_EQ(a.fluid_mass_kg(), b.fluid_mass_kg());
      EXPECT_EQ(a.momentum_kg_m_s(), b.momentum_kg_m_s());
      EXPECT_EQ(a.applied_target_force_N(a.cell(15, 8, 0)), b.applied_target_force_N(b.cell(15, 8, 0)));
    }
}

// "auto" takes in-place streaming only where every boundary rule is local; "aa" elsewhere is an
// input error naming the key and what is allowed.
TEST(Streaming, AutoKeepsTwoArraysWhereARuleReadsAFluidNeighbour) {
  log::set_level(log::Level::warn);
  FluidConfig c = lbmtest::channel(8, 0.8, "trt", 3.0 / 16.0, "double");
  EXPECT_EQ(Solver(c).streaming(), "aa");
  c.geometry.faces[2] = Face::free_slip;
  EXPECT_EQ(Solver(c).streaming(), "two_array");
  c.streaming = "aa";
  try {
    Solver s(c);
    ADD_FAILURE() << "in-place streaming with a free-slip wall was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fluid.streaming"), std::string::npos) << e.what();
  }
  c.streaming = "pull";
  EXPECT_THROW(Solver s(c), InputError);
}
