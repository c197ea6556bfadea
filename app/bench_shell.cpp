// `barrierdesign bench shell [--json]`: barrier shell cost per outer step at the coupled step
// against node count, for the two stiffness extremes (0.05 and 50 GPa) and both integrators
// (plus what "auto" picks). lib/shell/bench.cpp does the work; this file only formats.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "shell/bench.hpp"

namespace bdapp {

namespace {
struct ShellBenchOptions {
  bool json = false;
  bool quick = false;
  int repeats = 3;
  double dt_outer_s = 1.86e-3;
  std::string layout = "coons";
};
}  // namespace

void add_bench_shell(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("shell", "Barrier shell (Kirchhoff-Love subdivision FEM) cost per outer step at the "
                                            "coupled step against node count, at 0.05 and 50 GPa, explicit and implicit");
  auto o = std::make_shared<ShellBenchOptions>();
  cmd->add_flag("--json", o->json, "machine-readable output on stdout");
  cmd->add_flag("--quick", o->quick, "one small mesh and 5 outer steps only");
  cmd->add_option("--repeats", o->repeats, "timed repeats per configuration (median reported)")
      ->check(CLI::Range(1, 50))->capture_default_str();
  cmd->add_option("--dt", o->dt_outer_s, "outer (coupled) step in s; default: the draft standard case")
      ->check(CLI::Range(1e-6, 1e-1))->capture_default_str();
  cmd->add_option("--layout", o->layout, "half-disk lattice: coons (library default, earlier tables) or hex (coupled default)")
      ->check(CLI::IsMember({"coons", "hex"}))->capture_default_str();
  cmd->callback([o]() {
    const auto rows = bd::shell::run_bench(o->quick, o->repeats, o->dt_outer_s, o->layout);
    if (o->json) {
      std::printf("{\"case\": \"half_disk D = 8 m, h = 0.01 m, 0.2 kg/m^2, follower pressure ramp 0-2 kPa over 0.05 s, "
                  "0.1 s\", \"layout\": \"%s\", \"precision\": \"double\", \"dt_outer_s\": %.6g, \"repeats\": %d, \"results\": [",
                  o->layout.c_str(), o->dt_outer_s, o->repeats);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto& r = rows[i];
        std::printf("%s\n  {\"integrator\": \"%s\", \"chosen\": \"%s\", \"E_Pa\": %.4g, \"spacing_m\": %.4g, \"nodes\": %d, "
                    "\"elements\": %d, \"threads\": %d, \"outer_steps\": %d, \"substeps\": %d, \"dt_sub_s\": %.4g, "
                    "\"seconds_per_outer_step\": %.6g, \"seconds_per_force_eval\": %.6g, \"newton_per_step\": %.4g, "
                    "\"tangents_per_step\": %.4g, \"seconds_per_tangent\": %.6g, \"seconds_per_factor\": %.6g, "
                    "\"seconds_per_solve\": %.6g, \"max_displacement_m\": %.6g, \"ns_per_element_substep\": %.4g}",
                    i ? "," : "", r.integrator.c_str(), r.chosen.c_str(), r.E_Pa, r.spacing_m, r.nodes, r.elements,
                    r.threads, r.outer_steps, r.substeps, r.dt_sub_s, r.seconds_per_outer_step, r.seconds_per_force_eval,
                    r.newton_per_step, r.tangents_per_step, r.seconds_per_tangent, r.seconds_per_factor,
                    r.seconds_per_solve, r.max_displacement_m,
                    1e9 * r.seconds_per_outer_step / (double(r.substeps) * r.elements));
      }
      std::printf("\n]}\n");
      return;
    }
    std::printf("barrier shell bench: half-disk D = 8 m (%s lattice), h = 0.01 m, 0.2 kg/m^2, follower pressure 0-2 kPa\n"
                "over 0.05 s, outer step %.3g s, 1 thread, double precision, medians of %d repeats (shared machine: noisy)\n",
                o->layout.c_str(), o->dt_outer_s, o->repeats);
    // ns/el-sub: CPU time per element and per (sub-)step, the explicit kernel's cost measure.
    std::printf("%-18s %-18s %6s %7s %6s %6s %6s %6s %11s %10s %9s %7s %7s %10s %10s %10s %9s\n", "integrator", "chosen",
                "E_GPa", "spacing", "nodes", "elems", "steps", "subst", "s/outer", "s/force", "ns/el-sub", "newton", "tang",
                "s/tangent", "s/factor", "s/solve", "w_max_m");
    for (const auto& r : rows)
      std::printf("%-18s %-18s %6.3g %7.3g %6d %6d %6d %6d %11.4g %10.3g %9.4g %7.3g %7.3g %10.3g %10.3g %10.3g %9.4g\n",
                  r.integrator.c_str(), r.chosen.c_str(), r.E_Pa / 1e9, r.spacing_m, r.nodes, r.elements, r.outer_steps,
                  r.substeps, r.seconds_per_outer_step, r.seconds_per_force_eval,
                  1e9 * r.seconds_per_outer_step / (double(r.substeps) * r.elements), r.newton_per_step,
                  r.tangents_per_step, r.seconds_per_tangent, r.seconds_per_factor, r.seconds_per_solve,
                  r.max_displacement_m);
  });
}

}  // namespace bdapp
