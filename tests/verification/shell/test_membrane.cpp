// Large-deflection membrane case (our choice, issue 5): a pinned circular membrane under uniform
// follower pressure, the Foeppl-Hencky problem. Reference: Hencky (1915) series solution as
// tabulated by Fichter (1997, NASA TP-3658): centre deflection w0 = 0.653 a (q a / (E h))^(1/3)
// for nu = 0.3 (the energy estimate in Timoshenko & Woinowsky-Krieger, Sec. 103, gives 0.662).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace {
using Quiet = bd::log::ScopedLevel;  // warnings and errors only while alive

double hencky_centre_deflection(double spacing) {
  const double a = 1.0, h = 1e-3, E = 1e9, q = 3400.0;
  ShellConfig c;
  c.mesh.shape = "disk";
  c.mesh.diameter_m = 2 * a;
  c.mesh.spacing_m = spacing;
  c.mesh.edge_curved = "pinned";
  c.material = {h, E, 0.3, 1000.0, 1.0};
  c.integrator.name = "newmark";
  Shell s(c);
  // Initial guess: a paraboloid at 80 % of the reference height (only a start for Newton).
  const double w_ref = 0.653 * a * std::cbrt(q * a / (E * h));
  for (int i = 0; i < s.n_nodes(); ++i) {
    const double r2 = s.y_m[i] * s.y_m[i] + s.z_m[i] * s.z_m[i];
    s.x_m[i] += 0.8 * w_ref * (1 - r2 / (a * a));
  }
  s.positions_changed();
  // Follower pressure: recompute the nodal loads on the current surface in every residual.
  const Shell::ExtraLoad pressure = [&](const double* x, const double* y, const double* z, double* fx, double* fy, double* fz) {
    std::vector<double> sx = s.x_m, sy = s.y_m, sz = s.z_m;
    std::copy(x, x + s.n_nodes(), s.x_m.begin());
    std::copy(y, y + s.n_nodes(), s.y_m.begin());
    std::copy(z, z + s.n_nodes(), s.z_m.begin());
    s.add_pressure_forces(q, fx, fy, fz);
    s.x_m = sx; s.y_m = sy; s.z_m = sz;
  };
  s.solve_static(1e-9, 60, pressure);
  int centre = -1;
  for (int k = 0; k < s.n_nodes(); ++k)
    if (s.mesh().lattice[k] == std::array<int, 2>{0, 0}) centre = k;
  const double w = s.limit_point(centre).x();
  std::printf("Hencky membrane spacing a/%.0f: w0 = %.5f m, reference %.5f m, rel. error %.4f\n", a / spacing, w, w_ref, w / w_ref - 1);
  return w / w_ref - 1;
}
}  // namespace

TEST(HenckyMembrane, CentreDeflectionOfPressurisedPinnedMembrane) {
  Quiet q;
  const double e1 = hencky_centre_deflection(1.0 / 6), e2 = hencky_centre_deflection(1.0 / 12);
  std::printf("a/6: %.4f, a/12: %.4f (both inside the model difference, no order claimed)\n", e1, e2);
  // 3 %: Hencky's series solves Foeppl's moderate-rotation membrane equations, our shell is
  // exact in rotation and keeps a small bending stiffness (h/w0 ~ 1e-2), which differ by
  // O((w0/a)^2) ~ 1 %; the coefficient itself is given to 3 digits (0.1 %).
  EXPECT_LT(std::abs(e1), 0.03);
  EXPECT_LT(std::abs(e2), 0.03);
}
