// Node mass scaling seen by the grain-node contact: the coupled loop hands the contact the
// shell's inertial node masses (Shell::mass_kg(), physical x numerics.barrier_mass_scale), so a
// contact's stable step 2 / omega, omega^2 = max(k_n, k_t) / m*, m* = m_g m_n / (m_g + m_n),
// grows as sqrt(m*(s m_n) / m*(m_n)) -> sqrt(s) for a grain much heavier than the node, and the
// node's added omega^2 (k / m_n) falls as 1/s. Reference: those formulas (undamped contact,
// A = 0, so the damped limit 2 (sqrt(1 + zeta^2) - zeta) / omega is 2 / omega); tolerance 1e-12
// relative (same contact, same stiffness: only the mass differs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coupling/grain_node.hpp"
#include "dem/material.hpp"
#include "dem/system.hpp"

using namespace bd;

TEST(GrainNodeMassScale, ContactStableStepGrowsWithTheNodeMass) {
  dem::Material mat;
  mat.E_Pa = 1e9;
  dem::Config cfg;
  cfg.threads = 1;
  dem::System sys(cfg, {mat});
  const double r = 0.2;
  sys.add_grain(Vec3(0.0, 0.0, r - 0.004), r);  // 4 mm into the node at the origin
  sys.initialise();
  const double m_g = sys.grains().m[0];
  const dem::PairParams pp = dem::derive_pair(mat, mat, r, 1.0, true);
  coupling::GrainNodeParams p;
  p.E_star_Pa = pp.E_star_Pa;
  p.G_star_Pa = pp.G_star_Pa;
  p.A_s = 0.0;
  p.mu = pp.mu;
  const double x = 0, y = 0, z = 0, nx = 0, ny = 0, nz = 1;
  const double m_node = 0.0133;  // a paper-net node (5 kg over 376 nodes)
  auto run = [&](double scale) {
    coupling::GrainNodeContact c(1, r, p);
    const double m = scale * m_node;
    coupling::NodeView v;
    v.n = 1, v.x = &x, v.y = &y, v.z = &z, v.nx = &nx, v.ny = &ny, v.nz = &nz, v.m = &m;
    sys.clear_external();
    return c.apply(sys.grains(), v, 1e-6, nullptr, nullptr, nullptr);
  };
  const auto t1 = run(1.0);
  ASSERT_EQ(t1.n_contacts, 1);
  for (double s : {4.0, 16.0}) {
    const auto ts = run(s);
    const double ms1 = m_g * m_node / (m_g + m_node), mss = m_g * s * m_node / (m_g + s * m_node);
    const double ratio = ts.stable_dt_s / t1.stable_dt_s;
    std::printf("node mass x%g: contact stable step %.4g s (x1: %.4g s), ratio %.6f (formula %.6f, sqrt(s) %.4f)\n", s,
                ts.stable_dt_s, t1.stable_dt_s, ratio, std::sqrt(mss / ms1), std::sqrt(s));
    EXPECT_NEAR(ratio / std::sqrt(mss / ms1), 1.0, 1e-12);
    EXPECT_NEAR(ts.omega2_node_max * s / t1.omega2_node_max, 1.0, 1e-12);
    EXPECT_EQ(ts.force_on_barrier_N, t1.force_on_barrier_N);  // undamped: the force does not see the mass
  }
}
