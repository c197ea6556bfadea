// Free-surface verification (VERIFICATION.md "Fluid"): mass conservation, dam break against
// Martin & Moyce (1952).
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "cases.hpp"

using namespace lbmtest;

namespace {
/// Quasi-2D dam break: column a wide, 2a high against x = 0 in a 5a x 2.5a tank, one cell in y
/// (periodic), free-slip walls, open top. Lattice units, gravity g along -z.
FluidConfig dam_break(int a, double g, const std::string& prec, const std::string& rheology) {
  FluidConfig c = lattice_config(0.51, "trt", 3.0 / 16.0, prec);
  c.rheology.name = rheology;
  c.free_surface = true;
  c.hydrostatic_init = true;
  c.gravity_m_s2 = Vec3(0, 0, -g);
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3(5 * a, 1, 2.5 * a);
  c.geometry.faces = {Face::free_slip, Face::free_slip, Face::periodic,
                      Face::periodic,  Face::free_slip, Face::open};
  c.initial_fluid.push_back({Vec3::Zero(), Vec3(a, 1, 2 * a)});
  return c;
}
double row_fill(const Solver& s, int k) {  // fill integral along x at height k
  double f = 0;
  for (int i = 0; i < s.dims()[0]; ++i) f += s.fill(s.cell(i, 0, k));
  return f;
}
double column_fill(const Solver& s, int i) {  // fill integral along z at column i
  double f = 0;
  for (int k = 0; k < s.dims()[2]; ++k) f += s.fill(s.cell(i, 0, k));
  return f;
}
double interp(const std::vector<double>& t, const std::vector<double>& v, double x) {
  if (x <= t.front()) return v.front();
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] >= x) return v[i - 1] + (v[i] - v[i - 1]) * (x - t[i - 1]) / (t[i] - t[i - 1]);
  return v.back();
}
}  // namespace

namespace {
// 600 steps of solver s: the largest relative change of the fluid mass in one step, and the
// gas-liquid contacts summed over the steps.
void run_mass_budget(Solver& s, double& worst, int& contacts) {
  const double m0 = s.fluid_mass_lu();
  worst = 0;
  contacts = 0;
  for (int n = 0; n < 600; ++n) {
    const double before = s.fluid_mass_lu();
    s.step();
    worst = std::max(worst, std::abs(s.fluid_mass_lu() - before) / m0);
    contacts += s.count_gas_liquid_contacts();
  }
}
}  // namespace

TEST(FreeSurface, MassConservedEachStepAndInterfaceClosed) {
  Quiet q;
  Solver s(dam_break(16, 2e-5, "double", "newtonian"));
  double worst = 0;
  int contacts = 0;
  run_mass_budget(s, worst, contacts);
  // VERIFICATION.md: liquid + interface + excess mass constant to 1e-12 relative per step
  // (double); no gas cell touches a liquid cell (the interface layer is closed).
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(contacts, 0);
  EXPECT_GT(s.n_interface_cells(), 0);
}

TEST(FreeSurface, NormalReconstructionConservesMass) {
  // Same case and reference as above with surface_reconstruction = "normal": the rebuilt
  // populations change densities, not the mass exchange, so the total stays constant.
  Quiet q;
  FluidConfig c = dam_break(16, 2e-5, "double", "newtonian");
  c.surface_reconstruction = "normal";
  Solver s(c);
  double worst = 0;
  int contacts = 0;
  run_mass_budget(s, worst, contacts);
  EXPECT_LT(worst, 1e-12);  // VERIFICATION.md: 1e-12 relative per step (double)
  EXPECT_EQ(contacts, 0);
}

TEST(FreeSurface, OutletCountsTheMassLeaving) {
  // Tilted open channel, lattice units, double: a block released against the closed x- end
  // runs out through the open x+ face (zero-gradient outflow, stream.cpp). Reference: mass is
  // conserved, so liquid + interface + excess + counted outflow stays constant to round-off
  // (VERIFICATION.md free-surface mass: 1e-12 relative per step in double).
  Quiet q;
  FluidConfig c = lattice_config(0.51, "trt", 0.25, "double");
  c.rheology.name = "newtonian";
  c.free_surface = true;
  c.gravity_m_s2 = Vec3(2e-5, 0, -1e-4);
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3(40, 6, 10);
  c.geometry.faces = {Face::wall, Face::open, Face::wall, Face::wall, Face::wall, Face::open};
  c.initial_fluid.push_back({Vec3::Zero(), Vec3(12, 6, 6)});
  Solver s(c);
  const double m0 = s.fluid_mass_lu();
  double worst = 0;
  for (int n = 0; n < 4000; ++n) {
    const double before = s.fluid_mass_lu() + s.outflow_mass_kg();  // rho0 = dx = 1: kg = lu
    s.step();
    worst = std::max(worst, std::abs(s.fluid_mass_lu() + s.outflow_mass_kg() - before) / m0);
  }
  std::printf("outlet: %.3f of the mass left, worst per-step balance error %.2e\n",
              s.outflow_mass_kg() / m0, worst);
  EXPECT_GT(s.outflow_mass_kg(), 0.05 * m0);  // the case does exercise the outlet
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(s.count_gas_liquid_contacts(), 0);
}

class DamBreak : public ::testing::TestWithParam<std::string> {};

TEST_P(DamBreak, MartinMoyceFrontAndResidualHeight) {
  Quiet q;
  const int a = 24;
  const double g = 2e-5;
  // Parameter "precision" or "precision:reconstruction" (FluidConfig::surface_reconstruction).
  const std::string par = GetParam();
  const auto colon = par.find(':');
  FluidConfig cfg = dam_break(a, g, par.substr(0, colon), "newtonian");
  if (colon != std::string::npos) cfg.surface_reconstruction = par.substr(colon + 1);
  Solver s(cfg);
  const double tz = std::sqrt(2 * g / a), th = std::sqrt(g / a);  // T = t tz, tau = t th
  std::vector<double> t, Z, H;
  const int steps = int(3.5 / th) + 1;
  for (int n = 0; n <= steps; ++n) {
    if (n % 10 == 0) {
      t.push_back(s.time_s());
      Z.push_back(row_fill(s, 0) / a);
      H.push_back(column_fill(s, 0) / (2.0 * a));
    }
    s.step();
  }
  // Martin & Moyce 1952, Tables 2 and 6 (VERIFICATION.md): (T, Z) and (tau, H).
  const double front[][2] = {{0.41, 1.11}, {0.84, 1.22}, {1.19, 1.44}, {1.43, 1.67},
                             {1.63, 1.89}, {1.83, 2.11}, {1.98, 2.33}, {2.20, 2.56},
                             {2.32, 2.78}, {2.51, 3.00}, {2.65, 3.22}, {2.83, 3.44},
                             {2.98, 3.67}, {3.11, 3.89}, {3.33, 4.11}};
  const double height[][2] = {{0.56, 0.94}, {0.77, 0.89}, {0.93, 0.83}, {1.08, 0.78},
                              {1.28, 0.72}, {1.46, 0.67}, {1.66, 0.61}, {1.84, 0.56},
                              {2.00, 0.50}, {2.21, 0.44}, {2.45, 0.39}, {2.70, 0.33},
                              {3.06, 0.28}, {3.44, 0.22}};
  // Best time shift in [-0.2, 0.2] (VERIFICATION.md: the experiment lags early, gate opening).
  double best = 1e9, best_shift = 0;
  for (double sh = -0.2; sh <= 0.2001; sh += 0.01) {
    double worst = 0;
    for (const auto& p : front) {
      if (p[0] < 1.0 || p[0] > 3.3) continue;
      const double z = interp(t, Z, (p[0] - sh) / tz);
      worst = std::max(worst, std::abs(z - p[1]) / p[1]);
    }
    if (worst < best) {
      best = worst;
      best_shift = sh;
    }
  }
  double worst_h = 0;
  for (const auto& p : height) {
    if (p[0] > 3.0) continue;
    worst_h = std::max(worst_h, std::abs(interp(t, H, p[0] / th) - p[1]));
  }
  std::printf("dam break a = %d (%s): front max rel err %.3f with shift %.2f, residual height "
              "max abs err %.3f\n",
              a, GetParam().c_str(), best, best_shift, worst_h);
  for (const auto& p : front)
    std::printf("  T %.2f  Z_exp %.2f  Z_sim %.3f\n", p[0], p[1],
                interp(t, Z, (p[0] - best_shift) / tz));
  // VERIFICATION.md: Z within 10 % for 1 <= T <= 3.3; H within 0.05 for tau <= 3.
  EXPECT_LT(best, 0.10);
  EXPECT_LT(worst_h, 0.05);
  // The film speed limit (docs/lbm.md) is a guard for sub-cell sheets; it must not shape the
  // verification result: here it never acts.
  EXPECT_EQ(s.film_limited_cell_steps(), 0);
}

INSTANTIATE_TEST_SUITE_P(Precision, DamBreak,
                         ::testing::Values("double", "float", "double:normal", "float:normal"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == ':') ch = '_';
                           return n;
                         });

// The standing gravity wave runs under the long label (tests/long/lbm/test_gravity_wave.cpp):
// it needs a 128-cell wavelength to meet the 2 % tolerance (docs/lbm.md).

// Free surface on two threads gives the one-thread numbers bit for bit (lib/lbm/stream.cpp,
// merge_conversion_lists; lattice.cpp, mass_lu). The sweep hands its work units to the threads by
// a dynamic schedule; the cells it lists for conversion, and the fluid mass, used to be collected
// in thread order, and the free-surface update adds the excess mass of converted cells into
// shared neighbours in list order, so two runs of one scene on two threads differed in the last
// bits from the first conversion on (and the coupled, chaotic run then visibly; the barrier
// position, from the fluid mass, one rounding apart). A 3D dam break with enough active bricks
// (>= 64) for the threaded sweep, 150 steps.
TEST(FreeSurface, TwoThreadsGiveTheOneThreadNumbersBitForBit) {
  Quiet q;
  const int a = 20;
  FluidConfig c = dam_break(a, 2e-5, "float", "newtonian");
  c.geometry.hi_m = Vec3(5 * a, 2 * a, 2.5 * a);
  c.geometry.faces = {Face::free_slip, Face::free_slip, Face::free_slip,
                      Face::free_slip, Face::free_slip, Face::open};
  c.initial_fluid = {{Vec3::Zero(), Vec3(a, 2 * a, 2 * a)}};
  const int keep = omp_get_max_threads();
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    auto s = std::make_unique<Solver>(c);
    for (int n = 0; n < 150; ++n) s->step();
    return s;
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(keep);
  const auto d = one->dims();
  long differ = 0, iface = 0;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const std::int64_t cell = one->cell(i, j, k);
        differ += one->cell_type(cell) != two->cell_type(cell) || one->fill(cell) != two->fill(cell) ||
                  one->density_lu(cell) != two->density_lu(cell) ||
                  one->velocity_m_s(cell) != two->velocity_m_s(cell);
        iface += one->cell_type(cell) == CellType::interface;
      }
  std::printf("two-thread dam break: %ld of %ld cells differ from one thread after 150 steps (%ld interface); "
              "mass %.17g / %.17g lu\n", differ, long(d[0]) * d[1] * d[2], iface, one->fluid_mass_lu(),
              two->fluid_mass_lu());
  EXPECT_GT(iface, 0);
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(one->fluid_mass_lu(), two->fluid_mass_lu());
}
