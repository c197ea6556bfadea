// The film speed limit (FluidConfig::film_u_lattice_limit, docs/lbm.md "Film speed limit"):
// interface cells without a liquid neighbour that move faster than the limit collide from the
// equilibrium at the limit speed; density and total mass are untouched, every act is counted.
#include <gtest/gtest.h>

#include <cmath>

#include "../../verification/lbm/cases.hpp"
#include "lbm/solver.hpp"

using namespace bd;
using namespace bd::lbm;

namespace {

// A one-cell-thick liquid sheet (z = 8) in a periodic 16^3 box without gravity, in lattice
// units. Every sheet cell touches gas, so all are interface cells without a liquid neighbour.
FluidConfig sheet_box(double limit) {
  // tau = 0.6; u_lattice_max = 0.1, so the auto limit is 0.2.
  FluidConfig c = lbmtest::lattice_config(0.6, "trt", 3.0 / 16.0, "double");
  c.free_surface = true;
  c.film_u_lattice_limit = limit;
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3(16, 16, 16);
  c.geometry.faces = {Face::periodic, Face::periodic, Face::periodic,
                      Face::periodic, Face::periodic, Face::periodic};
  c.initial_fluid.push_back({Vec3(0, 0, 8), Vec3(16, 16, 9)});
  return c;
}

// Sets every sheet cell sliding along x at speed u (lattice), runs one step; returns the
// largest sheet speed after it.
double slide_one_step(Solver& s, double u) {
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) s.set_equilibrium(s.cell(i, j, 8), 1.0, Vec3(u, 0, 0));
  s.step();
  double umax = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) umax = std::max(umax, s.velocity_lu(s.cell(i, j, 8)).norm());
  return umax;
}

}  // namespace

TEST(FilmLimit, FastSheetIsHeldAtTheLimitWithMassConserved) {
  Solver s(sheet_box(-1.0));  // auto: 2 x u_lattice_max = 0.2
  ASSERT_EQ(s.n_interface_cells(), 256);
  const double m0 = s.fluid_mass_lu();
  const double umax = slide_one_step(s, 0.35);
  // Limited to 0.2 before the collision; the collision conserves momentum, so the speed after
  // the step is the limit (round-off only).
  EXPECT_NEAR(umax, 0.2, 1e-12);
  EXPECT_EQ(s.film_limited_cell_steps(), 256);
  // Kinetic energy removed: 256 cells of mass 1 (full interface cells), (0.35^2 - 0.2^2) / 2
  // each, in lattice units; converted with rho0 dx^3 (dx/dt)^2 = 1.
  EXPECT_NEAR(s.film_limited_energy_J(), 256 * 0.5 * (0.35 * 0.35 - 0.2 * 0.2), 1e-9);
  // Densities are kept, so the mass of the sheet does not change (VERIFICATION.md: 1e-12
  // relative per step in double).
  EXPECT_LT(std::abs(s.fluid_mass_lu() - m0) / m0, 1e-12);
}

TEST(FilmLimit, SlowSheetAndDisabledLimitAreUntouched) {
  Solver slow(sheet_box(-1.0));
  EXPECT_NEAR(slide_one_step(slow, 0.15), 0.15, 1e-12);  // below the limit: not acted on
  EXPECT_EQ(slow.film_limited_cell_steps(), 0);
  Solver off(sheet_box(0.0));
  EXPECT_NEAR(slide_one_step(off, 0.35), 0.35, 1e-12);  // limit off: the speed is kept
  EXPECT_EQ(off.film_limited_cell_steps(), 0);
}
