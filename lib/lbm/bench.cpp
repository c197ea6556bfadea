#include "lbm/bench.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include <omp.h>

#include "core/log.hpp"
#include "lbm/solver.hpp"

namespace bd::lbm {

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

BenchResult time_solver(Solver& s, const std::string& name, const std::string& prec, int steps,
                        int repeats, bool count_fluid_only, double triad) {
  BenchResult r;
  r.name = name;
  r.precision = prec;
  const auto d = s.dims();
  r.nx = d[0];
  r.ny = d[1];
  r.nz = d[2];
  r.threads = omp_get_max_threads();
  r.steps = steps;
  r.repeats = repeats;
  for (int i = 0; i < 2; ++i) s.step();  // warm-up (first touch, caches)
  std::vector<double> ml;
  long long cells_sum = 0;
  for (int rep = 0; rep < repeats; ++rep) {
    const long long cells = count_fluid_only ? s.n_fluid_cells() : (long long)d[0] * d[1] * d[2];
    cells_sum += cells;
    const double t0 = now_s();
    for (int i = 0; i < steps; ++i) s.step();
    const double t1 = now_s();
    ml.push_back(double(cells) * steps / (t1 - t0) / 1e6);
  }
  r.cells_updated_per_step = cells_sum / repeats;
  r.mlups_median = median(ml);
  r.mlups_min = *std::min_element(ml.begin(), ml.end());
  r.mlups_max = *std::max_element(ml.begin(), ml.end());
  r.streaming = s.streaming();
  r.bytes_per_cell = s.bytes_per_cell();
  // 19 populations read and 19 written per update in either scheme; with two arrays a plain
  // store also reads the line it overwrites (write-allocate), which this bound leaves out, as
  // the triad's count leaves out its own (docs/lbm.md "In-place streaming").
  r.bytes_per_update = 2.0 * 19 * (prec == "double" ? 8 : 4);
  r.bound_mlups = triad * 1e9 / r.bytes_per_update / 1e6;
  r.fraction_of_bound = r.mlups_median / r.bound_mlups;
  return r;
}

FluidConfig periodic_box(int n, const std::string& prec, const std::string& streaming = "auto") {
  FluidConfig c;
  c.streaming = streaming;
  c.dx_m = 1.0;
  c.dt_s = 1.0;
  c.rho_kg_m3 = 1.0;
  c.rheology.name = "newtonian";
  c.rheology.mu_Pa_s = 0.1 / 3.0;  // tau = 0.6
  c.u_max_expected_m_s = 0.05;
  c.gravity_m_s2 = Vec3(1e-6, 0, 0);
  c.precision = prec;
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3(n, n, n);
  c.geometry.faces.fill(Face::periodic);
  return c;
}

// Free-surface Bingham dam break after the paper's debris (Sec. 4): sigma_y = 500 Pa,
// mu_pl = 50 Pa s, rho = 1500 kg/m^3, dx = 0.1 m; a 6.4 x 3.2 x 3.2 m block in a 19.2 m box.
FluidConfig dam_break() {
  FluidConfig c;
  c.dx_m = 0.1;
  c.rho_kg_m3 = 1500;
  c.rheology.name = "bingham_capped";
  c.rheology.mu_pl_Pa_s = 50;
  c.rheology.sigma_y_Pa = 500;
  c.u_max_expected_m_s = 10;
  c.gravity_m_s2 = Vec3(9.81 * 0.2588, 0, -9.81 * 0.9659);
  c.free_surface = true;
  c.geometry.lo_m = Vec3::Zero();
  c.geometry.hi_m = Vec3(19.2, 3.2, 4.8);
  c.geometry.faces = {Face::wall, Face::open, Face::wall, Face::wall, Face::wall, Face::open};
  c.initial_fluid.push_back({Vec3::Zero(), Vec3(6.4, 3.2, 3.2)});
  return c;
}
}  // namespace

double measure_triad_GB_s(int repeats) {
  const std::size_t n = std::size_t(1) << 24;  // 3 x 128 MiB
  std::vector<double> a(n), b(n), c(n);
  const double s = 1.5;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  std::vector<double> bw;
  for (int r = 0; r < repeats + 1; ++r) {
    const double t0 = now_s();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    const double t1 = now_s();
    if (r > 0) bw.push_back(24.0 * double(n) / (t1 - t0) / 1e9);
  }
  return median(bw);
}

BenchReport run_bench(const BenchOptions& opt) {
  BenchReport rep;
  rep.threads = omp_get_max_threads();
  rep.triad_GB_s = measure_triad_GB_s(std::max(3, opt.repeats));
  const auto lvl = log::level();
  log::set_level(log::Level::warn);
  {
    Solver s(periodic_box(opt.box_n, "float"));
    rep.cases.push_back(time_solver(s, "periodic_box", "float", opt.steps, opt.repeats, false,
                                    rep.triad_GB_s));
  }
  if (opt.run_double) {
    Solver s(periodic_box(opt.box_n, "double"));
    rep.cases.push_back(time_solver(s, "periodic_box", "double", opt.steps, opt.repeats, false,
                                    rep.triad_GB_s));
  }
  {
    Solver s(dam_break());
    rep.cases.push_back(time_solver(s, "free_surface_bingham_dam_break", "float", opt.steps * 4,
                                    opt.repeats, true, rep.triad_GB_s));
  }
  {
    Solver s(periodic_box(opt.box_n, "float", "two_array"));
    rep.cases.push_back(time_solver(s, "periodic_box", "float", opt.steps, opt.repeats, false,
                                    rep.triad_GB_s));
  }
  log::set_level(lvl);
  return rep;
}

}  // namespace bd::lbm
