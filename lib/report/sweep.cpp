#include "report/sweep.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/json.hpp"

namespace bd::report {

const std::vector<std::string>& sweep_scalar_keys() {
  static const std::vector<std::string> k = {"peak_force_N",      "stationary_force_N", "t_S_s",       "t_H_s",
                                             "rim_energy_peak_J", "retained_mass_kg",   "utilisation"};
  return k;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// A varied value as JSON: numbers and booleans as such, a TOML string without its quotes,
// anything else (arrays) as its text.
std::string json_value(const std::string& v) {
  if (v == "true" || v == "false") return v;
  if (!v.empty()) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (end && *end == '\0' && std::isfinite(d)) return json::number(d);
  }
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
    return json::quote(v.substr(1, v.size() - 2));
  return json::quote(v);
}

}  // namespace

std::string sweep_csv(const std::vector<std::string>& vary_keys, const std::vector<SweepRow>& rows) {
  std::string s = "member";
  for (const auto& k : vary_keys) s += "," + csv_cell(k);
  s += ",exit_code,status,verdict";
  for (const auto& k : sweep_scalar_keys()) s += "," + k;
  s += ",wall_s,error\n";
  for (const auto& r : rows) {
    s += csv_cell(r.folder);
    for (const auto& k : vary_keys) {
      std::string v;
      for (const auto& [key, val] : r.values)
        if (key == k) v = val;
      s += "," + csv_cell(v);
    }
    s += "," + (r.exit_code < 0 ? std::string() : std::to_string(r.exit_code)) + "," + r.status + "," + r.verdict;
    for (const auto& k : sweep_scalar_keys()) s += "," + (r.summary.has(k) ? num(r.summary.get(k, NAN)) : std::string());
    s += "," + num(r.wall_s) + "," + csv_cell(r.error) + "\n";
  }
  return s;
}

std::string sweep_json(const std::string& scene, const std::vector<std::pair<std::string, std::vector<std::string>>>& vary,
                       const std::vector<SweepRow>& rows, int exit_code) {
  json::Object o;
  o.str("scene", scene);
  std::vector<std::string> v;
  for (const auto& [key, values] : vary) {
    std::vector<std::string> items;
    for (const auto& x : values) items.push_back(json_value(x));
    json::Object e;
    e.str("key", key).raw("values", json::array(items));
    v.push_back(e.dump());
  }
  o.raw("vary", json::array(v));
  o.integer("exit_code", exit_code);
  std::vector<std::string> members;
  for (const auto& r : rows) {
    json::Object m;
    m.str("folder", r.folder);
    json::Object vals;
    for (const auto& [key, val] : r.values) vals.raw(key, json_value(val));
    m.obj("values", vals);
    m.raw("exit_code", r.exit_code < 0 ? std::string("null") : std::to_string(r.exit_code));
    m.str("status", r.status);
    m.str("verdict", r.verdict);
    for (const auto& k : sweep_scalar_keys()) m.num(k, r.summary.get(k, NAN));
    m.num("wall_s", r.wall_s);
    m.str("error", r.error);
    members.push_back(m.dump());
  }
  // One member per line (the writer indents continuation lines to the member's level).
  std::string arr = "[";
  for (size_t i = 0; i < members.size(); ++i) arr += std::string(i ? ",\n  " : "\n  ") + members[i];
  arr += members.empty() ? "]" : "\n]";
  o.raw("members", arr);
  return o.dump(2) + "\n";
}

}  // namespace bd::report
