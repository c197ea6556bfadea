// The hard-case suite (SPEC Sec. 6, issue 8): every scene of catalogs/hard/ runs as shipped
// (draft quality, one thread, end time = first contact + about 1.5 s) and must either
//   (a) finish with the fluid mass conserved, the grain count conserved and bounded energy, or
//   (b) stop with bd::NumericalError naming the module (what `run` reports with exit 3),
// where (b) is allowed only for the cases marked `may_stop` below, each with its reason. A case
// inside the method's stated range (SPEC Sec. 2-3 and the paper's parameter ranges) must finish:
// a numerical stop there is a solver defect and fails the test.
//
// Energy bound (why it holds): gravity is the only source of energy (no inflow, the barrier is
// unloaded at t = 0, nothing is prescribed to move); every other mechanism (Bingham and
// numerical viscosity, contact damping, friction, Coulomb slip, the shell's damping) only
// dissipates. So at the end of the run the kinetic energy of grains and fluid plus the
// shell's kinetic and strain energy cannot exceed the potential energy released,
//   E_kin(t) + E_shell(t) <= PE(0) - PE(t),
// with PE = -sum m g.x over the fluid cells (cell mass = fill x density x dx^3) and active grains.
// Material removed at the open end is booked at the lowest point of the domain (x = channel
// length, bed z = 0), which makes PE(t) a lower bound and the check conservative. The margin is
// 1 % of the released energy plus 1 kJ, for what the sum leaves out: the LBM's hydrostatic
// start stores elastic energy p^2/(2K) ~ 7 kJ (K = rho c_s^2 ~ 5 MPa at draft, p <= 40 kPa,
// 140 m^3), not counted on either side. A blow-up that is still finite breaks it by orders of
// magnitude.
// Mass: |fluid mass error| < 1e-3 (outflow counted; docs/lbm.md: mass tracking conserves to
// float round-off, the watchdog stops at 1e-2), grains in + out = grains placed.
//
// Each case prints one line (BD_HARD: ...) with the figures of docs/hard-cases.md.
// Run:  build/tests/test_long_sim --gtest_filter='HardCases*'   (about 5 min on one thread, 22 Dec)
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "dem/system.hpp"
#include "lbm/solver.hpp"
#include "scene/catalog.hpp"
#include "scene/load.hpp"
#include "shell/shell.hpp"
#include "sim/model.hpp"
#include "sim/simulation.hpp"

using namespace bd;

namespace {

struct HardCase {
  const char* name;   // catalogs/hard/<name>.toml
  bool may_stop;      // true: a NumericalError naming the module is an accepted outcome
  const char* why;    // why it must finish, or why a numerical stop is acceptable
};

// The decision per case (docs/hard-cases.md has the measured outcome next to it).
const HardCase kCases[] = {
    {"stiff_50gpa", false, "SPEC Sec. 2: the shell must stay stable from 0.05 to 50 GPa at the coupled step"},
    {"soft_005gpa", false, "SPEC Sec. 2: the shell must stay stable from 0.05 to 50 GPa at the coupled step"},
    {"release_20m", false, "R = 20 m is the paper's own range (10-20 m, Fig. 7)"},
    {"dry", false, "the paper runs dry cases (Fig. 6); the DEM alone must hold"},
    {"grain_free", false, "the fluid alone runs 20 s of the standard case (docs/lbm.md)"},
    {"large_grains", false, "r = 0.17-0.30 m: standard sizes and up, all held by the net"},
    {"small_grains", false, "the drag path for grains below 1.5 dx is part of the method (SPEC Sec. 2)"},
    {"high_grain_content", false, "phi = 0.28 by Eq. 5.2 is the paper's highest grain content (Sec. 5)"},
    {"slope_30", true, "twice the paper's slope: faster than any case the method was shown for"},
    {"plug_flow", true, "sigma_y = 5 kPa: the capped closure runs at its viscosity cap (tau_max) over most of the flow"},
    {"water_like", true, "tau = 0.5051 at the TRT floor 0.505 with the Smagorinsky model on: the edge of the stable band"},
};

// Potential energy -sum m g.x of the debris (J); removed material at the lowest point.
double potential_energy_J(const sim::Model& m) {
  const Vec3 g = m.gravity_m_s2;
  double E = 0.0, removed_kg = 0.0;
  if (m.fluid) {
    const auto& f = *m.fluid;
    const auto d = f.dims();
    const double dv = m.dx_m * m.dx_m * m.dx_m;
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const auto c = f.cell(i, j, k);
          const double phi = f.fill(c);
          if (phi <= 0) continue;
          E -= phi * f.density_kg_m3(c) * dv * g.dot(f.cell_centre_m(i, j, k));
        }
    removed_kg += f.outflow_mass_kg();
  }
  if (m.grains) {
    const auto& G = m.grains->grains();
    for (size_t i = 0; i < G.size(); ++i)
      if (G.active[i]) E -= G.m[i] * g.dot(G.x[i]);
    removed_kg += m.grains->diagnostics().mass_out_kg;
  }
  return E - removed_kg * g.dot(Vec3(m.channel_length_m, 0.0, 0.0));
}

class HardCases : public ::testing::TestWithParam<HardCase> {};

TEST_P(HardCases, FinishesConservedOrStopsNamingTheModule) {
  const HardCase hc = GetParam();
  const std::string root = BD_SOURCE_DIR;
  const std::string path = root + "/catalogs/hard/" + hc.name + ".toml";
  log::ScopedLevel quiet(log::Level::warn);
  const auto cat = scene::Catalog::load(root + "/catalogs/barriers.toml");
  const auto sc = scene::load_scene(path, {"numerics.threads=1"}, &cat);
  const auto t0 = std::chrono::steady_clock::now();
  sim::Model m = sim::build_model(sc, cat, 1);
  const double pe0 = potential_energy_J(m);
  sim::RunOptions opt;
  opt.progress = false;
  io::Result r;
  try {
    r = sim::run(m, opt);
  } catch (const NumericalError& e) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The time reached (the DEM's clock, else the fluid's) and the step sizes, for the report.
    const double t_stop = m.grains ? m.grains->time_s() : (m.fluid ? m.fluid->time_s() : 0.0);
    std::printf("BD_HARD: %s | exit 3 | module %s | t %.4f s | wall %.0f s | dt_dem %.3g s, shell explicit dt %.3g s | %s\n",
                hc.name, e.module().c_str(), t_stop, wall, m.dt_dem_s, m.shell ? m.shell->stable_dt_s() : 0.0,
                e.cause().c_str());
    EXPECT_TRUE(e.module() == "lbm" || e.module() == "dem" || e.module() == "shell" || e.module() == "coupling")
        << "module not named: '" << e.module() << "'";
    EXPECT_FALSE(e.cause().empty());
    EXPECT_TRUE(hc.may_stop) << hc.name << " must finish (" << hc.why << ") but stopped: numerical failure in "
                             << e.module() << ": " << e.cause();
    return;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& S = r.series;
  ASSERT_FALSE(S.t_s.empty());
  const double mass_err = r.meta.conservation.get("fluid_mass_error_rel", 0.0);
  const double n_in = r.summary.get("grains_in", 0.0), n_out = r.summary.get("grains_out", 0.0);
  double ek = 0.0;
  if (!S.kinetic_energy_grains_J.empty()) ek += S.kinetic_energy_grains_J.back();
  if (!S.kinetic_energy_fluid_J.empty()) ek += S.kinetic_energy_fluid_J.back();
  double es = 0.0;
  if (m.shell) {
    const auto e = m.shell->energies();
    // The work the flow did on the net is strain + kinetic energy of the inertial (possibly
    // scaled, numerics.barrier_mass_scale) node masses; equal to the physical one at scale 1.
    es = e.strain_J() + e.kinetic_inertial_J;
  }
  const double released = pe0 - potential_energy_J(m);
  std::printf("BD_HARD: %s | exit 0 | t_end %.2f s | wall %.0f s | first contact %.3f s | mass err %.2e | grains in %.0f out %.0f"
              " | max overlap/r %.4f | F_P %.4g N | E_kin %.4g J + E_shell %.4g J vs released PE %.4g J\n",
              hc.name, S.t_s.back(), wall, r.summary.get("first_contact_s", NAN), mass_err, n_in, n_out,
              r.summary.get("max_overlap_over_radius", NAN), r.summary.get("peak_force_N", NAN), ek, es, released);
  std::printf("BD_HARD_TIMINGS: %s |", hc.name);
  for (const auto& t : r.meta.timings.items) std::printf(" %s %.1f", t.key.c_str(), t.value);
  std::printf("\n");
  EXPECT_LT(std::abs(mass_err), 1e-3) << "fluid mass not conserved";
  if (m.grains) {
    EXPECT_EQ(n_in + n_out, static_cast<double>(m.n_grains)) << "grains lost or created";
  }
  EXPECT_TRUE(std::isfinite(ek) && std::isfinite(es));
  EXPECT_GT(released, 0.0) << "the debris must have descended";
  EXPECT_LE(ek + es, 1.01 * released + 1e3) << "energy not bounded by the released potential energy";
  // A grain deep in the net is a broken contact, not an inaccurate one: the 0.05 GPa barrier once
  // finished with exit 0 and a grain-node overlap of 0.81 r (docs/shell.md, "Contact forces in the
  // explicit step"). Limit: twice SPEC's 5 % accuracy target for the standard case, so that hard
  // cases keep the slack of their harsher loading while a broken contact fails.
  if (r.meta.conservation.has("max_overlap_barrier_over_radius")) {
    EXPECT_LE(r.meta.conservation.get("max_overlap_barrier_over_radius", 0.0), 0.10) << "grain-barrier overlap";
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, HardCases, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<HardCase>& i) { return std::string(i.param.name); });

}  // namespace
