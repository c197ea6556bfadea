#!/usr/bin/env bash
# Wall time of the standard check (SPEC Sec. 6 targets: draft under 20 s, standard under 3 min,
# on 2 threads) with the split by module, for the README and docs/coupling.md.
# usage: bench/coupled/check_timings.sh [BARRIERDESIGN] [OUTDIR] [STANDARD_END_S]
# Runs, one after another on this machine (run it on a quiet machine; one run each, so quote
# the machine's load beside the figures):
#   1. check paper-net --quality draft --threads 1   (full length: early stop or 20 s)
#   2. check paper-net --quality draft --threads 2   (OMP_WAIT_POLICY=passive)
#   3. check paper-net --quality standard --threads 2 --end-time STANDARD_END_S (default 3 s; a
#      full standard check is long on this machine, so its rate is measured on the first seconds)
# and prints per run: exit code, simulated time, solver wall time and the timer table.
set -u
B="${1:-build/app/barrierdesign}"
OUT="${2:-$(mktemp -d)}"
TS="${3:-3}"
mkdir -p "$OUT"
run() {
  local name="$1"; shift
  local t0 t1 rc
  t0=$(date +%s%N)
  "$B" check paper-net --no-render --overwrite --out "$OUT/$name" "$@" >"$OUT/$name.log" 2>&1
  rc=$?
  t1=$(date +%s%N)
  echo "== $name: $* (exit $rc, process wall $(( (t1 - t0) / 1000000 )) ms, load $(cut -d' ' -f1-3 /proc/loadavg))"
  grep -E "^run: .* wall for|error:" "$OUT/$name.log" | tail -2
  sed -n '/^section/,/^$/p' "$OUT/$name.log"
}
run draft_1thread --quality draft --threads 1
OMP_WAIT_POLICY=passive run draft_2threads --quality draft --threads 2
OMP_WAIT_POLICY=passive run standard_2threads --quality standard --threads 2 --end-time "$TS"
echo "logs and results in $OUT"
