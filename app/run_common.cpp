#include "run_common.hpp"
#ifdef BD_SIM_COUPLED
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "core/log.hpp"
#include "io/text.hpp"
#include "scene/load.hpp"
#include "sim/model.hpp"
#include "sim/simulation.hpp"
#ifdef BD_HAVE_REPORT
#include "report/report.hpp"
#endif

namespace fs = std::filesystem;

namespace bdapp {

void add_run_options(CLI::App* c, RunSettings& s) {
  c->add_option("--quality", s.quality, "Resolution preset: draft | standard | fine")
      ->check(CLI::IsMember({"draft", "standard", "fine"}));
  c->add_option("--threads", s.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
  c->add_option("--set", s.sets, "Override a scene key: key.path=value (repeatable)")->allow_extra_args(false);
  c->add_option("--catalog", s.catalog, "Catalog file (default: the shipped one)");
  c->add_option("--end-time", s.end_time, "Cap on simulated time in s (default: numerics.end_time)");
  c->add_flag("--no-render", s.no_render, "Skip images and report (data files only)");
  c->add_flag("--overwrite", s.overwrite, "Replace an existing result folder");
}

bd::scene::Catalog load_catalog(const RunSettings& s) {
  return bd::scene::Catalog::load(s.catalog.empty() ? default_catalog_path() : s.catalog);
}

std::string standard_case_path() { return bd::scene::catalog_dir(BD_SOURCE_DIR) + "/cases/standard.toml"; }

std::vector<std::string> check_overrides(const std::string& id, const bd::scene::Catalog& cat,
                                         const std::vector<std::string>& sets) {
  if (!cat.find(id))
    throw bd::InputError({bd::InputIssue{cat.source(), "ID", "\"" + id + "\"", "must be one of: " + cat.id_list()}});
  std::vector<std::string> out = sets;
  out.insert(out.begin(), "barrier.catalog_id=\"" + id + "\"");
  return out;
}

std::vector<std::string> with_quality(const RunSettings& s, std::vector<std::string> sets) {
  if (!s.quality.empty()) sets.push_back("numerics.quality=" + s.quality);
  return sets;
}

void collect_scene_issues(const std::string& scene_path, const std::vector<std::string>& sets,
                          const bd::scene::Catalog& cat, std::vector<bd::InputIssue>& issues) {
  std::ifstream in(scene_path);
  if (!in) {
    issues.push_back(bd::InputIssue{scene_path, "(file)", "", "cannot be read"});
    return;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  bd::scene::parse_scene(ss.str(), scene_path, sets, &cat, issues);
}

void check_out_free(const std::string& out, bool overwrite, const std::string& option) {
  if (fs::exists(out) && !overwrite)
    throw bd::InputError({bd::InputIssue{option, option, out, "already exists; choose another folder or pass --overwrite"}});
}

namespace {

// Writes everything into a sibling temporary folder, then renames it to `out`.
void write_atomically(const std::string& out, const bd::io::Result& r, bool render) {
  const fs::path target = fs::absolute(out);
  fs::create_directories(target.parent_path());
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(getpid()));
  fs::remove_all(tmp);
  try {
#ifdef BD_HAVE_REPORT
    bd::report::OutputOptions o;
    o.render = render;
    if (!render) o.formats.clear();
    bd::report::write_all(tmp.string(), r, o);
#else
    (void)render;
    bd::io::write_result_folder(tmp.string(), r);
#endif
  } catch (...) {
    fs::remove_all(tmp);
    throw;
  }
  if (fs::exists(target)) fs::remove_all(target);
  fs::rename(tmp, target);
}

}  // namespace

bd::io::Result run_to_folder(const RunSettings& s, const std::string& scene_path, const std::vector<std::string>& sets,
                             const bd::scene::Catalog& cat, const std::string& out) {
  check_out_free(out, s.overwrite);
  const bd::scene::Scene scene = bd::scene::load_scene(scene_path, sets, &cat);
  int threads = s.threads > 0 ? s.threads : static_cast<int>(scene.numerics.threads);
  if (threads <= 0) threads = omp_get_max_threads();
  bd::sim::Model model = bd::sim::build_model(scene, cat, threads);
  bd::sim::RunOptions ro;
  ro.end_time_s = s.end_time;
  bd::io::Result r = bd::sim::run(model, ro);
  r.meta.scene_text = bd::io::read_text_file(scene_path);
  for (size_t i = 0; i < sets.size(); ++i) r.meta.labels.push_back({"override_" + std::to_string(i + 1), sets[i]});
  write_atomically(out, r, !s.no_render && scene.output.render);
#ifdef BD_HAVE_REPORT
  std::printf("%s", bd::report::end_summary(r, out).c_str());
#else
  std::printf("result written to %s\n", out.c_str());
#endif
  std::fflush(stdout);
  return r;
}

int result_exit_code(const bd::io::Result& r) { return r.verdict == "FAIL" ? verdict_fail : ok; }

MemberOutcome run_member(const RunSettings& s, const std::string& scene_path, const std::vector<std::string>& sets,
                         const bd::scene::Catalog& cat, const std::string& out) {
  MemberOutcome o;
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  try {
    bd::io::Result r = run_to_folder(s, scene_path, sets, cat, out);
    o.exit_code = result_exit_code(r);
    o.status = o.exit_code == ok ? "ok" : "verdict_fail";
    o.verdict = r.verdict;
    o.summary = std::move(r.summary);
    o.resolution = std::move(r.meta.resolution);
    o.timings = std::move(r.meta.timings);
    o.probes = std::move(r.series.probes);
  } catch (const bd::Interrupted&) {
    throw;
  } catch (const bd::InputError& e) {
    // The scene was checked before the first member ran; what is left is found by the model
    // builder (e.g. a lattice the relaxation-time band refuses).
    o.exit_code = bad_input;
    o.status = "bad_input";
    o.error = e.what();
  } catch (const bd::NumericalError& e) {
    o.exit_code = numerical;
    o.status = "numerical_failure";
    o.error = e.what();
  } catch (const std::exception& e) {
    o.exit_code = numerical;
    o.status = "numerical_failure";
    o.error = e.what();
  }
  o.wall_s = wall();
  if (!o.error.empty()) bd::log::error(out, ": ", o.error);
  return o;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial-" + std::to_string(getpid());
  bd::io::write_text_file(tmp, text);
  fs::rename(tmp, path);
}

}  // namespace bdapp
#endif  // BD_SIM_COUPLED
