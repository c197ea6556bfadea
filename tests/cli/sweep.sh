#!/usr/bin/env bash
# `sweep` contract (issue 6): a bad --vary fails before anything runs (exit 2, nothing written);
# two members run one after another into full result folders; a member that fails numerically
# is recorded in sweep.csv/json with its error and the sweep goes on (sweep exit 3).
# usage: sweep.sh BARRIERDESIGN SOURCE_DIR
set -u
B="$1"; SRC="$2"; fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scene="$SRC/catalogs/examples/grains_rigid_barrier.toml"
say() { echo "$@"; }
small=(--set grains.count=10 --set barrier.position_x=3.6 --threads 1 --end-time 0.8 --no-render)

# Bad --vary: an out-of-range value and an unknown key, both named; nothing is written.
"$B" sweep "$scene" --vary grains.count=10,-5 --out "$tmp/bad" "${small[@]}" >"$tmp/out" 2>"$tmp/err"
rc=$?; [ $rc -eq 2 ] || { say "FAIL: bad --vary value: exit $rc, expected 2"; fail=1; }
grep -q "grains.count = -5" "$tmp/err" || { say "FAIL: message does not name key and value"; cat "$tmp/err"; fail=1; }
[ -e "$tmp/bad" ] && { say "FAIL: bad --vary left $tmp/bad"; fail=1; }
"$B" sweep "$scene" --vary grains.cont=10,20 --out "$tmp/bad" "${small[@]}" >"$tmp/out" 2>"$tmp/err"
rc=$?; [ $rc -eq 2 ] || { say "FAIL: unknown --vary key: exit $rc, expected 2"; fail=1; }
grep -q "grains.cont" "$tmp/err" || { say "FAIL: unknown key not named"; cat "$tmp/err"; fail=1; }
[ -e "$tmp/bad" ] && { say "FAIL: unknown key left $tmp/bad"; fail=1; }

# Two members; the soft one (E = 1e5 Pa at the 1 ms step) blows up in the DEM (exit 3).
"$B" sweep "$scene" --vary grains.youngs_modulus=1e8,1e5 --out "$tmp/s" "${small[@]}" --set numerics.dem_dt=0.001 \
  >"$tmp/out" 2>"$tmp/err"
rc=$?; [ $rc -eq 3 ] || { say "FAIL: sweep with a failing member: exit $rc, expected 3"; tail -5 "$tmp/err"; fail=1; }
good="$tmp/s/grains.youngs_modulus=1e8"; bad="$tmp/s/grains.youngs_modulus=1e5"
for f in summary.json forces.csv result.h5; do
  [ -s "$good/$f" ] || { say "FAIL: member folder lacks $f"; fail=1; }
done
[ -e "$bad" ] && { say "FAIL: the failed member left a folder"; fail=1; }
ls -a "$tmp/s" | grep -q partial && { say "FAIL: a partial folder was left behind"; fail=1; }
[ -s "$tmp/s/sweep.json" ] || { say "FAIL: no sweep.json"; fail=1; }
csv="$tmp/s/sweep.csv"
[ "$(wc -l <"$csv")" -eq 3 ] || { say "FAIL: sweep.csv should have a header and 2 rows"; cat "$csv"; fail=1; }
head -1 "$csv" | grep -q "^member,grains.youngs_modulus,exit_code,status,verdict,peak_force_N,stationary_force_N,t_S_s,t_H_s,rim_energy_peak_J,retained_mass_kg,utilisation,wall_s,error$" \
  || { say "FAIL: sweep.csv header"; head -1 "$csv"; fail=1; }
grep -q "^grains.youngs_modulus=1e8,1e8,0,ok," "$csv" || { say "FAIL: row of the good member"; cat "$csv"; fail=1; }
grep -q "^grains.youngs_modulus=1e5,1e5,3,numerical_failure,.*overlap blow-up" "$csv" || { say "FAIL: row of the failed member"; cat "$csv"; fail=1; }
# The table's F_P is the member's summary.json value (9 significant digits in the CSV).
fp_sum=$(grep -o '"peak_force_N": [-0-9.e+]*' "$good/summary.json" | awk '{print $2}')
fp_csv=$(awk -F, 'NR==2 {print $6}' "$csv")
awk -v a="$fp_sum" -v b="$fp_csv" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a > 0 && d <= 1e-8 * a) }' \
  || { say "FAIL: sweep.csv F_P $fp_csv != summary.json $fp_sum"; fail=1; }
grep -q '"exit_code": 3' "$tmp/s/sweep.json" || { say "FAIL: sweep.json exit_code"; fail=1; }
# An existing sweep folder is not overwritten silently.
"$B" sweep "$scene" --vary grains.count=10 --out "$tmp/s" "${small[@]}" >/dev/null 2>&1
rc=$?; [ $rc -eq 2 ] || { say "FAIL: sweep into a non-empty folder: exit $rc, expected 2"; fail=1; }
[ $fail -eq 0 ] && say "ok: sweep contract"
exit $fail
