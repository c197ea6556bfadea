// Integrator selection ("auto") and integrator input checks.
#include <gtest/gtest.h>

#include <cmath>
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

namespace {
// A stiff spring-dashpot on one free node, evaluated from the node's state before every explicit
// step (as the coupling evaluates a grain-node contact between shell steps), omega_c = sqrt(k/m)
// with omega_c dt = Omega; the shell's own modes are resolved (dt = half its stable step, so
// omega_s dt <= 0.38). Returns the largest and the last total energy (kinetic + strain + spring)
// over `steps` steps relative to the start (node started at 1 m/s along the normal).
struct SpringRun {
  double max_ratio = 0, end_ratio = 0;
};
SpringRun spring_on_node(double Omega, double zeta, bool half_step_velocity, int steps) {
  ShellConfig c = small(0.05e9);
  c.integrator.name = "central_difference";
  Shell s(c);
  int k = -1;
  for (int i = 0; i < s.n_nodes() && k < 0; ++i)
    if (!s.mesh().fixed[i] && s.mesh().edge[i] < 0) k = i;
  const double m = s.mass_kg()[k], dt = 0.5 * s.stable_dt_s(), w = Omega / dt, K = m * w * w;
  const double C = 2 * zeta * std::sqrt(K * m), X0 = s.x_m[k];
  s.vx_m_s[k] = 1.0;
  auto force = [&] { return -K * (s.x_m[k] - X0) - C * (half_step_velocity ? s.vhx_m_s[k] : s.vx_m_s[k]); };
  // Energy with the node's velocity as the next step completes it (vx_m_s still holds the last
  // half kick with the force of the step before; see Shell::fx_ext_N).
  auto energy = [&] {
    const Energies e = s.energies();
    const double v = s.vx_m_s[k], vc = v + 0.5 * dt * (force() - s.fx_ext_N[k]) / m;
    return e.kinetic_J + 0.5 * m * (vc * vc - v * v) + e.strain_J() + 0.5 * K * std::pow(s.x_m[k] - X0, 2);
  };
  const double E0 = energy();
  SpringRun r;
  for (int n = 0; n < steps; ++n) {
    s.fx_ext_N[k] = force();
    s.advance(dt);
    const double E = energy() / E0;
    if (!std::isfinite(E)) { r.max_ratio = r.end_ratio = 1e300; return r; }
    r.max_ratio = std::max(r.max_ratio, E);
    r.end_ratio = E;
  }
  return r;
}
}  // namespace

// Reference: velocity Verlet / central difference on a linear oscillator conserves
// 1/2 m v_n^2 + 1/2 k x_n^2 (1 - (omega dt)^2/4), so the true energy stays within a factor
// 1/(1 - (omega dt)^2/4) of its start; with the shell's own modes (omega_s dt <= 0.38) the
// coupled modes have (omega dt)^2 <= Omega^2 + 0.144, hence the bound 1/(1 - Omega^2/4 - 0.036)
// (1.06 / 1.40 / 6.5 at Omega = 0.3 / 1 / 1.8). Before the fix the force of x_n was first applied at
// x_{n+1}: amplitude growth sqrt(1 + (omega dt)^2) = 1.41 per step at omega dt = 1.
TEST(Integrator, ExplicitStepTakesTheExternalForceAtTheCurrentPositions) {
  log::set_level(log::Level::warn);
  for (double Omega : {0.3, 1.0, 1.8}) {
    const SpringRun r = spring_on_node(Omega, 0.0, true, 3000);
    EXPECT_LT(r.max_ratio, 1.0 / (1 - Omega * Omega / 4 - 0.036)) << "omega dt = " << Omega;
  }
}

// Dashpot of damping ratio zeta on the half-step velocity vh*_m_s: the central-difference limit
// is omega dt <= 2 (sqrt(1 + zeta^2) - zeta) (Belytschko, Liu & Moran 2000, Sec. 6.3), 0.83 at
// zeta = 1 (the grain-node contact caps its dashpot at critical). At omega dt = 0.75 the energy
// must fall (dissipation) and never exceed the undamped bound 1/(1 - 0.75^2/4) + 0.04 = 1.2.
// On the end-of-step velocity vx_m_s the same contact is unstable from omega dt = 0.48 (amplification
// 1.43 per step at 0.6, ./amp in docs/shell.md), which the second check shows.
TEST(Integrator, ContactDashpotOnHalfStepVelocityIsStableToBelytschkoLimit) {
  log::set_level(log::Level::warn);
  const SpringRun ok = spring_on_node(0.75, 1.0, true, 3000);
  EXPECT_LT(ok.max_ratio, 1.2);
  EXPECT_LT(ok.end_ratio, 0.5);
  const SpringRun bad = spring_on_node(0.75, 1.0, false, 3000);
  EXPECT_GT(bad.max_ratio, 10.0) << "the end-of-step velocity was expected to destabilise the dashpot";
}
