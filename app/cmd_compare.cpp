// `barrierdesign compare ID ID... --out DIR`: the standard load case (or --case) on several
// catalog entries, side by side (SPEC Sec. 1 job 2). Each entry is a `check` into DIR/<ID>/
// (or, with --reuse, the result already there); then DIR/comparison.csv, the overlaid force
// curves DIR/images/compare_forces.png and the ranked summary report DIR/comparison.pdf/.html
// (lib/report write_comparison). Ids, folders and scenes are checked before anything runs.
// Exit: 0 every entry PASS (or no verdict); 1 at least one FAIL; 2 bad input; 3 an entry failed
// numerically (the comparison of the others is still written); 4 interrupted.
#include "commands.hpp"
#if defined(BD_SIM_COUPLED) && defined(BD_HAVE_REPORT)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include "core/log.hpp"
#include "io/text.hpp"
#include "report/report.hpp"
#include "run_common.hpp"

namespace fs = std::filesystem;

namespace bdapp {

namespace {

struct CompareArgs {
  std::vector<std::string> ids;
  std::string scene, out;
  std::vector<std::string> formats = {"pdf", "html"};
  bool reuse = false;
  RunSettings s;
};

void execute(const CompareArgs& a) {
  const auto cat = load_catalog(a.s);
  const std::string scene = a.scene.empty() ? standard_case_path() : a.scene;
  std::set<std::string> seen;
  for (const auto& id : a.ids)
    if (!seen.insert(id).second) throw bd::InputError({bd::InputIssue{"compare", "ID", id, "is listed twice"}});
  for (const auto& f : a.formats)
    if (f != "pdf" && f != "html") throw bd::InputError({bd::InputIssue{"--format", "--format", f, "pdf | html (comma separated)"}});

  // Decide per entry: reuse, or run; check everything before the first run.
  const size_t n = a.ids.size();
  std::vector<bool> reuse(n, false);
  std::vector<bd::io::Result> results(n);
  std::vector<bd::InputIssue> issues;
  for (size_t i = 0; i < n; ++i) {
    const std::string dir = a.out + "/" + a.ids[i];
    const auto sets = with_quality(a.s, check_overrides(a.ids[i], cat, a.s.sets));
    if (a.reuse && fs::exists(dir + "/result.h5")) {
      reuse[i] = true;
      results[i] = bd::io::read_result_folder(dir);
      const std::string got = results[i].meta.label("catalog_id");
      if (got != a.ids[i])
        issues.push_back({dir, "catalog_id", "\"" + got + "\"", "the reused result is not of entry " + a.ids[i] + "; rerun without --reuse"});
      const std::string q = results[i].meta.label("quality");
      if (!a.s.quality.empty() && q != a.s.quality)
        bd::log::warn(dir, ": reused result has quality ", q, ", not the --quality ", a.s.quality, " asked for");
      continue;
    }
    if (fs::exists(dir) && !a.s.overwrite)
      issues.push_back({"--out", "--out", dir, "already exists without a result to reuse; pass --reuse, --overwrite or another folder"});
    collect_scene_issues(scene, sets, cat, issues);
  }
  if (!issues.empty()) throw bd::InputError(std::move(issues));

  std::vector<MemberOutcome> outcomes(n);
  for (size_t i = 0; i < n; ++i) {
    if (reuse[i]) {
      bd::log::info("compare: ", a.ids[i], ": reusing ", a.out, "/", a.ids[i]);
      outcomes[i].verdict = results[i].verdict;
      outcomes[i].exit_code = result_exit_code(results[i]);
      outcomes[i].status = "reused";
      continue;
    }
    bd::log::info("compare: entry ", i + 1, " of ", n, ": ", a.ids[i]);
    const auto sets = with_quality(a.s, check_overrides(a.ids[i], cat, a.s.sets));
    try {
      outcomes[i] = run_member(a.s, scene, sets, cat, a.out + "/" + a.ids[i]);
    } catch (const bd::Interrupted&) {
      std::fprintf(stderr, "interrupted: entry %s has no result; no comparison was written\n", a.ids[i].c_str());
      throw ExitCode{interrupted};
    }
    if (outcomes[i].exit_code == ok || outcomes[i].exit_code == verdict_fail)
      results[i] = bd::io::read_result_folder(a.out + "/" + a.ids[i]);
  }

  std::vector<const bd::io::Result*> ok_results;
  std::vector<std::string> labels;
  int rc = ok;
  for (size_t i = 0; i < n; ++i) {
    const int e = outcomes[i].exit_code;
    if (e == ok || e == verdict_fail) {
      ok_results.push_back(&results[i]);
      labels.push_back(a.ids[i]);
      if (e == verdict_fail && rc == ok) rc = verdict_fail;
    } else {
      rc = numerical;
      std::fprintf(stderr, "compare: %s failed (exit %d): %s; left out of the comparison\n", a.ids[i].c_str(), e,
                   outcomes[i].error.c_str());
    }
  }
  if (!ok_results.empty()) {
    const std::vector<std::string> formats = a.s.no_render ? std::vector<std::string>{} : a.formats;
    for (const auto& p : bd::report::write_comparison(a.out, ok_results, labels, formats)) std::printf("%s\n", p.c_str());
    std::printf("compare: %zu of %zu entries compared\n", ok_results.size(), n);
    for (size_t i = 0; i < n; ++i)
      std::printf("  %-24s %-18s verdict %s  utilisation %.3g\n", a.ids[i].c_str(),
                  outcomes[i].status.c_str(), outcomes[i].verdict.empty() ? "-" : outcomes[i].verdict.c_str(),
                  results[i].summary.get("utilisation", NAN));
  }
  if (rc != ok) throw ExitCode{rc};
}

}  // namespace

void add_compare(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  auto* c = app.add_subcommand("compare", "Run the standard load case on several catalog entries and rank them side by side");
  c->add_option("ID", a->ids, "Catalog ids (two or more)")->required()->expected(2, 64);
  c->add_option("--case", a->scene, "Load-case scene (default: catalogs/cases/standard.toml)");
  c->add_option("--out", a->out, "Folder: DIR/<ID>/ per entry, comparison.csv, comparison.pdf/.html, images/")->required();
  c->add_flag("--reuse", a->reuse, "Reuse DIR/<ID>/ where it already holds a result");
  c->add_option("--format", a->formats, "Comparison report formats: pdf,html (default both)")->delimiter(',');
  add_run_options(c, a->s);
  c->callback([a] { execute(*a); });
}

}  // namespace bdapp
#endif
