#!/usr/bin/env bash
# Fluid throughput on this machine (benchmark, not a test): `barrierdesign bench lbm --json` at
# 1 and 2 OpenMP threads (passive wait policy, for shared machines). Each run measures a
# STREAM-like triad first and reports every case's MLUPS (median of --repeats) against the
# bandwidth bound triad / (2 x 19 x sizeof(real)) B per update, with the streaming scheme of each
# case (in-place AA or two arrays).
# Usage: bench/lbm/run.sh [path/to/barrierdesign] [box edge, default 96] [repeats, default 3]
set -euo pipefail
exe=${1:-build/app/barrierdesign}
n=${2:-96}
rep=${3:-3}
for t in 1 2; do
  echo "== $t thread(s), OMP_WAIT_POLICY=passive, box $n^3, median of $rep"
  OMP_NUM_THREADS=$t OMP_WAIT_POLICY=passive "$exe" bench lbm --size "$n" --repeats "$rep" --json |
    python3 -c '
import json, sys
r = json.load(sys.stdin)
print("triad %.1f GB/s" % r["triad_GB_s"])
for c in r["cases"]:
    print("%-32s %-6s %-9s %4dx%-4dx%-4d %8d cells  %7.2f MLUPS [%.2f, %.2f]  bound %6.1f  %5.1f %%  %4.0f B/cell" % (
        c["name"], c["precision"], c.get("streaming", "two_array"), c["nx"], c["ny"], c["nz"], c["cells_per_step"], c["mlups_median"],
        c["mlups_min"], c["mlups_max"], c["bound_mlups"], 100 * c["fraction_of_bound"], c["bytes_per_cell"]))'
done
