#include "lbm/units.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/log.hpp"

namespace bd::lbm {

double tau_min_for(const std::string& collision) {
  // Measured on a doubly periodic shear layer at Ma = 0.09 (tests/long/lbm/test_stability.cpp,
  // docs/lbm.md): TRT (Lambda = 1/4) survives tau = 0.505 but not 0.502; BGK is held at 0.51.
  return collision == "bgk" ? 0.51 : 0.505;
}

namespace {
double base_viscosity(const RheologyConfig& r) {
  return r.name == "newtonian" ? r.mu_Pa_s : r.mu_pl_Pa_s;
}
}  // namespace

Converter::Converter(const FluidConfig& cfg) {
  std::vector<InputIssue> bad;
  auto need_pos = [&](double v, const char* key, const char* unit) {
    if (!(v > 0) || !std::isfinite(v))
      bad.push_back({"", key, log::cat(v, " ", unit), "must be > 0"});
  };
  const double mu = base_viscosity(cfg.rheology);
  need_pos(cfg.dx_m, "fluid.dx_m", "m");
  need_pos(cfg.rho_kg_m3, "fluid.rho_kg_m3", "kg/m^3");
  need_pos(mu, "fluid.rheology.mu", "Pa s");
  need_pos(cfg.u_max_expected_m_s, "fluid.u_max_expected_m_s", "m/s");
  need_pos(cfg.u_lattice_max, "fluid.u_lattice_max", "");
  if (cfg.surface_reconstruction != "gas_side" && cfg.surface_reconstruction != "normal")
    bad.push_back({"", "fluid.surface_reconstruction", cfg.surface_reconstruction,
                   "one of gas_side, normal"});
  if (cfg.rheology.name != "newtonian" && cfg.rheology.name != "bingham_capped" &&
      cfg.rheology.name != "bingham_exact")
    bad.push_back({"", "fluid.rheology.name", cfg.rheology.name,
                   "one of newtonian, bingham_capped, bingham_exact"});
  if (cfg.rheology.name != "newtonian") {
    if (!(cfg.rheology.sigma_y_Pa >= 0))
      bad.push_back({"", "fluid.rheology.sigma_y_Pa", log::cat(cfg.rheology.sigma_y_Pa), ">= 0"});
    if (!(cfg.rheology.cap > 1))
      bad.push_back({"", "fluid.rheology.cap", log::cat(cfg.rheology.cap), "must be > 1"});
  }
  if (cfg.collision.name != "trt" && cfg.collision.name != "bgk")
    bad.push_back({"", "fluid.collision.name", cfg.collision.name, "one of trt, bgk"});
  if (!(cfg.collision.magic > 0))
    bad.push_back({"", "fluid.collision.magic", log::cat(cfg.collision.magic), "must be > 0"});
  if (cfg.precision != "float" && cfg.precision != "double")
    bad.push_back({"", "fluid.precision", cfg.precision, "one of float, double"});
  if (!bad.empty()) throw InputError(bad);

  dx_m_ = cfg.dx_m;
  rho0_ = cfg.rho_kg_m3;
  const double nu = mu / rho0_;
  if (cfg.dt_s > 0) {
    dt_s_ = cfg.dt_s;
    dt_reason_ = "given";
  } else {
    // Mach limit: the largest expected speed maps to u_lattice_max.
    dt_s_ = cfg.u_lattice_max * dx_m_ / cfg.u_max_expected_m_s;
    dt_reason_ = "Mach limit";
    // Very viscous fluids: lower dt until tau <= tau_max (tau - 1/2 scales with dt).
    const double tau_mach = 0.5 + 3.0 * nu * dt_s_ / (dx_m_ * dx_m_);
    if (tau_mach > cfg.tau_max) {
      dt_s_ *= (cfg.tau_max - 0.5) / (tau_mach - 0.5);
      dt_reason_ = "tau limit";
    }
  }
  tau_ = 0.5 + 3.0 * nu * dt_s_ / (dx_m_ * dx_m_);
  const double u_lu = velocity_to_lu(cfg.u_max_expected_m_s);
  const double tmin = tau_min_for(cfg.collision.name);
  log::info("lbm: dx = ", dx_m_, " m, dt = ", dt_s_, " s (", dt_reason_, "), tau = ", tau_,
            ", nu = ", nu, " m^2/s, u_max = ", cfg.u_max_expected_m_s, " m/s -> ", u_lu,
            " lattice (Ma = ", u_lu / std::sqrt(1.0 / 3.0), "), collision ", cfg.collision.name,
            cfg.collision.name == "trt" ? log::cat(" Lambda = ", cfg.collision.magic) : "");
  if (tau_ < tmin)
    throw InputError({{"", "fluid.dx_m", log::cat(dx_m_, " m"),
                       log::cat("gives tau = ", tau_, " below the stable band [", tmin,
                                ", ...) of ", cfg.collision.name,
                                cfg.collision.name == "trt" ? "; use a finer dx or a larger viscosity"
                                                            : "; use a finer dx, a larger viscosity or trt")}});
  if (u_lu > 0.3)
    throw InputError({{"", "fluid.dt_s", log::cat(dt_s_, " s"),
                       log::cat("gives lattice speed ", u_lu, " > 0.3 (Mach limit)")}});
}

}  // namespace bd::lbm
