// Analytic element Hessian and assembled tangent against central differences of the exact
// internal force (VERIFICATION.md "Barrier", energy gradient check extended to the second
// derivative: 1e-6 relative).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/log.hpp"
#include "shell/mechanics.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace {
// A curved regular patch (lattice spacing h, reference surface z = k (x^2 - y^2/2)) and a large,
// rough current configuration (10 % of h noise, 20 % stretch along x, bending).
void patch(double (&X)[kPatchSize][3], double (&x)[kPatchSize][3], unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> N(0, 1);
  const double h = 0.3, s3 = std::sqrt(3.0) / 2;
  for (int i = 0; i < kPatchSize; ++i) {
    const double u = h * (kPatchOffsets[i][0] + 0.5 * kPatchOffsets[i][1]), v = h * s3 * kPatchOffsets[i][1];
    X[i][0] = u; X[i][1] = v; X[i][2] = 0.8 * (u * u - 0.5 * v * v);
    x[i][0] = 1.2 * u + 0.03 * N(gen);
    x[i][1] = v + 0.03 * N(gen);
    x[i][2] = X[i][2] + 0.3 * u * v + 0.03 * N(gen);
  }
}
}  // namespace

TEST(Hessian, AnalyticElementHessianMatchesCentralDifferencesOfTheForce) {
  for (int nq : {1, 3, 6})
    for (unsigned seed : {1u, 2u, 3u}) {
      const QuadratureTable qt = make_quadrature_table(nq);
      double X[kPatchSize][3], x[kPatchSize][3];
      patch(X, x, seed);
      std::vector<QpRef> ref(qt.rule.n);
      element_reference(qt, X, ref.data());
      // Bending made comparable to membrane (thick, h/L ~ 0.3) so both parts are checked.
      const double E = 1e9, t = 0.1, nu = 0.3;
      const ElementMaterial mat{E * t / (1 - nu * nu), E * t * t * t / (12 * (1 - nu * nu)), nu};
      std::vector<double> H(36 * 36);
      element_hessian(qt, ref.data(), mat, x, H.data());
      const double eps = 1e-6;
      double err = 0, hmax = 0, asym = 0;
      for (int c = 0; c < 36; ++c) {
        double fp[kPatchSize][3], fm[kPatchSize][3], a, b;
        double& v = x[c / 3][c % 3];
        const double v0 = v;
        v = v0 + eps; element_forces(qt, ref.data(), mat, x, fp, a, b);
        v = v0 - eps; element_forces(qt, ref.data(), mat, x, fm, a, b);
        v = v0;
        for (int r = 0; r < 36; ++r) {
          const double fd = (fp[r / 3][r % 3] - fm[r / 3][r % 3]) / (2 * eps);
          err = std::max(err, std::abs(fd - H[r * 36 + c]));
          hmax = std::max(hmax, std::abs(H[r * 36 + c]));
          asym = std::max(asym, std::abs(H[r * 36 + c] - H[c * 36 + r]));
        }
      }
      std::printf("nq %d seed %u: max |H - FD| / max |H| = %.2e\n", nq, seed, err / hmax);
      // Central differences: truncation O(eps^2 f''') ~ 1e-12 relative, round-off
      // ~1e-16 |f| / eps ~ 1e-9 relative; 1e-6 as in VERIFICATION.md for the gradient.
      EXPECT_LT(err / hmax, 1e-6) << nq << " " << seed;
      EXPECT_EQ(asym, 0.0);  // symmetrised
    }
}

TEST(Hessian, AssembledTangentMatchesCentralDifferencesOfTheAssembledForce) {
  log::set_level(log::Level::warn);
  for (std::string shape : {"rectangle", "half_disk"}) {
    ShellConfig c;
    c.mesh.shape = shape;
    c.mesh.spacing_m = 0.6;
    c.mesh.width_m = 2.0;
    c.mesh.height_m = 1.5;
    c.mesh.origin_m = Vec3(1.0, 0.0, 4.0);
    c.material.E_Pa = 1e9;
    c.material.rim_stiffening = 10;
    Shell s(c);
    const int n = s.n_nodes();
    std::mt19937 gen(11);
    std::normal_distribution<double> N(0, 1);
    std::vector<double> x(n), y(n), z(n), px(n), py(n), pz(n), mx(n), my(n), mz(n);
    for (int i = 0; i < n; ++i) {
      x[i] = s.x_m[i] + 0.06 * N(gen) + 0.3 * std::cos(0.4 * s.y_m[i]);
      y[i] = s.y_m[i] + 0.01 * N(gen);
      z[i] = s.z_m[i] + 0.01 * N(gen);
    }
    std::vector<int> map;
    const int nf = s.free_dof_map(map);
    const Eigen::SparseMatrix<double> K = s.tangent_stiffness(x.data(), y.data(), z.data(), map, nf);
    const Eigen::MatrixXd Kd(K);
    const double eps = 1e-6;
    double err = 0, kmax = Kd.cwiseAbs().maxCoeff();
    for (int j = 0; j < n; ++j)
      for (int d = 0; d < 3; ++d) {
        const int col = map[3 * j + d];
        if (col < 0) continue;
        std::vector<double>* v = d == 0 ? &x : d == 1 ? &y : &z;
        const double v0 = (*v)[j];
        (*v)[j] = v0 + eps;
        s.internal_forces(x.data(), y.data(), z.data(), px.data(), py.data(), pz.data(), nullptr, nullptr, nullptr);
        (*v)[j] = v0 - eps;
        s.internal_forces(x.data(), y.data(), z.data(), mx.data(), my.data(), mz.data(), nullptr, nullptr, nullptr);
        (*v)[j] = v0;
        for (int i = 0; i < n; ++i)
          for (int k = 0; k < 3; ++k) {
            const int row = map[3 * i + k];
            if (row < 0) continue;
            const double fd = ((k == 0 ? px[i] - mx[i] : k == 1 ? py[i] - my[i] : pz[i] - mz[i])) / (2 * eps);
            err = std::max(err, std::abs(fd - Kd(row, col)));
          }
      }
    std::printf("%s: %d free DOFs, max |K - FD| / max |K| = %.2e\n", shape.c_str(), nf, err / kmax);
    EXPECT_LT(err / kmax, 1e-6) << shape;  // same bound as the element check
  }
}
