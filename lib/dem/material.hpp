// Grain materials and their pair parameters (SPEC Sec. 2 "Grains"; paper Eq. 2.6-2.7).
// Engineering inputs (E, nu, density, restitution, friction) in; the reduced pair quantities and
// the Brilliantov damping constant A are derived here, in one place, and logged.
#pragma once
#include <string>
#include <vector>

namespace bd::dem {

/// One grain (or wall) material, SI units, owned by value by dem::System.
struct Material {
  std::string name = "grain";
  double E_Pa = 1.0e8;            ///< Young's modulus [Pa] (peer chute case: 1e8)
  double nu = 0.3;                ///< Poisson ratio [-], in (-1, 0.5)
  double density_kg_m3 = 3500.0;  ///< grain density [kg/m^3] (SPEC Sec. 3: 3500)
  /// Normal restitution at the reference speed Config::v_ref_m_s [-], in (0, 1]; used to derive
  /// the Brilliantov damping constant A when damping_A_s < 0.
  double restitution = 0.88;
  /// Brilliantov dissipative constant A of paper Eq. 2.6 [s]; < 0: derive from `restitution`.
  double damping_A_s = -1.0;
  double friction_mu = 0.5;  ///< Coulomb friction coefficient tan(psi) of Eq. 2.7 [-]
  /// Tangential damping gamma of Eq. 2.7 [kg/s]. >= 0: this constant; < 0: derived per contact
  /// as gamma = 2 zeta_t sqrt(m* k_t(delta)) with k_t the Mindlin stiffness 8 G* sqrt(R* delta).
  double tangential_damping_kg_s = -1.0;
  /// Damping ratio zeta_t used when tangential_damping_kg_s < 0; < 0: from restitution as
  /// -ln e / sqrt(ln^2 e + pi^2) (the linear-oscillator ratio giving e).
  double tangential_damping_ratio = -1.0;
};

/// Derived parameters of one material pair (grain-grain or grain-wall). Plain data.
struct PairParams {
  double E_star_Pa = 0.0;  ///< 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2 [Pa] (VERIFICATION.md)
  double G_star_Pa = 0.0;  ///< 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2 [Pa] (Mindlin)
  double A_s = 0.0;        ///< Brilliantov damping constant A [s] (Eq. 2.6)
  double mu = 0.0;         ///< friction coefficient [-] (mean of the two materials)
  double gamma_t_kg_s = -1.0;  ///< constant tangential damping [kg/s]; < 0: use zeta_t
  double zeta_t = 0.0;         ///< tangential damping ratio when gamma_t_kg_s < 0 [-]
  double restitution = 1.0;    ///< target restitution at the reference speed [-] (for logging)
};

/// Reduced Young's modulus E* [Pa] of two materials.
double reduced_modulus(const Material& a, const Material& b);
/// Reduced shear modulus G* [Pa] of two materials (Mindlin tangential stiffness).
double reduced_shear_modulus(const Material& a, const Material& b);

/// Restitution e(beta) of the dimensionless Brilliantov collision
///   xi'' = -kappa (xi^{3/2} + A sqrt(xi) xi'),  kappa = (4/3) E* sqrt(R*) / m*,
/// as a function of beta = A kappa^{2/5} v^{1/5} (the only group it depends on; Schwager &
/// Poeschel 1998). Integrated numerically (RK4, repulsive force only). Valid for beta >= 0.
double brilliantov_restitution(double beta);
/// Series of Schwager & Poeschel 1998: e = 1 - C1 beta + C2 beta^2, C1 = 1.15344, C2 = 0.79826.
double brilliantov_restitution_series(double beta);
/// Inverse of brilliantov_restitution: beta with e(beta) = e (bisection). e in (0, 1].
double brilliantov_beta_for_restitution(double e);

/// Brilliantov A [s] giving restitution e for a head-on collision at relative normal speed
/// v_ref [m/s] between two bodies of reduced radius R* [m], reduced mass m* [kg], modulus E*.
double damping_A_from_restitution(double e, double v_ref_m_s, double R_star_m, double m_star_kg,
                                  double E_star_Pa);

/// Pair parameters for materials a, b. The reference pair for A is two grains of radius
/// r_ref_m of these materials (grain-wall: R* = r_ref, m* = mass of one grain of material a)
/// colliding at v_ref_m_s. `wall` selects the grain-wall reference pair. Throws InputError on
/// bad material data.
PairParams derive_pair(const Material& a, const Material& b, double r_ref_m, double v_ref_m_s,
                       bool wall);

/// Throws bd::InputError naming `where` (e.g. "dem.material[0]") if a material is invalid.
void validate_material(const Material& m, const std::string& where);

/// Hertz contact time t_c = 2.868 (m*^2 / (R* E*^2 v))^{1/5} [s] of an elastic collision at
/// relative speed v [m/s] (VERIFICATION.md, Hertz theory).
double hertz_contact_time(double m_star_kg, double R_star_m, double E_star_Pa, double v_m_s);
/// Largest elastic overlap delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5} [m].
double hertz_max_overlap(double m_star_kg, double R_star_m, double E_star_Pa, double v_m_s);
/// Rayleigh time step pi R sqrt(rho/G) / (0.1631 nu + 0.8766) [s], G = E/(2(1+nu)).
double rayleigh_time_step(double radius_m, const Material& m);

/// Damping ratio c / (2 sqrt(k m*)) of a Brilliantov contact (paper Eq. 2.6) at the largest
/// overlap of a collision at v [m/s], with the tangent stiffness k = 2 E* sqrt(R* delta_max) and
/// c = (4/3) E* sqrt(R* delta_max) A. Equals A omega_max / 3 = 1.343 A / t_c, since
/// omega_max t_c = 4.03 for every Hertz collision. [-]
double brilliantov_peak_damping_ratio(double A_s, double m_star_kg, double R_star_m, double E_star_Pa,
                                      double v_m_s);

/// Smallest steps per Hertz contact (t_c / dt) at which the integrator ("gear" or "verlet", as
/// implemented here) is linearly stable on a binary contact with the peak normal damping ratio
/// zeta_n and the tangential-spring damping ratio zeta_t (Mindlin spring, sphere: omega_t =
/// 1.69 omega_n). From the spectral radii of bench/dem/gear_stability.py (docs/dem.md Sec. 6):
/// largest stable omega dt of Gear falls from 0.63 at zeta 0.05 to 0.10 at 0.8, Verlet's from 1.90
/// to 0.96. A floor, not a guarantee: dense packings have higher network frequencies.
double min_stable_steps_per_contact(const std::string& integrator, double zeta_n, double zeta_t);

/// The time step chosen for a grain set and why (printed by dem::System).
struct TimeStepPlan {
  double t_contact_s = 0.0;   ///< Hertz contact time of the smallest pair at v_max [s]
  double dt_hertz_s = 0.0;    ///< t_contact / steps_per_contact [s]
  double dt_rayleigh_s = 0.0; ///< rayleigh_fraction * Rayleigh step of the smallest grain [s]
  double dt_s = 0.0;          ///< the step used: min of the two, or the user's override [s]
  std::string limited_by;     ///< "hertz", "rayleigh" or "user"
};

/// Plans dt for grains with radii in [r_min, ...] of the given materials at the largest expected
/// relative speed v_max_m_s. dt_user_s > 0 overrides (the plan still reports both limits).
TimeStepPlan plan_time_step(const std::vector<Material>& materials, double r_min_m,
                            double v_max_m_s, double steps_per_contact, double rayleigh_fraction,
                            double dt_user_s);

}  // namespace bd::dem
