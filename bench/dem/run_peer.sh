#!/bin/sh
# DEM against LIGGGHTS on the same inputs, in the same run (shared/peers/dem: chute and dense
# pile, 1300 spheres, Hertz + tangential history, E = 1e8 Pa, nu = 0.3, e = 0.88, mu = 0.5,
# dt = 1e-4 s, skin 0.1 m). For each case and each repeat, runs LIGGGHTS on 1 rank and on 2
# MPI ranks and `barrierdesign bench dem` on 1 and 2 threads, interleaved so that load drift on
# a shared machine hits both codes alike; prints medians and the ratio ours / LIGGGHTS.
#
# usage: sh bench/dem/run_peer.sh [STEPS] [REPEATS]
#   env: BD_BIN   barrierdesign executable (default: <repo>/build/app/barrierdesign)
#        PEER_DIR peer inputs (default: <repo>/../shared/peers/dem)
#        INTEGRATORS "gear verlet" (default both)
#        OMP_WAIT_POLICY passed to ours (on a loaded machine "passive" avoids spinning threads;
#        mpirun --oversubscribe likewise makes the LIGGGHTS ranks yield when idle)
set -e
REPO=$(cd "$(dirname "$0")/../.." && pwd)
STEPS=${1:-20000}
REPEATS=${2:-3}
BD_BIN=${BD_BIN:-$REPO/build/app/barrierdesign}
PEER_DIR=${PEER_DIR:-$REPO/../shared/peers/dem}
INTEGRATORS=${INTEGRATORS:-"gear verlet"}
# Debian 12: installing liggghts removes libvtk9-dev (its python3-paraview conflicts with
# python3-vtk9), so build barrierdesign first; afterwards `apt-get remove python3-paraview
# liggghts && apt-get install libvtk9-dev` restores the build dependencies.
command -v liggghts >/dev/null || { echo "liggghts not found (apt-get install liggghts; note: it removes libvtk9-dev)"; exit 2; }
[ -x "$BD_BIN" ] || { echo "barrierdesign not found at $BD_BIN (set BD_BIN)"; exit 2; }
[ -f "$PEER_DIR/chute.in" ] || { echo "peer inputs not found in $PEER_DIR (set PEER_DIR)"; exit 2; }
PEER_DIR=$(cd "$PEER_DIR" && pwd)  # absolute: the runs below happen in a scratch folder
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cp "$PEER_DIR"/* "$WORK"/
cd "$WORK"
[ -f pile_settled.data ] || { echo "pile_settled.data missing in $PEER_DIR"; exit 2; }
OUT="$WORK/results.txt"
: > "$OUT"
for rep in $(seq 1 "$REPEATS"); do
  for case in chute pile; do
    if [ "$case" = chute ]; then IN=chute.in; GRID="-var py 2"; else IN=pile_run.in; GRID="-var px 2"; fi
    # one-rank / one-thread runs also record the process CPU time (user + sys, set-up included):
    # on a loaded machine it measures the work done, independent of the CPU share received
    /usr/bin/time -f "%U %S" -o cpu.txt liggghts -in $IN -var nsteps "$STEPS" -log lig1.log > /dev/null 2>&1
    t=$(grep "Loop time" lig1.log | awk '{print $4}'); echo "$case liggghts 1 $t" >> "$OUT"
    echo "$case liggghts cpu1 $(awk '{print $1 + $2}' cpu.txt)" >> "$OUT"
    # Our JSON goes to a file and is read after the run: a reader started beside the run (a
    # pipe into python3) took the second core during the timed loop and cost the two-thread
    # runs 16-19 % (measured 22 Dec: 1.06-1.09 s piped against 0.91 s to a file, chute, Gear).
    for integ in $INTEGRATORS; do
      /usr/bin/time -f "%U %S" -o cpu.txt "$BD_BIN" bench dem --case $case --integrator $integ --threads 1 --steps "$STEPS" --repeats 1 --peer-dir "$PEER_DIR" --json > ours.json 2>/dev/null
      python3 -c "import json; r=json.load(open('ours.json'))['results'][0]; print('$case ours-$integ 1', r['wall_s_median'])" >> "$OUT"
      echo "$case ours-$integ cpu1 $(awk '{print $1 + $2}' cpu.txt)" >> "$OUT"
    done
    mpirun --allow-run-as-root --oversubscribe -np 2 liggghts -in $IN $GRID -var nsteps "$STEPS" -log lig2.log > /dev/null 2>&1
    t=$(grep "Loop time" lig2.log | awk '{print $4}'); echo "$case liggghts 2 $t" >> "$OUT"
    for integ in $INTEGRATORS; do
      "$BD_BIN" bench dem --case $case --integrator $integ --threads 2 --steps "$STEPS" --repeats 1 --peer-dir "$PEER_DIR" --json > ours.json 2>/dev/null
      python3 -c "import json; r=json.load(open('ours.json'))['results'][0]; print('$case ours-$integ 2', r['wall_s_median'])" >> "$OUT"
    done
  done
done
python3 - "$OUT" "$STEPS" <<'PY'
import sys, statistics, collections
rows = collections.defaultdict(list)
cpu = collections.defaultdict(list)
for line in open(sys.argv[1]):
    case, code, thr, t = line.split()
    if thr == "cpu1":
        cpu[(case, code)].append(float(t))
        continue
    rows[(case, code, int(thr))].append(float(t))
steps = int(sys.argv[2]); n = 1300
print(f"DEM peer benchmark: 1300 spheres, {steps} steps, dt 1e-4 s; medians of {len(next(iter(rows.values())))} interleaved repeats")
print(f"{'case':6} {'code':13} {'thr':>3} {'wall_s':>8} {'particle-st/s':>14} {'ours/LIGGGHTS':>14} {'vs LIGGGHTS 1':>14}")
for case in ("chute", "pile"):
    lig1 = statistics.median(rows[(case, "liggghts", 1)])
    for thr in (1, 2):
        lig = statistics.median(rows[(case, "liggghts", thr)])
        for (c, code, t), v in sorted(rows.items()):
            if c != case or t != thr: continue
            w = statistics.median(v)
            ratio = lig / w
            print(f"{case:6} {code:13} {thr:3d} {w:8.3f} {n*steps/w:14.3e} {ratio:14.2f} {lig1/w:14.2f}")
print(f"\none thread / one rank by process CPU time (user + sys, set-up included):")
print(f"{'case':6} {'code':13} {'cpu_s':>8} {'particle-st/cpu-s':>18} {'ours/LIGGGHTS':>14}")
for case in ("chute", "pile"):
    ref = statistics.median(cpu[(case, "liggghts")])
    for (c, code), v in sorted(cpu.items()):
        if c != case: continue
        w = statistics.median(v)
        print(f"{case:6} {code:13} {w:8.3f} {n*steps/w:18.3e} {ref / w:14.2f}")
print("ours/LIGGGHTS = LIGGGHTS wall / our wall at the same thread (rank) count; "
      "'vs LIGGGHTS 1' compares with LIGGGHTS on one rank (target >= 1.0 on 1, >= 1.7 on 2).")
PY
