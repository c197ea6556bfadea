#!/usr/bin/env bash
# A/B throughput of two builds on this machine (benchmark, not a test). Shared machines drift by
# up to 2x over minutes, so the two builds are run alternately, round after round, at 1 and 2
# OpenMP threads (passive wait policy), and the table gives every round's median of --repeats and
# the median over the rounds for each build, with the triad of each run. Cases are paired by their
# position in the old build's list (name, precision; the streaming scheme of each side is printed).
# Usage: bench/lbm/ab.sh OLD_EXE NEW_EXE [rounds, default 3] [box edge, default 96] [repeats, default 3]
# THREADS="1 2" (default) picks the thread counts.
set -euo pipefail
old=${1:?old barrierdesign}
new=${2:?new barrierdesign}
rounds=${3:-3}
n=${4:-96}
rep=${5:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
threads=${THREADS:-1 2}
for t in $threads; do
  for r in $(seq "$rounds"); do
    for which in old new; do
      exe=$old; [ "$which" = new ] && exe=$new
      OMP_NUM_THREADS=$t OMP_WAIT_POLICY=passive "$exe" bench lbm --size "$n" --repeats "$rep" --json \
        > "$tmp/$t-$r-$which.json"
    done
  done
done
python3 - "$tmp" "$rounds" $threads <<'PY'
import json, statistics, sys
d, rounds = sys.argv[1], int(sys.argv[2])
for t in [int(x) for x in sys.argv[3:]]:
    runs = {w: [json.load(open(f"{d}/{t}-{r}-{w}.json")) for r in range(1, rounds + 1)] for w in ("old", "new")}
    tri = [x["triad_GB_s"] for w in runs for x in runs[w]]
    print(f"== {t} thread(s), triad {min(tri):.1f}-{max(tri):.1f} GB/s over {2 * rounds} runs")
    names = [(c["name"], c["precision"]) for c in runs["old"][0]["cases"]]
    for i, (nm, pr) in enumerate(names):
        col = {w: [x["cases"][i]["mlups_median"] for x in runs[w]] for w in runs}
        bound = statistics.median([x["cases"][i]["bound_mlups"] for w in runs for x in runs[w]])
        mo, mn = statistics.median(col["old"]), statistics.median(col["new"])
        so = runs["old"][0]["cases"][i].get("streaming", "two_array")
        sn = runs["new"][0]["cases"][i].get("streaming", "two_array")
        print(f"{nm:32s} {pr:6s} {so}->{sn:9s} old {' / '.join(f'{v:.1f}' for v in col['old']):>20s}  "
              f"new {' / '.join(f'{v:.1f}' for v in col['new']):>20s}  median {mo:.1f} -> {mn:.1f} MLUPS "
              f"({mn / mo:.2f}x), new {100 * mn / bound:.0f} % of the bound {bound:.0f}, "
              f"{runs['new'][0]['cases'][i]['bytes_per_cell']:.0f} B/cell")
PY
