#!/usr/bin/env bash
# --controller in the orbit commands: an SWC closed-loop orbit of the compass (exact output
# zeroing, ideal reset, level ground: by Theorem 3.1 every state with y = ydot = 0 at q1 = -qbar
# just after the exchange lies on a period-one orbit) found by fixed-point from a guess off that
# set, checked by simulate (one exchange later the state is back), and its multipliers by floquet
# (all routes agree; the family shows a multiplier 1).
source "$(dirname "$0")/lib.sh" "$@"
FIG3="$SRC/data/models/fig3.json"
LOOP=(--model "$FIG3" --controller swc-exact --reset mirror --qbar 0.3)

"$SWC" fixed-point "${LOOP[@]}" --x0=-0.3,0.31,2.5,-2.4 --out loop.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "closed-loop fixed-point: exit $rc: $(cat stderr.txt)"
[ "$(rows_of loop.csv | wc -l)" -eq 1 ] || fail "closed-loop fixed-point: expected one row"
IFS=, read -r q1 q2 qd1 qd2 p1 p2 T res status _ < <(rows_of loop.csv)
[ "$status" = "converged" ] || fail "closed-loop fixed-point: status $status"
awk -v q1="$q1" -v q2="$q2" -v a="$qd1" -v b="$qd2" -v r="$res" 'BEGIN {
  e1 = q1 + 0.3; e2 = q1 + q2; e3 = a + b
  exit !(r <= 1e-10 && e1 * e1 < 1e-18 && e2 * e2 < 1e-16 && e3 * e3 < 1e-16 && a > 0) }' ||
  fail "closed-loop orbit is not at q1 = -qbar with y = ydot = 0, moving forward: $(rows_of loop.csv)"
contains loop.csv "closed loop's return map on exchange+" || fail "the CSV does not say it is the closed loop"

# simulate from x*: the first exchange+ returns to x* (canonical p1, p2 after the reset).
"$SWC" simulate --model "$FIG3" --controller swc-exact --reset ideal --qbar 0.3 \
  --x0="$q1,$q2,$qd1,$qd2" --tmax "$(awk -v t="$T" 'BEGIN { print 1.5 * t }')" \
  --events-out ev.csv 2>stderr.txt || fail "simulate from the closed-loop orbit: $(cat stderr.txt)"
hdr=$(awk '!/^#/ { print; exit }' ev.csv)
first=$(rows_of ev.csv | head -1)
[ -n "$first" ] || fail "simulate: no exchange within 1.5 T"
paste -d, <(echo "$hdr" | tr ',' '\n') <(echo "$first" | tr ',' '\n') >ev_first.txt
get() { awk -F, -v k="$1" '$1 == k { print $2 }' ev_first.txt; }
t_ev=$(get t)
awk -v t="$t_ev" -v T="$T" 'BEGIN { d = t - T; exit !(d * d < 1e-16) }' ||
  fail "first exchange at t = $t_ev, the orbit's period is $T"
for k in q1 q2 p1 p2; do
  want=$(case $k in q1) echo "$q1" ;; q2) echo "$q2" ;; p1) echo "$p1" ;; p2) echo "$p2" ;; esac)
  got=$(get "${k}_plus")
  [ -n "$got" ] || { fail "events CSV lacks ${k}_plus: $hdr"; break; }
  awk -v a="$got" -v b="$want" 'BEGIN { d = a - b; exit !(d * d < 1e-16) }' ||
    fail "after one exchange $k = $got, the orbit has $want"
done

# floquet --compare on it: four routes that agree, one multiplier 1 (the family).
"$SWC" floquet "${LOOP[@]}" --orbit loop.csv --compare --out fl.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "closed-loop floquet: exit $rc: $(cat stderr.txt) $(cat stdout.txt)"
[ "$(rows_of fl.csv | wc -l)" -eq 12 ] || fail "closed-loop floquet: expected 4 routes x 3 rows"
[ "$(rows_of fl.csv | cut -d, -f7 | sort -u | tr '\n' ' ')" = "cvodes fd jet saltation " ] ||
  fail "closed-loop floquet routes: $(rows_of fl.csv | cut -d, -f7 | sort -u)"
rows_of fl.csv | awk -F, '$7 == "saltation" { d = $2 - 1; if (d * d + $3 * $3 < 1e-12) n++ }
  END { exit !(n == 1) }' || fail "no multiplier 1 by saltation: $(rows_of fl.csv)"
paste -d, <(rows_of fl.csv | awk -F, '$7 == "saltation"') <(rows_of fl.csv | awk -F, '$7 == "jet"') |
  awk -F, '{ d = $2 - $21; e = $3 - $22; if (d * d + e * e > 1e-12) exit 1 }' ||
  fail "saltation and jet multipliers differ: $(rows_of fl.csv)"
paste -d, <(rows_of fl.csv | awk -F, '$7 == "saltation"') <(rows_of fl.csv | awk -F, '$7 == "cvodes"') |
  awk -F, '{ d = $2 - $21; e = $3 - $22; if (d * d + e * e > 1e-12) exit 1 }' ||
  fail "saltation and cvodes multipliers differ: $(rows_of fl.csv)"
# --method cvodes in fixed-point: the same orbit, multipliers by CVODES sensitivities.
"$SWC" fixed-point "${LOOP[@]}" --x0=-0.3,0.31,2.5,-2.4 --method cvodes --out loop_cv.csv 2>stderr.txt ||
  fail "closed-loop fixed-point --method cvodes: $(cat stderr.txt)"
[ "$(col loop_cv.csv floquet_status)" = ok ] || fail "cvodes route: $(col loop_cv.csv floquet_status)"
near "$(col loop_cv.csv modulus1)" "$(col loop.csv modulus1)" 1e-6 ||
  fail "cvodes route: modulus1 $(col loop_cv.csv modulus1) vs $(col loop.csv modulus1)"

# Bad input: exit 2, one error line, nothing written.
bad() {
  local expected="$1"
  shift
  expect_bad "$expected" "$@" --out out/bad.csv
}
X=--x0=-0.3,0.3,2.5,-2.5
bad "--reset = none is invalid with --controller swc-pd" fixed-point --model "$FIG3" --controller swc-pd --reset none $X
bad "--controller hip is not supported for kind compass in swc fixed-point: expected none, swc-exact or swc-pd" fixed-point --model "$FIG3" --controller hip $X
bad "qbar = 2 is invalid" fixed-point --model "$FIG3" --controller swc-pd --qbar 2 $X
bad "param = H0 is invalid with --controller swc-exact" continue "${LOOP[@]}" $X --param H0 --from 1 --to 2
bad "--orbit is not supported" continue "${LOOP[@]}" --orbit loop.csv --param kp --from 400 --to 500
bad "missing start: give --x0" continue "${LOOP[@]}" --param kp --from 400 --to 500

finish
