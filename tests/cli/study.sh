#!/usr/bin/env bash
# `study convergence` contract (issue 8) on a cheap scene: the fluid-only dam break (made viscous,
# mu = 2 Pa s, so that every rung has tau - 1/2 >= 0.012: inside the TRT band and above the 0.01
# below which the fluid switches its subgrid model on, so the ladder compares one model at three
# lattices; with mu = 1 Pa s rungs 0-1 ran with it and rung 2 without) over a dx ladder of three
# rungs, ratio sqrt(2), from dx = 0.035 m. Checks, with their tolerances:
#  - rung k ran at dx = 0.035 / sqrt(2)^k (1e-8 relative: the CSV has 9 significant digits);
#  - the recorded front position of each rung is its summary.json probe final (9 significant
#    digits in the CSV: 1e-8 relative) and the error column is |f_k - f_2| / |f_2| (1e-6);
#  - every rung conserves fluid mass to 1e-4 relative (the LBM's own check stops at 1 %; the
#    free-surface scheme conserves mass to round-off in float storage, VERIFICATION.md);
#  - the fronts of the three rungs agree within 3 cells of the coarsest lattice (0.105 m): a
#    lattice that changed the flow by more would make the study meaningless.
# Also: a ladder that refines nothing in the scene is refused (exit 2, nothing written).
# usage: study.sh BARRIERDESIGN SOURCE_DIR
set -u
B="$1"; SRC="$2"; fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scene="$SRC/catalogs/examples/dam_break.toml"
say() { echo "$@"; }
common=(--set fluid.viscosity=2.0 --set numerics.dx=0.035 --threads 1 --end-time 0.25 --no-render)

"$B" study convergence "$scene" --ladder dem_dt --out "$tmp/bad" "${common[@]}" >/dev/null 2>"$tmp/err"
rc=$?; [ $rc -eq 2 ] || { say "FAIL: dem_dt ladder on a scene without grains: exit $rc, expected 2"; fail=1; }
[ -e "$tmp/bad" ] && { say "FAIL: refused study left a folder"; fail=1; }

"$B" study convergence "$scene" --ladder dx --rungs 3 --out "$tmp/st" "${common[@]}" >"$tmp/out" 2>"$tmp/err"
rc=$?; [ $rc -eq 0 ] || { say "FAIL: study exit $rc"; tail -5 "$tmp/err"; fail=1; }
for f in study.csv study.json images/convergence.png rung_0/summary.json rung_1/summary.json rung_2/summary.json; do
  [ -s "$tmp/st/$f" ] || { say "FAIL: missing $f"; fail=1; }
done
csv="$tmp/st/study.csv"
[ "$(wc -l <"$csv")" -eq 4 ] || { say "FAIL: study.csv should have a header and 3 rungs"; cat "$csv"; fail=1; }
col() { head -1 "$csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
cdx=$(col dx_m); cf=$(col probe_front_final); ce=$(col probe_front_final_err_finest)
[ -n "$cdx" ] && [ -n "$cf" ] && [ -n "$ce" ] || { say "FAIL: study.csv columns"; head -1 "$csv"; exit 1; }
final() { grep -o '"front":{"unit":"m","max":[-0-9.e+]*,"final":[-0-9.e+]*' "$1" | sed 's/.*"final"://'; }
dxj() { grep -o '"dx_m":[-0-9.e+]*' "$1" | head -1 | sed 's/.*://'; }
f2=$(final "$tmp/st/rung_2/summary.json")
for k in 0 1 2; do
  row=$((k + 2)); s="$tmp/st/rung_$k/summary.json"
  awk -F, -v r=$row -v c=$cdx -v k=$k -v j="$(dxj "$s")" 'NR == r {
      want = 0.035 / sqrt(2)^k; d1 = $c - want; d2 = j - want
      exit !(d1 * d1 <= 1e-16 * want * want && d2 * d2 <= 1e-16 * want * want) }' "$csv" \
    || { say "FAIL: rung $k dx"; fail=1; }
  fk=$(final "$s")
  awk -F, -v r=$row -v c=$cf -v e=$ce -v fk="$fk" -v f2="$f2" 'NR == r {
      d = $c - fk; if (d < 0) d = -d; if (d > 1e-8 * fk) exit 1
      want = (fk - f2) / f2; if (want < 0) want = -want; d = $e - want; if (d < 0) d = -d
      exit !(d <= 1e-6 * (want > 1e-3 ? want : 1e-3)) }' "$csv" \
    || { say "FAIL: rung $k front value or error column"; fail=1; }
  m=$(grep -o '"fluid_mass_error_rel":[-0-9.e+]*' "$s" | sed 's/.*://')
  awk -v m="$m" 'BEGIN { if (m < 0) m = -m; exit !(m != "" && m <= 1e-4) }' || { say "FAIL: rung $k fluid mass error $m"; fail=1; }
  awk -v a="$fk" -v b="$f2" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 3 * 0.035) }' \
    || { say "FAIL: rung $k front $fk differs from the finest $f2 by more than 3 coarse cells"; fail=1; }
done
grep -q '"probe_front_final"' "$tmp/st/study.json" || { say "FAIL: study.json lacks the front"; fail=1; }
grep -q '"richardson"' "$tmp/st/study.json" || { say "FAIL: study.json lacks the Richardson block"; fail=1; }
# --seeds: each rung is the mean of its members (grain seeds 1..3 of a small dry case), with the
# standard error of that mean; checked against the members' own summary.json (the CSV has 9
# significant digits: 1e-8 relative). A scene without grains refuses --seeds (exit 2).
"$B" study convergence "$scene" --ladder dx --seeds 2 --out "$tmp/bad2" "${common[@]}" >/dev/null 2>&1
rc=$?; [ $rc -eq 2 ] || { say "FAIL: --seeds on a scene without grains: exit $rc, expected 2"; fail=1; }
gscene="$SRC/catalogs/examples/grains_rigid_barrier.toml"
"$B" study convergence "$gscene" --ladder dem_dt --rungs 2 --seeds 3 --threads 1 --end-time 2 --no-render \
  --out "$tmp/sd" >"$tmp/out2" 2>"$tmp/err2"
rc=$?; [ $rc -eq 0 ] || { say "FAIL: seeded study exit $rc"; tail -5 "$tmp/err2"; fail=1; }
csv2="$tmp/sd/study.csv"
c2() { head -1 "$csv2" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
cm=$(c2 members); cp=$(c2 peak_force_N); cs=$(c2 peak_force_N_sem)
[ -n "$cm" ] && [ -n "$cp" ] && [ -n "$cs" ] || { say "FAIL: seeded study.csv columns"; head -1 "$csv2"; fail=1; }
pk() { grep -o '"peak_force_N": *[-0-9.e+]*' "$1" | head -1 | sed 's/.*: *//'; }
for k in 0 1; do
  vals=""
  for sd in 1 2 3; do
    f="$tmp/sd/rung_$k/seed_$sd/summary.json"
    [ -s "$f" ] || { say "FAIL: missing rung_$k/seed_$sd/summary.json"; fail=1; continue; }
    vals="$vals $(pk "$f")"
  done
  awk -F, -v r=$((k + 2)) -v cm="$cm" -v cp="$cp" -v cs="$cs" -v vals="$vals" 'NR == r {
      n = split(vals, v, " "); if (n != 3 || $cm != 3) exit 1
      m = (v[1] + v[2] + v[3]) / 3; ss = 0; for (i = 1; i <= 3; ++i) ss += (v[i] - m) ^ 2
      se = sqrt(ss / 2 / 3); d = $cp - m; e = $cs - se; if (d < 0) d = -d; if (e < 0) e = -e
      exit !(d <= 1e-8 * m && e <= 1e-8 * m) }' "$csv2" || { say "FAIL: rung $k seed mean or standard error"; grep -v '^rung' "$csv2" | head -3; fail=1; }
done
[ $fail -eq 0 ] && say "ok: study convergence contract"
exit $fail
