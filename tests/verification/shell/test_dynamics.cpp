// Free vibration of a simply supported plate (VERIFICATION.md "Barrier": undamped Newmark
// beta = 1/4, gamma = 1/2: energy constant to 1e-8 relative, period error ~ (omega dt)^2 / 12).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/log.hpp"
#include "shell/shell.hpp"

using namespace bd;
using namespace bd::shell;

namespace {
using Quiet = bd::log::ScopedLevel;  // warnings and errors only while alive

ShellConfig plate(int n, const std::string& integrator, double thickness_m = 0.01) {
  ShellConfig c;
  c.mesh.shape = "rectangle";
  c.mesh.width_m = c.mesh.height_m = 1.0;
  c.mesh.spacing_m = 1.0 / n;
  c.mesh.edge_bottom = c.mesh.edge_top = c.mesh.edge_left = c.mesh.edge_right = "pinned";
  c.material = {thickness_m, 1e9, 0.3, 1000.0, 1.0};
  c.integrator.name = integrator;
  c.integrator.newton_tol = 1e-13;
  return c;
}

struct VibrationRun {
  double omega_h, period_measured, energy_drift, energy_swing;
};

/// Start from a small multiple of the discrete first mode, integrate n_periods with dt, measure
/// the period from upward zero crossings of the modal coordinate and the energy history.
VibrationRun vibrate(Shell& s, double dt, double n_periods, double amplitude_m) {
  std::vector<double> mode;
  const double w = s.first_frequency_rad_s(&mode);
  const int nn = s.n_nodes();
  std::vector<double> X = s.x_m, Y = s.y_m, Z = s.z_m;
  const double amp = amplitude_m / *std::max_element(mode.begin(), mode.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  for (int i = 0; i < nn; ++i) {
    s.x_m[i] += amp * mode[3 * i]; s.y_m[i] += amp * mode[3 * i + 1]; s.z_m[i] += amp * mode[3 * i + 2];
  }
  s.positions_changed();
  auto coord = [&] {
    double c = 0;
    for (int i = 0; i < nn; ++i)
      c += s.mass_kg()[i] * ((s.x_m[i] - X[i]) * mode[3 * i] + (s.y_m[i] - Y[i]) * mode[3 * i + 1] + (s.z_m[i] - Z[i]) * mode[3 * i + 2]);
    return c;
  };
  const double T = 2 * std::numbers::pi / w;
  const int steps = int(std::ceil(n_periods * T / dt));
  const Energies e0 = s.energies();
  const double E0 = e0.strain_J() + e0.kinetic_J;
  double prev = coord(), emax = E0, emin = E0, t = 0;
  std::vector<double> crossings;
  for (int k = 0; k < steps; ++k) {
    s.step(dt);
    t += dt;
    const double c = coord();
    if (prev < 0 && c >= 0) crossings.push_back(t - dt * c / (c - prev));
    prev = c;
    const Energies e = s.energies();
    emax = std::max(emax, e.strain_J() + e.kinetic_J);
    emin = std::min(emin, e.strain_J() + e.kinetic_J);
  }
  const Energies e1 = s.energies();
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  return {w, period, std::abs(e1.strain_J() + e1.kinetic_J - E0) / E0, (emax - emin) / E0};
}
}  // namespace

TEST(FreeVibration, FirstPlateFrequencyMatchesKirchhoff) {
  Quiet q;
  // omega_11 = 2 pi^2 / a^2 sqrt(D / (rho h)) (Kirchhoff plate, simply supported square).
  Shell s(plate(16, "newmark"));
  const double D = 1e9 * 1e-6 / (12 * 0.91), w_ref = 2 * std::pow(std::numbers::pi, 2) * std::sqrt(D / (1000 * 0.01));
  const double w = s.first_frequency_rad_s();
  std::printf("omega_1 = %.5f rad/s, Kirchhoff %.5f rad/s, rel. diff %.4f\n", w, w_ref, w / w_ref - 1);
  // Lumped mass and the stiffness both converge as O(h^2); at n = 16 (pi h / a ~ 0.2) the
  // expected error is a few (pi h/a)^2 / 12 ~ 0.3..3 %, so 3 % (measured -1.4 %).
  EXPECT_NEAR(w / w_ref, 1.0, 0.03);
}

TEST(FreeVibration, NewmarkAverageAccelerationConservesEnergyAndHasTheoreticalPeriodError) {
  Quiet q;
  // Thickness 0.05 m (a/h = 20) and amplitude 1e-5 m (2e-4 h): the mode is linear to ~1e-8 in
  // energy and the bending energy stands well above the round-off floor of the membrane terms
  // (~1e-16 strain), which a 0.01 m plate at sub-micron amplitude would not.
  Shell s(plate(8, "newmark", 0.05));
  const double w = s.first_frequency_rad_s();
  const double dt = 2 * std::numbers::pi / w / 20;  // 20 steps per period: omega dt = 0.314
  const VibrationRun r = vibrate(s, dt, 4.2, 1e-5);
  // Trapezoidal rule: omega_num dt = 2 atan(omega dt / 2), so T_num / T = omega dt / (2 atan(omega dt/2))
  // = 1 + (omega dt)^2/12 + O(dt^4) (Hughes 1987, Sec. 9.3).
  const double Th = 2 * std::numbers::pi / r.omega_h;
  const double predicted = w * dt / (2 * std::atan(0.5 * w * dt)) - 1;
  const double measured = r.period_measured / Th - 1;
  std::printf("newmark: omega dt = %.4f, period error measured %.6f, predicted %.6f, (omega dt)^2/12 = %.6f, energy drift %.2e\n",
              w * dt, measured, predicted, std::pow(w * dt, 2) / 12, r.energy_drift);
  EXPECT_NEAR(measured, predicted, 0.05 * predicted);  // zero-crossing timing error << 5 % of the effect
  EXPECT_LT(r.energy_drift, 1e-8);  // VERIFICATION.md: energy drift < 1e-8 relative
  EXPECT_LT(r.energy_swing, 1e-8);
}

TEST(FreeVibration, CentralDifferenceIsStableAtItsMeasuredStepAndKeepsEnergyBounded) {
  Quiet q;
  Shell s(plate(8, "central_difference"));
  const double dt = s.stable_dt_s();
  const double w = s.first_frequency_rad_s();
  const VibrationRun r = vibrate(s, dt, 2.2, 1e-5);
  // Central difference: omega_num dt = 2 asin(omega dt / 2) -> T_num/T = 1 - (omega dt)^2/24;
  // here omega_1 dt ~ 1e-2, so the period must match omega_h to 1e-4 (plus timing error).
  const double Th = 2 * std::numbers::pi / r.omega_h;
  const double predicted = w * dt / (2 * std::asin(0.5 * w * dt)) - 1;
  std::printf("central difference: dt = %.3e s, omega_1 dt = %.4f, period error %.2e (predicted %.2e), energy swing %.2e\n",
              dt, w * dt, r.period_measured / Th - 1, predicted, r.energy_swing);
  EXPECT_NEAR(r.period_measured / Th - 1, predicted, 1e-4);
  // Explicit scheme conserves a shadow energy: the true energy oscillates by O((omega_max dt)^2)
  // in the high modes, which are not excited here; bounded to 1e-3 relative.
  EXPECT_LT(r.energy_swing, 1e-3);
}

// Stability over the paper's stiffness range (issue 5: E_s from 0.05 to 50 GPa at the coupled
// step): the standard half-disk barrier under a suddenly applied 2 kPa pressure, advanced with
// the coupled solver's outer step 1e-4 s. Undamped, so the energy balance K + U = W_ext must
// hold; its error bounds the integration error.
TEST(Stability, HalfDiskBarrierFrom0p05To50GPaAtOuterStep1e4) {
  Quiet q;
  for (const std::string integ : {"central_difference", "newmark"})
    for (double E : {0.05e9, 50e9}) {
      ShellConfig c;
      c.mesh.spacing_m = 0.8;
      c.mesh.origin_m = Vec3(10, 0, 4);
      c.material.E_Pa = E;
      c.integrator.name = integ;
      c.integrator.max_dt_s = 1e-4;
      Shell s(c);
      s.add_pressure_forces(2e3, s.fx_ext_N.data(), s.fy_ext_N.data(), s.fz_ext_N.data());
      const int steps = integ == "newmark" ? 30 : 100;
      for (int k = 0; k < steps; ++k) s.advance(1e-4);
      const Energies e = s.energies();
      const double balance = (e.kinetic_J + e.strain_J() - e.external_work_J) / e.external_work_J;
      std::printf("%s E = %.2g Pa: substeps %d, W_ext = %.4g J, energy balance error %.2e, max displacement %.3g m\n",
                  integ.c_str(), E, s.last_substeps(), e.external_work_J, balance, s.max_displacement_m());
      EXPECT_GT(e.external_work_J, 0);
      // Central difference conserves a shadow energy within O((omega dt)^2) of the true one;
      // average acceleration conserves it up to the nonlinearity and the Newton tolerance.
      // 1 % covers both with margin at these steps (the measured values are printed).
      EXPECT_LT(std::abs(balance), 1e-2) << integ << " " << E;
    }
}
