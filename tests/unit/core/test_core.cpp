#include <gtest/gtest.h>

#include <limits>

#include "core/error.hpp"
#include "core/fpenv.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/timer.hpp"

using namespace bd;

TEST(InputIssue, FormatsFileKeyValueAllowed) {
  InputIssue i{"standard.toml", "grains.radius_min", "-0.1 m", "must be > 0"};
  EXPECT_EQ(i.str(), "standard.toml: grains.radius_min = -0.1 m: must be > 0");
}

TEST(InputError, JoinsEveryIssue) {
  InputError e({{"a.toml", "x", "1", "must be > 2"}, {"a.toml", "y", "", "is required"}});
  EXPECT_EQ(e.issues().size(), 2u);
  EXPECT_STREQ(e.what(), "a.toml: x = 1: must be > 2\na.toml: y: is required");
}

TEST(NumericalError, NamesModuleAndCause) {
  NumericalError e("lbm", "NaN density at cell 17");
  EXPECT_EQ(e.module(), "lbm");
  EXPECT_STREQ(e.what(), "numerical failure in lbm: NaN density at cell 17");
}

TEST(Log, SinkReceivesMessagesAtOrAboveLevel) {
  std::vector<std::string> got;
  log::set_sink([&](log::Level, const std::string& m) { got.push_back(m); });
  log::set_level(log::Level::info);
  log::debug("hidden");
  log::info("dt = ", 0.5, " s");
  log::warn("w");
  log::reset_sink();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], "dt = 0.5 s");
}

TEST(Timer, AccumulatesBySection) {
  TimerRegistry reg;
  reg.add("lbm", 1.5);
  reg.add("lbm", 0.5);
  reg.add("dem", 1.0);
  EXPECT_DOUBLE_EQ(reg.seconds("lbm"), 2.0);
  EXPECT_EQ(reg.entries().at("lbm").calls, 2);
  const std::string t = reg.table();
  EXPECT_LT(t.find("lbm"), t.find("dem"));  // sorted by time
}

TEST(Progress, LineShowsFractionAndTimes) {
  Progress p("run", 20.0, "MLUPS");
  const std::string s = p.line(5.0, 42.0);
  EXPECT_NE(s.find("25.0%"), std::string::npos);
  EXPECT_NE(s.find("42 MLUPS"), std::string::npos);
}

// The tool's floating-point mode (core/fpenv.hpp): subnormal results flush to zero and
// subnormal inputs read as zero on every thread of a two-thread team. Reference: IEEE 754
// gradual underflow gives 1e-308 * 1e-10 = 1e-318 (subnormal) and denorm_min * 1 = denorm_min,
// so without the mode both checks below fail.
TEST(FloatEnv, SubnormalsFlushToZeroOnEveryThread) {
  ASSERT_TRUE(bd::core::flush_subnormals());
  int flushed = 0, threads = 0;
#pragma omp parallel num_threads(2) reduction(+ : flushed, threads)
  {
    volatile double small = 1e-308, scale = 1e-10, sub = std::numeric_limits<double>::denorm_min();
    volatile double product = small * scale;  // subnormal result
    volatile double read = sub * 1.0;         // subnormal input
    volatile float fsmall = 1e-38f, fscale = 1e-3f;
    volatile float fproduct = fsmall * fscale;
    flushed += (product == 0.0 && read == 0.0 && fproduct == 0.0f && bd::core::flushing_subnormals()) ? 1 : 0;
    threads += 1;
  }
  EXPECT_EQ(flushed, threads);
  EXPECT_EQ(threads, 2);
}
