// The explicit stable step is measured matrix free: a power iteration whose product K u is a
// central difference of the exact internal force (Shell::tangent_times). Checked here against
// the analytic assembled tangent (tangent_stiffness, itself checked against central differences
// in test_hessian.cpp) and against the dense largest eigenvalue of M^-1/2 K M^-1/2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace {
struct Quiet {
  log::Level old = log::level();
  Quiet() { log::set_level(log::Level::warn); }
  ~Quiet() { log::set_level(old); }
};

// Paper-net barrier (hex half-disk, rim band x10), D and spacing chosen by the caller, deformed
// by a smooth bulge plus rough noise so that the membrane and bending geometric parts matter.
Shell deformed_barrier(double diameter_m, double spacing_m, double amplitude_m) {
  ShellConfig c;
  c.mesh.diameter_m = diameter_m;
  c.mesh.spacing_m = spacing_m;
  c.mesh.half_disk_layout = "hex";
  c.mesh.origin_m = Vec3(30.0, 0.0, 0.5 * diameter_m);
  c.material.E_Pa = 2.53e8;
  c.material.density_kg_m3 = 20.0;
  c.integrator.name = "central_difference";
  Shell s(c);
  std::mt19937 gen(7);
  std::normal_distribution<double> N(0, 1);
  const double R = 0.5 * diameter_m;
  for (int i = 0; i < s.n_nodes(); ++i) {
    if (s.mesh().fixed[i]) continue;
    const double r2 = (s.y_m[i] * s.y_m[i] + (s.z_m[i] - R) * (s.z_m[i] - R)) / (R * R);
    s.x_m[i] += amplitude_m * (1 - r2) + 0.02 * amplitude_m * N(gen);
    s.y_m[i] += 0.02 * amplitude_m * N(gen);
    s.z_m[i] += 0.02 * amplitude_m * N(gen);
  }
  s.positions_changed();
  return s;
}
}  // namespace

// Reference: K u with K the analytic tangent on the free DOFs. Tolerance 1e-6 relative (the
// energy-gradient tolerance of VERIFICATION.md); expected ~1e-9 (central-difference truncation
// (d/h_e)^2 ~ 1e-10 and the rounding of x + d u, docs/shell.md).
TEST(StableStep, MatrixFreeProductEqualsAssembledTangent) {
  Quiet q;
  for (double amp : {0.0, 0.3}) {
    Shell s = deformed_barrier(3.0, 0.3, amp);
    std::vector<int> map;
    const int nf = s.free_dof_map(map);
    const Eigen::SparseMatrix<double> K = s.tangent_stiffness(s.x_m.data(), s.y_m.data(), s.z_m.data(), map, nf);
    std::mt19937 gen(3);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd u(nf), Ku;
      for (int i = 0; i < nf; ++i) u[i] = U(gen);
      s.tangent_times(u, Ku);
      const Eigen::VectorXd ref = K * u;
      const double err = (Ku - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
      std::printf("amplitude %.2g m, trial %d: max |K_fd u - K u| / max |K u| = %.2e (%d DOFs)\n", amp, trial, err, nf);
      EXPECT_LT(err, 1e-6);
    }
    Eigen::VectorXd bad(nf + 1), Ku;
    bad.setOnes();
    try {
      s.tangent_times(bad, Ku);
      ADD_FAILURE() << "a vector of the wrong size must be refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(nf)), std::string::npos) << e.what();
    }
  }
}

// Reference: the dense largest eigenvalue lambda_max of M^-1/2 K M^-1/2 (Eigen's self-adjoint
// solver). The power iteration's Rayleigh quotient approaches it from below: the measured
// omega_max / 1.05 (the margin stable_dt_s adds) must lie in [1 - 1e-2, 1 + 1e-8] of
// sqrt(lambda_max); 1e-2 is a fifth of the 5 % margin the step relies on, 1e-8 the
// product's own error.
TEST(StableStep, PowerIterationFindsTheLargestEigenvalue) {
  Quiet q;
  for (double amp : {0.0, 0.3}) {
    Shell s = deformed_barrier(3.0, 0.3, amp);
    std::vector<int> map;
    const int nf = s.free_dof_map(map);
    const Eigen::MatrixXd K(s.tangent_stiffness(s.x_m.data(), s.y_m.data(), s.z_m.data(), map, nf));
    Eigen::VectorXd ms(nf);
    for (int i = 0; i < s.n_nodes(); ++i)
      for (int k = 0; k < 3; ++k)
        if (map[3 * i + k] >= 0) ms[map[3 * i + k]] = 1.0 / std::sqrt(s.mass_kg()[i]);
    const Eigen::MatrixXd A = ms.asDiagonal() * K * ms.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (A + A.transpose()), Eigen::EigenvaluesOnly);
    const double w_exact = std::sqrt(es.eigenvalues().maxCoeff());
    s.update_stable_dt();  // at the deformed state (warm start from the mode at rest)
    const double w = s.omega_max_rad_s() / 1.05;
    std::printf("amplitude %.2g m: omega_max %.10g rad/s (%d power iterations), dense %.10g, ratio - 1 = %.2e\n", amp, w,
                s.omega_max_iterations(), w_exact, w / w_exact - 1);
    EXPECT_LE(w / w_exact, 1 + 1e-8);
    EXPECT_GE(w / w_exact, 1 - 1e-2);
    EXPECT_NEAR(s.stable_dt_s(), s.config().integrator.safety * 2.0 / s.omega_max_rad_s(), 1e-15);
  }
}
