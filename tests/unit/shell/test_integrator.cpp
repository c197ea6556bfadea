// Integrator selection ("auto") and integrator input checks.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace {
ShellConfig small(double E) {
  ShellConfig c;
  c.mesh.spacing_m = 1.0;
  c.mesh.origin_m = Vec3(0, 0, 4);
  c.material.E_Pa = E;
  c.material.density_kg_m3 = 20.0;
  return c;
}
}  // namespace

TEST(Integrator, AutoIsTheDefaultAndPicksBySubStepCount) {
  log::set_level(log::Level::warn);
  EXPECT_EQ(IntegratorConfig{}.name, "auto");
  Shell s(small(50e9));
  const double dt_stable = s.stable_dt_s();
  const int limit = s.config().integrator.auto_max_substeps;
  // A step needing exactly `limit` explicit sub-steps stays explicit ...
  s.advance(dt_stable * limit * 0.999);
  EXPECT_EQ(s.last_integrator(), "central_difference");
  EXPECT_EQ(s.last_substeps(), limit);
  // ... one needing more goes implicit, one step per outer step (below max_dt).
  s.advance(dt_stable * (limit + 1.5));
  EXPECT_EQ(s.last_integrator(), "generalized_alpha");
  EXPECT_EQ(s.last_substeps(), 1);
  EXPECT_EQ(s.implicit_stats().steps, 1);
  // And back: the explicit scheme re-derives its accelerations (state stays finite and at rest).
  s.advance(dt_stable * 0.5);
  EXPECT_EQ(s.last_integrator(), "central_difference");
  EXPECT_LT(s.max_displacement_m(), 1e-9);
}

TEST(Integrator, BadIntegratorInputNamesKeyValueAndAllowed) {
  ShellConfig c = small(1e9);
  c.integrator.name = "verlet";
  try {
    Shell s(c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("numerics.shell_integrator"), std::string::npos) << m;
    EXPECT_NE(m.find("verlet"), std::string::npos) << m;
    EXPECT_NE(m.find("generalized_alpha"), std::string::npos) << m;
  }
  c = small(1e9);
  c.integrator.rho_inf = 1.5;
  EXPECT_THROW(Shell s(c), InputError);
  c = small(1e9);
  c.integrator.newton_tol = 0;
  EXPECT_THROW(Shell s(c), InputError);
}

TEST(Integrator, ImplicitShellAtRestNeedsNoIterations) {
  // A shell at rest under no load is already in equilibrium: the residual is round-off of f_int
  // (~1e-15 E h s) and the convergence scale's floor (1e-6 E h s) must accept it at once
  // (without the floor every step failed and was halved to the limit).
  log::set_level(log::Level::warn);
  for (const std::string integ : {"generalized_alpha", "newmark"}) {
    ShellConfig c = small(0.25e9);
    c.integrator.name = integ;
    Shell s(c);
    for (int k = 0; k < 3; ++k) s.advance(1.86e-3);
    EXPECT_EQ(s.implicit_stats().steps, 3) << integ;
    EXPECT_EQ(s.implicit_stats().newton_iterations, 0) << integ;
    EXPECT_EQ(s.implicit_stats().halvings, 0) << integ;
    EXPECT_LT(s.max_displacement_m(), 1e-12) << integ;
  }
}
