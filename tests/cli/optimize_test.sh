#!/usr/bin/env bash
# swc optimize: a short NLopt run on a tiny grid (result row, one history row per evaluation,
# the result is the best feasible history row), an impossible torque bound (exit 1, files kept
# with feasible = 0), bad input (exit 2, no file).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/fig3.json"
SMALL=(--q-frac=-0.5:0.5:2 --pc=-1:1:3 --tmax 1)
# A bound that the start meets, so that a feasible design exists.
BOUND=(--tau-max 1000)

"$SWC" optimize --model "$MODEL" "${SMALL[@]}" --max-evals 4 "${BOUND[@]}" --out design.csv --history-out hist.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "optimize: exit code $rc: $(cat stderr.txt)"
[ "$(header_of design.csv)" = "qbar,kp,kd,safe_fraction,max_abs_tau,feasible,evaluations,nlopt_code,status,ok" ] ||
  fail "result header: $(header_of design.csv)"
header_of hist.csv | grep -q '^evaluation,qbar,kp,kd,safe_fraction,max_abs_tau,feasible,objective,n_' ||
  fail "history header: $(header_of hist.csv)"
n=$(rows_of hist.csv | wc -l)
[ "$n" -ge 1 ] && [ "$n" -le 4 ] || fail "history has $n rows, expected 1..4"
[ "$(rows_of design.csv | awk -F, '{ print $7 }')" -eq "$n" ] || fail "evaluations column != history rows"
best=$(rows_of hist.csv | awk -F, '$7 == 1 && $5 > b { b = $5 } END { printf "%.12g", b }')
got=$(rows_of design.csv | awk -F, '{ printf "%.12g", $4 }')
[ "$best" = "$got" ] || fail "result safe fraction $got is not the best feasible $best"

"$SWC" optimize --model "$MODEL" "${SMALL[@]}" --max-evals 2 --tau-max 1e-6 --out d2.csv --history-out h2.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 1 ] || fail "impossible torque bound: exit code $rc, expected 1"
[ -e d2.csv ] && [ -e h2.csv ] || fail "impossible torque bound: files missing"
[ "$(rows_of d2.csv | wc -l)" -eq 1 ] || fail "impossible torque bound: expected one result row"
rows_of d2.csv | awk -F, '$6 != 0 || $10 != 0 { exit 1 }' || fail "impossible bound reported feasible"

for args in "--tau-max 0" "--kp-bounds 800:50" "--start 0.3,400" "--algorithm lbfgs" "--qbar-bounds 0.1:0.9" "--max-evals 0"; do
  # shellcheck disable=SC2086
  "$SWC" optimize --model "$MODEL" $args --out bad.csv --history-out badh.csv 2>stderr.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "optimize $args: exit code $rc, expected 2"
  [ -e bad.csv ] || [ -e badh.csv ] && fail "optimize $args: wrote a file"
  grep -q '^swc: error: ' stderr.txt || fail "optimize $args: message: $(cat stderr.txt)"
done
finish
