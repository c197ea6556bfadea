// Node mass scaling (MaterialConfig::mass_scale, scene key numerics.barrier_mass_scale): the
// lumped masses are multiplied by s >= 1 where they enter inertia only. Checked here:
//  - the explicit stable step measured by power iteration grows as sqrt(s) (M^-1 K scales as
//    1/s exactly, so omega_max falls as 1/sqrt(s));
//  - the net's weight is the physical one (sum of the nodal gravity forces = rho h A g), so the
//    sag of a net at rest under its own weight (static equilibrium, independent of mass) is the
//    same for every s;
//  - the reported kinetic energy uses the physical mass, the inertial one closes the balance;
//  - s < 1 and non-finite s are refused, naming the key, the value and the range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"
#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace {
using Quiet = bd::log::ScopedLevel;

// The paper net as a half-disk barrier (hex layout, rim band x10, pinned arc, free top edge):
// D = 3 m at 0.3 m spacing keeps the test fast, E_s and the density are those of paper-net.
ShellConfig paper_net(double mass_scale) {
  ShellConfig c;
  c.mesh.diameter_m = 3.0;
  c.mesh.spacing_m = 0.3;
  c.mesh.half_disk_layout = "hex";
  c.mesh.origin_m = Vec3(0.0, 0.0, 1.5);
  c.material.E_Pa = 2.53e8;
  c.material.density_kg_m3 = 19.9;
  c.material.mass_scale = mass_scale;
  c.integrator.name = "central_difference";
  return c;
}
}  // namespace

// Reference: omega_max(s) = omega_max(1) / sqrt(s), since M^-1 K -> M^-1 K / s. The power
// iteration runs on M^-1/2 K M^-1/2, whose iterates are the same vectors scaled by 1/s, so the
// ratio holds to round-off; tolerance 1e-9 relative (far below the 5 % margin of the estimate,
// far above double round-off of ~40 iterations).
TEST(MassScale, StableStepGrowsAsSqrtOfScale) {
  Quiet q(log::Level::warn);
  Shell s1(paper_net(1.0));
  const double dt1 = s1.stable_dt_s(), w1 = s1.omega_max_rad_s();
  ASSERT_GT(dt1, 0.0);
  for (double sc : {4.0, 16.0, 100.0}) {
    Shell s(paper_net(sc));
    const double dt = s.stable_dt_s(), w = s.omega_max_rad_s();
    std::printf("mass scale %g: omega_max %.6g rad/s (s = 1: %.6g), stable dt %.6g s, ratio %.12f (sqrt(s) = %.12f)\n",
                sc, w, w1, dt, dt / dt1, std::sqrt(sc));
    EXPECT_NEAR(dt / dt1, std::sqrt(sc), 1e-9 * std::sqrt(sc));
    EXPECT_NEAR(w * std::sqrt(sc) / w1, 1.0, 1e-9);
    // Inertial mass = s x physical mass, node by node.
    for (int i = 0; i < s.n_nodes(); ++i) ASSERT_DOUBLE_EQ(s.mass_kg()[i], sc * s.physical_mass_kg()[i]);
  }
}

// Reference: the net's weight is sum_i m_i g with the physical masses, m_i = rho h A_e / 3 per
// element corner, so sum_i m_i = rho h A (A the reference area of the mesh, computed here from
// the flat triangles of the half disk). Static equilibrium dU/dx = f_ext does
// not contain the mass, so the sag of the net under its own weight must be the same for every s
// (tolerance 1e-8 of the largest displacement; the two solves see the same numbers, so the
// expected difference is zero). A weight taken from the scaled mass would sag about s times more
// (the displacement here, 4 mm, is in the near-linear range).
TEST(MassScale, SagUnderOwnWeightIsIndependentOfScale) {
  Quiet q(log::Level::warn);
  // Gravity of the standard case's channel frame (15 deg slope): a normal component that bends
  // the net and an in-plane one that stretches it.
  const Vec3 g(9.81 * std::sin(15 * M_PI / 180), 0.0, -9.81 * std::cos(15 * M_PI / 180));
  std::vector<double> sag_ref;
  for (double sc : {1.0, 16.0}) {
    Shell s(paper_net(sc));
    double area = 0;
    for (const auto& t : s.mesh().tri) {
      const Vec3 a(s.mesh().X_m[t[0]], s.mesh().Y_m[t[0]], s.mesh().Z_m[t[0]]);
      const Vec3 b(s.mesh().X_m[t[1]], s.mesh().Y_m[t[1]], s.mesh().Z_m[t[1]]);
      const Vec3 c(s.mesh().X_m[t[2]], s.mesh().Y_m[t[2]], s.mesh().Z_m[t[2]]);
      area += 0.5 * (b - a).cross(c - a).norm();
    }
    s.add_gravity_forces(g, s.fx_ext_N.data(), s.fy_ext_N.data(), s.fz_ext_N.data());
    double Fz = 0;
    double Fx = 0;
    for (int i = 0; i < s.n_nodes(); ++i) Fz += s.fz_ext_N[i], Fx += s.fx_ext_N[i];
    const double weight = 19.9 * 0.01 * area * 9.81;
    // Against the flat triangles: 2e-3, since the lumped masses integrate the limit surface by
    // quadrature, which differs from the control triangles at the boundary (measured 1.0e-3).
    EXPECT_NEAR(std::hypot(Fx, Fz) / weight, 1.0, 2e-3);
    double mphys = 0;
    for (double mk : s.physical_mass_kg()) mphys += mk;
    EXPECT_NEAR(std::hypot(Fx, Fz) / (mphys * 9.81), 1.0, 1e-12);  // the physical, not the inertial, mass
    s.solve_static(1e-10, 50);
    std::vector<double> sag(s.n_nodes());
    double smax = 0;
    for (int i = 0; i < s.n_nodes(); ++i) {
      sag[i] = std::sqrt(std::pow(s.x_m[i] - s.mesh().X_m[i], 2) + std::pow(s.y_m[i] - s.mesh().Y_m[i], 2) +
                         std::pow(s.z_m[i] - s.mesh().Z_m[i], 2));
      smax = std::max(smax, std::abs(sag[i]));
    }
    std::printf("mass scale %g: weight %.6g N (rho h A g = %.6g N), largest displacement %.6g m\n", sc, std::hypot(Fx, Fz), weight, smax);
    ASSERT_GT(smax, 0.0);
    if (sag_ref.empty()) {
      sag_ref = sag;
      continue;
    }
    double d = 0, ref = 0;
    for (int i = 0; i < s.n_nodes(); ++i) d = std::max(d, std::abs(sag[i] - sag_ref[i])), ref = std::max(ref, std::abs(sag_ref[i]));
    EXPECT_LT(d, 1e-8 * ref) << "sag changed with the mass scale";
  }
}

// Reference: E_kin = 1/2 sum m v^2; reported with the physical mass, the inertial one (s times
// larger) is the term of the energy balance. Exact up to round-off (1e-12 relative).
TEST(MassScale, KineticEnergyPhysicalAndInertial) {
  Quiet q(log::Level::warn);
  Shell s(paper_net(9.0));
  double mphys = 0;
  for (int i = 0; i < s.n_nodes(); ++i) {
    if (s.mesh().fixed[i]) continue;
    s.vx_m_s[i] = 2.0;  // 2 m/s along the normal at every free node
    mphys += s.physical_mass_kg()[i];
  }
  const Energies e = s.energies();
  EXPECT_NEAR(e.kinetic_J / (0.5 * mphys * 4.0), 1.0, 1e-12);
  EXPECT_NEAR(e.kinetic_inertial_J / (9.0 * e.kinetic_J), 1.0, 1e-12);
}

TEST(MassScale, ScaleBelowOneOrNonFiniteIsRefused) {
  Quiet q(log::Level::error);
  for (double bad : {0.5, 0.0, -2.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      Shell s(paper_net(bad));
      ADD_FAILURE() << "mass scale " << bad << " must be refused";
    } catch (const InputError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("numerics.barrier_mass_scale"), std::string::npos) << w;
      EXPECT_NE(w.find("must be in [1, 10000]"), std::string::npos) << w;
    }
  }
}
