#!/usr/bin/env bash
# `compare` contract (issue 7): results under DIR/<ID>/ are reused with --reuse (nothing is
# rerun), the comparison table, overlaid force plot and ranked report are written; bad ids and
# existing folders without --reuse fail before anything runs (exit 2).
# usage: compare.sh BARRIERDESIGN SOURCE_DIR
set -u
B="$1"; SRC="$2"; fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scene="$SRC/catalogs/examples/grains_rigid_barrier.toml"
say() { echo "$@"; }
small=(--case "$scene" --set grains.count=10 --set barrier.position_x=3.6 --threads 1 --end-time 0.8)

"$B" compare paper-net no-such-net --out "$tmp/c" "${small[@]}" >"$tmp/out" 2>"$tmp/err"
rc=$?; [ $rc -eq 2 ] || { say "FAIL: unknown id: exit $rc, expected 2"; fail=1; }
grep -q "no-such-net" "$tmp/err" || { say "FAIL: unknown id not named"; cat "$tmp/err"; fail=1; }
[ -e "$tmp/c" ] && { say "FAIL: bad id left $tmp/c"; fail=1; }

# The entries' results as `check` writes them (the cheap rigid-barrier case), then compare --reuse.
for id in paper-net wire-150; do
  "$B" check $id --out "$tmp/c/$id" --no-render "${small[@]}" >/dev/null 2>"$tmp/err" \
    || { say "FAIL: check $id"; tail -3 "$tmp/err"; fail=1; }
done
stamp=$(stat -c %Y "$tmp/c/paper-net/result.h5")
"$B" compare paper-net wire-150 --out "$tmp/c" "${small[@]}" >"$tmp/out" 2>"$tmp/err"
rc=$?; [ $rc -eq 2 ] || { say "FAIL: existing entry folders without --reuse: exit $rc, expected 2"; fail=1; }
"$B" compare paper-net wire-150 --out "$tmp/c" --reuse "${small[@]}" >"$tmp/out" 2>"$tmp/err"
rc=$?; [ $rc -eq 0 ] || { say "FAIL: compare --reuse: exit $rc, expected 0 (rigid barrier: no verdict)"; tail -5 "$tmp/err"; fail=1; }
[ "$(stat -c %Y "$tmp/c/paper-net/result.h5")" = "$stamp" ] || { say "FAIL: --reuse reran an entry"; fail=1; }
for f in comparison.csv images/compare_forces.png comparison.html comparison.pdf; do
  [ -s "$tmp/c/$f" ] || { say "FAIL: missing $f"; fail=1; }
done
csv="$tmp/c/comparison.csv"
[ "$(wc -l <"$csv")" -eq 3 ] || { say "FAIL: comparison.csv should have a header and 2 rows"; cat "$csv"; fail=1; }
# Each row carries its entry's F_P from summary.json (9 significant digits).
for id in paper-net wire-150; do
  a=$(grep -o '"peak_force_N": [-0-9.e+]*' "$tmp/c/$id/summary.json" | awk '{print $2}')
  b=$(awk -F, -v id=$id '$1 == id {print $4}' "$csv")
  awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a > 0 && d <= 1e-8 * a) }' \
    || { say "FAIL: comparison.csv F_P of $id: $b, summary.json $a"; fail=1; }
done
grep -q "Ranked summary" "$tmp/c/comparison.html" || { say "FAIL: comparison.html lacks the ranked summary"; fail=1; }
[ $fail -eq 0 ] && say "ok: compare contract"
exit $fail
