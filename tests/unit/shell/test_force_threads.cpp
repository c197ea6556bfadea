// Run-time choice between serial and threaded element forces (Shell::internal_forces on meshes
// from 512 elements with more than one thread; docs/shell.md "Two threads: chosen at run time").
// The choice follows timings, so it must not change a result: the forces of every evaluation,
// serial or threaded, are compared bit for bit with the first one.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <vector>

#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

TEST(ForceThreads, RunTimeChoiceGivesTheSameForcesInBothModes) {
  bd::log::ScopedLevel quiet(bd::log::Level::warn);
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(2);
  ShellConfig c;  // the coupled case's net: D = 8 m at 0.3 m, 675 elements
  c.mesh.spacing_m = 0.3;
  c.mesh.origin_m = Vec3(0, 0, 4);
  c.material.E_Pa = 2.53e8;
  c.material.density_kg_m3 = 20.0;
  c.integrator.name = "central_difference";
  Shell s(c);
  ASSERT_GE(s.n_elements(), 512);
  const int n = s.n_nodes();
  std::vector<double> x = s.x_m, y = s.y_m, z = s.z_m;
  for (int i = 0; i < n; ++i) {  // a smooth bulge, so every element carries membrane and bending forces
    x[i] += 0.05 * std::sin(0.7 * y[i]) * std::cos(0.5 * z[i]);
    y[i] *= 1.01;
  }
  std::vector<double> fx0(n), fy0(n), fz0(n), fx(n), fy(n), fz(n);
  s.internal_forces(x.data(), y.data(), z.data(), fx0.data(), fy0.data(), fz0.data(), nullptr, nullptr, nullptr);
  double fmax = 0.0;
  for (int i = 0; i < n; ++i) fmax = std::max(fmax, std::abs(fx0[i]));
  ASSERT_GT(fmax, 1.0);  // the bulge loads the net
  // A first probe is 8 blocks of 32 evaluations (2 untimed, then 3 serial and 3 threaded,
  // alternating); 400 evaluations cover it and part of the chosen mode's run.
  long differ = 0;
  for (int k = 0; k < 400; ++k) {
    s.internal_forces(x.data(), y.data(), z.data(), fx.data(), fy.data(), fz.data(), nullptr, nullptr, nullptr);
    for (int i = 0; i < n; ++i) differ += (fx[i] != fx0[i]) + (fy[i] != fy0[i]) + (fz[i] != fz0[i]);
  }
  omp_set_num_threads(threads_before);
  EXPECT_EQ(differ, 0);
  EXPECT_GE(s.force_threads_probes(), 1);
  EXPECT_TRUE(s.force_threads_choice() == 0 || s.force_threads_choice() == 1);
}
