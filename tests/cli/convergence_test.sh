#!/usr/bin/env bash
# swc convergence (apps/swc/convergence.cc, analysis/speed_convergence.h): the CSV's columns and
# rows, the summary's counts, determinism and the batched runs equal to the scalar ones (width 1,
# one thread) file for file, a settling time recomputed from `swc simulate`'s events of the same
# start (an independent route through the scalar integrator and awk), and bad input (exit 2, one
# line, nothing written).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/skipper.json"
HEADER="index,law,kind,outcome,settling_time,confirmed_time,held,termination,last_guard,t_final,exchanges,forward_exchanges,backward_exchanges,last_speed,q1,qd1,lean,d3,d4,d5,E0,xdot0,q5d_final,v_final"
OUTCOMES="reached fell lift_off slip stopped not_reached numerical_failure"

"$SWC" convergence --model "$MODEL" --speed-control all --n 8 --tmax 2 --seed 5 --out c.csv \
  --summary-out s.json 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "convergence: exit $rc: $(cat stderr.txt)"
[ "$(grep -c '^swc convergence: .* law, 8 starts:' stderr.txt)" -eq 3 ] || fail "report: $(cat stderr.txt)"
[ "$(header_of c.csv)" = "$HEADER" ] || fail "header: $(header_of c.csv)"
[ "$(rows_of c.csv | wc -l)" -eq 24 ] || fail "expected 3 x 8 rows"
for law in torso leg both; do
  [ "$(rows_of c.csv | awk -F, -v l=$law '$2 == l' | wc -l)" -eq 8 ] || fail "expected 8 $law rows"
done
rows_of c.csv | awk -F, -v oc="$OUTCOMES" 'BEGIN { n = split(oc, o, " "); for (i = 1; i <= n; ++i) ok[o[i]] = 1 }
  NF != 24 || !($4 in ok) || !($3 == "standstill" || $3 == "forward" || $3 == "backward") { exit 1 }' ||
  fail "a row has the wrong width, an unknown outcome or kind"
# The same starts for every law: the describing columns agree row for row.
for law in leg both; do
  diff <(rows_of c.csv | awk -F, '$2 == "torso"' | cut -d, -f1,3,15-22) \
    <(rows_of c.csv | awk -F, -v l=$law '$2 == l' | cut -d, -f1,3,15-22) >/dev/null ||
    fail "the $law law's starts differ from the torso law's"
done
# The summary counts every run once.
python3 - s.json <<'PY' || fail "summary: $(cat s.json)"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["n"] == 8 and j["tmax"] == 2 and j["speed"] == 0.5
for law in ("torso", "leg", "both"):
    l = j["laws"][law]
    assert sum(l["counts"].values()) == 8, l
    assert abs(sum(l["fractions"].values()) - 1) < 1e-12, l
    assert sum(k["n"] for k in l["by_start_kind"].values()) == 8, l
    for key in ("wall_seconds", "cpu_seconds", "width", "threads", "trajectories_per_second"):
        assert key in l, key
PY
# Deterministic, and the scalar driver on one thread gives the same file.
"$SWC" convergence --model "$MODEL" --law all --n 8 --tmax 2 --seed 5 --out c2.csv 2>/dev/null ||
  fail "second run"
"$SWC" convergence --model "$MODEL" --law all --n 8 --tmax 2 --seed 5 --width 1 --threads 1 \
  --out c1.csv 2>/dev/null || fail "width-1 run"
diff <(rows_of c.csv) <(rows_of c2.csv) >/dev/null || fail "not deterministic"
diff <(rows_of c.csv) <(rows_of c1.csv) >/dev/null || fail "width 1 differs from the batch"
"$SWC" convergence --model "$MODEL" --law torso --n 8 --tmax 2 --seed 6 --out c6.csv 2>/dev/null
diff <(rows_of c.csv | cut -d, -f15-20) <(rows_of c6.csv | cut -d, -f15-20) >/dev/null &&
  fail "seeds 5 and 6 drew the same starts"

# Walking starts at q1 = 0 on the manifold, undisturbed: the state is --x0 0,0,r0,r0-delta,0,
# qd1,-qd1,0,0,0 of swc simulate (up to the last bit of q4). Both laws reach 0.5 m/s; the settling time from simulate's
# events (the first of 5 consecutive complete steps with |X/s - 0.5| <= 0.025) must be the CSV's.
"$SWC" convergence --model "$MODEL" --law both --n 2 --mix 0,1,0 --rate-range 1.2:1.4 \
  --q1-fraction 0 --leg-disturbance 0 --torso-disturbance 0 --tmax 16 --out w.csv 2>stderr.txt ||
  fail "walking starts: $(cat stderr.txt)"
while IFS=, read -r idx law kind outcome st ct rest; do
  qd1=$(echo "$rest" | cut -d, -f10)
  [ "$outcome" = reached ] || { fail "start $idx ($qd1 rad/s): $outcome"; continue; }
  "$SWC" simulate --model "$MODEL" --controller swc-exact --speed-control both --speed 0.5 \
    --qbar 0.25 --x0 "0,0,0.4,0.36,0,$qd1,-$qd1,0,0,0" --tmax 16 --rtol 1e-9 --atol 1e-10 \
    --events-out "ev$idx.csv" 2>/dev/null || fail "simulate start $idx"
  got=$(rows_of "ev$idx.csv" | awk -F, '$2 ~ /^exchange/ { if (seen++) { d = $5 - 0.5; if (d < 0) d = -d
      if (d <= 0.025) { if (!k++) t0 = $1; if (k == 5) { print t0; exit } } else k = 0 } }')
  # (not bitwise: simulate's q4 = 0.36 is r_d(0) = 0.4 - 0.04 to the last bit only nearly)
  awk -v a="$st" -v b="$got" 'BEGIN { d = a - b; exit !(b != "" && d < 1e-6 && d > -1e-6) }' ||
    fail "start $idx: settling time $st, from simulate's events $got"
  awk -v a="$st" -v b="$ct" 'BEGIN { exit !(a > 0 && b > a && b < 16) }' ||
    fail "start $idx: settling $st, confirmed $ct"
done < <(rows_of w.csv)

# Bad input: exit 2, one line "swc: error: ...", nothing written.
cp "$MODEL" m.json
for args in "--n 0" "--n -3" "--n 1000001" "--law walk" "--speed nan" "--speed 0" "--tmax 0" "--mix 0,0,0" \
  "--mix 1,1" "--rate-range 2:1" "--rate-range 1" "--rel-tol 1" "--steps 0" "--standstill-lean 1.3" \
  "--leg-disturbance 0.2" "--width 3" "--controller none" "--gamma1 -1" "--speed-control none" \
  "--lean0 0.2" "--speed-profile 0:0.5" "--controller swc-pd --kp 100" "--out m.json" \
  "--out out/c.csv --summary-out out/c.csv" "--model $SRC/data/models/fig3.json"; do
  rm -rf out && mkdir out
  # The defaults of this loop, each only where the case does not give the option itself.
  base=""
  for opt in "--model m.json" "--n 2" "--tmax 1" "--out out/c.csv" "--summary-out out/s.json"; do
    case " $args " in *" ${opt%% *} "*) ;; *) base="$base $opt" ;; esac
  done
  # shellcheck disable=SC2086
  "$SWC" convergence $base $args 2>stderr.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "convergence $args: exit code $rc, expected 2"
  { [ -z "$(ls out)" ] && cmp -s m.json "$MODEL"; } || fail "convergence $args: wrote a file"
  grep -q '^swc: error: ' stderr.txt || fail "convergence $args: message: $(cat stderr.txt)"
  grep -q 'At Most 1' stderr.txt && fail "convergence $args: an option given twice: $(cat stderr.txt)"
  [ "$(wc -l <stderr.txt)" -eq 1 ] || fail "convergence $args: more than one line: $(cat stderr.txt)"
done
finish
