// `barrierdesign sweep SCENE.toml --vary key.path=v1,v2,... [--vary ...] --out DIR`: a parameter
// study (SPEC Sec. 1 job 4). The members are the cartesian product of the --vary lists (the first
// --vary varies slowest); they run one after another, each into a full result folder
// DIR/<key>=<value>[,...]/ written like `run`. DIR/sweep.csv and DIR/sweep.json hold one row per
// member and are rewritten after every member, so a long sweep can be watched.
// Every member's scene is checked before the first one runs (exit 2, nothing written). A member
// that fails numerically is recorded with its error and the sweep goes on.
// Exit: 0 every member finished (PASS or no verdict); 1 every member finished and at least one
// verdict is FAIL; 2 bad input (before anything ran), or a member's model could not be built;
// 3 at least one member failed numerically; 4 interrupted (the finished members are kept).
#include "commands.hpp"
#if defined(BD_SIM_COUPLED) && defined(BD_HAVE_REPORT)
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include "core/log.hpp"
#include "report/sweep.hpp"
#include "run_common.hpp"

namespace fs = std::filesystem;

namespace bdapp {

namespace {

struct Vary {
  std::string key;
  std::vector<std::string> values;
};

// Splits "v1,v2,[a,b],'x,y'" at the commas outside brackets and quotes.
std::vector<std::string> split_values(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (char c : s) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  return out;
}

Vary parse_vary(const std::string& arg) {
  const auto eq = arg.find('=');
  Vary v;
  if (eq == std::string::npos || eq == 0)
    throw bd::InputError({bd::InputIssue{"--vary", "--vary", arg, "must be key.path=v1,v2,..."}});
  v.key = arg.substr(0, eq);
  v.values = split_values(arg.substr(eq + 1));
  for (const auto& x : v.values)
    if (x.empty()) throw bd::InputError({bd::InputIssue{"--vary", v.key, arg.substr(eq + 1), "empty value in the list v1,v2,..."}});
  std::set<std::string> seen;
  for (const auto& x : v.values)
    if (!seen.insert(x).second) throw bd::InputError({bd::InputIssue{"--vary", v.key, x, "is listed twice"}});
  return v;
}

// A value as a folder-name part: quotes dropped, anything but [A-Za-z0-9._+-] replaced by '_'.
std::string folder_part(const std::string& v) {
  std::string s = v;
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) s = s.substr(1, s.size() - 2);
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' || c == '-')) c = '_';
  return s;
}

struct SweepArgs {
  std::string scene, out;
  std::vector<std::string> vary;
  RunSettings s;
};

int sweep_exit(const std::vector<bd::report::SweepRow>& rows) {
  int rc = ok;
  for (const auto& r : rows) {
    if (r.exit_code == numerical) return numerical;
    if (r.exit_code == bad_input) rc = bad_input;
    if (r.exit_code == verdict_fail && rc == ok) rc = verdict_fail;
  }
  return rc;
}

void execute(const SweepArgs& a) {
  std::vector<Vary> vary;
  for (const auto& v : a.vary) vary.push_back(parse_vary(v));
  for (size_t i = 0; i < vary.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (vary[i].key == vary[j].key)
        throw bd::InputError({bd::InputIssue{"--vary", vary[i].key, "", "is varied twice; give all its values in one --vary"}});
  const auto cat = load_catalog(a.s);

  // Members: cartesian product, the first --vary slowest.
  size_t n = 1;
  for (const auto& v : vary) n *= v.values.size();
  std::vector<bd::report::SweepRow> rows(n);
  std::vector<std::vector<std::string>> member_sets(n);
  for (size_t m = 0; m < n; ++m) {
    size_t rest = m, stride = n;
    auto& row = rows[m];
    std::string folder;
    for (const auto& v : vary) {
      stride /= v.values.size();
      const std::string& val = v.values[rest / stride];
      rest %= stride;
      row.values.push_back({v.key, val});
      member_sets[m].push_back(v.key + "=" + val);
      folder += (folder.empty() ? "" : ",") + v.key + "=" + folder_part(val);
    }
    row.folder = folder;
    row.exit_code = -1;
    row.status = "pending";
  }
  std::set<std::string> names;
  for (const auto& r : rows)
    if (!names.insert(r.folder).second)
      throw bd::InputError({bd::InputIssue{"--vary", "--vary", r.folder, "two members would share this folder name; give distinct values"}});

  // Check every member's scene before anything runs (the checks of `validate` and `run`).
  std::vector<bd::InputIssue> issues;
  std::set<std::string> seen;
  // A member's overrides: --set, --quality, then its varied values (so a varied key wins).
  auto overrides = [&](size_t m) {
    std::vector<std::string> sets = with_quality(a.s, a.s.sets);
    sets.insert(sets.end(), member_sets[m].begin(), member_sets[m].end());
    return sets;
  };
  for (size_t m = 0; m < n; ++m) {
    std::vector<bd::InputIssue> mi;
    collect_scene_issues(a.scene, overrides(m), cat, mi);
    for (auto& i : mi)
      if (seen.insert(i.str()).second) issues.push_back(std::move(i));
  }
  if (!issues.empty()) throw bd::InputError(std::move(issues));
  if (fs::exists(a.out) && !fs::is_empty(a.out) && !a.s.overwrite)
    throw bd::InputError({bd::InputIssue{"--out", "--out", a.out, "already exists and is not empty; choose another folder or pass --overwrite"}});
  fs::create_directories(a.out);

  std::vector<std::pair<std::string, std::vector<std::string>>> vary_lists;
  std::vector<std::string> keys;
  for (const auto& v : vary) {
    vary_lists.push_back({v.key, v.values});
    keys.push_back(v.key);
  }
  auto write_tables = [&](int rc) {
    write_file_atomically(a.out + "/sweep.csv", bd::report::sweep_csv(keys, rows));
    write_file_atomically(a.out + "/sweep.json", bd::report::sweep_json(a.scene, vary_lists, rows, rc));
  };
  write_tables(-1);
  for (size_t m = 0; m < n; ++m) {
    bd::log::info("sweep: member ", m + 1, " of ", n, ": ", rows[m].folder);
    MemberOutcome o;
    try {
      o = run_member(a.s, a.scene, overrides(m), cat, a.out + "/" + rows[m].folder);
    } catch (const bd::Interrupted&) {
      rows[m].status = "interrupted";
      rows[m].exit_code = interrupted;
      write_tables(interrupted);
      std::fprintf(stderr, "interrupted: member %s has no result; the %zu finished member(s) are in %s (sweep.csv)\n",
                   rows[m].folder.c_str(), m, a.out.c_str());
      throw ExitCode{interrupted};
    }
    auto& row = rows[m];
    row.exit_code = o.exit_code;
    row.status = o.status;
    row.verdict = o.verdict;
    row.error = o.error;
    row.wall_s = o.wall_s;
    row.summary = std::move(o.summary);
    write_tables(-1);
  }
  const int rc = sweep_exit(rows);
  write_tables(rc);
  std::printf("sweep: %zu member(s), tables in %s/sweep.csv and sweep.json\n", n, a.out.c_str());
  for (const auto& r : rows)
    std::printf("  %-40s %-18s F_P = %.4g N  verdict %s\n", r.folder.c_str(), r.status.c_str(),
                r.summary.get("peak_force_N", NAN), r.verdict.empty() ? "-" : r.verdict.c_str());
  if (rc != ok) throw ExitCode{rc};
}

}  // namespace

void add_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* c = app.add_subcommand("sweep", "Run a scene over the cartesian product of parameter lists (one result folder per member)");
  c->add_option("SCENE", a->scene, "Scene file (TOML)")->required();
  c->add_option("--vary", a->vary, "key.path=v1,v2,... (repeatable; members are the cartesian product)")
      ->required()
      ->allow_extra_args(false);
  c->add_option("--out", a->out, "Sweep folder: one result folder per member, sweep.csv, sweep.json")->required();
  add_run_options(c, a->s);
  c->callback([a] { execute(*a); });
}

}  // namespace bdapp
#endif
