// Shell benchmark drivers (used by `barrierdesign bench shell`); not tests, no assertions.
#pragma once
#include <string>
#include <vector>

namespace bd::shell {

/// One benchmark row: the standard half-disk barrier (diameter 8 m, paper net: h = 0.01 m,
/// 0.2 kg/m^2) at one spacing and one modulus, advanced over outer steps of dt_outer_s under a
/// follower pressure ramped from 0 to 2 kPa over 0.05 s (re-applied every outer step, as the
/// coupling re-applies contact forces).
struct BenchRow {
  std::string integrator;              ///< as configured; "auto" rows name the choice in `chosen`
  std::string chosen;
  double E_Pa = 0, spacing_m = 0, dt_outer_s = 0, dt_sub_s = 0;
  int nodes = 0, elements = 0, threads = 0, substeps = 0, outer_steps = 0;
  double seconds_per_outer_step = 0;   ///< median over repeats
  double seconds_per_force_eval = 0;   ///< median internal-force evaluation time
  double seconds_per_tangent = 0;      ///< implicit: analytic tangent assembly, per refresh
  double seconds_per_factor = 0;       ///< implicit: numeric LDL^T factorisation, per refresh
  double seconds_per_solve = 0;        ///< implicit: one forward/back substitution
  double newton_per_step = 0, tangents_per_step = 0;  ///< implicit: iterations and refreshes per step
  double max_displacement_m = 0;       ///< at the end of the measured interval
};

/// Run the benchmark matrix: spacings x {0.05, 50} GPa x {central_difference,
/// generalized_alpha} at dt_outer_s (default: the coupled draft step 1.86 ms), one thread.
/// `quick` shrinks it for tests. Timings are medians of `repeats` runs. `layout`: the half-disk
/// lattice (MeshConfig::half_disk_layout: "coons", the library default and that of the earlier
/// tables, or "hex", the coupled scenes' default); throws bd::InputError otherwise.
std::vector<BenchRow> run_bench(bool quick, int repeats = 3, double dt_outer_s = 1.86e-3,
                                const std::string& layout = "coons");

}  // namespace bd::shell
