#include "sim/force_analysis.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace bd::sim {

std::vector<double> smooth_uniform(const std::vector<double>& y, double h_s, double period_s) {
  const int n = static_cast<int>(y.size());
  if (n < 3 || period_s <= 2 * h_s) return y;
  const double s = 2.0 * std::sin(M_PI * h_s / period_s);
  const double lambda = 1.0 / (s * s * s * s);
  // A = I + lambda D^T D, pentadiagonal SPD, D the (n-2) x n second-difference matrix.
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(5 * n);
  for (int i = 0; i < n; ++i) trip.emplace_back(i, i, 1.0);
  for (int r = 0; r + 2 < n; ++r) {
    const int c[3] = {r, r + 1, r + 2};
    const double d[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) trip.emplace_back(c[a], c[b], lambda * d[a] * d[b]);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  Eigen::Map<const Eigen::VectorXd> rhs(y.data(), n);
  Eigen::VectorXd z = ldlt.solve(rhs);
  return std::vector<double>(z.data(), z.data() + n);
}

ForceMetrics analyse_force(const std::vector<double>& t, const std::vector<double>& F,
                           double smoothing_period_s, double tail_s) {
  if (t.size() != F.size() || t.size() < 3)
    throw InputError("force analysis needs matching time and force series of at least 3 samples");
  const size_t n = t.size();
  const double h = (t.back() - t.front()) / static_cast<double>(n - 1);
  ForceMetrics m;
  m.smoothed_N = smooth_uniform(F, h, smoothing_period_s);
  const auto& z = m.smoothed_N;
  double fmax = 0;
  for (double f : F) fmax = std::max(fmax, std::abs(f));
  m.max_raw_force_N = *std::max_element(F.begin(), F.end());
  size_t i0 = n;
  for (size_t i = 0; i < n; ++i)
    if (std::abs(F[i]) > 1e-9 * fmax && fmax > 0) { i0 = i; break; }
  if (i0 == n) return m;  // no contact at all
  m.has_contact = true;
  m.t_first_contact_s = t[i0];

  // Stationary force: mean of the raw tail.
  double sum = 0;
  int cnt = 0;
  for (size_t i = 0; i < n; ++i)
    if (t[i] >= t.back() - tail_s) sum += F[i], ++cnt;
  m.stationary_force_N = cnt ? sum / cnt : 0.0;

  // First significant local maximum of the smoothed force after first contact: at least half
  // of the smoothed maximum, and a peak, not a shoulder on the rise: before the smoothed force
  // next exceeds it (or by the end of the record) it must fall by kProminence of its value.
  // Measured why: on the draft standard check the rise to 565 kN at 2.8 s has shoulders at
  // 294 kN (1.8 s, a 5 % dip) and 470 kN (2.3 s, an 11 % dip) that the half-maximum rule alone
  // took as F_P (docs/force-analysis.md).
  constexpr double kProminence = 0.15;
  const double zmax = *std::max_element(z.begin() + i0, z.end());
  size_t ip = n;
  for (size_t i = std::max<size_t>(i0, 1); i + 1 < n && ip == n; ++i) {
    if (!(z[i] - z[i - 1] > 0 && z[i + 1] - z[i] <= 0 && z[i] >= 0.5 * zmax)) continue;
    double low = z[i];
    for (size_t j = i + 1; j < n && z[j] <= z[i]; ++j) low = std::min(low, z[j]);
    if (z[i] - low >= kProminence * z[i]) ip = i;
  }
  if (ip == n) ip = static_cast<size_t>(std::max_element(z.begin() + i0, z.end()) - z.begin());
  m.max_smoothed_force_N = zmax;
  m.peak_force_N = z[ip];
  m.t_peak_s = t[ip];
  m.t_S_s = t[ip] - m.t_first_contact_s;

  // Burst width at half height above F_S.
  const double level = m.stationary_force_N + 0.5 * (m.peak_force_N - m.stationary_force_N);
  if (m.peak_force_N > m.stationary_force_N) {
    size_t l = ip, r = ip;
    while (l > 0 && z[l - 1] > level) --l;
    while (r + 1 < n && z[r + 1] > level) ++r;
    auto cross = [&](size_t a, size_t b) {  // interpolate z = level between samples a and b
      const double dz = z[b] - z[a];
      return dz == 0 ? t[a] : t[a] + (level - z[a]) / dz * (t[b] - t[a]);
    };
    const double tl = l > 0 ? cross(l - 1, l) : t[0];
    const double tr = r + 1 < n ? cross(r, r + 1) : t[n - 1];
    m.t_H_s = tr - tl;
  }
  return m;
}

bool settled(const std::vector<double>& t, const std::vector<std::vector<double>>& series,
             const std::vector<double>& floors, double window_s, double tol) {
  if (t.size() < 4 || t.back() - t.front() < window_s) return false;
  const double t_end = t.back(), t_mid = t_end - 0.5 * window_s, t_start = t_end - window_s;
  for (size_t k = 0; k < series.size(); ++k) {
    double a = 0, b = 0;
    int na = 0, nb = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] < t_start) continue;
      if (t[i] < t_mid) a += series[k][i], ++na;
      else b += series[k][i], ++nb;
    }
    if (!na || !nb) return false;
    a /= na, b /= nb;
    const double ref = std::max({std::abs(a), std::abs(b), k < floors.size() ? floors[k] : 0.0});
    if (ref > 0 && std::abs(b - a) > tol * ref) return false;
  }
  return true;
}

std::string settle_rule_text(double window_s, double tol) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "early stop when the mean barrier force and the mean kinetic energy change by less "
                "than %.1f %% between the two halves of the last %.2f s",
                100 * tol, window_s);
  return buf;
}

}  // namespace bd::sim
