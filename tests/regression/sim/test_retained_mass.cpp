// Retained mass counts what the deformed barrier holds (SPEC Sec. 3 "retained mass: grains and
// fluid held upstream of the barrier"): a grain inside the net's bulge, downstream of the
// undeformed barrier plane but upstream of the displaced net, is retained; the same grain with the
// net at rest has passed. Reference: the grain's own mass; tolerance: 1e-9 relative (the sums
// differ by exactly that grain).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/log.hpp"
#include "dem/system.hpp"
#include "io/result.hpp"
#include "scene/catalog.hpp"
#include "scene/load.hpp"
#include "shell/shell.hpp"
#include "sim/model.hpp"
#include "sim/probes.hpp"

using namespace bd;

namespace {

const std::string kRoot = BD_SOURCE_DIR;

sim::Model standard_model() {
  static const scene::Catalog cat = scene::Catalog::load(kRoot + "/catalogs/barriers.toml");
  const auto sc = scene::load_scene(kRoot + "/catalogs/cases/standard.toml", {"grains.count=20", "numerics.threads=1"}, &cat);
  return sim::build_model(sc, cat, 1);
}

// Retained mass of one sample with grain 0 half a metre past the node nearest the net's centre
// and every shell node moved downstream by `bulge_m`.
double retained_with_bulge(double bulge_m, double& grain_mass) {
  sim::Model m = standard_model();
  auto& sh = *m.shell;
  double cy = 0, cz = 0;
  const int n = sh.n_nodes();
  for (int i = 0; i < n; ++i) cy += sh.y_m[i] / n, cz += sh.z_m[i] / n;
  int c = 0;
  for (int i = 1; i < n; ++i)
    if (std::hypot(sh.y_m[i] - cy, sh.z_m[i] - cz) < std::hypot(sh.y_m[c] - cy, sh.z_m[c] - cz)) c = i;
  auto& G = m.grains->grains();
  G.x[0] = Vec3(sh.x_m[c] + 0.5, sh.y_m[c], sh.z_m[c]);
  grain_mass = G.m[0];
  for (int i = 0; i < n; ++i) sh.x_m[i] += bulge_m;
  io::Result r;
  sim::Recorder rec(m, r);
  rec.sample(0.0, Vec3::Zero(), 0.0);
  return r.series.retained_mass_kg.empty() ? -1.0 : r.series.retained_mass_kg.back();
}

}  // namespace

TEST(RetainedMass, GrainInTheBulgeOfTheNetIsRetained) {
  log::ScopedLevel quiet(log::Level::warn);
  double mg = 0;
  const double flat = retained_with_bulge(0.0, mg);
  const double bulged = retained_with_bulge(1.0, mg);
  ASSERT_GT(flat, 0.0);
  EXPECT_NEAR(bulged - flat, mg, 1e-9 * bulged);
}
