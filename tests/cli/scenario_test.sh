#!/usr/bin/env bash
# swc scenario (apps/swc/scenario.cc) and swc simulate --wall (apps/swc/simulate_five_link_swc.cc):
# each preset runs (short --tmax) and writes traj.csv, events.csv, summary.json with the columns
# analysis/study_speed.sh reads; the wall stops the walking robot (speed ~ 0 at the wall, no
# fall) and it walks on after the removal; bad input exits 2 with nothing written.
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/skipper.json"
header_of() { awk '!/^#/ { print; exit }' "$1"; }
rows_of() { awk '!/^#/ { if (n++) print }' "$1"; }
# col FILE NAME: the column index of NAME in FILE's header.
col() { header_of "$1" | tr ',' '\n' | grep -nx -- "$2" | cut -d: -f1; }
NEEDED="t x xdot xdot_d q1 q2 q3 q4 q5 qd1 qd2 qd3 qd4 qd5 q5d rho1 rho2 tau1 tau2 E fn ft stance_x"

# Each preset at full length (about a second each): exit 0, the three files, the columns, no fall.
for name in fig7a fig7b fig9; do
  "$SWC" scenario "$name" --model "$MODEL" --out "out_$name" >/dev/null 2>"err_$name.txt"
  rc=$?
  [ "$rc" -eq 0 ] || fail "$name: exit $rc: $(cat "err_$name.txt")"
  for f in traj.csv events.csv summary.json; do
    [ -s "out_$name/$f" ] || fail "$name: no $f"
  done
  for c in $NEEDED; do
    [ -n "$(col "out_$name/traj.csv" "$c")" ] || fail "$name: traj.csv lacks column $c"
  done
  for c in t step_length mean_step_speed E_minus E_plus guard; do
    [ -n "$(col "out_$name/events.csv" "$c")" ] || fail "$name: events.csv lacks column $c"
  done
  contains "out_$name/summary.json" '"termination": "reached_t_end"' ||
    fail "$name: $(grep termination "out_$name/summary.json")"
  contains "out_$name/summary.json" "\"scenario\": \"$name\"" || fail "$name: summary lacks the scenario"
done
# mean_step_speed of the exchanges in (A, B]: "t speed" lines.
speeds() { rows_of "$1" | awk -F, -v a="$2" -v b="$3" '$2 ~ /^exchange/ && $1 > a && $1 <= b { print $1, $5 }'; }
# last5 FILE A B CMD TOL: the mean of the last five step speeds in (A, B] within TOL (relative) of CMD.
last5() {
  speeds "$1" "$2" "$3" | tail -5 | awk -v c="$4" -v tol="$5" '{ s += $2; n++ }
    END { m = s / n; d = (m - c) / (c < 0 ? -c : c); if (d < 0) d = -d
          printf "%.4f", m; exit !(n == 5 && d <= tol) }'
}
# fig7a: starts at rest (xdot = 0, q1 = -qbar), walks, settles within 2 % of 1.0 m/s and stays.
xd=$(col out_fig7a/traj.csv xdot)
rows_of out_fig7a/traj.csv | head -1 | awk -F, -v c="$xd" '{ exit !($c == 0 && $5 < -0.2499) }' ||
  fail "fig7a does not start at the standstill"
m=$(last5 out_fig7a/events.csv 0 30 1.0 0.02) || fail "fig7a: last five steps at $m m/s, not within 2 % of 1.0"
speeds out_fig7a/events.csv 10 30 | awk '{ d = $2 - 1.0; if (d < 0) d = -d; if (d > 0.02) { print; exit 1 } }' ||
  fail "fig7a: a step after 10 s outside 2 % of 1.0 m/s"
# fig7b: each plateau's last five steps within 5 % of its command; backward steps in the middle.
for p in "0 15 0.5" "15 30 -0.5" "30 45 0.5"; do
  set -- $p
  m=$(last5 out_fig7b/events.csv "$1" "$2" "$3" 0.05) ||
    fail "fig7b: plateau ($1, $2] at $m m/s, not within 5 % of $3"
done
nb=$(rows_of out_fig7b/events.csv | awk -F, '$1 > 15 && $1 <= 30 && $2 == "exchange-"' | wc -l)
[ "$nb" -ge 20 ] || fail "fig7b: only $nb backward steps while commanded -0.5 m/s"
# fig9: the wall stops the robot within 3 s of the impact, holds it, and it walks at 0.5 m/s again.
for k in '"wall_x": 4.65' '"t_remove": 16.0' '"wall_remove_t": 16.0'; do
  contains out_fig9/summary.json "$k" || fail "fig9 summary lacks $k: $(cat out_fig9/summary.json)"
done
ti=$(grep '"wall_impact_t"' out_fig9/summary.json | tr -dc '0-9.')
awk -v a="$ti" 'BEGIN { exit !(a > 5 && a < 16) }' || fail "fig9: wall impact at '$ti'"
rows_of out_fig9/traj.csv | awk -F, -v c="$xd" -v a="$ti" '$1 >= a + 3 && $1 < 16 {
    v = $c < 0 ? -$c : $c; if (v > 0.01) { print "t", $1, "xdot", $c; exit 1 } }' ||
  fail "fig9: not at rest at the wall from 3 s after the impact to the removal"
m=$(last5 out_fig9/events.csv 16 30 0.5 0.05) || fail "fig9: after the removal $m m/s, not within 5 % of 0.5"
# --tmax shortens a preset.
"$SWC" scenario fig9 --model "$MODEL" --out short --tmax 2 >/dev/null 2>err.txt || fail "--tmax 2: $(cat err.txt)"
contains short/summary.json '"t_final": 2.0' || fail "--tmax 2: $(grep t_final short/summary.json)"
# Without --model, from a directory outside the checkout (this test's own), the shipped
# skipper.json: the same rows as with it.
"$SWC" scenario fig9 --out short_default --tmax 2 >/dev/null 2>err.txt ||
  fail "no --model outside the checkout: $(cat err.txt)"
cmp -s <(rows_of short/traj.csv) <(rows_of short_default/traj.csv) ||
  fail "the default model's run differs from --model data/models/skipper.json"

# The wall, short: walking at 0.5 m/s from x = 0, a wall at 1.09 m (0.1 m ahead of the sixth
# stance foot, as fig9's), removed at 8 s, 13 s in all. At the model's mu = 0.7 the exchange next
# to this wall needs |ft| = 0.92 fn of the new stance foot: the run ends there with slip.
"$SWC" simulate --model "$MODEL" --controller swc-exact --speed-control torso --speed 0.5 \
  --qbar 0.25 --x0 0,0,0.4,0.36,0,1,-1,0,0,0 --tmax 13 --dt 0.01 --wall 1.09,8 \
  --events-out s_ev.csv --summary-out s_run.json >/dev/null 2>s_err.txt
contains s_run.json "guard 'slip' fired" || fail "mu 0.7 wall run: $(grep -E 'termination|message' s_run.json)"
[ "$(rows_of s_ev.csv | tail -1 | cut -d, -f1,2)" = "$(rows_of s_ev.csv | tail -2 | head -1 | cut -d, -f1),slip" ] &&
  rows_of s_ev.csv | tail -2 | head -1 | grep -q ',exchange+,' ||
  fail "mu 0.7 wall run: the slip is not at an exchange: $(rows_of s_ev.csv | tail -2)"
# With mu = 1 the robot is stopped and held by the wall.
"$SWC" simulate --model "$MODEL" --set mu=1 --controller swc-exact --speed-control torso --speed 0.5 \
  --qbar 0.25 --x0 0,0,0.4,0.36,0,1,-1,0,0,0 --tmax 13 --dt 0.01 --wall 1.09,8 \
  --out w_traj.csv --events-out w_ev.csv --summary-out w_run.json >/dev/null 2>w_err.txt
rc=$?
[ "$rc" -eq 0 ] || fail "wall: exit $rc: $(cat w_err.txt)"
contains w_run.json '"termination": "reached_t_end"' || fail "wall run fell: $(grep -E 'termination|message' w_run.json)"
ti=$(grep '"wall_impact_t"' w_run.json | tr -dc '0-9.\n')
tr_=$(grep '"wall_remove_t"' w_run.json | tr -dc '0-9.\n')
awk -v a="$ti" 'BEGIN { exit !(a > 1 && a < 6) }' || fail "wall impact at t = '$ti'"
awk -v a="$tr_" 'BEGIN { d = a - 8; exit !(d < 1e-9 && d > -1e-9) }' || fail "wall removal at '$tr_'"
rows_of w_ev.csv | grep -q ',wall_contact,' || fail "no wall_contact event row"
rows_of w_ev.csv | grep -q ',wall_removed,' || fail "no wall_removed event row"
xd=$(col w_traj.csv xdot)
wf=$(col w_traj.csv wall_force)
# Held: |xdot| < 0.02 m/s over the last second before the removal, the wall pushing.
rows_of w_traj.csv | awk -F, -v c="$xd" -v f="$wf" '$1 >= 7 && $1 < 8 {
    v = $c < 0 ? -$c : $c; if (v > 0.02 || $f <= 0) { print "t", $1, "xdot", $c, "F", $f; exit 1 } }' ||
  fail "not held at rest by the wall before the removal"
# Walks on: the CoM gets at least 0.5 m beyond the wall's stop position after the removal.
x=$(col w_traj.csv x)
gain=$(rows_of w_traj.csv | awk -F, -v c="$x" '$1 <= 8 { a = $c } END { print $c - a }')
awk -v g="$gain" 'BEGIN { exit !(g > 0.5) }' || fail "after the removal the CoM moved only $gain m"
n=$(rows_of w_ev.csv | awk -F, '$1 > 8 && $2 == "exchange+"' | wc -l)
[ "$n" -ge 4 ] || fail "only $n forward exchanges after the removal"

# Bad input: exit 2, a message naming the option, nothing written.
bad_sim() {
  local what="$1" needle="$2"
  shift 2
  rm -rf out && mkdir out
  "$SWC" simulate --model "$MODEL" "$@" --out out/t.csv --events-out out/e.csv \
    --summary-out out/s.json >/dev/null 2>err.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "$what: exit $rc: $(cat err.txt)"
  grep -qF -- "$needle" err.txt || fail "$what: message lacks '$needle': $(cat err.txt)"
  [ -z "$(ls out)" ] || fail "$what: wrote $(ls out)"
}
WALK=(--controller swc-exact --speed-control torso --qbar 0.25 --x0 0,0,0.4,0.36,0,1,-1,0,0,0)
bad_sim "wall at the robot's front point" "--wall" "${WALK[@]}" --wall 0
bad_sim "wall far behind" "--wall" "${WALK[@]}" --wall -1,3
bad_sim "wall not a number" "--wall" "${WALK[@]}" --wall abc
bad_sim "wall removal not a number" "--wall" "${WALK[@]}" --wall 2,x
bad_sim "negative gamma1 with a wall" "gamma1" "${WALK[@]}" --gamma1 -1 --wall 2
bad_sim "profile out of order with a wall" "--speed-profile" "${WALK[@]}" \
  --speed-profile 0:0.5,10:-0.5,5:0.5 --wall 2
bad_scn() {
  local what="$1" needle="$2"
  shift 2
  rm -rf sdir
  "$SWC" scenario "$@" >/dev/null 2>err.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "$what: exit $rc: $(cat err.txt)"
  grep -qF -- "$needle" err.txt || fail "$what: message lacks '$needle': $(cat err.txt)"
  [ ! -e sdir ] || fail "$what: created sdir ($(ls sdir))"
}
bad_scn "unknown scenario" "fig8" fig8 --out sdir --model "$MODEL"
bad_scn "negative tmax" "--tmax" fig7a --out sdir --model "$MODEL" --tmax -1
bad_scn "missing model" "nope.json" fig7a --out sdir --model nope.json
finish
