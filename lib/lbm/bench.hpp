// Throughput drivers for `barrierdesign bench lbm` (benchmarks, not tests). The app file only
// formats the results.
#pragma once
#include <string>
#include <vector>

namespace bd::lbm {

/// One benchmark case result.
struct BenchResult {
  std::string name;           ///< "periodic_box" or "free_surface_bingham_dam_break"
  std::string precision;      ///< "float" or "double"
  std::string streaming;      ///< "aa" (in place, one array) or "two_array" (Solver::streaming)
  int nx = 0, ny = 0, nz = 0; ///< lattice size (cells)
  long long cells_updated_per_step = 0;  ///< cells counted for MLUPS (fluid + interface)
  int threads = 0;
  int steps = 0;              ///< steps per timed repeat
  int repeats = 0;
  double mlups_median = 0;    ///< million cell updates per second, median of the repeats
  double mlups_min = 0, mlups_max = 0;
  double bytes_per_cell = 0;  ///< memory per stored cell (B)
  double bytes_per_update = 0;  ///< populations read + written per cell update (B), either scheme
  double bound_mlups = 0;     ///< triad bandwidth / bytes_per_update
  double fraction_of_bound = 0;
};

struct BenchReport {
  double triad_GB_s = 0;      ///< STREAM-like triad a = b + s c, 24 B per element, median
  int threads = 0;
  std::vector<BenchResult> cases;
};

struct BenchOptions {
  int box_n = 128;            ///< periodic box edge (cells)
  int repeats = 5;
  int steps = 10;
  bool run_double = true;     ///< also time the double-precision box
};

/// STREAM-like triad over arrays much larger than the caches; returns GB/s (median of repeats).
double measure_triad_GB_s(int repeats);
/// Runs the triad, the periodic box (float, optionally double; in-place streaming), the
/// free-surface Bingham dam break (float; two arrays) and the float box again with two arrays
/// (the same lattice in both schemes) with the current OpenMP thread count.
BenchReport run_bench(const BenchOptions& opt);

}  // namespace bd::lbm
