// Shared set-ups of the fluid verification cases, in lattice units (dx = dt = rho0 = 1, so SI
// inputs equal lattice values).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "core/log.hpp"
#include "lbm/solver.hpp"

namespace lbmtest {

using bd::Vec3;
using namespace bd::lbm;

/// Lattice-unit base config: tau from nu = (tau - 1/2)/3.
inline FluidConfig lattice_config(double tau, const std::string& collision, double magic,
                                  const std::string& precision) {
  FluidConfig c;
  c.dx_m = 1;
  c.dt_s = 1;
  c.rho_kg_m3 = 1;
  c.rheology.name = "newtonian";
  c.rheology.mu_Pa_s = (tau - 0.5) / 3.0;
  c.rheology.mu_pl_Pa_s = (tau - 0.5) / 3.0;
  c.collision.name = collision;
  c.collision.magic = magic;
  c.u_max_expected_m_s = 0.1;
  c.precision = precision;
  c.gravity_m_s2 = Vec3::Zero();
  c.hydrostatic_init = false;
  return c;
}

/// Plane channel of ny cells between no-slip walls at y = 0 and y = ny (halfway bounce-back),
/// periodic in x and z, one cell thick in x and z.
inline FluidConfig channel(int ny, double tau, const std::string& collision, double magic,
                           const std::string& precision) {
  FluidConfig c = lattice_config(tau, collision, magic, precision);
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3(1, ny, 1);
  c.geometry.faces = {Face::periodic, Face::periodic, Face::wall,
                      Face::wall,     Face::periodic, Face::periodic};
  return c;
}

/// x-velocity profile across the channel (cells j = 0..ny-1 at y = j + 1/2).
inline std::vector<double> profile_x(const Solver& s) {
  std::vector<double> u;
  for (int j = 0; j < s.dims()[1]; ++j) u.push_back(s.velocity_lu(s.cell(0, j, 0)).x());
  return u;
}

/// Steps until the profile changes by less than tol (relative, max norm) over `every` steps.
inline int run_to_steady(Solver& s, double tol, int every, int max_steps) {
  std::vector<double> prev = profile_x(s);
  int n = 0;
  while (n < max_steps) {
    for (int i = 0; i < every; ++i) s.step();
    n += every;
    const auto u = profile_x(s);
    double d = 0, m = 1e-300;
    for (std::size_t j = 0; j < u.size(); ++j) {
      d = std::max(d, std::abs(u[j] - prev[j]));
      m = std::max(m, std::abs(u[j]));
    }
    if (d / m < tol) break;
    prev = u;
  }
  return n;
}

/// Quiet logger for the duration of a test.
using Quiet = bd::log::ScopedLevel;  // warnings and errors only while alive

}  // namespace lbmtest
