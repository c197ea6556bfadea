// `barrierdesign study convergence SCENE.toml|ID --out DIR [--ladder dx|dem_dt|all] [--seeds N]`: how fast
// against how accurate (SPEC Sec. 1 job 5, Sec. 6). Rung 0 runs at the scene's resolution (its
// quality preset or explicit values); rung k refines the lattice spacing dx, the DEM step, or
// both, by ratio^k from the values rung 0 used. Every rung is a full result folder DIR/rung_<k>/.
// DIR/study.csv and DIR/study.json hold per rung the cost (solver wall time) and F_P, F_S, t_S,
// the rim energy peak and every probe's final value, their error against the finest rung and
// against a Richardson estimate with its observed order (lib/report/convergence.hpp);
// DIR/images/convergence.png plots error against cost, log-log.
// With --seeds N every rung is the mean of N runs at grain seeds s0..s0+N-1 (rung_<k>/seed_<s>/),
// with the standard error of that mean; a Richardson estimate is made only where the differences
// between rungs stand out of twice their standard error (docs/quality.md, run-to-run scatter).
// Exit: 0 every rung finished; 2 bad input (before anything ran); 3 a rung failed (the study of
// the others is still written); 4 interrupted.
#include "commands.hpp"
#if defined(BD_SIM_COUPLED) && defined(BD_HAVE_REPORT)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/log.hpp"
#include "render/plot.hpp"
#include "report/convergence.hpp"
#include "report/report.hpp"
#include "run_common.hpp"
#include "scene/load.hpp"

namespace fs = std::filesystem;

namespace bdapp {

namespace {

struct StudyArgs {
  std::string target, scene_case, out, ladder = "all";
  int rungs = 3;
  int seeds = 1;
  double ratio = std::sqrt(2.0);
  RunSettings s;
};

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

void execute(const StudyArgs& a) {
  const auto cat = load_catalog(a.s);
  // TARGET: a scene file, or a catalog id run on the load case.
  std::string scene_path;
  std::vector<std::string> base;
  if (fs::is_regular_file(a.target)) {
    scene_path = a.target;
    base = a.s.sets;
  } else if (cat.find(a.target)) {
    scene_path = a.scene_case.empty() ? standard_case_path() : a.scene_case;
    base = check_overrides(a.target, cat, a.s.sets);
  } else {
    throw bd::InputError({bd::InputIssue{"study convergence", "TARGET", a.target,
                                         "must be a scene file or a catalog id (" + cat.id_list() + ")"}});
  }
  base = with_quality(a.s, base);
  const bd::scene::Scene scene = bd::scene::load_scene(scene_path, base, &cat);
  const bool fluid = scene.fluid.has_value(), grains = scene.grains.has_value();
  if ((a.ladder == "dx" && !fluid) || (a.ladder == "dem_dt" && !grains) || (a.ladder == "all" && !fluid && !grains))
    throw bd::InputError({bd::InputIssue{scene_path, "--ladder", a.ladder,
                                         std::string("refines nothing in this scene: dx needs [fluid], dem_dt needs [grains]")}});
  if (a.seeds > 1 && !grains)
    throw bd::InputError({bd::InputIssue{scene_path, "--seeds", std::to_string(a.seeds),
                                         "averages over grain seeds: needs [grains] (use --seeds 1)"}});
  const long seed0 = grains ? scene.grains->seed : 0;
  check_out_free(a.out, a.s.overwrite);
  fs::create_directories(a.out + "/images");

  bd::report::ConvergenceStudy st;
  st.scene = a.target;
  st.ladder = a.ladder;
  st.ratio = a.ratio;
  st.rungs.resize(size_t(a.rungs));
  for (int k = 0; k < a.rungs; ++k) {
    st.rungs[size_t(k)].folder = "rung_" + std::to_string(k);
    st.rungs[size_t(k)].status = "pending";
    st.rungs[size_t(k)].exit_code = -1;
  }
  auto write_study = [&] {
    bd::report::analyse_study(st);
    write_file_atomically(a.out + "/study.csv", bd::report::study_csv(st));
    write_file_atomically(a.out + "/study.json", bd::report::study_json(st));
    const auto spec = bd::report::study_plot_spec(st);
    if (!spec.curves.empty()) bd::render::write_plot_png(a.out + "/images/convergence.png", spec);
  };

  const bool refine_dx = fluid && (a.ladder == "dx" || a.ladder == "all");
  const bool refine_dt = grains && (a.ladder == "dem_dt" || a.ladder == "all");
  double dx0 = 0, dt0 = 0;
  for (int k = 0; k < a.rungs; ++k) {
    auto& rung = st.rungs[size_t(k)];
    std::vector<std::string> sets = base;
    const double f = std::pow(a.ratio, -k);
    if (k > 0 && refine_dx) sets.push_back("numerics.dx=" + num(dx0 * f));
    if (k > 0 && refine_dt) sets.push_back("numerics.dem_dt=" + num(dt0 * f));
    std::vector<bd::InputIssue> issues;
    collect_scene_issues(scene_path, sets, cat, issues);
    if (!issues.empty()) {
      rung.exit_code = bad_input;
      rung.status = "bad_input";
      for (const auto& i : issues) rung.error += (rung.error.empty() ? "" : "; ") + i.str();
      bd::log::error(rung.folder, ": ", rung.error);
      continue;
    }
    bd::log::info("study: rung ", k, " of ", a.rungs - 1, sets.size() > base.size() ? ": " + sets.back() : std::string(": scene resolution"));
    // One member per grain seed (rung_<k>/ itself with one seed, rung_<k>/seed_<s>/ with more);
    // the rung's values are the members' means, its cost the mean member wall time.
    std::vector<bd::io::Scalars> member_values;
    double wall_sum = 0;
    if (a.seeds > 1) fs::create_directories(a.out + "/" + rung.folder);
    for (int j = 0; j < a.seeds; ++j) {
      std::vector<std::string> msets = sets;
      std::string folder = a.out + "/" + rung.folder;
      if (a.seeds > 1) {
        msets.push_back("grains.seed=" + std::to_string(seed0 + j));
        folder += "/seed_" + std::to_string(seed0 + j);
      }
      MemberOutcome o;
      try {
        o = run_member(a.s, scene_path, msets, cat, folder);
      } catch (const bd::Interrupted&) {
        rung.status = "interrupted";
        rung.exit_code = interrupted;
        write_study();
        std::fprintf(stderr, "interrupted: rung %d has no result; the study of the finished rungs is in %s\n", k, a.out.c_str());
        throw ExitCode{interrupted};
      }
      if (j == 0 || !(o.exit_code == 0 || o.exit_code == 1)) {
        rung.exit_code = o.exit_code;
        rung.status = o.status;
        rung.error = a.seeds > 1 && !o.error.empty() ? "seed " + std::to_string(seed0 + j) + ": " + o.error : o.error;
      }
      if (j == 0) {
        rung.dx_m = o.resolution.get("dx_m", 0);
        rung.dt_dem_s = o.resolution.get("dt_dem_s", 0);
      }
      wall_sum += o.timings.get("total_s", o.wall_s);
      if (!(o.exit_code == 0 || o.exit_code == 1)) break;  // a failed member fails the rung
      bd::io::Scalars v;
      for (const auto& key : bd::report::study_scalar_keys())
        if (const auto* x = o.summary.find(key)) v.set(x->key, x->value, x->unit, x->note);
      for (const auto& p : o.probes)
        if (!p.values.empty()) v.set("probe_" + p.name + "_final", p.values.back(), p.unit);
      member_values.push_back(std::move(v));
    }
    rung.members = static_cast<int>(member_values.size());
    rung.wall_s = wall_sum / std::max(1, rung.members);
    if (rung.finished() && !member_values.empty()) {
      for (const auto& x : member_values.front().items) {
        std::vector<double> xs;
        for (const auto& v : member_values)
          if (v.has(x.key)) xs.push_back(v.get(x.key, 0.0));
        if (xs.size() != member_values.size()) continue;  // a quantity every member has
        double mean = 0, sem = 0;
        bd::report::mean_sem(xs, mean, sem);
        rung.values.set(x.key, mean, x.unit, x.note);
        if (xs.size() >= 2) rung.sem.set(x.key, sem, x.unit, "standard error of the mean over the seeds");
      }
    }
    if (k == 0) {
      if (!rung.finished()) {
        write_study();
        std::fprintf(stderr, "study: rung 0 (the scene's own resolution) failed; no finer rung can be derived\n");
        throw ExitCode{numerical};
      }
      dx0 = rung.dx_m;
      dt0 = rung.dt_dem_s;
    }
    // The ladder step relative to rung 0, from what the rung really used.
    const double hx = dx0 > 0 && rung.dx_m > 0 ? rung.dx_m / dx0 : NAN;
    const double ht = dt0 > 0 && rung.dt_dem_s > 0 ? rung.dt_dem_s / dt0 : NAN;
    rung.h = refine_dx && std::isfinite(hx) ? hx : std::isfinite(ht) ? ht : f;
    write_study();
  }
  write_study();
  int rc = ok;
  for (const auto& r : st.rungs)
    if (!r.finished()) rc = r.exit_code == bad_input ? (rc == ok ? bad_input : rc) : numerical;
  std::printf("study convergence (%s ladder, ratio %.4g, %d rungs): %s/study.csv, study.json, images/convergence.png\n",
              a.ladder.c_str(), a.ratio, a.rungs, a.out.c_str());
  for (const auto& q : st.quantities) {
    const auto& R = q.richardson;
    std::printf("  %-26s finest %-12.6g", q.key.c_str(), q.value.empty() ? NAN : q.value.back());
    if (!q.sem.empty() && std::isfinite(q.sem.back())) std::printf(" (standard error %.3g)", q.sem.back());
    if (R.valid && std::isfinite(R.order)) std::printf(" Richardson %-12.6g order %.3g", R.estimate, R.order);
    else if (R.valid) std::printf(" (%s)", R.note.c_str());  // no order to print
    else std::printf(" no Richardson estimate (%s)", R.note.c_str());
    std::printf("\n");
  }
  if (rc != ok) throw ExitCode{rc};
}

}  // namespace

void add_study(CLI::App& app) {
  auto* study = app.add_subcommand("study", "Studies of the solver on a case");
  study->require_subcommand(1);
  auto a = std::make_shared<StudyArgs>();
  auto* c = study->add_subcommand("convergence", "Error against cost over a ladder of resolutions (dx, DEM step, or both)");
  c->add_option("TARGET", a->target, "Scene file (TOML) or catalog id (run on --case, default the standard case)")->required();
  c->add_option("--case", a->scene_case, "Load-case scene for a catalog id (default: catalogs/cases/standard.toml)");
  c->add_option("--out", a->out, "Study folder: rung_<k>/ result folders, study.csv, study.json, images/convergence.png")->required();
  c->add_option("--ladder", a->ladder, "What to refine: dx | dem_dt | all (default all)")->check(CLI::IsMember({"dx", "dem_dt", "all"}));
  c->add_option("--rungs", a->rungs, "Number of rungs including the scene's own resolution (default 3)")->check(CLI::Range(2, 8));
  c->add_option("--ratio", a->ratio, "Refinement ratio between rungs (default sqrt 2)")->check(CLI::Range(1.05, 4.0));
  c->add_option("--seeds", a->seeds,
                "Grain seeds per rung (default 1): each rung is the mean of runs at seeds s0..s0+N-1, "
                "with its standard error; differences within twice their standard error are not resolved")
      ->check(CLI::Range(1, 32));
  add_run_options(c, a->s);
  c->callback([a] { execute(*a); });
}

}  // namespace bdapp
#endif
