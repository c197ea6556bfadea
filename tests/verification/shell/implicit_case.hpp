// Shared case of the implicit-at-the-coupled-step tests (verification: 0.05 and 0.25 GPa; long: 50
// GPa, whose explicit reference needs ~1e5 sub-steps). Issue 5: the standard half-disk barrier
// (coarse, 0.8 m spacing, to keep the explicit reference cheap) with the paper net's mass (h = 0.01
// m, 0.2 kg/m^2) under a ramped follower pressure and a ramped point load at the centre, for E_s =
// 0.05, 0.25 and 50 GPa, stepped with the draft outer step 1.86 ms by generalised-alpha (rho_inf =
// 0.5) and with the explicit scheme at its stable step.
//
// Reference: the explicit central-difference solution (second order, dt far below every period of
// interest). The load rises over T_r = 0.1 s, many periods of the loaded net's lowest mode
// (printed: omega_1 T_r = 7-24), so the response is quasi-static plus an oscillation about it. The
// compared quantity is the mean deflection of the loaded node over the hold [T_r, 2 T_r]: the
// implicit scheme damps the unresolved membrane modes (omega dt >> 1) that the explicit scheme
// carries undamped, but those carry almost no displacement; the low modes both schemes resolve
// (omega_1 dt < 1) set the mean. Tolerance 2 %: the generalised-alpha period error at omega_1 dt <=
// 1 is <= (omega_1 dt)^2/12 of a period, on an oscillation whose amplitude is up to ~30 % of the
// mean (printed: peak vs mean; the slack net starts with no transverse stiffness, so the ramp does
// excite it), and the mean over the hold window moves by about amplitude x phase drift / radians
// averaged <= 0.3 x (omega_1 T_r (omega_1 dt)^2/12 <= 0.4) / (omega_1 T_r >= 7) ~ 1.7 %, hence 2 %.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace implicit_case {
using Quiet = bd::log::ScopedLevel;  // warnings and errors only while alive

constexpr double kRamp = 0.1, kDtOuter = 1.86e-3;

inline ShellConfig net(double E, const std::string& integ, double spacing) {
  ShellConfig c;
  c.mesh.spacing_m = spacing;
  c.mesh.origin_m = Vec3(0, 0, 4);
  c.material.E_Pa = E;
  c.material.thickness_m = 0.01;
  c.material.density_kg_m3 = 20.0;
  c.integrator.name = integ;
  return c;
}

inline int centre_node(const Shell& s) {
  // Node nearest the middle of the half-disk (0, 0, 2): the point-load target.
  int best = 0;
  double d = 1e30;
  for (int i = 0; i < s.n_nodes(); ++i) {
    const double r = std::hypot(s.y_m[i], s.z_m[i] - 2.0);
    if (r < d) { d = r; best = i; }
  }
  return best;
}

struct Run {
  double mean_w = 0, peak_w = 0;
  long newton = 0, tangents = 0, steps = 0, halvings = 0;
};

// load: "pressure" (2 kPa) or "point" (5 kN along +x at the centre node).
inline Run run(Shell& s, const std::string& load) {
  const int k = centre_node(s);
  const double X0 = s.x_m[k];
  Run r;
  int n_mean = 0;
  const int n = int(std::ceil(2 * kRamp / kDtOuter));
  for (int step = 0; step < n; ++step) {
    const double f = std::min(1.0, s.time_s() / kRamp);
    std::fill(s.fx_ext_N.begin(), s.fx_ext_N.end(), 0.0);
    std::fill(s.fy_ext_N.begin(), s.fy_ext_N.end(), 0.0);
    std::fill(s.fz_ext_N.begin(), s.fz_ext_N.end(), 0.0);
    if (load == "pressure") s.add_pressure_forces(2e3 * f, s.fx_ext_N.data(), s.fy_ext_N.data(), s.fz_ext_N.data());
    else s.fx_ext_N[k] = 5e3 * f;
    s.advance(kDtOuter);
    const double w = s.x_m[k] - X0;
    r.peak_w = std::max(r.peak_w, w);
    if (s.time_s() > kRamp) { r.mean_w += w; ++n_mean; }
  }
  r.mean_w /= n_mean;
  const ImplicitStats& st = s.implicit_stats();
  r.newton = st.newton_iterations; r.tangents = st.tangents; r.steps = st.steps; r.halvings = st.halvings;
  return r;
}

// implicit: "generalized_alpha" (one step per outer step, max_dt_s) or "auto" (which picks
// generalized_alpha here and sub-steps it to omega_1 dt <= auto_max_omega1_dt).
inline void compare(double E, const std::string& load, double spacing, const std::string& implicit = "generalized_alpha") {
  Quiet q;
  Shell ex(net(E, "central_difference", spacing)), im(net(E, implicit, spacing));
  const Run a = run(ex, load), b = run(im, load);
  const double w1 = im.first_frequency_rad_s();
  std::printf("%s E = %.3g GPa, %d nodes: mean deflection explicit %.5g m (%d sub-steps), implicit %.5g m, rel. diff %.2e; "
              "peak %.5g / %.5g m; loaded omega_1 = %.4g rad/s (omega_1 dt = %.3f, omega_1 T_r = %.0f); implicit %ld steps, "
              "%.2f Newton iterations and %.3f tangents per step, %ld halvings\n",
              load.c_str(), E / 1e9, im.n_nodes(), a.mean_w, ex.last_substeps(), b.mean_w, b.mean_w / a.mean_w - 1, a.peak_w,
              b.peak_w, w1, w1 * kDtOuter, w1 * kRamp, b.steps, double(b.newton) / b.steps, double(b.tangents) / b.steps,
              b.halvings);
  EXPECT_GT(a.mean_w, 0);
  EXPECT_NEAR(b.mean_w / a.mean_w, 1.0, 0.02) << load << " E " << E;
  EXPECT_EQ(im.last_integrator(), "generalized_alpha");
  EXPECT_EQ(b.halvings, 0);
  const long n_outer = long(std::ceil(2 * kRamp / kDtOuter));
  if (implicit == "generalized_alpha") EXPECT_EQ(b.steps, n_outer) << "one implicit step per outer step";
  else std::printf("  auto: %ld implicit steps for %ld outer steps; last omega_1 of the step rule %.4g rad/s (omega_1 dt = %.3f per sub-step)\n",
                   b.steps, n_outer, im.auto_omega1_rad_s(), im.auto_omega1_rad_s() * kDtOuter / im.last_substeps());
}
}  // namespace implicit_case

