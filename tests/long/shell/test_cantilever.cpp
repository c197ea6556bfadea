// Cantilever strip rolled up by an end moment (VERIFICATION.md "Barrier": it rolls into a circle
// of radius E I / M; M = 2 pi E I / L closes it; tip position within 1 % of L).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"
#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace {
struct Quiet {
  Quiet() { log::set_level(getenv("SHELL_DEBUG") ? log::Level::debug : log::Level::warn); }
  ~Quiet() { log::set_level(log::Level::info); }
};

/// Strip of length L along e_u (= +y), width b along e_v (= +z), normal +x; clamped at u = -L/2,
/// free elsewhere; nu = 0 so that the strip and beam stiffness coincide (EI = E b t^3 / 12).
struct Strip {
  double L = 1.0, b = 0.1, t = 0.02, E = 1e7;
  int n = 40;
  ShellConfig config() const {
    ShellConfig c;
    c.mesh.shape = "rectangle";
    c.mesh.width_m = L;
    c.mesh.height_m = b;
    c.mesh.spacing_m = L / n;
    c.mesh.edge_left = "clamped";
    c.mesh.edge_right = c.mesh.edge_top = c.mesh.edge_bottom = "free";
    c.mesh.rim_band_width_m = 1e-9;  // no stiffened band in this test
    c.material = {t, E, 0.0, 1000.0, 1.0};
    c.integrator.name = "newmark";
    return c;
  }
  double EI() const { return E * b * t * t * t / 12; }
};
}  // namespace

/// Largest tip error (m) over a load path of `steps` increments up to M = 2 pi EI / L.
double roll_up(int n, int steps, double& reached) {
  reached = 1.0;
  Strip st;
  st.n = n;
  Shell s(st.config());
  const Mesh& m = s.mesh();
  const int nx = st.n;
  // Tip column and the column before it, paired by lattice row j.
  std::vector<std::pair<int, int>> pairs;
  int nj = 0;
  for (int k = 0; k < s.n_nodes(); ++k) nj = std::max(nj, m.lattice[k][1]);
  for (int j = 0; j <= nj; ++j) {
    int tip = -1, prev = -1;
    for (int k = 0; k < s.n_nodes(); ++k) {
      if (m.lattice[k] == std::array<int, 2>{nx, j}) tip = k;
      if (m.lattice[k] == std::array<int, 2>{nx - 1, j}) prev = k;
    }
    pairs.push_back({tip, prev});
  }
  // End moment as a conservative load: potential -M theta with theta the rotation of the end
  // tangent (x_tip - x_prev) in the (e_u, e_n) plane; for the free-edge ghost rule this is the
  // rotation of the limit surface at the edge. Trapezoidal weights across the width.
  double M = 0;
  // The reference is the plane elastica, so the strip is held in its rolling plane: a penalty
  // spring k_v on every node's displacement along the width e_v. At nu = 0 the exact solution has
  // no such displacement, so the penalty does no work on it (tip error unchanged to 3 digits for
  // k_v = 1e3 ... 1e5 N/m, docs/shell.md). Without it the discrete strip drifts sideways (the
  // single-diagonal lattice is not mirror-symmetric about the centre line: |u.e_v| up to 1.5 cm
  // at 0.875 M_full) and the lowest eigenvalue of the total tangent, a width-direction mode at
  // the free tip corners, crosses zero at 0.90 M_full on both meshes: Newton then fails there.
  // The constant 1e-300 N marks every node as loaded, so that solve_static differentiates the
  // penalty (it differentiates the extra load over the nodes that carry one).
  constexpr double k_v = 1e4;
  const Shell::ExtraLoad moment = [&](const double* x, const double* y, const double* z, double* fx, double* fy, double* fz) {
    for (size_t p = 0; p < pairs.size(); ++p) {
      const double w = (p == 0 || p + 1 == pairs.size() ? 0.5 : 1.0) / (pairs.size() - 1);
      const auto [a, c] = pairs[p];
      const Vec3 d(x[a] - x[c], y[a] - y[c], z[a] - z[c]);
      const double du = d.dot(m.e_u), dn = d.dot(m.e_n), r2 = du * du + dn * dn;
      const Vec3 g = (M * w / r2) * (du * m.e_n - dn * m.e_u);  // M w dtheta/dd
      fx[a] += g.x(); fy[a] += g.y(); fz[a] += g.z();
      fx[c] -= g.x(); fy[c] -= g.y(); fz[c] -= g.z();
    }
    for (int i = 0; i < m.n_nodes(); ++i) {
      const double dv = (x[i] - m.X_m[i]) * m.e_v.x() + (y[i] - m.Y_m[i]) * m.e_v.y() + (z[i] - m.Z_m[i]) * m.e_v.z();
      const Vec3 f = -k_v * dv * m.e_v;
      fx[i] += f.x() + 1e-300; fy[i] += f.y(); fz[i] += f.z();
    }
  };
  const double M_full = 2 * std::numbers::pi * st.EI() / st.L;

  double worst = 0;
  std::vector<double> px = s.x_m, py = s.y_m, pz = s.z_m;
  double M_done = 0;
  // Adaptive load stepping: secant predictor from the last two converged states; on a failed
  // Newton solve, restore the last converged state and halve the increment (Crisfield 1991).
  auto solve_to = [&](double M_target) {
    double dM = M_target - M_done;
    while (M_done < M_target * (1 - 1e-12)) {
      const std::vector<double> cx = s.x_m, cy = s.y_m, cz = s.z_m;
      for (int i = 0; i < s.n_nodes(); ++i) {
        s.x_m[i] += cx[i] - px[i]; s.y_m[i] += cy[i] - py[i]; s.z_m[i] += cz[i] - pz[i];
      }
      M = std::min(M_done + dM, M_target);
      try {
        s.solve_static(1e-9, 40, moment);
        px = cx; py = cy; pz = cz;
        M_done = M;
      } catch (const NumericalError&) {
        s.x_m = cx; s.y_m = cy; s.z_m = cz;
        px = cx; py = cy; pz = cz;  // restart without predictor
        dM *= 0.5;
        if (dM < 1e-4 * M_target) throw;
      }
    }
  };
  for (int k = 1; k <= steps; ++k) {
    try {
      solve_to(M_full * k / steps);
    } catch (const NumericalError& e) {
      std::printf("n=%d: Newton failed beyond M/M_full = %.3f: %s\n", n, M_done / M_full, e.what());
      reached = M_done / M_full;
      return worst / st.L;
    }
    // Exact: circle of radius rho = EI/M from the clamp, tip at rho sin(L/rho) along e_u and
    // rho (1 - cos(L/rho)) along e_n, relative to the clamp point (u = -L/2).
    const double rho = st.EI() / M, phi = st.L / rho;
    const double u_ex = -0.5 * st.L + rho * std::sin(phi), n_ex = rho * (1 - std::cos(phi));
    double err = 0;
    for (auto [a, c] : pairs) {
      const Vec3 p = s.limit_point(a);
      err = std::max(err, std::hypot(p.dot(m.e_u) - u_ex, p.dot(m.e_n) - n_ex));
    }
    worst = std::max(worst, err);
    if (k % 16 == 0 || k > steps - 4) std::printf("n=%d M/M_full = %.2f: tip error %.4f L\n", n, double(k) / steps, err / st.L);
  }
  return worst / st.L;
}

// Long label: the clamped edge fixes two node rows, so the clamp sits one element row too
// stiff and the tip error is first order in h (about 1.4 % of L at L/h = 40, see docs/shell.md);
// 1 % of L needs L/h = 80, which takes about a minute.
TEST(Cantilever, EndMomentRollsStripIntoCircle) {
  Quiet q;
  double r40, r80;
  const double e40 = roll_up(40, 64, r40), e80 = roll_up(80, 64, r80);
  std::printf("tip error over the load path: L/h=40 %.4f L (to M/M_full %.3f), L/h=80 %.4f L (to %.3f), observed order %.2f\n",
              e40, r40, e80, r80, std::log(e40 / e80) / std::log(2.0));
  EXPECT_EQ(r80, 1.0);   // the strip must close into the full circle
  EXPECT_LT(e80, 0.01);  // 1 % of L over the whole load path (VERIFICATION.md)
}
