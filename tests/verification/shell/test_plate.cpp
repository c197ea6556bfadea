// Simply supported square plate under uniform pressure (VERIFICATION.md "Barrier": Kirchhoff
// w_max = 0.00406 q a^4 / D, nu = 0.3; 2 % on a fine mesh, convergence reported).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace {
using Quiet = bd::log::ScopedLevel;  // warnings and errors only while alive

/// Centre deflection (limit surface) of a pinned a x a plate with n x n cells under pressure q.
double plate_centre_deflection(int n, double a, double q, double E, double h, double nu) {
  ShellConfig c;
  c.mesh.shape = "rectangle";
  c.mesh.width_m = a;
  c.mesh.height_m = a;
  c.mesh.spacing_m = a / n;
  c.mesh.edge_bottom = c.mesh.edge_top = c.mesh.edge_left = c.mesh.edge_right = "pinned";
  c.material = {h, E, nu, 1000.0, 1.0};
  Shell s(c);
  s.add_pressure_forces(q, s.fx_ext_N.data(), s.fy_ext_N.data(), s.fz_ext_N.data());
  s.solve_static(1e-10, 20);
  int centre = -1;
  for (int k = 0; k < s.n_nodes(); ++k)
    if (s.mesh().lattice[k][0] == n / 2 && s.mesh().lattice[k][1] == n / 2) centre = k;
  return s.limit_point(centre).x();  // plane normal is +x, origin at the plate centre
}
}  // namespace

TEST(SimplySupportedPlate, CentreDeflectionConvergesToKirchhoff) {
  Quiet quiet;
  const double a = 1.0, q = 1.0, E = 1e9, h = 0.01, nu = 0.3;
  const double D = E * h * h * h / (12 * (1 - nu * nu));
  const double w_ref = 0.00406 * q * a * a * a * a / D;  // Timoshenko & Woinowsky-Krieger Table 8
  std::vector<int> ns = {8, 16, 32};
  std::vector<double> err;
  for (int n : ns) {
    const double w = plate_centre_deflection(n, a, q, E, h, nu);
    err.push_back(std::abs(w / w_ref - 1));
    std::printf("plate n=%d: w = %.6e m, w_ref = %.6e m, rel. error %.4f\n", n, w, w_ref, err.back());
  }
  for (size_t i = 1; i < err.size(); ++i)
    std::printf("observed order %d->%d: %.2f\n", ns[i - 1], ns[i], std::log(err[i - 1] / err[i]) / std::log(2.0));
  // 2 % on the finest mesh (VERIFICATION.md); the reference itself is rounded to 3 digits (0.1 %).
  EXPECT_LT(err.back(), 0.02);
  EXPECT_LT(err.back(), err.front());  // converging
}

TEST(SimplySupportedPlate, ReactionsBalanceTheAppliedLoad) {
  Quiet quiet;
  // Static equilibrium and translation invariance of U give sum(R) = -sum(f_ext) over all nodes
  // (reactions are the forces the supports exert on the shell). Relative 1e-8 (solver tolerance).
  ShellConfig c;
  c.mesh.shape = "rectangle";
  c.mesh.width_m = c.mesh.height_m = 1.0;
  c.mesh.spacing_m = 1.0 / 8;
  c.mesh.edge_bottom = c.mesh.edge_top = c.mesh.edge_left = c.mesh.edge_right = "pinned";
  c.material = {0.01, 1e9, 0.3, 1000.0, 1.0};
  Shell s(c);
  s.add_pressure_forces(1.0, s.fx_ext_N.data(), s.fy_ext_N.data(), s.fz_ext_N.data());  // 1 Pa: linear range
  double load = 0;
  for (int i = 0; i < s.n_nodes(); ++i) load += s.fx_ext_N[i];
  EXPECT_NEAR(load, 1.0, 1e-12);  // consistent pressure load integrates p over the area
  s.solve_static(1e-11, 20);
  std::vector<double> rx, ry, rz;
  s.reactions(rx, ry, rz);
  double R = 0;
  for (int i = 0; i < s.n_nodes(); ++i) R += rx[i];
  EXPECT_NEAR(R, -load, 1e-8 * load);
  const ElementFields f = s.element_fields();
  double Ub = 0;
  for (int e = 0; e < s.n_elements(); ++e) Ub += f.bending_J_m2[e];
  EXPECT_GT(Ub, 0);
}
