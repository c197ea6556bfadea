// Fluid-grain exchange against conservation and statics (VERIFICATION.md "Fluid-grain coupling";
// docs/coupling.md "Fluid-grain exchange"). Resolved grains use the LBM's velocity targets: the
// forcing is evaluated inside the collision from the pre-collision state, and the grain takes
// minus the force the fluid received (FluidGrainCoupling::prepare before the fluid step, collect
// after it).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "coupling/fluid_grain.hpp"
#include "dem/system.hpp"

using namespace bd;

namespace {

lbm::FluidConfig box_config(int n, double dx, bool periodic, const Vec3& g) {
  lbm::FluidConfig c;
  c.dx_m = dx;
  c.rho_kg_m3 = 1000.0;
  c.rheology.name = "newtonian";
  c.rheology.mu_Pa_s = 1.0;
  c.gravity_m_s2 = g;
  c.u_max_expected_m_s = 1.0;
  c.precision = "double";
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3::Constant(n * dx);
  for (auto& f : c.geometry.faces) f = periodic ? lbm::Face::periodic : lbm::Face::wall;
  return c;
}

// A one-thread DEM system holding the grains of a test (grains of one material of the given
// density under the given gravity); the tests add grains and move them themselves.
dem::System grain_container(double density_kg_m3, const Vec3& gravity) {
  dem::Material m;
  m.density_kg_m3 = density_kg_m3;
  dem::Config dc;
  dc.gravity_m_s2 = gravity;
  dc.threads = 1;
  return dem::System(dc, {m});
}

}  // namespace

// Momentum exchange (VERIFICATION.md: total fluid + grain momentum change = external forces x
// time, 1e-10 rel.). Periodic box, no gravity, no walls: no external force at all, so the total
// momentum of a moving resolved grain (r = 4 dx, immersed boundary with velocity targets) and the
// fluid it drags must stay constant. The fluid's momentum is the one its populations hold after a
// step (Solver::momentum_kg_m_s).
TEST(FluidGrain, MomentumExchangeConservesTotalMomentum) {
  const int n = 16;
  const double dx = 0.05;
  lbm::Solver fluid(box_config(n, dx, true, Vec3::Zero()));
  dem::System grains = grain_container(2500, Vec3::Zero());
  const Vec3 v0(0.3, -0.1, 0.2);
  grains.add_grain(Vec3(0.4, 0.41, 0.39), 4 * dx, 0, v0);  // r = 4 dx: resolved
  grains.initialise();
  coupling::FluidGrainParams p;
  coupling::FluidGrainCoupling cpl(fluid, p, Vec3::Zero());
  std::vector<Vec3> F, T;
  const double dt = fluid.dt_s();
  const double mg = grains.grains().m[0];
  const Vec3 P0 = fluid.momentum_kg_m_s() + mg * grains.grains().v[0];
  const double P_scale = mg * v0.norm();
  for (int step = 0; step < 100; ++step) {
    cpl.prepare(grains.grains());
    fluid.step();
    const auto tot = cpl.collect(grains.grains(), F, T);
    ASSERT_EQ(tot.n_resolved, 1);
    ASSERT_GT(tot.n_cells, 200);  // 4/3 pi 4^3 = 268 cells
    // Action equals reaction, summed over the cells (Eq. 3.4; roundoff of the sum).
    EXPECT_NEAR((tot.force_on_fluid_N + F[0]).norm(), 0.0, 1e-12 * F[0].norm() + 1e-15);
    // The grain moves with the exchange force alone (no contacts), integrated here impulse-
    // exactly over the fluid step: the DEM's velocity Verlet would give the first half sub-step
    // of each call the previous call's force (a telescoping offset of half a sub-step impulse,
    // not part of the exchange under test).
    auto& gr = grains.grains();
    gr.v[0] += dt * gr.inv_m[0] * F[0];
    gr.w[0] += dt * gr.inv_I[0] * T[0];
    gr.x[0] += dt * gr.v[0];
    // Total momentum conserved at every step (VERIFICATION.md: 1e-10 relative, double).
    const Vec3 P1 = fluid.momentum_kg_m_s() + mg * grains.grains().v[0];
    ASSERT_NEAR((P1 - P0).norm(), 0.0, 1e-10 * P_scale)
        << "step " << step << " P0 " << P0.transpose() << " P1 " << P1.transpose();
  }
  // The exchange did something: the grain slowed down and the fluid picked the momentum up
  // (1 % of the speed: the fluid inside and around the grain holds a fair part of its mass).
  EXPECT_LT(grains.grains().v[0].norm(), v0.norm() * 0.99);
  EXPECT_GT(fluid.momentum_kg_m_s().dot(v0), 0.01 * P_scale * v0.norm());
}

// Buoyancy of a grain at rest in fluid at rest (VERIFICATION.md: rho_f V g, 1 %): the net
// fluid force on a fully submerged resolved grain (r = 4 dx, held fixed) in a closed box under
// gravity, hydrostatic start. The interior-fluid model cannot produce buoyancy from pressure
// (the fluid inside carries its own weight), so it is added explicitly; the test checks that, and
// that the immersed-boundary exchange adds less than 1 % of it for fluid at rest.
TEST(FluidGrain, BuoyancyOfGrainAtRest) {
  const int n = 20;
  const double dx = 0.05, g = 9.81;
  lbm::Solver fluid(box_config(n, dx, false, Vec3(0, 0, -g)));
  dem::System grains = grain_container(dem::Material{}.density_kg_m3, dem::Config{}.gravity_m_s2);
  const double r = 4 * dx;  // resolved
  grains.add_grain(Vec3(0.5, 0.5, 0.5), r);
  grains.initialise();
  coupling::FluidGrainCoupling cpl(fluid, coupling::FluidGrainParams{}, Vec3(0, 0, -g));
  std::vector<Vec3> F, T;
  const double V = 4.0 / 3.0 * M_PI * r * r * r, B = 1000.0 * V * g;
  for (int s = 0; s < 200; ++s) {  // grain held fixed; the hydrostatic start must stay at rest
    cpl.prepare(grains.grains());
    fluid.step();
    const auto tot = cpl.collect(grains.grains(), F, T);
    ASSERT_EQ(tot.n_resolved, 1);
    ASSERT_TRUE(F[0].allFinite()) << "step " << s;
  }
  EXPECT_NEAR(F[0].z(), B, 0.01 * B);
  EXPECT_NEAR(F[0].x(), 0.0, 0.01 * B);
  EXPECT_NEAR(F[0].y(), 0.0, 0.01 * B);
}

// Same statics for a drag-coupled grain (r = 1 dx < drag_radius_cells dx): for fluid at rest the
// lagged drag feedback adds nothing and the force is the explicit buoyancy (VERIFICATION.md:
// rho_f V g, 1 %). The cells around the grain are fully liquid, so V_sub = V. The drag uses the
// fluid's viscosity (1 Pa s; the default 50 Pa s is the plastic viscosity of a slurry).
TEST(FluidGrain, BuoyancyOfDragCoupledGrainAtRest) {
  const int n = 20;
  const double dx = 0.05, g = 9.81;
  lbm::Solver fluid(box_config(n, dx, false, Vec3(0, 0, -g)));
  dem::System grains = grain_container(dem::Material{}.density_kg_m3, dem::Config{}.gravity_m_s2);
  const double r = dx;  // 1 dx: drag-coupled
  grains.add_grain(Vec3(0.5, 0.5, 0.5), r);
  grains.initialise();
  coupling::FluidGrainParams p;
  p.drag_viscosity_Pa_s = 1.0;
  coupling::FluidGrainCoupling cpl(fluid, p, Vec3(0, 0, -g));
  std::vector<Vec3> F, T;
  for (int s = 0; s < 200; ++s) {
    cpl.prepare(grains.grains());
    fluid.step();
    const auto tot = cpl.collect(grains.grains(), F, T);
    ASSERT_EQ(tot.n_drag, 1);
  }
  const double V = 4.0 / 3.0 * M_PI * r * r * r, B = 1000.0 * V * g;
  EXPECT_NEAR(F[0].z(), B, 0.01 * B);
  EXPECT_NEAR(F[0].x(), 0.0, 0.01 * B);
  EXPECT_NEAR(F[0].y(), 0.0, 0.01 * B);
}

// Settling of a drag-coupled grain of radius r_over_dx * dx in a closed box of Newtonian fluid
// at rest. Returns the mean settling speed over the last part of the fall divided by the terminal
// velocity of the Schiller-Naumann law, where drag balances the submerged weight:
// 3 pi mu d (1 + 0.15 Re^0.687) v = (rho_g - rho_f) V g.
double settling_ratio(double r_over_dx, double* Re_out) {
  const int n = 24;
  const double dx = 0.05, g = 9.81, mu = 10.0, rho_f = 1000.0, rho_g = 2500.0;
  auto cfg = box_config(n, dx, false, Vec3(0, 0, -g));
  cfg.rheology.mu_Pa_s = mu;
  lbm::Solver fluid(cfg);
  dem::System grains = grain_container(rho_g, Vec3(0, 0, -g));
  const double r = r_over_dx * dx;
  grains.add_grain(Vec3(0.6, 0.6, 1.0), r);
  grains.initialise();
  coupling::FluidGrainParams p;
  p.drag_viscosity_Pa_s = mu;
  coupling::FluidGrainCoupling cpl(fluid, p, Vec3(0, 0, -g));
  const double d = 2 * r, V = 4.0 / 3.0 * M_PI * r * r * r, W = (rho_g - rho_f) * V * g;
  double v = W / (3 * M_PI * mu * d);
  for (int it = 0; it < 100; ++it) v = W / (3 * M_PI * mu * d * (1 + 0.15 * std::pow(rho_f * v * d / mu, 0.687)));
  *Re_out = rho_f * v * d / mu;
  std::vector<Vec3> F, T;
  auto& G = grains.grains();
  const double dt = fluid.dt_s();
  const int sub = 10;
  double vz_sum = 0;
  int n_avg = 0;
  for (int s = 0; G.x[0].z() > 0.35 && s < 20000; ++s) {
    cpl.prepare(G);
    fluid.step();
    const auto tot = cpl.collect(G, F, T);
    EXPECT_EQ(tot.n_drag, 1);
    for (int k = 0; k < sub; ++k) {
      grains.clear_external();
      G.f_ext[0] = F[0], G.t_ext[0] = T[0];
      grains.step(dt / sub);
    }
    if (G.x[0].z() < 0.6) vz_sum += -G.v[0].z(), ++n_avg;
  }
  return n_avg > 10 ? vz_sum / n_avg / v : 0.0;
}

// Reference: the Schiller-Naumann terminal velocity (Schiller & Naumann 1933; the law the
// coupling implements). Known model error: the relative velocity is taken to the fluid
// interpolated at the grain centre, which includes the grain's own wake (the spread reaction drags
// the surrounding fluid along), so the grain settles faster than the law. Measured
// (docs/coupling.md "Drag path"): +17 % at r = 0.25 dx, +31 % at 0.5 dx, +44 % at 1 dx. Check at
// r = 0.5 dx: between the law and +35 % (the measured self-induced excess plus 4 points); a
// drag that is too weak, too strong, or unstable fails.
TEST(FluidGrain, DragCoupledGrainSettlesNearSchillerNaumannVelocity) {
  double Re = 0;
  const double q = settling_ratio(0.5, &Re);
  std::printf("r = 0.5 dx: settling speed / Schiller-Naumann terminal velocity = %.4f (Re %.3f)\n", q, Re);
  EXPECT_GT(q, 1.0);
  EXPECT_LT(q, 1.35);
}

// The exchange's per-grain pass runs in chunks of 64 grains on the threads, joined in grain
// order (FluidGrainCoupling::prepare); the loads of cells shared by drag-coupled grains are
// summed after the join. So one and two threads must give the same grain forces bit for bit.
// 600 small drag-coupled grains and 4 resolved ones in an 8^3 periodic box (about nine grains
// per cell, so most cells collect weights from grains of several chunks), three coupled steps.
TEST(FluidGrain, ExchangeOnTwoThreadsGivesTheOneThreadForces) {
  const int n = 8;
  const double dx = 0.05;
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    lbm::Solver fluid(box_config(n, dx, true, Vec3::Zero()));
    dem::System grains = grain_container(2500, Vec3::Zero());
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, n * dx), s(-0.3, 0.3);
    for (int i = 0; i < 600; ++i) grains.add_grain(Vec3(u(rng), u(rng), u(rng)), 0.6 * dx, 0, Vec3(s(rng), s(rng), s(rng)));
    for (int i = 0; i < 4; ++i) grains.add_grain(Vec3(u(rng), u(rng), u(rng)), 2.0 * dx, 0, Vec3(s(rng), s(rng), s(rng)));
    grains.initialise();
    coupling::FluidGrainCoupling cpl(fluid, coupling::FluidGrainParams{}, Vec3::Zero());
    std::vector<Vec3> F, T, all;
    coupling::FluidGrainTotals tot;
    for (int step = 0; step < 3; ++step) {
      cpl.prepare(grains.grains());
      fluid.step();
      tot = cpl.collect(grains.grains(), F, T);
      all.insert(all.end(), F.begin(), F.end());
      all.insert(all.end(), T.begin(), T.end());
    }
    EXPECT_EQ(tot.n_drag, 600);
    EXPECT_GT(tot.n_resolved, 0);
    EXPECT_GT(tot.n_drag_capped, 0);  // shared cells: the load cap acts, so the summed loads matter
    return all;
  };
  const int keep = omp_get_max_threads();
  const std::vector<Vec3> one = run(1), two = run(2);
  omp_set_num_threads(keep);
  ASSERT_EQ(one.size(), two.size());
  long differ = 0;
  for (std::size_t k = 0; k < one.size(); ++k) differ += one[k] != two[k];
  std::printf("fluid-grain forces and torques, one against two threads: %ld of %zu differ\n", differ, one.size());
  EXPECT_EQ(differ, 0);
}
