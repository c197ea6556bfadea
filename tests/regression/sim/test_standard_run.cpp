// Regression of the coupled standard case (SPEC Sec. 3) at a small test resolution: the wet
// debris (fluid + 1300 grains) at draft quality against a rigid barrier, for the first
// seconds of the impact. The expected numbers and their tolerances are stored beside this file
// in standard_draft_rigid.expected.toml, each with the reason for its tolerance. This is a
// regression test (it catches unintended changes of the coupled answer), not a verification:
// the reference is an earlier run of this code, recorded with the commit that set it.
// When a change of the method moves these numbers on purpose, re-run with
// BD_PRINT_REGRESSION=1, check the new values, and update the file with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <toml++/toml.h>

#include "scene/catalog.hpp"
#include "scene/load.hpp"
#include "sim/model.hpp"
#include "sim/simulation.hpp"

using namespace bd;

TEST(StandardCase, WetDraftRigidBarrierRegression) {
  const std::string root = BD_SOURCE_DIR;
  const auto expected = toml::parse_file(root + "/tests/regression/sim/standard_draft_rigid.expected.toml");
  std::vector<std::string> sets;
  for (auto&& [k, v] : *expected["scene"].as_table()) sets.push_back(std::string(k.str()) + "=" + *v.value<std::string>());
  const auto cat = scene::Catalog::load(root + "/catalogs/barriers.toml");
  const auto sc = scene::load_scene(root + "/catalogs/cases/standard.toml", sets, &cat);
  sim::Model m = sim::build_model(sc, cat, 1);
  sim::RunOptions opt;
  opt.progress = false;
  const io::Result r = sim::run(m, opt);
  const bool print = std::getenv("BD_PRINT_REGRESSION") != nullptr;
  int checked = 0;
  for (auto&& [k, node] : *expected["values"].as_table()) {
    const std::string key(k.str());
    const auto& t = *node.as_table();
    const double want = t["value"].value_or(0.0);
    const double tol = t["abs_tol"] ? t["abs_tol"].value_or(0.0) : t["rel_tol"].value_or(0.0) * std::abs(want);
    const auto& from = r.summary.has(key) ? r.summary : r.meta.conservation;
    ASSERT_TRUE(from.has(key)) << key << " missing from the summary and the conservation block";
    const double got = from.get(key, NAN);
    if (print) std::printf("%s = %.6g (expected %.6g +- %.3g)\n", key.c_str(), got, want, tol);
    EXPECT_NEAR(got, want, tol) << key << ": " << t["why"].value_or(std::string());
    ++checked;
  }
  EXPECT_GE(checked, 5);
}
