// The wet standard case on the paper net at draft quality, as the regression tests of the
// coupled loop build and run it (test_grain_order.cpp, test_concurrent_barrier.cpp).
#pragma once
#include <string>
#include <vector>

#include "scene/catalog.hpp"
#include "scene/load.hpp"
#include "sim/model.hpp"
#include "sim/simulation.hpp"

namespace regtest {

inline const bd::scene::Catalog& catalog() {
  static const bd::scene::Catalog cat = bd::scene::Catalog::load(std::string(BD_SOURCE_DIR) + "/catalogs/barriers.toml");
  return cat;
}

/// The scene with `threads` threads and grain snapshots at `snapshots` (s), plus further `sets`.
inline bd::scene::Scene paper_net_draft(int threads, const std::string& snapshots,
                                        std::vector<std::string> sets = {}) {
  sets.insert(sets.begin(), {"barrier.catalog_id=\"paper-net\"", "numerics.quality=\"draft\"",
                             "numerics.threads=" + std::to_string(threads), "output.snapshots=" + snapshots});
  return bd::scene::load_scene(std::string(BD_SOURCE_DIR) + "/catalogs/cases/standard.toml", sets, &catalog());
}

/// Runs model `m` to `t_end` s without a progress line.
inline bd::io::Result run_to(bd::sim::Model& m, double t_end) {
  bd::sim::RunOptions o;
  o.progress = false;
  o.end_time_s = t_end;
  return bd::sim::run(m, o);
}

}  // namespace regtest
