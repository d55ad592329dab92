#!/usr/bin/env bash
# The orbit commands on a robot described as a tree (kind tree, registry/tree_ops.h): the passive
# compass of data/models/compass_slope.json written as a tree (data/models/compass_slope_tree.json,
# theta = (q1, q2 - q1)) gives the compass kind's gait, multipliers, Floquet routes and first
# period doubling; columns are named by the file's joints; its named parameters (m1, m2, L, b)
# work in --set and as continuation parameters; `swc batch` runs the five-link tree
# (data/models/skipper_tree.json) as the five_link kind runs the same starts; bad input is refused
# (exit 2).
source "$(dirname "$0")/lib.sh" "$@"
COMPASS="$SRC/data/models/compass_slope.json"
TREE="$SRC/data/models/compass_slope_tree.json"
mkdir out

# --- fixed-point: the same gait in the tree's coordinates, the same period and multipliers ---
"$SWC" fixed-point --model "$COMPASS" --reset impact --x0=-0.2,0.3,1.0,0.3 --out out/c.csv \
  2>stderr.txt || fail "compass fixed-point: $(cat stderr.txt)"
"$SWC" fixed-point --model "$TREE" --x0=-0.2,0.5,1.0,-0.7 --out out/t.csv 2>stderr.txt ||
  fail "tree fixed-point: $(cat stderr.txt)"
echo "tree: $(cat stderr.txt)"
[ "$(header_of out/t.csv | cut -d, -f1-7)" = "stance_angle,hip,stance_angle_dot,hip_dot,T,residual,status" ] ||
  fail "tree fixed-point header: $(header_of out/t.csv)"
[ "$(col out/t.csv status)" = converged ] || fail "tree status: $(col out/t.csv status)"
near "$(col out/t.csv T)" "$(col out/c.csv T)" 1e-10 || fail "T: $(col out/t.csv T) vs $(col out/c.csv T)"
near "$(col out/t.csv stance_angle)" "$(col out/c.csv q1)" 1e-9 || fail "q1"
near "$(col out/t.csv hip)" "$(awk "BEGIN { printf \"%.17g\", $(col out/c.csv q2) - ($(col out/c.csv q1)) }")" 1e-9 ||
  fail "hip = q2 - q1: $(col out/t.csv hip)"
near "$(col out/t.csv stance_angle_dot)" "$(col out/c.csv qd1)" 1e-9 || fail "qd1"
for k in 1 2 3; do
  near "$(col out/t.csv modulus$k)" "$(col out/c.csv modulus$k)" 1e-9 ||
    fail "modulus$k: $(col out/t.csv modulus$k) vs $(col out/c.csv modulus$k)"
  near "$(col out/t.csv lambda${k}_re)" "$(col out/c.csv lambda${k}_re)" 1e-9 || fail "lambda${k}_re"
  t_im=$(col out/t.csv lambda${k}_im); c_im=$(col out/c.csv lambda${k}_im)
  near "${t_im#-}" "${c_im#-}" 1e-9 || fail "|lambda${k}_im|: $t_im vs $c_im"
done

# --- floquet --compare: all four routes on the tree, from the fixed-point CSV ---
"$SWC" floquet --model "$TREE" --orbit out/t.csv --compare --out out/f.csv >stdout.txt 2>stderr.txt ||
  fail "tree floquet: $(cat stderr.txt) $(cat stdout.txt)"
cat stdout.txt
for m in saltation jet fd cvodes; do
  grep -qE "^ *$m: stable" stdout.txt || fail "floquet route $m: $(cat stdout.txt)"
done
awk '/max \|lambda - lambda_saltation\| = / { v = $NF; if (v + 0 > 1e-8) { print "route differs by " v; exit 1 } n++ }
  END { if (n != 3) { print n " comparisons"; exit 1 } }' stdout.txt >cmp.txt || fail "floquet routes: $(cat cmp.txt)"
[ "$(header_of out/f.csv | cut -d, -f12-13)" = "v_stance_angle_re,v_stance_angle_im" ] ||
  fail "floquet header: $(header_of out/f.csv)"

# --- continue in slope: the first period doubling of the compass kind ---
CONT=(--param slope --from 0.05235987755982988 --to 0.09 --ds 0.02 --ds-max 0.2 --relax 40)
"$SWC" continue --model "$COMPASS" --x0=-0.2,0.3,1.1,0.3 "${CONT[@]}" --out out/cb.csv 2>c_err.txt ||
  fail "compass continue: $(cat c_err.txt)"
"$SWC" continue --model "$TREE" --x0=-0.2,0.5,1.1,-0.8 "${CONT[@]}" --out out/tb.csv 2>t_err.txt ||
  fail "tree continue: $(cat t_err.txt)"
cat t_err.txt
pd_of() { sed -n 's/.*period_doubling at slope = \([0-9.e+-]*\) .*/\1/p' "$1" | head -1; }
near "$(pd_of t_err.txt)" "$(pd_of c_err.txt)" 1e-8 ||
  fail "first period doubling: tree $(pd_of t_err.txt), compass $(pd_of c_err.txt)"
near "$(pd_of t_err.txt)" 0.0766356316 1e-9 || fail "first period doubling at $(pd_of t_err.txt)"
header_of out/tb.csv | grep -q '^branch,index,param,stance_angle_minus,hip_minus,stance_angle_dot_minus,hip_dot_minus,' ||
  fail "continue header: $(header_of out/tb.csv)"

# --- named parameters: --set b and a continuation in b give the compass kind's gaits ---
"$SWC" fixed-point --model "$COMPASS" --set b=0.45 --reset impact --x0=-0.2,0.3,1.0,0.3 --out out/cb45.csv \
  2>stderr.txt || fail "compass b = 0.45: $(cat stderr.txt)"
"$SWC" fixed-point --model "$TREE" --set b=0.45 --x0=-0.2,0.5,1.0,-0.7 --out out/tb45.csv 2>stderr.txt ||
  fail "tree --set b=0.45: $(cat stderr.txt)"
near "$(col out/tb45.csv T)" "$(col out/cb45.csv T)" 1e-10 || fail "b = 0.45: T $(col out/tb45.csv T) vs $(col out/cb45.csv T)"
near "$(col out/tb45.csv modulus1)" "$(col out/cb45.csv modulus1)" 1e-9 || fail "b = 0.45: modulus1"
grep -q '"parameters":{"L":1.0,"b":0.45,' out/tb45.csv || fail "the model line lacks b = 0.45: $(grep '^# model' out/tb45.csv)"
X0T=$(rows_of out/t.csv | cut -d, -f1-4)
"$SWC" continue --model "$TREE" --x0="$X0T" --param b --from 0.5 --to 0.46 --ds 0.01 --ds-max 0.01 \
  --max-points 6 --out out/tbb.csv 2>stderr.txt || fail "tree continue in b: $(cat stderr.txt)"
last=$(rows_of out/tbb.csv | awk -F, '$1 == 0 && $15 == "converged" { b = $3; T = $9 } END { print b "," T }')
[ "$(header_of out/tbb.csv | cut -d, -f3,9,15)" = "param,T,status" ] || fail "continue header: $(header_of out/tbb.csv)"
b_last=${last%,*}; T_last=${last#*,}
echo "continuation in b: last point b = $b_last, T = $T_last"
"$SWC" fixed-point --model "$COMPASS" --set "b=$b_last" --reset impact --x0=-0.2,0.3,1.0,0.3 --out out/cbl.csv \
  2>stderr.txt || fail "compass at b = $b_last: $(cat stderr.txt)"
near "$T_last" "$(col out/cbl.csv T)" 1e-8 || fail "continuation in b: T = $T_last at b = $b_last, compass $(col out/cbl.csv T)"

# --- batch: the five-link tree against kind five_link from the same 8 starts ---
# theta = (q1, q3, q5 - q1, q2 - q1, q4) (data/models/skipper_tree.json's description).
J5="stance_ankle,stance_leg,torso_hip,swing_hip,swing_leg"
J5D="stance_ankle_dot,stance_leg_dot,torso_hip_dot,swing_hip_dot,swing_leg_dot"
echo "q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5" >q.csv
echo "$J5,$J5D" >theta.csv
for i in 0 1 2 3 4 5 6 7; do
  awk -v i="$i" 'BEGIN { q1 = 0.12 + 0.004 * i; q2 = -0.08; q3 = 0.4; q4 = 0.38; q5 = 0.05 - 0.003 * i
    d1 = 0.3 + 0.02 * i; d5 = -0.01 * i
    printf "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0,0,0,%.17g\n", q1, q2, q3, q4, q5, d1, d5 >> "q.csv"
    printf "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0,%.17g,%.17g,0\n", q1, q3, q5 - q1, q2 - q1, q4, d1, d5 - d1, -d1 >> "theta.csv" }'
done
BOPT=(--tmax 1.5 --rtol 1e-12 --atol 1e-12)
"$SWC" batch --model "$SRC/data/models/skipper.json" --x0-csv q.csv "${BOPT[@]}" --out out/b5.csv 2>stderr.txt ||
  fail "five_link batch: $(cat stderr.txt)"
"$SWC" batch --model "$SRC/data/models/skipper_tree.json" --x0-csv theta.csv "${BOPT[@]}" --out out/bt.csv \
  2>stderr.txt || fail "tree batch: $(cat stderr.txt)"
echo "tree batch: $(cat stderr.txt)"
[ "$(header_of out/bt.csv)" = "index,termination,t_final,$J5,$J5D,events,heel_strikes,steps,E0,E" ] ||
  fail "tree batch header: $(header_of out/bt.csv)"
paste -d, <(rows_of out/b5.csv) <(rows_of out/bt.csv) | awk -F, '
  # five_link (18 columns): index, termination, t_final, q1..q5, qd1..qd5, events, heel_strikes,
  # steps, E0, E; then the tree: o + 1 index, o + 2 termination, o + 3 t_final, o + 4.. theta,
  # o + 9.. theta_dot, o + 14 events, o + 15 heel_strikes (o = 18).
  function d(a, b) { x = a - b; return x < 0 ? -x : x }
  { o = 18
    if ($2 != $(o + 2) || $15 != $(o + 15)) { print "row " NR ": " $2 "/" $15 " vs " $(o + 2) "/" $(o + 15); bad = 1; exit }
    e = d($3, $(o + 3))
    for (r = 0; r <= 5; r += 5) {  # positions, then rates: q = (t1, t4 + t1, t2, t5, t3 + t1)
      t1 = $(o + 4 + r); t2 = $(o + 5 + r); t3 = $(o + 6 + r); t4 = $(o + 7 + r); t5 = $(o + 8 + r)
      m[1] = d($(4 + r), t1); m[2] = d($(5 + r), t4 + t1); m[3] = d($(6 + r), t2)
      m[4] = d($(7 + r), t5); m[5] = d($(8 + r), t3 + t1)
      for (k = 1; k <= 5; k++) if (m[k] > e) e = m[k]
    }
    if (e > worst) worst = e; n++; hs += $15 }
  END { printf "%d runs, %d heel strikes, largest difference %.3g\n", n, hs, worst
        if (bad || n != 8 || hs < 8 || worst > 1e-9) exit 1 }' >bcmp.txt ||
  fail "tree batch vs five_link batch: $(cat bcmp.txt)"
echo "batch: $(cat bcmp.txt)"
expect_bad "missing initial states: give --x0-csv FILE with columns $J5,$J5D (kind tree)" batch \
  --model "$SRC/data/models/skipper_tree.json" --out out/x.csv
expect_bad "has no column stance_ankle: expected columns $J5,$J5D (any order)" batch \
  --model "$SRC/data/models/skipper_tree.json" --x0-csv q.csv --out out/x.csv

# --- bad input ---
expect_bad "--x0 is required for kind tree: expected the guess stance_angle,hip,stance_angle_dot,hip_dot" \
  fixed-point --model "$TREE" --out out/x.csv
expect_bad "has 3 values" fixed-point --model "$TREE" --x0 0.1,0.2,0.3 --out out/x.csv
expect_bad "--reset is not supported for kind tree" fixed-point --model "$TREE" --reset mirror \
  --x0=-0.2,0.5,1.0,-0.7 --out out/x.csv
expect_bad "--hold = knee: 'knee' is not a state name" fixed-point --model "$TREE" --hold knee \
  --x0=-0.2,0.5,1.0,-0.7 --out out/x.csv
expect_bad "param = m3 is invalid for kind tree: expected one of g, slope, mu, L, b, m1, m2" continue \
  --model "$TREE" --x0=-0.2,0.5,1.1,-0.8 --param m3 --from 1 --to 2 --out out/x.csv
expect_bad "unknown key 'm3' for kind tree (expected one of g, slope, mu, L, b, m1, m2" fixed-point \
  --model "$TREE" --set m3=1 --x0=-0.2,0.5,1.0,-0.7 --out out/x.csv
sed 's/"impact": {"relabel": \[\[1, 1\], \[0, -1\]\]}/"impact": {}/' "$TREE" >norelabel.json
grep -q relabel norelabel.json && fail "test setup: relabel not removed"
expect_bad "the tree has no impact.relabel" fixed-point --model norelabel.json --x0=-0.2,0.5,1.0,-0.7 \
  --out out/x.csv
finish
