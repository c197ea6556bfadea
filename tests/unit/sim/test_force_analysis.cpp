#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/design_checks.hpp"
#include "sim/force_analysis.hpp"

using namespace bd::sim;

namespace {
// A synthetic impact: zero before t0, a Gaussian burst of height A at t0 + ts with standard
// deviation s on top of a smooth rise to the stationary value Fs.
double burst(double t, double t0, double ts, double A, double s, double Fs) {
  if (t < t0) return 0.0;
  const double rise = Fs * (1 - std::exp(-(t - t0) / 0.3));
  return rise + A * std::exp(-0.5 * std::pow((t - t0 - ts) / s, 2));
}
}  // namespace

// The smoother's transfer function is 1 / (1 + lambda (2 sin(omega h/2))^4) with lambda set so
// that the given period passes at half power: a sine of that period keeps amplitude 1/2,
// a sine 10x slower passes almost whole, one 5x faster (4 samples a period) almost nothing
// (interior samples against the exact discrete transfer function).
TEST(Smoothing, TransferFunctionAtDesignPeriod) {
  const double h = 0.01, T = 0.2;
  for (double period : {T, 10 * T, T / 5}) {
    std::vector<double> y(4000);
    for (size_t i = 0; i < y.size(); ++i) y[i] = std::sin(2 * M_PI * i * h / period);
    const auto z = smooth_uniform(y, h, T);
    double num = 0, den = 0;
    for (size_t i = 1000; i < 3000; ++i) num += z[i] * y[i], den += y[i] * y[i];
    const double gain = num / den;
    const double s = 2 * std::sin(M_PI * h / T), lam = 1 / std::pow(s, 4);
    const double theory = 1 / (1 + lam * std::pow(2 * std::sin(M_PI * h / period), 4));
    EXPECT_NEAR(gain, theory, 1e-3) << "period " << period;
    if (period == T) {
      EXPECT_NEAR(gain, 0.5, 1e-3);
    }
  }
}

// Smoothing reproduces straight lines exactly (second differences of a line vanish).
TEST(Smoothing, KeepsLinearTrend) {
  std::vector<double> y(200);
  for (size_t i = 0; i < y.size(); ++i) y[i] = 3.0 + 0.5 * i;
  const auto z = smooth_uniform(y, 0.01, 0.3);
  for (size_t i = 0; i < y.size(); ++i) EXPECT_NEAR(z[i], y[i], 1e-8);
}

// Metrics of a synthetic burst with known shape: the smoothed peak sits at t0 + ts (within a
// sample or two), F_S is the tail mean, and t_H of a Gaussian of std s on a flat base is the
// full width at half maximum 2 sqrt(2 ln 2) s; smoothing at a period well below the burst
// width changes them by a few percent at most.
TEST(ForceMetrics, SyntheticBurst) {
  const double dt = 0.005, t0 = 1.0, ts = 0.5, A = 8e6, s = 0.15, Fs = 2e6;
  std::vector<double> t, F;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1e5);
  for (double x = 0; x <= 12.0 + 1e-9; x += dt) {
    t.push_back(x);
    const double f = burst(x, t0, ts, A, s, Fs);
    F.push_back(f > 0 ? f + noise(rng) : 0.0);
  }
  const ForceMetrics m = analyse_force(t, F, 0.1, 2.0);
  ASSERT_TRUE(m.has_contact);
  EXPECT_NEAR(m.t_first_contact_s, t0, dt);
  EXPECT_NEAR(m.stationary_force_N, Fs, 0.01 * Fs);
  const double peak_true = burst(t0 + ts, t0, ts, A, s, Fs);
  EXPECT_NEAR(m.peak_force_N, peak_true, 0.03 * peak_true);
  EXPECT_NEAR(m.t_S_s, ts, 0.03);
  const double fwhm = 2 * std::sqrt(2 * std::log(2.0)) * s;  // base is close to Fs near the peak
  EXPECT_NEAR(m.t_H_s, fwhm, 0.1 * fwhm);
}

// A small early bump from a single grain must not be taken as F_P.
TEST(ForceMetrics, IgnoresEarlySmallBump) {
  std::vector<double> t, F;
  for (double x = 0; x <= 8.0; x += 0.01) {
    t.push_back(x);
    double f = burst(x, 1.0, 1.5, 5e6, 0.2, 1e6);
    f += 4e5 * std::exp(-0.5 * std::pow((x - 1.3) / 0.05, 2)) * (x > 1.0);
    F.push_back(f);
  }
  const ForceMetrics m = analyse_force(t, F, 0.05, 2.0);
  EXPECT_NEAR(m.t_peak_s, 2.5, 0.05);
}

// A shoulder on the rise is not the peak: a ramp from contact at 1 s that pauses at 60 % of the
// final peak (a local maximum with a 5 % dip after it, above the half-maximum line) before it
// rises on to the peak at 2.8 s and decays to a stationary level, as in the draft standard check
// (docs/force-analysis.md). Reference: the constructed signal's peak time and value; F_P within
// 2 % of the smoothed maximum and t at the peak within 0.05 s.
TEST(ForceMetrics, ShoulderOnTheRiseIsNotThePeak) {
  std::vector<double> t, F;
  auto f = [](double x) {
    if (x < 1.0) return 0.0;
    if (x < 1.8) return 3.0e5 * (x - 1.0) / 0.8;                    // rise to the shoulder
    if (x < 2.0) return 3.0e5 - 1.5e4 * std::sin(M_PI * (x - 1.8) / 0.2);  // 5 % dip
    if (x < 2.8) return 3.0e5 + 2.0e5 * (x - 2.0) / 0.8;           // on to 500 kN
    return 4.0e5 + 1.0e5 * std::exp(-(x - 2.8) / 0.5);             // decay to 400 kN
  };
  for (double x = 0; x <= 10.0; x += 0.01) t.push_back(x), F.push_back(f(x));
  const ForceMetrics m = analyse_force(t, F, 0.1, 2.0);
  EXPECT_NEAR(m.t_peak_s, 2.8, 0.05);
  EXPECT_NEAR(m.peak_force_N, 5.0e5, 0.02 * 5.0e5);
}

TEST(ForceMetrics, RiseIntoAHigherPlateauReportsTheLargerLoad) {
  // A first peak of 400 kN that falls by 25 %, then a rise to a 600 kN plateau (the full draft
  // check has this shape: F_P 352 kN below F_S 472 kN). F_P stays the first peak (SPEC Sec. 3),
  // t_H is 0 (no burst above F_S) and max_smoothed_force_N is the plateau, the load to design for.
  std::vector<double> t, F;
  auto f = [](double x) {
    if (x < 1.0) return 0.0;
    if (x < 1.5) return 4.0e5 * (x - 1.0) / 0.5;
    if (x < 2.0) return 4.0e5 - 1.0e5 * (x - 1.5) / 0.5;  // down to 300 kN
    if (x < 4.0) return 3.0e5 + 3.0e5 * (x - 2.0) / 2.0;  // up to 600 kN
    return 6.0e5;
  };
  for (double x = 0; x <= 10.0; x += 0.01) t.push_back(x), F.push_back(f(x));
  const ForceMetrics m = analyse_force(t, F, 0.1, 2.0);
  EXPECT_NEAR(m.peak_force_N, 4.0e5, 0.03 * 4.0e5);  // smoothing rounds the corner: 3 %
  EXPECT_NEAR(m.stationary_force_N, 6.0e5, 1.0);
  EXPECT_EQ(m.t_H_s, 0.0);
  EXPECT_NEAR(m.max_smoothed_force_N, 6.0e5, 0.005 * 6.0e5);
}

TEST(ForceMetrics, NoContact) {
  const std::vector<double> t = {0, 1, 2, 3}, F = {0, 0, 0, 0};
  EXPECT_FALSE(analyse_force(t, F, 0.1, 1).has_contact);
}

TEST(Settled, DetectsStationaryTail) {
  std::vector<double> t, F, K;
  for (double x = 0; x <= 10; x += 0.01) {
    t.push_back(x);
    F.push_back(1e6 * (1 + std::exp(-x)));
    K.push_back(1e5 * std::exp(-x));
  }
  // Kinetic energy falls to ~5 J while its floor (1 % of its peak, 1e3 J) stops it counting.
  EXPECT_TRUE(settled(t, {F, K}, {0, 1e3}, 2.0, 0.02));
  std::vector<double> t2(t.begin(), t.begin() + 300), F2(F.begin(), F.begin() + 300), K2(K.begin(), K.begin() + 300);
  EXPECT_FALSE(settled(t2, {F2, K2}, {0, 1e3}, 2.0, 0.02));
}

// Eq. 5.1 and 5.2 with the standard case: 140 m^3 fluid at 1500 kg/m^3 and about 34 m^3 of
// grains at 3500 kg/m^3 (SPEC Sec. 3: phi about 0.20 by Eq. 5.2).
TEST(DesignChecks, StaticLoadAndGrainContent) {
  const double m = 140 * 1500 + 34 * 3500;
  EXPECT_NEAR(static_load(m, 9.81, 15), m * 9.81 * 0.25881904510252074, 1e-6 * m);
  EXPECT_NEAR(grain_content(34, 140), 0.195, 0.001);
}

TEST(DesignChecks, AlphaAndBands) {
  const double F = hydrodynamic_force(1.2, 1800, 6, 1.5, 6);
  EXPECT_NEAR(alpha_sim(F, 1800, 6, 1.5, 6), 1.2, 1e-12);
  EXPECT_TRUE(std::isnan(alpha_sim(1, 1800, 0, 1, 1)));
  EXPECT_NE(place_in_bands(0.6).find("Bugnion"), std::string::npos);
  EXPECT_NE(place_in_bands(1.0).find("Ng"), std::string::npos);
  EXPECT_NE(place_in_bands(1.2).find("1.5"), std::string::npos);
  EXPECT_NE(place_in_bands(3.0).find("above"), std::string::npos);
  EXPECT_NEAR(hydrostatic_force(1, 1000, 9.81, 2, 3), 0.5 * 1000 * 9.81 * 4 * 3, 1e-9);
}

TEST(DesignChecks, UtilisationVerdict) {
  auto u = utilisation(10e3, 20e3, 150e3, 100e3);
  EXPECT_DOUBLE_EQ(u.net, 0.5);
  EXPECT_DOUBLE_EQ(u.rim, 1.5);
  EXPECT_EQ(u.governing_part, "rim");
  EXPECT_FALSE(u.pass);
  EXPECT_TRUE(utilisation(1, 2, 1, 2).pass);
  EXPECT_TRUE(utilisation(2, 2, 0, 2).pass);  // exactly 1 passes (<= 1)
}
