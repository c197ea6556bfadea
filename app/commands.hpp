// Subcommand registration. Each subcommand lives in its own file (STYLE.md: app/ holds no
// physics) and adds itself to the CLI11 tree here. Handlers run inside app/main.cpp's error
// mapping, so they simply throw the library's typed errors.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace bdapp {

void add_catalog(CLI::App& app);
void add_validate(CLI::App& app);
/// `schema --markdown|--json`: the scene schema (docs/scene-format.md is generated from it).
void add_schema(CLI::App& app);
#ifdef BD_SIM_COUPLED
/// `run SCENE` and `check ID` (cmd_run.cpp).
void add_run(CLI::App& app);
#ifdef BD_HAVE_REPORT
/// `sweep SCENE --vary key=v1,v2 ...` (cmd_sweep.cpp).
void add_sweep(CLI::App& app);
/// `compare ID ID...` (cmd_compare.cpp).
void add_compare(CLI::App& app);
/// `study convergence SCENE|ID` (cmd_study.cpp).
void add_study(CLI::App& app);
#endif
#endif
#ifdef BD_HAVE_RENDER
void add_render(CLI::App& app);
#endif
#ifdef BD_HAVE_REPORT
void add_report(CLI::App& app);
#endif
/// `bench` and its per-module children (bench_<module>.cpp, present once the module exists).
void add_bench(CLI::App& app);
#ifdef BD_HAVE_DEM
void add_bench_dem(CLI::App& bench);
#endif
#ifdef BD_HAVE_LBM
void add_bench_lbm(CLI::App& bench);
#endif
#ifdef BD_HAVE_SHELL
void add_bench_shell(CLI::App& bench);
#endif

/// Thrown by a handler to end with a given exit code after printing its own output.
struct ExitCode {
  int code;
};

/// The catalog file used when none is given (shipped catalogs/barriers.toml).
std::string default_catalog_path();

/// Exit codes of SPEC Sec. 4.
enum Exit : int { ok = 0, verdict_fail = 1, bad_input = 2, numerical = 3, interrupted = 4 };

}  // namespace bdapp
