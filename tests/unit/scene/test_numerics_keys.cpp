// [numerics] keys of the run's numerics choices:
// - numerics.barrier_mass_scale (node mass scaling of the barrier, docs/coupling.md): default 1
//   (off); values below 1 and non-finite values are refused with the file, key, value and range.
// - numerics.subgrid_cs (the fluid's Smagorinsky constant, docs/lbm.md): default -1 (the auto
//   rule), a value in [-1, 1] is taken, anything else refused with file, key, value and range.
#include <gtest/gtest.h>

#include "scene/catalog.hpp"
#include "scene/load.hpp"

using namespace bd::scene;

namespace {
std::vector<bd::InputIssue> issues_for(const std::string& text, Scene* out_scene = nullptr) {
  static const Catalog cat = Catalog::load(std::string(BD_SOURCE_DIR) + "/catalogs/barriers.toml");
  std::vector<bd::InputIssue> out;
  Scene s = parse_scene(text, "t.toml", {}, &cat, out);
  if (out_scene) *out_scene = s;
  return out;
}
}  // namespace

TEST(BarrierMassScale, DefaultIsOffAndAValueIsTaken) {
  Scene s;
  EXPECT_TRUE(issues_for("[numerics]\n", &s).empty());
  EXPECT_EQ(s.numerics.barrier_mass_scale, 1.0);
  EXPECT_TRUE(issues_for("[numerics]\nbarrier_mass_scale = 16.0\n", &s).empty());
  EXPECT_EQ(s.numerics.barrier_mass_scale, 16.0);
}

TEST(BarrierMassScale, BelowOneOrNonFiniteIsRefused) {
  for (const char* v : {"0.5", "0.0", "-1.0", "nan", "inf", "20000.0"}) {
    const auto is = issues_for(std::string("[numerics]\nbarrier_mass_scale = ") + v + "\n");
    ASSERT_EQ(is.size(), 1u) << v;
    const std::string m = is[0].str();
    EXPECT_EQ(m.rfind("t.toml: numerics.barrier_mass_scale = ", 0), 0u) << m;
    EXPECT_NE(m.find("must be in [1, 10000]"), std::string::npos) << m;
  }
}

TEST(SubgridKey, DefaultIsAutoAndAValueIsTaken) {
  Scene s;
  EXPECT_TRUE(issues_for("[numerics]\n", &s).empty());
  EXPECT_EQ(s.numerics.subgrid_cs, -1.0);
  EXPECT_TRUE(issues_for("[numerics]\nsubgrid_cs = 0.1\n", &s).empty());
  EXPECT_EQ(s.numerics.subgrid_cs, 0.1);
  EXPECT_TRUE(issues_for("[numerics]\nsubgrid_cs = 0.0\n", &s).empty());
  EXPECT_EQ(s.numerics.subgrid_cs, 0.0);
}

TEST(SubgridKey, OutOfRangeIsRefused) {
  for (const char* v : {"-2.0", "1.5", "nan"}) {
    const auto is = issues_for(std::string("[numerics]\nsubgrid_cs = ") + v + "\n");
    ASSERT_EQ(is.size(), 1u) << v;
    const std::string m = is[0].str();
    EXPECT_EQ(m.rfind("t.toml: numerics.subgrid_cs = ", 0), 0u) << m;
    EXPECT_NE(m.find("[-1, 1]"), std::string::npos) << m;
  }
}
