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

# Each preset, shortened: exit 0, the three files, the columns, no fall.
for name in fig7a fig7b fig9; do
  "$SWC" scenario "$name" --model "$MODEL" --out "out_$name" --tmax 3 >/dev/null 2>"err_$name.txt"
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
# fig7a starts at rest: the first row has xdot = 0, and the robot has stepped within 3 s.
xd=$(col out_fig7a/traj.csv xdot)
rows_of out_fig7a/traj.csv | head -1 | awk -F, -v c="$xd" '{ exit !($c == 0) }' ||
  fail "fig7a does not start at rest"
n=$(rows_of out_fig7a/events.csv | awk -F, '$2 == "exchange+"' | wc -l)
[ "$n" -ge 3 ] || fail "fig7a: only $n forward exchanges in 3 s from the standstill"
# fig9 summary names the wall.
for k in '"wall_x": 4.65' '"t_remove": 16.0' '"wall_impact_t": null' '"wall_remove_t": null'; do
  contains out_fig9/summary.json "$k" || fail "fig9 summary lacks $k: $(cat out_fig9/summary.json)"
done

# The wall, short: walking at 0.5 m/s from x = 0, a wall at 1.09 m (0.1 m ahead of the sixth
# stance foot, as fig9's), removed at 8 s, 13 s in all.
"$SWC" simulate --model "$MODEL" --controller swc-exact --speed-control torso --speed 0.5 \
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
bad_sim "wall behind the robot" "--wall" "${WALK[@]}" --wall 0.05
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
