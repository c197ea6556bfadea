#include "shell/bench.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <omp.h>

#include "core/error.hpp"
#include "core/log.hpp"
#include "shell/shell.hpp"

namespace bd::shell {
namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
// Process CPU seconds: the bench runs one thread, and on a shared machine CPU time is far less
// noisy than wall time.
double now() { return double(std::clock()) / CLOCKS_PER_SEC; }
constexpr double kRampTime_s = 0.05, kPressure_Pa = 2e3;

void apply_load(Shell& sh) {
  std::fill(sh.fx_ext_N.begin(), sh.fx_ext_N.end(), 0.0);
  std::fill(sh.fy_ext_N.begin(), sh.fy_ext_N.end(), 0.0);
  std::fill(sh.fz_ext_N.begin(), sh.fz_ext_N.end(), 0.0);
  const double p = kPressure_Pa * std::min(1.0, sh.time_s() / kRampTime_s);
  sh.add_pressure_forces(p, sh.fx_ext_N.data(), sh.fy_ext_N.data(), sh.fz_ext_N.data());
}
}  // namespace

std::vector<BenchRow> run_bench(bool quick, int repeats, double dt_outer, const std::string& layout) {
  if (layout != "coons" && layout != "hex")
    throw InputError({{"", "bench shell --layout", layout, "must be coons or hex"}});
  const int max_threads = omp_get_max_threads();
  std::vector<BenchRow> rows;
  const std::vector<double> spacings = quick ? std::vector<double>{0.6} : std::vector<double>{0.6, 0.3, 0.15};
  const auto old = log::level();
  log::set_level(log::Level::warn);
  omp_set_num_threads(1);
  for (double s : spacings)
    for (double E : {0.05e9, 50e9})
      for (const std::string integ : {"central_difference", "generalized_alpha", "auto"}) {
        ShellConfig c;
        c.mesh.spacing_m = s;
        c.mesh.origin_m = Vec3(0, 0, 4);
        c.mesh.half_disk_layout = layout;
        c.material.E_Pa = E;
        c.material.thickness_m = 0.01;
        c.material.density_kg_m3 = 20.0;  // paper net 0.2 kg/m^2
        c.integrator.name = integ;
        BenchRow r;
        r.integrator = integ;
        r.E_Pa = E;
        r.spacing_m = s;
        r.dt_outer_s = dt_outer;
        r.threads = 1;
        std::vector<double> t_step, t_force, t_tan, t_fac, t_sol, newton, tangents;
        for (int rep = 0; rep < repeats; ++rep) {
          Shell sh(c);
          r.nodes = sh.n_nodes();
          r.elements = sh.n_elements();
          // Outer steps over the ramp (0.1 s); explicit runs stop early after 2 s of wall time.
          const int n_steps = quick ? 5 : int(std::ceil(2 * kRampTime_s / dt_outer));
          int done = 0;
          const ImplicitStats s0 = sh.implicit_stats();
          const double t0 = now();
          for (; done < n_steps; ++done) {
            apply_load(sh);
            sh.advance(dt_outer);
            if (now() - t0 > 2.0 && done >= 1) { ++done; break; }
          }
          t_step.push_back((now() - t0) / done);
          const ImplicitStats& s1 = sh.implicit_stats();
          const double impl_steps = double(s1.steps - s0.steps);
          newton.push_back(impl_steps > 0 ? (s1.newton_iterations - s0.newton_iterations) / double(done) : 0.0);
          tangents.push_back(impl_steps > 0 ? (s1.tangents - s0.tangents) / double(done) : 0.0);
          r.outer_steps = done;
          r.substeps = sh.last_substeps();
          r.chosen = sh.last_integrator();
          r.max_displacement_m = sh.max_displacement_m();
          std::vector<double> fx(sh.n_nodes()), fy(fx.size()), fz(fx.size());
          const double t1 = now();
          for (int k = 0; k < 10; ++k)
            sh.internal_forces(sh.x_m.data(), sh.y_m.data(), sh.z_m.data(), fx.data(), fy.data(), fz.data(), nullptr, nullptr, nullptr);
          t_force.push_back((now() - t1) / 10);
          if (s1.tangents > 0) {
            t_tan.push_back(s1.tangent_s / s1.tangents);
            t_fac.push_back(s1.factor_s / s1.factorisations);
            t_sol.push_back(s1.solve_s / std::max(1L, s1.newton_iterations));
          }
        }
        r.dt_sub_s = r.dt_outer_s / r.substeps;
        r.seconds_per_outer_step = median(t_step);
        r.seconds_per_force_eval = median(t_force);
        if (!t_tan.empty()) {
          r.seconds_per_tangent = median(t_tan);
          r.seconds_per_factor = median(t_fac);
          r.seconds_per_solve = median(t_sol);
        }
        r.newton_per_step = median(newton);
        r.tangents_per_step = median(tangents);
        rows.push_back(r);
      }
  omp_set_num_threads(max_threads);
  log::set_level(old);
  return rows;
}

}  // namespace bd::shell
