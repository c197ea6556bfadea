#include "report/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "render/render.hpp"

namespace bd::report {

std::string fmt_number(double v, int sig) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  const double a = std::abs(v);
  if (a == 0) return "0";
  if (a >= 1e6 || a < 1e-3) {
    std::snprintf(b, sizeof b, "%.*e", sig - 1, v);
    return b;
  }
  const int digits = int(std::floor(std::log10(a))) + 1;
  const int dec = std::max(0, sig - digits);
  std::snprintf(b, sizeof b, "%.*f", dec, v);
  return b;
}

std::pair<std::string, std::string> fmt_quantity(double v, const std::string& unit, int sig) {
  if (unit == "N") return {fmt_number(v / 1e3, sig), "kN"};
  if (unit == "N/m") return {fmt_number(v / 1e3, sig), "kN/m"};
  if (unit == "J") return {fmt_number(v / 1e3, sig), "kJ"};
  if (unit == "Pa" && std::abs(v) >= 1e8) return {fmt_number(v / 1e9, sig), "GPa"};
  if (unit == "Pa" && std::abs(v) >= 1e5) return {fmt_number(v / 1e6, sig), "MPa"};
  if (unit == "1") return {fmt_number(v, sig), "-"};
  return {fmt_number(v, sig), unit};
}

namespace {

std::string nice_key(const std::string& k) {
  std::string s = k;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

/// A quantity | value | unit | note table of a Scalars list.
Table scalars_table(const std::string& id, const std::string& title, const io::Scalars& s) {
  Table t{id, title, "", {"quantity", "value", "unit", "meaning"}, {}, ""};
  for (const auto& x : s.items) {
    const auto [v, u] = fmt_quantity(x.value, x.unit);
    t.rows.push_back({x.key, v, u, x.note});
  }
  return t;
}

struct Row {
  std::vector<std::string> keys;  ///< the summary key and its accepted aliases
  const char* name;
  const char* symbol;
  const char* over;  ///< "F_T", "m_T" or "" : what the normalised column divides by
  const char* over_name;
};

// Result rows in report order; keys as written by lib/sim (first) and older aliases.
const std::vector<Row>& result_rows() {
  static const std::vector<Row> rows = {
      {{"peak_force_N"}, "peak force (first peak)", "F_P", "F_T", "F_P / F_T"},
      {{"stationary_force_N"}, "stationary force", "F_S", "F_T", "F_S / F_T"},
      {{"peak_normal_force_N"}, "peak force normal to the barrier", "F_n,max", "F_T", "/ F_T"},
      {{"stationary_normal_force_N"}, "stationary force normal to the barrier", "F_n,S", "F_T", "/ F_T"},
      {{"max_smoothed_force_N"}, "largest smoothed force (design load where above F_P)", "F_max", "F_T", "F_max / F_T"},
      {{"max_raw_force_N"}, "largest unsmoothed force", "F_raw,max", "F_T", "/ F_T"},
      {{"first_contact_s", "t_first_contact_s"}, "first grain contact", "t_0", "", ""},
      {{"t_S_s"}, "delay of the peak after first contact", "t_S", "", ""},
      {{"t_H_s"}, "burst duration at half height", "t_H", "", ""},
      {{"impulse_axial_N_s"}, "impulse on the barrier (axial)", "J_x", "", ""},
      {{"retained_mass_kg"}, "retained mass (upstream of the barrier)", "m_ret", "m_T", "/ m_T"},
      {{"passed_mass_kg"}, "mass passed", "m_pass", "m_T", "/ m_T"},
      {{"deposit_distance_m", "final_distance_m"}, "final distance of the debris centre of mass", "D", "", ""},
      {{"rim_energy_peak_J"}, "peak stretching energy of the rim band", "E_rim", "", ""},
      {{"max_membrane_force_net_N_m"}, "largest membrane force per width, net", "n_net", "", ""},
      {{"max_membrane_force_rim_N_m"}, "largest membrane force per width, rim band", "n_rim", "", ""},
      {{"rim_band_force_N", "max_rim_force_N"}, "rim band force", "N_rim", "", ""},
      {{"support_reaction_max_node_N"}, "largest support reaction at one anchor node", "R_max", "", ""},
      {{"support_reaction_total_N"}, "total support reaction", "R_tot", "F_T", "/ F_T"},
      {{"support_reaction_x_N"}, "support reaction along the axis", "R_x", "F_T", "/ F_T"},
      {{"max_deflection_m"}, "largest barrier displacement", "w_max", "", ""},
  };
  return rows;
}

std::string in_band(double a, double lo, double hi) {
  if (!std::isfinite(a)) return "n/a";
  if (a < lo) return "below the band";
  if (a > hi) return "above the band";
  return "inside the band";
}

}  // namespace

ReportModel build_model(const io::Result& r, const std::string& dir) {
  ReportModel m;
  const auto& U = r.summary;
  const std::string id = r.meta.label("catalog_id");
  const bool has_barrier = r.barrier.n_nodes() > 0 || !r.meta.catalog.items.empty();
  m.title = has_barrier ? "Flexible barrier design check" + (id.empty() ? std::string() : ": " + id)
                        : std::string("Simulation report");
  m.subtitle = "Coupled LBM-DEM-FEM impact simulation after Leonardi et al. (2016)";
  if (!r.meta.label("quality").empty()) m.subtitle += ", quality " + r.meta.label("quality");
  if (!r.meta.label("title").empty()) m.subtitle = r.meta.label("title") + " - " + m.subtitle;
  m.synthetic = r.meta.synthetic;
  m.version = r.meta.version;
  m.created_utc = r.meta.created_utc;
  m.scene_name = r.meta.scene_name;
  m.scene_text = r.meta.scene_text;
  m.verdict = r.verdict.empty() ? "-" : r.verdict;
  const double un = U.get("utilisation_net", NAN), ur = U.get("utilisation_rim", NAN), u = U.get("utilisation", NAN);
  if (std::isfinite(u)) {
    const char* where = std::isfinite(un) && std::isfinite(ur) ? (un >= ur ? "net" : "rim cable") : "barrier";
    m.verdict_text = "Largest utilisation " + fmt_number(u, 3) + " (" + where + ") " + (u <= 1.0 ? "<= 1" : "> 1") +
                     ": the barrier " + (u <= 1.0 ? "holds" : "does not hold") + " the standard load case.";
  } else {
    m.verdict_text = "No verdict: the result holds no utilisation.";
  }
  // A run cut off before the load settled (end-time cap or --end-time) has no stationary force:
  // say so next to the verdict, which then rests on the peak and the demand seen so far.
  if (U.has("settled") && U.get("settled", 1) == 0 && U.has("simulated_time_s"))
    m.verdict_text += " The run ended at t = " + fmt_number(U.get("simulated_time_s", NAN), 3) +
                      " s before the load settled: F_S is the mean of its last part, not a stationary value.";
  if (m.synthetic) m.verdict_text = "SYNTHETIC DATA, not a simulation. " + m.verdict_text;

  const double FT = r.meta.load_case.get_any({"static_load_FT_N", "F_T_N"}, U.get_any({"static_load_FT_N", "F_T_N"}, NAN));
  const double mT = r.meta.load_case.get_any({"total_mass_kg", "debris_mass_kg"}, U.get("total_mass_kg", NAN));
  Table res{"results", "Results", "Forces are the grain-barrier contact forces; normalised by F_T = m_T g sin(15 deg) (paper Eq. 5.1).",
            {"quantity", "symbol", "value", "unit", "normalised"}, {}, ""};
  for (const auto& row : result_rows()) {
    const io::Scalar* s = U.find_any(row.keys);
    if (!s) continue;
    const auto [v, unit] = fmt_quantity(s->value, s->unit);
    std::string norm;
    const double d = std::string(row.over) == "F_T" ? FT : std::string(row.over) == "m_T" ? mT : NAN;
    if (std::isfinite(d) && d > 0) norm = row.over_name + std::string(" = ") + fmt_number(s->value / d, 3);
    res.rows.push_back({row.name, row.symbol, v, unit, norm});
  }
  res.note = "F_P, F_S, t_S, t_H from the smoothing spline of F(t); definitions below.";

  Table cat = scalars_table("barrier", "Barrier: catalog entry and equivalent shell", r.meta.catalog);
  cat.intro = "Catalog entry " + (id.empty() ? std::string("(none)") : id) +
              (r.meta.label("catalog_name").empty() ? "" : " - " + r.meta.label("catalog_name")) +
              ". The cable net is replaced by a shell of equal membrane stiffness per width, "
              "pi E_c r_c^2 / s = h_s E_s (paper Eq. 4.2).";
  Table load = scalars_table("load_case", "Load case", r.meta.load_case);
  load.intro = has_barrier ? "Impact load case (the standard case is SPEC Sec. 3, after the paper's Sec. 4: dam-break "
                             "release of a Bingham fluid and grain mixture in a half-pipe channel onto the barrier)."
                           : "Load case as given by the scene.";

  // Analytic comparison.
  Table ana{"analytic", "Comparison with analytic estimates",
            "Hydrodynamic F = alpha rho v^2 h w with v and h from the upstream gauge; alpha_sim = F_P / (rho v^2 h w). "
            "Hydrostatic F = k rho g h^2 w / 2 of the final deposit.",
            {"quantity", "value", "unit", "comment"}, {}, ""};
  const double a = U.get("alpha_sim", NAN);
  for (const char* k : {"gauge_velocity_m_s", "gauge_depth_m", "gauge_width_m", "bulk_density_kg_m3",
                        "hydrodynamic_force_alpha_10_N", "hydrodynamic_force_alpha_15_N", "hydrodynamic_force_alpha_20_N",
                        "alpha_sim", "deposit_depth_m", "hydrostatic_force_N"})
    if (const io::Scalar* s = U.find(k)) {
      const auto [v, unit] = fmt_quantity(s->value, s->unit);
      ana.rows.push_back({nice_key(k), v, unit, s->note});
    }
  if (U.has("hydrostatic_force_N") && U.has("stationary_force_N"))
    ana.rows.push_back({"F_S / hydrostatic estimate", fmt_number(U.get("stationary_force_N", 0) / U.get("hydrostatic_force_N", 1), 3),
                        "-", "1 would mean the settled load is purely hydrostatic (k = 1)"});
  Table bands{"alpha_bands", "alpha_sim against published bands", "", {"source", "alpha", "use", "alpha_sim"}, {}, ""};
  bands.rows.push_back({"Bugnion et al. 2012 (field measurements)", "0.4 - 0.8", "field", in_band(a, 0.4, 0.8)});
  bands.rows.push_back({"Ng et al. 2017", "about 1", "flume tests", std::isfinite(a) ? "ratio " + fmt_number(a / 1.0, 3) : "n/a"});
  bands.rows.push_back({"Hong Kong GEO", "1.5", "rigid-barrier design", std::isfinite(a) ? "ratio " + fmt_number(a / 1.5, 3) : "n/a"});
  bands.rows.push_back({"Kwan & Cheung 2012", "2.0", "flexible-barrier design", std::isfinite(a) ? "ratio " + fmt_number(a / 2.0, 3) : "n/a"});
  bands.note = "Ratio = alpha_sim / alpha of the source; below 1 the design value is conservative for this case.";

  Table ut{"utilisation", "Utilisation and verdict", "Utilisation = demand / capacity; PASS when every utilisation <= 1.",
           {"member", "demand", "capacity", "unit", "utilisation"}, {}, ""};
  const double cn = r.meta.catalog.get("net_capacity_N_m", NAN), cr = r.meta.catalog.get("rim_capacity_N", NAN);
  if (U.has("utilisation_net"))
    ut.rows.push_back({"net (membrane force per width)", fmt_number(U.get("max_membrane_force_net_N_m", NAN) / 1e3),
                       fmt_number(cn / 1e3), "kN/m", fmt_number(un, 3)});
  if (U.has("utilisation_rim"))
    ut.rows.push_back({"rim cable (rim band force)", fmt_number(U.get_any({"rim_band_force_N", "max_rim_force_N"}, NAN) / 1e3), fmt_number(cr / 1e3),
                       "kN", fmt_number(ur, 3)});
  ut.rows.push_back({"verdict", "", "", "", m.verdict});
  ut.note = "Net capacity = cable breaking load / spacing / partial factor; rim capacity = rim breaking load / partial "
            "factor (catalog values).";

  Table resn = scalars_table("resolution", "Solver resolution", r.meta.resolution);
  for (const auto& t : r.meta.labels)
    if (t.key != "catalog_id" && t.key != "catalog_name" && t.key != "title") resn.rows.push_back({t.key, t.value, "", ""});
  Table cons = scalars_table("conservation", "Conservation and accuracy checks", r.meta.conservation);
  Table tim = scalars_table("timings", "Run time by module", r.meta.timings);

  // Summary scalars not shown in another table, so that nothing the solver reported is hidden.
  Table other{"other", "Other results", "", {"quantity", "value", "unit", "meaning"}, {}, ""};
  std::vector<std::string> shown = {"alpha_sim", "gauge_velocity_m_s", "gauge_depth_m", "gauge_width_m", "bulk_density_kg_m3",
                                    "hydrodynamic_force_alpha_10_N", "hydrodynamic_force_alpha_15_N",
                                    "hydrodynamic_force_alpha_20_N", "deposit_depth_m", "hydrostatic_force_N",
                                    "utilisation", "utilisation_net", "utilisation_rim", "peak_force_over_FT",
                                    "stationary_force_over_FT"};
  for (const auto& row : result_rows()) shown.insert(shown.end(), row.keys.begin(), row.keys.end());
  for (const auto& x : U.items)
    if (std::find(shown.begin(), shown.end(), x.key) == shown.end()) {
      const auto [v, unit] = fmt_quantity(x.value, x.unit);
      other.rows.push_back({x.key, v, unit, x.note});
    }
  const bool has_util = U.has("utilisation") || U.has("utilisation_net") || U.has("utilisation_rim");
  const bool has_analytic = U.has("alpha_sim");
  for (Table* t : {&res, &ut, &cat, &load, &ana, &bands, &other, &resn, &cons, &tim}) {
    if (t == &ut && !has_util) continue;
    if ((t == &ana || t == &bands) && !has_analytic) continue;
    if (t->rows.empty()) continue;
    m.tables.push_back(*t);
  }

  m.definitions = {
      {"F(t)", "force of the grains on the barrier: the sum of the grain-shell contact forces, along the channel axis "
               "and normal to the deformed surface."},
      {"F_P", "peak force: the first peak of the smoothing spline of F(t)."},
      {"t_S", "delay of the peak F_P after the first grain-barrier contact."},
      {"F_S", "stationary force: mean of F(t) over the settled tail of the run."},
      {"t_H", "burst duration: width of the initial burst above F_S at half height, F_S + (F_P - F_S)/2; 0 when "
              "F_P <= F_S (no burst)."},
      {"F_max", "largest value of the smoothing spline of F(t). Where it exceeds F_P the force rose past its "
                "first peak, and F_max, not F_P, is the load to design for."},
      {"F_T", "reference force m_T g sin(theta), m_T the total debris mass (paper Eq. 5.1)."},
      {"phi", "grain content V_g / (V_g + V_f) (paper Eq. 5.2)."},
      {"alpha_sim", "F_P / (rho v^2 h w), the dynamic coefficient the simulation implies."},
  };

  const std::string img = dir + "/images/";
  for (const auto& im : render::planned_images(r)) {
    if (im.file == "force_time.png" || im.file == "rim_energy.png") {
      m.plots.push_back(im.file == "force_time.png" ? render::force_plot_spec(r) : render::rim_energy_plot_spec(r));
      m.figures.push_back({"images/" + im.file, im.caption, int(m.plots.size()) - 1});
    } else if (std::filesystem::exists(img + im.file)) {
      m.figures.push_back({"images/" + im.file, im.caption, -1});
    }
  }

  m.limits = {
      "The fluid passes through the barrier: there is no fluid-shell coupling (as in the paper); only grains load the net.",
      "The cable net is an equivalent isotropic shell (Eq. 4.2): single cables, rings, brakes and energy dissipators are "
      "not modelled, and the membrane force per width stands for the cable force.",
      "Grains are spheres with Hertz contact; the air is not simulated; the fluid is a Bingham plastic.",
      "The result is one load case at one resolution; check its sensitivity with `barrierdesign study convergence`.",
      "The capacities come from the catalog; shipped strengths are illustrative unless a source is named. The verdict "
      "does not replace the checks required by the applicable design code.",
  };
  const double mass_scale = r.meta.resolution.get("barrier_mass_scale", 1.0);
  if (mass_scale > 1.0)
    m.limits.push_back("The barrier's node masses were scaled by " + fmt_number(mass_scale, 3) +
                       " for inertia only (numerics.barrier_mass_scale; the net's weight is physical): the net answers "
                       "the impact more slowly than the real one would; docs/quality.md gives the measured effect on the loads.");
  // What the quality preset's resolution is known to cost in accuracy on the standard load case
  // (docs/quality.md, "Quality presets": settled 20 s ladders, three grain seeds per lattice).
  const std::string quality = r.meta.label("quality");
  if (quality == "draft")
    m.limits.push_back(
        "Draft quality (lattice 0.19 m for the standard channel): on the standard load case the stationary force "
        "read 10 +/- 4.5 % below a lattice twice as fine (rigid barrier, three grain seeds, 20 s) and 4.6 +/- 3.3 % "
        "above standard quality on the paper net; the largest smoothed force agreed within about 4 %, the deposit "
        "held behind the barrier was 20 % lighter. No lattice tested gives a converged stationary force "
        "(docs/quality.md).");
  else if (quality == "standard")
    m.limits.push_back(
        "Standard quality: on the standard load case a lattice close to standard (0.135 m) read the stationary "
        "force 14 +/- 4 % below a lattice of 0.095 m (rigid barrier, three grain seeds, 20 s), the retained deposit "
        "7 % lighter; the largest smoothed force agreed within about 4 %. No lattice tested gives a converged "
        "stationary force (docs/quality.md).");
  else if (quality == "fine")
    m.limits.push_back(
        "Fine quality: no finer lattice has been run to the settled state; between neighbouring lattices of the "
        "ladders run so far the stationary force changed by up to 17 % (docs/quality.md).");
  return m;
}

ReportModel build_compare_model(const std::vector<const io::Result*>& results, const std::vector<std::string>& labels) {
  ReportModel m;
  m.title = "Barrier comparison";
  m.subtitle = "Standard impact load case on " + std::to_string(results.size()) + " catalog entries";
  m.version = results.empty() ? "" : results[0]->meta.version;
  std::vector<size_t> order(results.size());
  std::iota(order.begin(), order.end(), size_t(0));
  auto util = [&](size_t i) {
    const double u = results[i]->summary.get("utilisation", NAN);
    return std::isfinite(u) ? u : 1e300;
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return util(a) < util(b); });
  Table t{"ranking", "Ranked summary", "Ranked by largest utilisation, smallest first (most reserve).",
          {"rank", "entry", "verdict", "utilisation", "F_P [kN]", "F_P/F_T", "F_S [kN]", "t_S [s]", "t_H [s]", "E_rim [kJ]",
           "w_max [m]"},
          {}, ""};
  bool all_pass = !results.empty();
  for (size_t k = 0; k < order.size(); ++k) {
    const auto& r = *results[order[k]];
    const auto& U = r.summary;
    m.synthetic = m.synthetic || r.meta.synthetic;
    all_pass = all_pass && r.verdict == "PASS";
    t.rows.push_back({std::to_string(k + 1), order[k] < labels.size() ? labels[order[k]] : r.meta.label("catalog_id"),
                      r.verdict.empty() ? "-" : r.verdict, fmt_number(U.get("utilisation", NAN), 3),
                      fmt_number(U.get("peak_force_N", NAN) / 1e3), fmt_number(U.get("peak_force_over_FT", NAN), 3),
                      fmt_number(U.get("stationary_force_N", NAN) / 1e3), fmt_number(U.get("t_S_s", NAN), 3),
                      fmt_number(U.get("t_H_s", NAN), 3), fmt_number(U.get("rim_energy_peak_J", NAN) / 1e3),
                      fmt_number(U.get("max_deflection_m", NAN), 3)});
  }
  size_t n_pass = 0;
  for (const auto* r : results) n_pass += r->verdict == "PASS";
  m.verdict = results.empty() ? "-" : all_pass ? "PASS (all entries)" : std::to_string(n_pass) + " of " + std::to_string(results.size()) + " pass";
  m.verdict_text = t.rows.empty() ? "No results." : "Most reserve: " + t.rows[0][1] + " (utilisation " + t.rows[0][3] + ").";
  if (m.synthetic) m.verdict_text = "SYNTHETIC DATA, not a simulation. " + m.verdict_text;
  m.tables = {t};
  std::vector<std::string> sorted_labels;
  for (size_t i = 0; i < results.size(); ++i) sorted_labels.push_back(i < labels.size() ? labels[i] : results[i]->meta.label("catalog_id"));
  m.plots = {render::compare_plot_spec(results, sorted_labels)};
  m.figures = {{"images/compare_forces.png", "Smoothing splines of the grain force on each barrier.", 0}};
  m.definitions = {{"F_P, F_S, t_S, t_H", "as in the single-entry report (SPEC Sec. 3)."},
                   {"utilisation", "largest demand / capacity over net and rim cable."}};
  m.limits = {"Each entry is one run of the same load case; see each entry's report for its model limits."};
  return m;
}

}  // namespace bd::report
