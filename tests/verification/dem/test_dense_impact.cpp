// Fast dense impact against a wall at the coupled case's step (docs/dem.md Sec. 6): 300 grains
// of the standard-case material (r 0.10-0.25 m, 3500 kg/m^3, E 2 GPa, e = 0.5 at 1 m/s,
// mu = 0.5, tangential spring) moving at 10 m/s down the channel half-pipe into its closed end.
// The peak Brilliantov damping ratio of the smallest pair at 10 m/s is 0.81, where the Gear
// predictor-corrector is only linearly stable for omega dt < 0.10 (bench/dem/gear_stability.py),
// i.e. about 40 steps per contact; it overflows (overlap > 0.5 r) at 20 and 30 steps per contact
// on this case while velocity Verlet (stable to omega dt < 0.96) runs. This test holds the
// property the quality presets rely on: Verlet at 20 steps per contact gives the same largest
// overlap and final kinetic energy as at 50.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "dem/generate.hpp"
#include "helpers.hpp"

using namespace demtest;

namespace {
struct ImpactResult {
  double max_overlap = 0.0, ke_end_J = 0.0;
  long n_in = 0;
};

ImpactResult dense_impact(const std::string& integrator, double steps_per_contact) {
  bd::dem::Material mat;  // SPEC Sec. 3 grains with the schema defaults (E 2 GPa, e 0.5)
  mat.E_Pa = 2e9;
  mat.nu = 0.3;
  mat.density_kg_m3 = 3500;
  mat.restitution = 0.5;
  mat.friction_mu = 0.5;
  bd::dem::Config c;
  c.integrator = integrator;
  c.steps_per_contact = steps_per_contact;
  c.v_max_m_s = 10.0;
  c.threads = 1;
  const double a = 15.0 * std::numbers::pi / 180.0;
  c.gravity_m_s2 = 9.81 * Vec3(std::sin(a), 0, -std::cos(a));
  bd::dem::System s(c, {mat});
  bd::dem::ChannelSpec ch;
  ch.radius_m = 4.0;
  ch.x_begin_m = 0.0;
  ch.x_end_m = 4.2;
  ch.closed_end = true;
  s.add_channel(ch);
  bd::dem::GenerationConfig gc;
  gc.lo_m = Vec3(0.3, -4, 0);
  gc.hi_m = Vec3(2.8, 4, 2.2);
  gc.channel_radius_m = 4.0;
  gc.channel_z_m = 4.0;
  gc.target_count = 300;
  gc.front_enrichment = 1.0;
  gc.seed = 1;
  const auto gen = bd::dem::generate_grains(gc);
  for (std::size_t i = 0; i < gen.x_m.size(); ++i) s.add_grain(gen.x_m[i], gen.r_m[i], 0, Vec3(10, 0, 0));
  bd::log::set_level(bd::log::Level::warn);
  s.initialise();
  const double dt = s.dt();
  s.substeps(static_cast<int>(0.4 / dt), dt);  // impact at about 0.14 s, then the heap settles
  const auto d = s.diagnostics();
  return {d.max_overlap_seen, d.kinetic_energy_J, d.n_in};
}
}  // namespace

TEST(DenseImpact, VerletAt20StepsPerContactMatches50) {
  const ImpactResult ref = dense_impact("verlet", 50.0);
  const ImpactResult v20 = dense_impact("verlet", 20.0);
  const ImpactResult g50 = dense_impact("gear", 50.0);
  std::printf("dense impact: largest overlap/r verlet@50 %.4f, verlet@20 %.4f, gear@50 %.4f; "
              "KE at 0.4 s %.4g, %.4g, %.4g J (from 1.34e6 J)\n",
              ref.max_overlap, v20.max_overlap, g50.max_overlap, ref.ke_end_J, v20.ke_end_J, g50.ke_end_J);
  // Reference: the same case at 50 steps per contact. The largest overlap is a maximum over a
  // chaotic dense flow: converged runs (gear@50, verlet@30, verlet@50) spread by 2.2 % and the
  // residual kinetic energy by 6 % (docs/dem.md Sec. 6), so 10 % and 20 % separate that spread
  // from a change of the solution; an unstable step gives overlap > 0.5 r (NumericalError).
  EXPECT_NEAR(v20.max_overlap, ref.max_overlap, 0.10 * ref.max_overlap);
  EXPECT_NEAR(v20.ke_end_J, ref.ke_end_J, 0.20 * ref.ke_end_J);
  EXPECT_NEAR(g50.max_overlap, ref.max_overlap, 0.10 * ref.max_overlap);
  EXPECT_EQ(v20.n_in, 300);
}
