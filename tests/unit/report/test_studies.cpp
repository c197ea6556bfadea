// Tests of the study tables (lib/report/sweep.hpp, convergence.hpp): Richardson extrapolation
// against sequences with a known limit and order, the error columns, and the sweep table shape.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "report/convergence.hpp"
#include "report/sweep.hpp"

using namespace bd;

namespace {
report::StudyRung rung(double h, double wall, std::vector<std::pair<std::string, double>> v) {
  report::StudyRung r;
  r.h = h;
  r.wall_s = wall;
  r.status = "ok";
  for (const auto& [k, x] : v) r.values.set(k, x, "N");
  return r;
}
}  // namespace

// f(h) = f* + C h^p is reproduced exactly by three rungs: the order to the bisection tolerance
// (1e-13 on p; 1e-9 allows for round-off in h^p), the limit to 1e-10 relative.
TEST(Richardson, RecoversOrderAndLimitOfAPowerLaw) {
  for (double p : {1.0, 2.0, 3.3})
    for (double r : {std::sqrt(2.0), 2.0}) {
      const double fs = 1234.5, C = -300.0;
      auto f = [&](double h) { return fs + C * std::pow(h, p); };
      const double h1 = 1, h2 = 1 / r, h3 = 1 / (r * r);
      const auto R = report::richardson(h1, f(h1), h2, f(h2), h3, f(h3));
      ASSERT_TRUE(R.valid) << R.note;
      EXPECT_NEAR(R.order, p, 1e-9) << "r = " << r;
      EXPECT_NEAR(R.estimate, fs, 1e-10 * fs);
    }
}

// Unequal ratios (the DEM step is rounded to divide the outer step, so real ladders are uneven).
TEST(Richardson, UnequalRatios) {
  const double fs = 2.0, C = 5.0, p = 2.0;
  auto f = [&](double h) { return fs + C * std::pow(h, p); };
  const auto R = report::richardson(1.0, f(1.0), 0.7, f(0.7), 0.45, f(0.45));
  ASSERT_TRUE(R.valid);
  EXPECT_NEAR(R.order, 2.0, 1e-9);
  EXPECT_NEAR(R.estimate, 2.0, 1e-10);
}

TEST(Richardson, OscillatingSequenceHasNoEstimate) {
  const auto R = report::richardson(1.0, 10.0, 0.5, 12.0, 0.25, 11.0);
  EXPECT_FALSE(R.valid);
  EXPECT_NE(R.note.find("change sign"), std::string::npos);
  EXPECT_FALSE(report::richardson(0.5, 1, 1.0, 2, 0.25, 3).valid);  // steps not decreasing
}

TEST(Richardson, IdenticalRungsAreConverged) {
  const auto R = report::richardson(1.0, 7.0, 0.5, 7.0, 0.25, 7.0);
  EXPECT_TRUE(R.valid);
  EXPECT_EQ(R.estimate, 7.0);
}

// Errors against the finest rung and the estimate, by hand: f = 100 + 40 h^2 at h = 1, 1/2, 1/4
// gives 140, 110, 102.5; finest 102.5; estimate 100.
TEST(ConvergenceStudy, ErrorsAgainstFinestAndEstimate) {
  report::ConvergenceStudy s;
  s.ladder = "dx";
  s.ratio = 2;
  s.rungs = {rung(1, 1, {{"peak_force_N", 140}, {"t_S_s", 0.2}}), rung(0.5, 8, {{"peak_force_N", 110}, {"t_S_s", 0.2}}),
             rung(0.25, 64, {{"peak_force_N", 102.5}})};
  report::analyse_study(s);
  ASSERT_EQ(s.quantities.size(), 1u);  // t_S_s is missing on the finest rung: left out
  const auto& q = s.quantities[0];
  EXPECT_EQ(q.key, "peak_force_N");
  EXPECT_NEAR(q.err_finest[0], 37.5 / 102.5, 1e-12);
  EXPECT_NEAR(q.err_finest[1], 7.5 / 102.5, 1e-12);
  EXPECT_EQ(q.err_finest[2], 0.0);
  ASSERT_TRUE(q.richardson.valid);
  EXPECT_NEAR(q.richardson.order, 2.0, 1e-9);
  EXPECT_NEAR(q.err_extrapolated[0], 0.40, 1e-9);
  EXPECT_NEAR(q.err_extrapolated[2], 0.025, 1e-9);
  const std::string csv = report::study_csv(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "rung,folder,h,dx_m,dt_dem_s,wall_s,exit_code,status,peak_force_N,peak_force_N_err_finest,"
            "peak_force_N_err_extrapolated,error");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const std::string js = report::study_json(s);
  EXPECT_NE(js.find("\"order\":2,"), std::string::npos) << js;
  const auto plot = report::study_plot_spec(s);
  ASSERT_EQ(plot.curves.size(), 1u);
  EXPECT_TRUE(plot.log_x && plot.log_y);
  EXPECT_EQ(plot.curves[0].x.size(), 3u);  // all three rungs have a nonzero error against the estimate
}

// Seed means: the same three rungs as above (f = 100 + 40 h^2) give an estimate when the seed
// standard errors are small against the differences (30 and 7.5), and none when the finer
// difference (7.5) is within twice its standard error sqrt(3^2 + 3^2) = 4.24; the CSV gains a
// members column and one _sem column per quantity.
TEST(ConvergenceStudy, SeedScatterDecidesWhetherDifferencesAreResolved) {
  for (const double e : {0.5, 3.0}) {
    report::ConvergenceStudy s;
    s.rungs = {rung(1, 1, {{"peak_force_N", 140}}), rung(0.5, 8, {{"peak_force_N", 110}}), rung(0.25, 64, {{"peak_force_N", 102.5}})};
    for (auto& r : s.rungs) r.members = 4, r.sem.set("peak_force_N", e, "N");
    report::analyse_study(s);
    ASSERT_EQ(s.quantities.size(), 1u);
    const auto& q = s.quantities[0];
    EXPECT_EQ(q.sem[1], e);
    if (e < 1) {
      EXPECT_TRUE(q.richardson.valid) << q.richardson.note;
      EXPECT_NEAR(q.richardson.order, 2.0, 1e-9);
    } else {
      EXPECT_FALSE(q.richardson.valid);
      EXPECT_NE(q.richardson.note.find("standard error"), std::string::npos) << q.richardson.note;
    }
    const std::string csv = report::study_csv(s);
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "rung,folder,h,dx_m,dt_dem_s,wall_s,exit_code,status,members,peak_force_N,peak_force_N_err_finest,"
              "peak_force_N_err_extrapolated,peak_force_N_sem,error");
  }
  double m = 0, se = 0;
  report::mean_sem({1.0, 2.0, 3.0, 6.0}, m, se);  // mean 3, sample sd sqrt(14/3), se sd/2
  EXPECT_DOUBLE_EQ(m, 3.0);
  EXPECT_NEAR(se, std::sqrt(14.0 / 3.0) / 2.0, 1e-14);
}

// Seed means that agree on every rung with zero spread (the rim energy of a rigid barrier: 0 on
// every member) are reported as agreeing, not as "not resolved".
TEST(ConvergenceStudy, IdenticalSeedMeansAgree) {
  report::ConvergenceStudy s;
  s.rungs = {rung(1, 1, {{"rim_energy_peak_J", 0}}), rung(0.5, 8, {{"rim_energy_peak_J", 0}}),
             rung(0.25, 64, {{"rim_energy_peak_J", 0}})};
  for (auto& r : s.rungs) r.members = 3, r.sem.set("rim_energy_peak_J", 0.0, "J");
  report::analyse_study(s);
  ASSERT_EQ(s.quantities.size(), 1u);
  EXPECT_TRUE(s.quantities[0].richardson.valid);
  EXPECT_NE(s.quantities[0].richardson.note.find("agree"), std::string::npos) << s.quantities[0].richardson.note;
}

// A failed rung counts for nothing: with two finished rungs there is no Richardson estimate.
TEST(ConvergenceStudy, FailedRungIsLeftOut) {
  report::ConvergenceStudy s;
  s.rungs = {rung(1, 1, {{"peak_force_N", 140}}), rung(0.5, 8, {{"peak_force_N", 110}}), rung(0.25, 64, {})};
  s.rungs[2].exit_code = 3;
  s.rungs[2].status = "numerical_failure";
  report::analyse_study(s);
  ASSERT_EQ(s.quantities.size(), 1u);
  EXPECT_FALSE(s.quantities[0].richardson.valid);
  EXPECT_NEAR(s.quantities[0].err_finest[0], 30.0 / 110.0, 1e-12);
  EXPECT_TRUE(std::isnan(s.quantities[0].err_finest[2]));
}

TEST(SweepTable, CsvAndJsonRows) {
  std::vector<report::SweepRow> rows(2);
  rows[0].values = {{"grains.count", "20"}, {"barrier.catalog_id", "\"paper-net\""}};
  rows[0].folder = "grains.count=20,barrier.catalog_id=paper-net";
  rows[0].status = "ok";
  rows[0].verdict = "PASS";
  rows[0].wall_s = 1.5;
  rows[0].summary.set("peak_force_N", 1.25e5, "N");
  rows[1].values = {{"grains.count", "40"}, {"barrier.catalog_id", "\"paper-net\""}};
  rows[1].folder = "grains.count=40,barrier.catalog_id=paper-net";
  rows[1].exit_code = 3;
  rows[1].status = "numerical_failure";
  rows[1].error = "dem: overlap 0.9, grain 3";
  const std::string csv = report::sweep_csv({"grains.count", "barrier.catalog_id"}, rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "member,grains.count,barrier.catalog_id,exit_code,status,verdict,peak_force_N,stationary_force_N,t_S_s,"
            "t_H_s,rim_energy_peak_J,retained_mass_kg,utilisation,wall_s,error");
  EXPECT_NE(csv.find("\"grains.count=20,barrier.catalog_id=paper-net\",20,\"\"\"paper-net\"\"\",0,ok,PASS,125000,,"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",3,numerical_failure,,,,,,,,,0,\"dem: overlap 0.9, grain 3\"\n"), std::string::npos) << csv;
  const std::string js = report::sweep_json("s.toml", {{"grains.count", {"20", "40"}}}, rows, 3);
  EXPECT_NE(js.find("\"values\":[20, 40]"), std::string::npos) << js;
  EXPECT_NE(js.find("\"barrier.catalog_id\":\"paper-net\""), std::string::npos) << js;
  EXPECT_NE(js.find("\"peak_force_N\":125000"), std::string::npos) << js;
  EXPECT_NE(js.find("\"stationary_force_N\":null"), std::string::npos) << js;
  EXPECT_NE(js.find("\"exit_code\": 3"), std::string::npos) << js;
}
