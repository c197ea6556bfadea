#include "lbm/solver.hpp"

#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "lbm/lattice.hpp"

namespace bd::lbm {

Solver::Solver(const FluidConfig& cfg) : cfg_(cfg), conv_(cfg), lat_(make_lattice(cfg, conv_)) {}
Solver::~Solver() = default;

void Solver::step() {
  lat_->step();
  ++steps_;
  if (steps_ % 64 == 0) lat_->check_finite(time_s());
}

void Solver::advance_to(double t_s) {
  while (time_s() < t_s - 1e-9 * conv_.dt_s()) step();
}

std::array<int, 3> Solver::dims() const { return lat_->dims(); }

std::int64_t Solver::cell(int i, int j, int k) const { return lat_->index(i, j, k); }

std::int64_t Solver::cell_at(const Vec3& x_m) const {
  const Vec3 r = (x_m - cfg_.geometry.lo_m) / cfg_.dx_m;
  const auto d = dims();
  const int i = int(std::floor(r.x())), j = int(std::floor(r.y())), k = int(std::floor(r.z()));
  if (i < 0 || j < 0 || k < 0 || i >= d[0] || j >= d[1] || k >= d[2]) return -1;
  return lat_->index(i, j, k);
}

Vec3 Solver::cell_centre_m(int i, int j, int k) const {
  return cfg_.geometry.lo_m + cfg_.dx_m * Vec3(i + 0.5, j + 0.5, k + 0.5);
}

CellType Solver::cell_type(std::int64_t c) const {
  if (c < 0) return CellType::outside;
  switch (lat_->flag(c) & kTypeMask) {
    case kGas: return CellType::gas;
    case kInterface: return CellType::interface;
    case kLiquid: return CellType::liquid;
    case kOpen: return CellType::gas;
    default: return CellType::solid;
  }
}

double Solver::density_lu(std::int64_t c) const { return lat_->rho_lu(c); }
Vec3 Solver::velocity_lu(std::int64_t c) const { return lat_->u_lu(c); }
double Solver::density_kg_m3(std::int64_t c) const { return conv_.density_to_si(lat_->rho_lu(c)); }
Vec3 Solver::velocity_m_s(std::int64_t c) const { return conv_.velocity_to_si(lat_->u_lu(c)); }
double Solver::pressure_Pa(std::int64_t c) const {
  const double r = lat_->rho_lu(c);
  return r > 0 ? conv_.pressure_to_si(r) : 0.0;
}
void Solver::set_equilibrium(std::int64_t c, double rho_kg_m3, const Vec3& u_m_s) {
  lat_->set_equilibrium_lu(c, rho_kg_m3 / conv_.rho0_kg_m3(), conv_.velocity_to_lu(u_m_s));
}
double Solver::fill(std::int64_t c) const { return lat_->fill(c); }
Solver::CellSample Solver::sample(std::int64_t c) const {
  CellSample s;
  s.type = cell_type(c);
  if (c < 0) return s;
  double rho = 0.0;
  Vec3 u = Vec3::Zero();
  lat_->sample_lu(c, rho, u, s.fill);
  if (rho > 0.0) {
    s.density_kg_m3 = conv_.density_to_si(rho);
    s.velocity_m_s = conv_.velocity_to_si(u);
  }
  return s;
}

void Solver::set_force_density(std::int64_t c, const Vec3& f) {
  lat_->set_force_lu(c, conv_.force_density_to_lu(f));
}
void Solver::clear_force_densities() { lat_->clear_forces(); }
void Solver::set_viscosity_override(std::int64_t c, double mu_Pa_s) {
  if (!(mu_Pa_s > 0)) throw InputError("lbm: viscosity override must be > 0 Pa s");
  lat_->set_tau_override(c, conv_.tau_for_viscosity(mu_Pa_s));
}
void Solver::clear_viscosity_overrides() { lat_->clear_tau_overrides(); }
void Solver::set_velocity_target(std::int64_t c, const Vec3& u, double weight) {
  lat_->set_velocity_target_lu(c, conv_.velocity_to_lu(u), weight);
}
void Solver::clear_velocity_targets() { lat_->clear_velocity_targets(); }
void Solver::set_exchange_fields(const std::vector<std::int64_t>& fc, const std::vector<Vec3>& f,
                                 const std::vector<std::int64_t>& oc, double mu_Pa_s,
                                 const std::vector<std::int64_t>& tc, const std::vector<Vec3>& u,
                                 const std::vector<double>& w) {
  if (fc.size() != f.size() || tc.size() != u.size() || tc.size() != w.size())
    throw std::logic_error("lbm: set_exchange_fields with lists of different lengths");
  lu_f_.resize(f.size());
  for (std::size_t m = 0; m < f.size(); ++m) lu_f_[m] = conv_.force_density_to_lu(f[m]);
  lat_->set_forces_lu(fc.data(), lu_f_.data(), fc.size());
  if (!oc.empty()) {
    if (!(mu_Pa_s > 0)) throw InputError("lbm: viscosity override must be > 0 Pa s");
    lat_->set_tau_overrides(oc.data(), oc.size(), conv_.tau_for_viscosity(mu_Pa_s));
  }
  lu_u_.resize(u.size());
  for (std::size_t m = 0; m < u.size(); ++m) lu_u_[m] = conv_.velocity_to_lu(u[m]);
  lat_->set_velocity_targets_lu(tc.data(), lu_u_.data(), w.data(), tc.size());
}
void Solver::clear_force_densities(const std::vector<std::int64_t>& fc) { lat_->clear_forces_at(fc.data(), fc.size()); }
Vec3 Solver::applied_target_force_N(std::int64_t c) const {
  // Lattice force per cell -> force density (N/m^3) -> force on the cell volume (N).
  const double V = conv_.dx_m() * conv_.dx_m() * conv_.dx_m();
  return conv_.force_density_to_si(lat_->applied_target_force_lu(c)) * V;
}
Vec3 Solver::momentum_kg_m_s() const {
  // Lattice momentum (rho0 dx^3 per unit density, dx/dt per unit velocity).
  return lat_->momentum_lu() * (conv_.mass_to_si(1.0) * conv_.dx_m() / conv_.dt_s());
}

double Solver::fluid_mass_lu() const { return lat_->mass_lu(); }
double Solver::fluid_mass_kg() const { return conv_.mass_to_si(lat_->mass_lu()); }
double Solver::outflow_mass_kg() const { return conv_.mass_to_si(lat_->outflow_mass_lu()); }
std::int64_t Solver::film_limited_cell_steps() const { return lat_->film_limited_cell_steps(); }
double Solver::film_limited_energy_J() const {
  const double v = conv_.velocity_to_si(1.0);
  return conv_.mass_to_si(lat_->film_limited_energy_lu()) * v * v;
}
std::int64_t Solver::n_fluid_cells() const { return lat_->n_fluid_cells(); }
std::int64_t Solver::n_interface_cells() const { return lat_->n_interface_cells(); }
std::int64_t Solver::n_active_bricks() const { return lat_->n_active_bricks(); }
double Solver::bytes_per_cell() const { return lat_->bytes_per_cell(); }
std::string Solver::streaming() const { return lat_->in_place_streaming() ? "aa" : "two_array"; }
int Solver::count_gas_liquid_contacts() const { return lat_->count_gas_liquid_contacts(); }

}  // namespace bd::lbm
