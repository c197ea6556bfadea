// `barrierdesign run SCENE.toml --out DIR` and `barrierdesign check ID --out DIR`: run a scene
// (or the standard load case on a catalog entry) and write the result folder. The folder is
// written under a temporary name and renamed into place only when complete, so a failed or
// interrupted run never leaves a result that looks finished (SPEC Sec. 4; run_common.hpp).
#include "commands.hpp"
#ifdef BD_SIM_COUPLED
#include <memory>

#include "run_common.hpp"

namespace bdapp {

namespace {
struct RunArgs {
  std::string scene, id, out;
  RunSettings s;
};
}  // namespace

void add_run(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "Run a scene file and write its result folder");
  run->add_option("SCENE", a->scene, "Scene file (TOML)")->required();
  run->add_option("--out", a->out, "Result folder (written complete or not at all)")->required();
  add_run_options(run, a->s);
  run->callback([a] {
    const auto cat = load_catalog(a->s);
    const int rc = result_exit_code(run_to_folder(a->s, a->scene, with_quality(a->s, a->s.sets), cat, a->out));
    if (rc != ok) throw ExitCode{rc};
  });

  auto b = std::make_shared<RunArgs>();
  auto* check = app.add_subcommand("check", "Run the standard impact load case on a catalog barrier (verdict: exit 0 PASS, 1 FAIL)");
  check->add_option("ID", b->id, "Catalog id")->required();
  check->add_option("--case", b->scene, "Load-case scene (default: catalogs/cases/standard.toml)");
  check->add_option("--out", b->out, "Result folder (written complete or not at all)")->required();
  add_run_options(check, b->s);
  check->callback([b] {
    const std::string scene = b->scene.empty() ? standard_case_path() : b->scene;
    const auto cat = load_catalog(b->s);
    const auto sets = with_quality(b->s, check_overrides(b->id, cat, b->s.sets));
    const int rc = result_exit_code(run_to_folder(b->s, scene, sets, cat, b->out));
    if (rc != ok) throw ExitCode{rc};
  });
}

}  // namespace bdapp
#endif  // BD_SIM_COUPLED
