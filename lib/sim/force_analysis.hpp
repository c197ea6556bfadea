// Analysis of the barrier force history F(t) (SPEC Sec. 3; paper Sec. 5, Fig. 5):
// smoothing, peak force F_P, its delay t_S after first contact, stationary force F_S and burst
// duration t_H. Pure functions of sampled series; no solver types.
#pragma once
#include <string>
#include <vector>

namespace bd::sim {

/// Discrete smoothing spline on uniformly spaced samples (Whittaker–Henderson with second
/// differences, the uniform-grid form of the cubic smoothing spline): z minimises
///   sum_i (y_i - z_i)^2 + lambda sum_i (z_{i-1} - 2 z_i + z_{i+1})^2.
/// Its transfer function is 1 / (1 + lambda (2 sin(omega h / 2))^4); `period_s` is the period at
/// which it passes half the power, which fixes lambda = (2 sin(pi h / period_s))^-4.
/// `h_s` is the sample spacing. Returns y unchanged when period_s <= 2 h_s.
std::vector<double> smooth_uniform(const std::vector<double>& y, double h_s, double period_s);

/// Definitions (printed in the report):
///  - first contact t_0: first sample with |F| > 1e-9 max|F|;
///  - F_S: mean of the raw force over the last `tail_s` seconds;
///  - F_P: the first local maximum of the smoothed force (sign change of its difference
///    quotient, the "differentiated spline" of the paper) that reaches at least half of the
///    smoothed maximum — so early bumps from single grains do not count;
///  - t_S = t(F_P) - t_0;
///  - t_H: width of the burst around F_P above F_S + (F_P - F_S) / 2 (linear interpolation of
///    the two crossings); 0 when F_P <= F_S (no burst: the force rises into its stationary level);
///  - max_smoothed: the largest smoothed force after first contact. Where it exceeds F_P (the
///    force rises past its first peak, or into a plateau above it) it is the load to design for.
struct ForceMetrics {
  bool has_contact = false;
  double t_first_contact_s = 0;
  double peak_force_N = 0;     ///< F_P
  double t_peak_s = 0;         ///< absolute time of F_P
  double t_S_s = 0;            ///< delay of F_P after first contact
  double stationary_force_N = 0;  ///< F_S
  double t_H_s = 0;            ///< burst duration at half height above F_S
  double max_raw_force_N = 0;  ///< largest raw sample (for reference)
  double max_smoothed_force_N = 0;  ///< largest smoothed value after first contact
  std::vector<double> smoothed_N;  ///< the smoothed series (same samples as the input)
};

/// `t_s` must be uniformly spaced (the run's output interval). Throws bd::InputError on
/// mismatched sizes or fewer than 3 samples.
ForceMetrics analyse_force(const std::vector<double>& t_s, const std::vector<double>& F_N,
                           double smoothing_period_s, double tail_s);

/// Early-stop rule (printed at the start of a run): the run has settled at sample n when, over
/// the last `window_s`, the mean of each series changed by less than `tol` relative to the
/// larger of its mean and `floor` between the two halves of the window. Series sampled on t_s.
bool settled(const std::vector<double>& t_s, const std::vector<std::vector<double>>& series,
             const std::vector<double>& floors, double window_s, double tol);
std::string settle_rule_text(double window_s, double tol);

}  // namespace bd::sim
