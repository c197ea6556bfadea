// Material pair derivations: reduced moduli, Brilliantov damping from restitution, time steps.
#include "dem/material.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/log.hpp"

namespace bd::dem {

double reduced_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.nu * a.nu) / a.E_Pa + (1.0 - b.nu * b.nu) / b.E_Pa);
}

double reduced_shear_modulus(const Material& a, const Material& b) {
  return 1.0 / (2.0 * (2.0 - a.nu) * (1.0 + a.nu) / a.E_Pa +
                2.0 * (2.0 - b.nu) * (1.0 + b.nu) / b.E_Pa);
}

namespace {
// Right-hand side of the dimensionless collision X'' = -max(0, X^{3/2} + beta sqrt(X) X').
inline double accel(double X, double V, double beta) {
  if (X <= 0.0) return 0.0;
  const double s = std::sqrt(X);
  return -std::max(0.0, s * (X + beta * V));
}
}  // namespace

double brilliantov_restitution(double beta) {
  // Units with kappa = 1 and impact speed 1; the elastic contact lasts about 3.2 time units.
  const double h = 2.0e-4;
  double X = 0.0, V = 1.0;
  for (int it = 0; it < 10000000; ++it) {
    const double k1x = V, k1v = accel(X, V, beta);
    const double k2x = V + 0.5 * h * k1v, k2v = accel(X + 0.5 * h * k1x, V + 0.5 * h * k1v, beta);
    const double k3x = V + 0.5 * h * k2v, k3v = accel(X + 0.5 * h * k2x, V + 0.5 * h * k2v, beta);
    const double k4x = V + h * k3v, k4v = accel(X + h * k3x, V + h * k3v, beta);
    const double Xn = X + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double Vn = V + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (Vn < 0.0) {
      // Separating: once the repulsive force has vanished it stays zero (X + beta V falls).
      if (Xn <= 0.0) {
        // elastic end: interpolate the velocity at X = 0
        const double f = X / (X - Xn);
        return -(V + f * (Vn - V));
      }
      if (Xn + beta * Vn <= 0.0) return -Vn;
    }
    X = Xn;
    V = Vn;
  }
  return 0.0;
}

double brilliantov_restitution_series(double beta) {
  // Schwager & Poeschel 1998, PRE 57:650; C1 checked against the first-order energy loss
  // integral 2 (2/5) B(3/5, 3/2) (5/4)^{3/5} = 1.15344 (docs/dem.md).
  return 1.0 - 1.15344 * beta + 0.79826 * beta * beta;
}

double brilliantov_beta_for_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw InputError("restitution must be in (0, 1], got " + std::to_string(e));
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 0.5;
  while (brilliantov_restitution(hi) > e) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1.0e3) throw InputError("restitution " + std::to_string(e) + " too small for the Brilliantov model");
  }
  for (int it = 0; it < 48; ++it) {
    const double mid = 0.5 * (lo + hi);
    (brilliantov_restitution(mid) > e ? lo : hi) = mid;
    if (hi - lo < 1e-9 * hi) break;
  }
  return 0.5 * (lo + hi);
}

double damping_A_from_restitution(double e, double v_ref_m_s, double R_star_m, double m_star_kg,
                                  double E_star_Pa) {
  const double kappa = 4.0 / 3.0 * E_star_Pa * std::sqrt(R_star_m) / m_star_kg;
  const double beta = brilliantov_beta_for_restitution(e);
  return beta / (std::pow(kappa, 0.4) * std::pow(v_ref_m_s, 0.2));
}

void validate_material(const Material& m, const std::string& where) {
  std::vector<InputIssue> issues;
  auto bad = [&](const std::string& key, double v, const std::string& allowed) {
    issues.push_back({"", where + "." + key, std::to_string(v), allowed});
  };
  if (!(m.E_Pa > 0.0)) bad("E_Pa", m.E_Pa, "must be > 0 Pa");
  if (!(m.nu > -1.0 && m.nu < 0.5)) bad("nu", m.nu, "must be in (-1, 0.5)");
  if (!(m.density_kg_m3 > 0.0)) bad("density_kg_m3", m.density_kg_m3, "must be > 0 kg/m3");
  if (m.damping_A_s < 0.0 && !(m.restitution > 0.0 && m.restitution <= 1.0))
    bad("restitution", m.restitution, "must be in (0, 1]");
  if (!(m.friction_mu >= 0.0)) bad("friction_mu", m.friction_mu, "must be >= 0");
  if (!issues.empty()) throw InputError(issues);
}

PairParams derive_pair(const Material& a, const Material& b, double r_ref_m, double v_ref_m_s,
                       bool wall) {
  PairParams p;
  p.E_star_Pa = reduced_modulus(a, b);
  p.G_star_Pa = reduced_shear_modulus(a, b);
  p.mu = 0.5 * (a.friction_mu + b.friction_mu);
  const double e = 0.5 * (a.restitution + b.restitution);
  p.restitution = e;
  const double vol = 4.0 / 3.0 * std::numbers::pi * r_ref_m * r_ref_m * r_ref_m;
  const double ma = a.density_kg_m3 * vol, mb = b.density_kg_m3 * vol;
  const double R_star = wall ? r_ref_m : 0.5 * r_ref_m;
  const double m_star = wall ? ma : ma * mb / (ma + mb);
  if (a.damping_A_s >= 0.0 && b.damping_A_s >= 0.0) {
    p.A_s = 0.5 * (a.damping_A_s + b.damping_A_s);
  } else {
    p.A_s = damping_A_from_restitution(e, v_ref_m_s, R_star, m_star, p.E_star_Pa);
  }
  if (a.tangential_damping_kg_s >= 0.0 && b.tangential_damping_kg_s >= 0.0) {
    p.gamma_t_kg_s = 0.5 * (a.tangential_damping_kg_s + b.tangential_damping_kg_s);
  } else {
    double z = 0.5 * (a.tangential_damping_ratio + b.tangential_damping_ratio);
    if (a.tangential_damping_ratio < 0.0 || b.tangential_damping_ratio < 0.0) {
      const double le = std::log(std::max(e, 1e-12));
      z = -le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
    }
    p.zeta_t = z;
  }
  return p;
}

double hertz_contact_time(double m_star_kg, double R_star_m, double E_star_Pa, double v_m_s) {
  return 2.868 * std::pow(m_star_kg * m_star_kg / (R_star_m * E_star_Pa * E_star_Pa * v_m_s), 0.2);
}

double hertz_max_overlap(double m_star_kg, double R_star_m, double E_star_Pa, double v_m_s) {
  return std::pow(15.0 * m_star_kg * v_m_s * v_m_s / (16.0 * E_star_Pa * std::sqrt(R_star_m)), 0.4);
}

double brilliantov_peak_damping_ratio(double A_s, double m_star_kg, double R_star_m, double E_star_Pa,
                                      double v_m_s) {
  const double d = hertz_max_overlap(m_star_kg, R_star_m, E_star_Pa, v_m_s);
  const double s = std::sqrt(R_star_m * d);
  const double k = 2.0 * E_star_Pa * s, c = 4.0 / 3.0 * E_star_Pa * s * A_s;
  return c / (2.0 * std::sqrt(k * m_star_kg));
}

namespace {
// Largest linearly stable omega dt against the damping ratio (bench/dem/gear_stability.py,
// spectral radius <= 1 + 1e-6), piecewise linear; beyond the last point limit ~ 1 / zeta.
struct StabilityTable {
  const double* zeta;
  const double* limit;
  int n;
};
double table_limit(const StabilityTable& t, double z) {
  if (z <= t.zeta[0]) return t.limit[0];
  for (int k = 1; k < t.n; ++k)
    if (z <= t.zeta[k]) {
      const double f = (z - t.zeta[k - 1]) / (t.zeta[k] - t.zeta[k - 1]);
      return t.limit[k - 1] + f * (t.limit[k] - t.limit[k - 1]);
    }
  return t.limit[t.n - 1] * t.zeta[t.n - 1] / z;
}
constexpr double kZn[] = {0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8};
constexpr double kGearN[] = {0.327, 0.627, 0.499, 0.336, 0.246, 0.157, 0.100};
constexpr double kVerletN[] = {2.0, 1.902, 1.810, 1.640, 1.488, 1.236, 0.961};
constexpr double kZt[] = {0.0, 0.041, 0.1, 0.215};
constexpr double kGearT[] = {0.696, 0.559, 0.416, 0.259};
constexpr double kVerletT[] = {2.0, 1.852, 1.661, 1.351};
}  // namespace

double min_stable_steps_per_contact(const std::string& integrator, double zeta_n, double zeta_t) {
  const bool gear = integrator == "gear";
  const double ln = table_limit({kZn, gear ? kGearN : kVerletN, 7}, std::max(0.0, zeta_n));
  const double lt = table_limit({kZt, gear ? kGearT : kVerletT, 4}, std::max(0.0, zeta_t));
  // omega_max t_c = 4.03 (normal, tangent stiffness at the largest overlap); omega_t = 1.69 omega_n
  return std::max(4.03 / ln, 1.69 * 4.03 / lt);
}

double rayleigh_time_step(double radius_m, const Material& m) {
  const double G = m.E_Pa / (2.0 * (1.0 + m.nu));
  return std::numbers::pi * radius_m * std::sqrt(m.density_kg_m3 / G) / (0.1631 * m.nu + 0.8766);
}

TimeStepPlan plan_time_step(const std::vector<Material>& materials, double r_min_m,
                            double v_max_m_s, double steps_per_contact, double rayleigh_fraction,
                            double dt_user_s) {
  if (materials.empty()) throw InputError("dem: no material defined");
  if (!(r_min_m > 0.0)) throw InputError("dem: smallest grain radius must be > 0 m");
  if (!(v_max_m_s > 0.0)) throw InputError("dem: v_max_m_s must be > 0 m/s");
  if (!(steps_per_contact >= 5.0)) throw InputError("dem: steps_per_contact must be >= 5");
  if (!(rayleigh_fraction > 0.0 && rayleigh_fraction <= 1.0))
    throw InputError("dem: rayleigh_fraction must be in (0, 1]");
  TimeStepPlan p;
  p.t_contact_s = 1e300;
  p.dt_rayleigh_s = 1e300;
  const double vol = 4.0 / 3.0 * std::numbers::pi * r_min_m * r_min_m * r_min_m;
  for (const auto& a : materials) {
    p.dt_rayleigh_s = std::min(p.dt_rayleigh_s, rayleigh_fraction * rayleigh_time_step(r_min_m, a));
    for (const auto& b : materials) {
      const double ma = a.density_kg_m3 * vol, mb = b.density_kg_m3 * vol;
      p.t_contact_s = std::min(p.t_contact_s, hertz_contact_time(ma * mb / (ma + mb), 0.5 * r_min_m,
                                                                 reduced_modulus(a, b), v_max_m_s));
    }
  }
  p.dt_hertz_s = p.t_contact_s / steps_per_contact;
  if (dt_user_s > 0.0) {
    p.dt_s = dt_user_s;
    p.limited_by = "user";
  } else if (p.dt_hertz_s <= p.dt_rayleigh_s) {
    p.dt_s = p.dt_hertz_s;
    p.limited_by = "hertz";
  } else {
    p.dt_s = p.dt_rayleigh_s;
    p.limited_by = "rayleigh";
  }
  return p;
}

}  // namespace bd::dem
