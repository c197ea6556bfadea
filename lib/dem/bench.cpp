#include "dem/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "core/log.hpp"

namespace bd::dem {

std::vector<XyzrGrain> read_xyzr(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError({{path, "peer-dir", path, "file not found (see --peer-dir)"}});
  std::vector<XyzrGrain> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    XyzrGrain g;
    double vals[10];
    int k = 0;
    while (k < 10 && is >> vals[k]) ++k;
    if (k < 4) continue;
    g.x = Vec3(vals[0], vals[1], vals[2]);
    g.r = vals[3];
    if (k >= 7) g.v = Vec3(vals[4], vals[5], vals[6]);
    if (k >= 10) g.w = Vec3(vals[7], vals[8], vals[9]);
    out.push_back(g);
  }
  return out;
}

std::unique_ptr<System> make_peer_case(const std::string& name, const std::string& peer_dir,
                                       const std::string& integrator, int threads) {
  Material m;  // common_material.in
  m.name = "peer";
  m.E_Pa = 1.0e8;
  m.nu = 0.3;
  m.restitution = 0.88;
  m.friction_mu = 0.5;
  m.density_kg_m3 = 3500.0;
  Config c;
  c.integrator = integrator;
  c.tangential_model = "spring";
  c.dt_s = 1.0e-4;
  c.skin_m = 0.1;
  c.threads = threads;
  std::string file;
  if (name == "chute") {
    const double s = std::sin(15.0 * std::numbers::pi / 180.0), co = std::cos(15.0 * std::numbers::pi / 180.0);
    c.gravity_m_s2 = 9.81 * Vec3(s, 0.0, -co);
    file = "chute_xyzr.txt";
  } else if (name == "pile") {
    c.gravity_m_s2 = Vec3(0.0, 0.0, -9.81);
    file = "pile_settled_xyzr.txt";
  } else {
    throw InputError({{"", "bench.case", name, "one of: chute, pile"}});
  }
  const auto grains = read_xyzr((std::filesystem::path(peer_dir) / file).string());
  auto sys = std::make_unique<System>(c, std::vector<Material>{m});
  for (const auto& g : grains) sys->add_grain(g.x, g.r, 0, g.v, g.w);
  if (name == "chute") {
    Wall cyl;
    cyl.kind = Wall::Kind::cylinder_x;
    cyl.point_m = Vec3(0.0, 0.0, 4.0);
    cyl.radius_m = 4.0;
    cyl.name = "xcylinder";
    sys->add_wall(cyl);
    sys->add_wall(make_plane(Vec3::Zero(), Vec3::UnitX(), 0, "rear"));
    sys->add_wall(make_plane(Vec3(16.0, 0.0, 0.0), -Vec3::UnitX(), 0, "barrier"));
  } else {
    sys->add_wall(make_plane(Vec3::Zero(), Vec3::UnitZ(), 0, "floor"));
    sys->add_wall(make_plane(Vec3::Zero(), Vec3::UnitX(), 0, "wx0"));
    sys->add_wall(make_plane(Vec3(5.0, 0.0, 0.0), -Vec3::UnitX(), 0, "wx1"));
    sys->add_wall(make_plane(Vec3::Zero(), Vec3::UnitY(), 0, "wy0"));
    sys->add_wall(make_plane(Vec3(0.0, 5.0, 0.0), -Vec3::UnitY(), 0, "wy1"));
  }
  return sys;
}

namespace {
constexpr long kSortEvery = 1000;  // steps between spatial renumberings of the grains
}  // namespace

BenchResult run_peer_bench(const std::string& case_name, const std::string& peer_dir,
                           const std::string& integrator, int threads, long steps, int repeats) {
  if (steps <= 0) throw InputError({{"", "bench.steps", std::to_string(steps), "must be > 0"}});
  if (repeats <= 0) repeats = 1;
  BenchResult res;
  res.case_name = case_name;
  res.integrator = integrator;
  res.threads = threads;
  res.steps = steps;
  res.repeats = repeats;
  std::vector<double> times;
  for (int rep = 0; rep < repeats; ++rep) {
    auto sys = make_peer_case(case_name, peer_dir, integrator, threads);
    const auto lvl = log::level();
    if (rep > 0) log::set_level(log::Level::warn);
    sys->initialise();
    log::set_level(lvl);
    const double dt = sys->dt();
    // The peer files list the grains layer by layer; the bench keeps no grain index, so it
    // renumbers them in spatial order at set-up and every kSortEvery steps of the timed loop
    // (the LAMMPS family's atom sort does the same, by default every 1000 steps; docs/dem.md,
    // "Spatial order").
    sys->sort_grains();
    const auto t0 = std::chrono::steady_clock::now();
    for (long s = 0; s < steps; ++s) {
      if (s > 0 && s % kSortEvery == 0) sys->sort_grains();
      sys->step(dt);
    }
    const auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double>(t1 - t0).count());
    const Diagnostics d = sys->diagnostics();
    res.n_grains = static_cast<long>(sys->n_grains());
    res.dt_s = dt;
    res.n_contacts_end = d.n_contacts;
    res.kinetic_energy_end_J = d.kinetic_energy_J;
    res.max_overlap_over_radius = d.max_overlap_seen;
    res.n_neighbor_builds = d.n_neighbor_builds;
    double mx = 0.0, msum = 0.0;
    const auto& g = sys->grains();
    for (std::size_t i = 0; i < g.size(); ++i) {
      mx += g.m[i] * g.x[i].x();
      msum += g.m[i];
    }
    res.x_cm_end_m = mx / msum;
  }
  std::sort(times.begin(), times.end());
  res.wall_s_median = times[times.size() / 2];
  if (times.size() % 2 == 0) res.wall_s_median = 0.5 * (times[times.size() / 2 - 1] + times[times.size() / 2]);
  res.wall_s_min = times.front();
  res.wall_s_max = times.back();
  res.particle_steps_per_s = static_cast<double>(res.n_grains) * steps / res.wall_s_median;
  return res;
}

}  // namespace bd::dem
