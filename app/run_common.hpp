// What every command that runs simulations shares (run, check, sweep, compare, study): the run
// options, loading the catalog and the scene, running one member and writing its result folder
// atomically (`.NAME.partial-PID`, renamed into place only when complete; SPEC Sec. 4).
// No physics: the model is built by lib/sim and stepped by sim::run.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/result.hpp"
#include "scene/catalog.hpp"

namespace bdapp {

/// Options common to the running commands.
struct RunSettings {
  std::string quality;            ///< draft | standard | fine, empty: the scene's
  std::string catalog;            ///< catalog file, empty: the shipped one
  std::vector<std::string> sets;  ///< --set key.path=value
  int threads = 0;                ///< OpenMP threads, 0: numerics.threads or all cores
  bool no_render = false;         ///< data files only (no images, no report)
  bool overwrite = false;         ///< replace an existing result folder
  double end_time = 0;            ///< cap on simulated time (s), 0: the scene's
};

/// Adds --quality, --threads, --set, --catalog, --end-time, --no-render, --overwrite to `c`.
void add_run_options(CLI::App* c, RunSettings& s);

/// The catalog of `s` (the shipped one unless --catalog).
bd::scene::Catalog load_catalog(const RunSettings& s);

/// catalogs/cases/standard.toml of the source tree.
std::string standard_case_path();

/// The overrides of a `check ID`: barrier.catalog_id = ID first, then `sets`. Throws
/// bd::InputError naming the id and the allowed ids when ID is not in the catalog.
std::vector<std::string> check_overrides(const std::string& id, const bd::scene::Catalog& cat,
                                         const std::vector<std::string>& sets);

/// `sets` followed by numerics.quality when --quality was given.
std::vector<std::string> with_quality(const RunSettings& s, std::vector<std::string> sets);

/// Parses and checks `scene_path` with `sets` without running it; appends every problem to
/// `issues` (the same checks as `validate` and `run`).
void collect_scene_issues(const std::string& scene_path, const std::vector<std::string>& sets,
                          const bd::scene::Catalog& cat, std::vector<bd::InputIssue>& issues);

/// Throws bd::InputError when `out` exists and overwriting was not asked for.
void check_out_free(const std::string& out, bool overwrite, const std::string& option = "--out");

/// Runs `scene_path` with `sets` (already holding the quality) and writes the result folder
/// `out` atomically, then prints the end-of-run summary. Throws bd::InputError, bd::NumericalError,
/// bd::Interrupted; nothing is left at `out` then.
bd::io::Result run_to_folder(const RunSettings& s, const std::string& scene_path, const std::vector<std::string>& sets,
                             const bd::scene::Catalog& cat, const std::string& out);

/// Exit code of a finished result (SPEC Sec. 4): 1 for verdict FAIL, else 0.
int result_exit_code(const bd::io::Result& r);

/// One member of a sweep, comparison or study: what came out of run_to_folder.
struct MemberOutcome {
  int exit_code = 0;        ///< 0, 1 (verdict FAIL), 2 (bad input found while building), 3 (numerical failure)
  std::string status;       ///< "ok", "verdict_fail", "bad_input", "numerical_failure"
  std::string error;        ///< the error message for exit 2 and 3
  double wall_s = 0;        ///< wall time of the member (build, run, write)
  std::string verdict;      ///< PASS, FAIL or empty
  bd::io::Scalars summary;  ///< summary scalars (empty when it failed)
  bd::io::Scalars resolution;
  bd::io::Scalars timings;   ///< solver wall time by section (total_s: the whole loop)
  std::vector<bd::io::Series::Probe> probes;  ///< probe series (for their final values)
};

/// run_to_folder for a member: a numerical failure (or a model that cannot be built) is
/// recorded in the outcome instead of thrown, so the caller goes on with the next member.
/// bd::Interrupted is rethrown.
MemberOutcome run_member(const RunSettings& s, const std::string& scene_path, const std::vector<std::string>& sets,
                         const bd::scene::Catalog& cat, const std::string& out);

/// Writes `text` to `path` through a temporary file and a rename (a reader never sees half a file).
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace bdapp
