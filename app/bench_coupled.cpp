// `barrierdesign bench coupled [--json] [--quality Q] [--end-time T] [--repeats N] [--threads N]`:
// cost of the coupled loop on the standard case (catalogs/cases/standard.toml, SPEC Sec. 3) with
// the flexible shell barrier and with a rigid barrier of the same shape, run to a short end time
// after the first grain contact (at about 1.45 s at draft). Prints the wall time of the loop,
// simulated seconds per wall second and the per-module split of the run's own timer table
// (lib/sim/simulation.cpp: lbm, dem, shell, coupling.*), each the median of --repeats runs.
// No physics here: lib/sim builds and steps the model.

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "run_common.hpp"
#include "scene/load.hpp"
#include "sim/model.hpp"
#include "sim/simulation.hpp"

namespace bdapp {

namespace {

struct CoupledBenchOptions {
  bool json = false;
  std::string quality = "draft";
  double end_time_s = 1.75;  // first contact at about 1.45 s: 0.3 s of impact
  int repeats = 1;
  int threads = 1;
  std::string variants = "both";
};

struct VariantResult {
  std::string barrier;                   // shell | rigid
  double build_s = 0, loop_s = 0;        // medians (s)
  double simulated_s = 0, first_contact_s = 0;
  std::map<std::string, double> section_s;  // median seconds per timer section
  long fluid_cells = 0, grains = 0, barrier_nodes = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

VariantResult run_variant(const CoupledBenchOptions& o, const std::string& barrier) {
  const auto cat = bd::scene::Catalog::load(bd::scene::catalog_dir(BD_SOURCE_DIR) + "/barriers.toml");
  const std::vector<std::string> sets = {"numerics.quality=\"" + o.quality + "\"", "barrier.model=\"" + barrier + "\"",
                                         "numerics.early_stop=false", "numerics.threads=" + std::to_string(o.threads),
                                         "output.vtk=false", "output.hdf5=false", "output.render=false",
                                         "output.report=false"};
  const auto sc = bd::scene::load_scene(standard_case_path(), sets, &cat);
  VariantResult v;
  v.barrier = barrier;
  std::vector<double> build, loop;
  std::map<std::string, std::vector<double>> sections;
  for (int rep = 0; rep < o.repeats; ++rep) {
    bd::log::ScopedLevel quiet(bd::log::Level::error);  // the runs' end-of-run warnings are expected here
    const double w0 = bd::wall_seconds();
    bd::sim::Model m = bd::sim::build_model(sc, cat, o.threads);
    build.push_back(bd::wall_seconds() - w0);
    bd::sim::RunOptions ro;
    ro.progress = false;
    ro.end_time_s = o.end_time_s;
    const bd::io::Result r = bd::sim::run(m, ro);
    loop.push_back(r.meta.timings.get("total_s", 0.0));
    for (const auto& s : r.meta.timings.items)
      if (s.key != "total_s") sections[s.key].push_back(s.value);
    v.simulated_s = r.summary.get("simulated_time_s", 0.0);
    v.first_contact_s = r.summary.get("first_contact_s", -1.0);
    v.fluid_cells = static_cast<long>(r.meta.resolution.get("fluid_cells", 0.0));
    v.grains = m.n_grains;
    v.barrier_nodes = static_cast<long>(r.meta.resolution.get("barrier_nodes", 0.0));
  }
  v.build_s = median(build);
  v.loop_s = median(loop);
  for (auto& [k, xs] : sections) v.section_s[k] = median(xs);
  // The shell steps of the contact sub-cycle run inside the grain-barrier section
  // (lib/sim/simulation.cpp, grains_substep), so that section is shown exclusive of them. In the
  // standard case the shell is not stepped before the first contact (no scene load), so every
  // shell second is inside it; the rigid variant has no shell section.
  auto gb = v.section_s.find("coupling.grain_barrier_s");
  auto sh = v.section_s.find("shell_s");
  if (gb != v.section_s.end() && sh != v.section_s.end()) {
    v.section_s["coupling.grain_barrier_excl_shell_s"] = std::max(0.0, gb->second - sh->second);
    v.section_s.erase(gb);
  }
  return v;
}

}  // namespace

void add_bench_coupled(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("coupled", "Coupled loop on the standard case (shell and rigid barrier) to a short "
                                              "end time after first contact: wall time, simulated s per wall s, "
                                              "per-module split");
  auto o = std::make_shared<CoupledBenchOptions>();
  cmd->add_flag("--json", o->json, "machine-readable output on stdout");
  cmd->add_option("--quality", o->quality, "quality preset of the standard case")
      ->check(CLI::IsMember({"draft", "standard", "fine"}))->capture_default_str();
  cmd->add_option("--end-time", o->end_time_s, "simulated end time in s (first contact is at about 1.45 s)")
      ->check(CLI::Range(0.01, 20.0))->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "runs per variant (medians reported)")
      ->check(CLI::Range(1, 50))->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::Range(1, 1024))->capture_default_str();
  cmd->add_option("--barrier", o->variants, "shell, rigid or both")
      ->check(CLI::IsMember({"shell", "rigid", "both"}))->capture_default_str();
  cmd->callback([o]() {
    std::vector<VariantResult> rows;
    for (const char* b : {"shell", "rigid"})
      if (o->variants == "both" || o->variants == b) rows.push_back(run_variant(*o, b));
    if (o->json) {
      std::printf("{\"case\": \"catalogs/cases/standard.toml\", \"quality\": \"%s\", \"end_time_s\": %.6g, "
                  "\"threads\": %d, \"repeats\": %d, \"statistic\": \"median\", \"results\": [",
                  o->quality.c_str(), o->end_time_s, o->threads, o->repeats);
      for (size_t i = 0; i < rows.size(); ++i) {
        const auto& r = rows[i];
        std::printf("%s\n  {\"barrier\": \"%s\", \"fluid_cells\": %ld, \"grains\": %ld, \"barrier_nodes\": %ld, "
                    "\"simulated_s\": %.6g, \"first_contact_s\": %.6g, \"build_s\": %.6g, \"wall_s\": %.6g, "
                    "\"simulated_per_wall\": %.6g, \"sections_s\": {",
                    i ? "," : "", r.barrier.c_str(), r.fluid_cells, r.grains, r.barrier_nodes, r.simulated_s,
                    r.first_contact_s, r.build_s, r.loop_s, r.loop_s > 0 ? r.simulated_s / r.loop_s : 0.0);
        bool first = true;
        for (const auto& [k, s] : r.section_s) {
          std::printf("%s\"%s\": %.6g", first ? "" : ", ", k.c_str(), s);
          first = false;
        }
        std::printf("}}");
      }
      std::printf("\n]}\n");
      return;
    }
    std::printf("coupled bench: standard case (catalogs/cases/standard.toml), quality %s, to t = %.3g s, %d thread(s),\n"
                "medians of %d run(s) per variant (shared machine: noisy)\n",
                o->quality.c_str(), o->end_time_s, o->threads, o->repeats);
    for (const auto& r : rows) {
      std::printf("\n%s barrier: %ld fluid cells, %ld grains, %ld barrier nodes; first contact %s\n", r.barrier.c_str(),
                  r.fluid_cells, r.grains, r.barrier_nodes,
                  r.first_contact_s > 0 ? (std::to_string(r.first_contact_s) + " s").c_str() : "none before the end time");
      std::printf("  build %.2f s, loop %.2f s wall for %.3f s simulated: %.4g simulated s per wall s\n", r.build_s,
                  r.loop_s, r.simulated_s, r.loop_s > 0 ? r.simulated_s / r.loop_s : 0.0);
      std::vector<std::pair<double, std::string>> by_time;
      double sum = 0;
      for (const auto& [k, s] : r.section_s) by_time.emplace_back(s, k), sum += s;
      std::sort(by_time.rbegin(), by_time.rend());
      std::printf("  %-36s %10s %7s\n", "section", "seconds", "share");
      for (const auto& [s, k] : by_time)
        std::printf("  %-36s %10.3f %6.1f%%\n", k.c_str(), s, r.loop_s > 0 ? 100.0 * s / r.loop_s : 0.0);
      if (r.section_s.count("coupling.concurrent_s"))  // sections overlap: no remainder to show
        std::printf("  (coupling.concurrent: wall time of the DEM steps in which the barrier's sub-cycle and the\n"
                    "   DEM's forces ran side by side; dem, shell and the contact inside it overlap)\n");
      else
        std::printf("  %-36s %10.3f %6.1f%%\n", "(outside the sections)", r.loop_s - sum,
                    r.loop_s > 0 ? 100.0 * (r.loop_s - sum) / r.loop_s : 0.0);
    }
  });
}

}  // namespace bdapp
