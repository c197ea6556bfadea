// `barrierdesign bench lbm [--json]`: fluid solver throughput (lib/lbm/bench.cpp does the work).
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "lbm/bench.hpp"

namespace bdapp {

void add_bench_lbm(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("lbm", "Fluid (LBM) throughput: periodic box and free-surface "
                                          "Bingham dam break, with a memory-bandwidth triad");
  auto json = std::make_shared<bool>(false);
  auto opt = std::make_shared<bd::lbm::BenchOptions>();
  cmd->add_flag("--json", *json, "machine-readable output on stdout");
  cmd->add_option("--size", opt->box_n, "periodic box edge in cells")->check(CLI::Range(16, 512));
  cmd->add_option("--repeats", opt->repeats, "timed repeats (median reported)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--steps", opt->steps, "steps per repeat")->check(CLI::Range(1, 10000));
  cmd->callback([json, opt]() {
    const auto r = bd::lbm::run_bench(*opt);
    if (*json) {
      std::printf("{\"triad_GB_s\": %.3f, \"threads\": %d, \"cases\": [", r.triad_GB_s, r.threads);
      for (std::size_t i = 0; i < r.cases.size(); ++i) {
        const auto& c = r.cases[i];
        std::printf(
            "%s{\"name\": \"%s\", \"precision\": \"%s\", \"streaming\": \"%s\", \"nx\": %d, \"ny\": %d, \"nz\": %d, "
            "\"cells_per_step\": %lld, \"threads\": %d, \"steps\": %d, \"repeats\": %d, "
            "\"mlups_median\": %.3f, \"mlups_min\": %.3f, \"mlups_max\": %.3f, "
            "\"bytes_per_cell\": %.1f, \"bytes_per_update\": %.1f, \"bound_mlups\": %.2f, "
            "\"fraction_of_bound\": %.4f}",
            i ? ", " : "", c.name.c_str(), c.precision.c_str(), c.streaming.c_str(), c.nx, c.ny, c.nz,
            c.cells_updated_per_step, c.threads, c.steps, c.repeats, c.mlups_median, c.mlups_min,
            c.mlups_max, c.bytes_per_cell, c.bytes_per_update, c.bound_mlups, c.fraction_of_bound);
      }
      std::printf("]}\n");
      return;
    }
    std::printf("memory bandwidth (triad, %d threads): %.1f GB/s\n", r.threads, r.triad_GB_s);
    std::printf("%-32s %-7s %-10s %-14s %10s %7s %9s %9s %8s %8s\n", "case", "prec", "streaming",
                "size", "cells/step", "threads", "MLUPS", "bound", "frac", "B/cell");
    for (const auto& c : r.cases) {
      char size[64];
      std::snprintf(size, sizeof size, "%dx%dx%d", c.nx, c.ny, c.nz);
      std::printf("%-32s %-7s %-10s %-14s %10lld %7d %9.1f %9.1f %7.0f%% %8.0f\n", c.name.c_str(),
                  c.precision.c_str(), c.streaming.c_str(), size, c.cells_updated_per_step, c.threads, c.mlups_median,
                  c.bound_mlups, 100.0 * c.fraction_of_bound, c.bytes_per_cell);
    }
    std::printf("MLUPS: median of %d repeats (timings on a shared machine are noisy); bound = "
                "triad bandwidth / (19 populations read + 19 written per update), either streaming scheme.\n",
                r.cases.empty() ? 0 : r.cases[0].repeats);
  });
}

}  // namespace bdapp
