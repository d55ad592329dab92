#!/usr/bin/env bash
# swc fixed-point: the passive compass gait on a 3 degree slope (converged, the documented
# columns, the literature's fixed point, stable multipliers), a symmetric orbit with the mirror
# reset (multipliers on the unit circle, rank 2), a guess that does not converge (status, exit 1),
# and bad input (exit 2, no file).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/compass_slope.json"
HEADER="q1,q2,qd1,qd2,p1,p2,T,residual,status,lambda1_re,lambda1_im,lambda2_re,lambda2_im,lambda3_re,lambda3_im,modulus1,modulus2,modulus3,classification,certificate,section_trivial,floquet_status,iterations,rank,method"

"$SWC" fixed-point --model "$MODEL" --reset impact --x0=-0.2,0.3,1.0,0.3 --out gait.csv \
  2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "slope gait: exit code $rc: $(cat stderr.txt)"
[ "$(header_of gait.csv)" = "$HEADER" ] || fail "header: $(header_of gait.csv)"
[ "$(rows_of gait.csv | wc -l)" -eq 1 ] || fail "expected one row"
# Goswami, Thuilot & Espiau (1998), 3 degrees, a = b = 0.5, M/m = 2: post-impact state
# (-0.2187, 0.3234, 1.0918..1.0924, 0.3772..0.3774) in our sign convention; stable.
rows_of gait.csv | awk -F, '
  function near(a, b, t) { return a - b <= t && b - a <= t }
  { if ($9 != "converged" || !($8 <= 1e-10)) exit 1
    if (!near($1, -0.21867, 1e-4) || !near($2, 0.32339, 1e-4)) exit 2
    if (!near($3, 1.0924, 1e-3) || !near($4, 0.3774, 1e-3)) exit 3
    if (!near($1 + $2, 2 * 0.05235987755982988, 1e-12)) exit 4
    if ($19 != "stable" || !($16 < 1) || !($16 >= $17) || !($17 >= $18)) exit 5
    if ($22 != "ok" || $24 != 4 || !($21 <= 1e-8)) exit 6 }' ||
  fail "slope gait row (awk exit $?): $(rows_of gait.csv)"
contains stderr.txt "swc fixed-point: converged" || fail "report: $(cat stderr.txt)"

# The same gait by the CVODES route: multipliers agree with the saltation route to 1e-7.
"$SWC" fixed-point --model "$MODEL" --x0=-0.2,0.3,1.0,0.3 --method cvodes --out gait_cv.csv \
  2>/dev/null || fail "slope gait (cvodes): exit code $?"
paste -d, <(rows_of gait.csv) <(rows_of gait_cv.csv) | awk -F, '
  { n = 25; d = 0
    for (k = 10; k <= 15; ++k) { e = $k - $(k + n); if (e < 0) e = -e; if (e > d) d = e }
    if (!(d <= 1e-7)) exit 1 }' || fail "cvodes and saltation multipliers differ by > 1e-7"

# A symmetric orbit of the Fig. 3 model with the mirror reset (level ground; guess near the
# q1* = 0.5 orbit of `swc orbit`, x = (-0.5, 0.5, 3.380, 1.747)): conservative,
# multipliers on the unit circle, rank 2 (the energy and family directions).
"$SWC" fixed-point --model "$SRC/data/models/fig3.json" --reset mirror \
  --x0=-0.5,0.5,3.3,1.8 --out sym.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "symmetric orbit: exit code $rc: $(cat stderr.txt)"
[ "$(rows_of sym.csv | wc -l)" -eq 1 ] || fail "symmetric orbit: expected one row"
rows_of sym.csv | awk -F, '
  { if ($9 != "converged" || $24 != 2) exit 1
    for (k = 16; k <= 18; ++k) if ($k - 1 > 1e-6 || 1 - $k > 1e-6) exit 2
    if ($19 != "parabolic" && $19 != "elliptic") exit 3 }' ||
  fail "symmetric orbit row (awk exit $?): $(rows_of sym.csv)"

# A guess that does not converge: the row is written with its status, exit 1.
"$SWC" fixed-point --model "$MODEL" --x0=-0.2,0.3,1.0,0.3 --max-iterations 1 --out nc.csv \
  2>stderr.txt
rc=$?
[ "$rc" -eq 1 ] || fail "non-converging: exit code $rc, expected 1"
[ -e nc.csv ] || fail "non-converging: no file"
[ "$(rows_of nc.csv | wc -l)" -eq 1 ] || fail "non-converging: expected one row"
rows_of nc.csv | awk -F, '$9 == "converged" || $13 != "nan" { exit 1 }' ||
  fail "non-converging row: $(rows_of nc.csv)"
# A guess whose first stride falls (the terminal fall guard): status guess_flow_terminal, exit 1.
"$SWC" fixed-point --model "$MODEL" --x0=-1.2,-1.2,0,0 --out fell.csv 2>/dev/null
[ "$?" -eq 1 ] || fail "falling guess: expected exit 1"
[ "$(rows_of fell.csv | wc -l)" -eq 1 ] || fail "falling guess: expected one row"
rows_of fell.csv | awk -F, '$9 != "guess_flow_terminal" { exit 1 }' ||
  fail "falling guess row: $(rows_of fell.csv)"

# Bad input: exit 2, one error line, no file.
X0=--x0=-0.2,0.3,1.0,0.3
for args in "--x0=1,2,3" "--x0=0,0,nan,0" "$X0 --period 0" "$X0 --period 17" \
  "$X0 --reset bounce" "$X0 --tol -1" "$X0 --max-iterations 0" "$X0 --method magic" \
  "$X0 --set m1=-1" "$X0 --rtol 0.5"; do
  # shellcheck disable=SC2086
  "$SWC" fixed-point --model "$MODEL" $args --out bad.csv 2>stderr.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "fixed-point $args: exit code $rc, expected 2"
  [ -e bad.csv ] && fail "fixed-point $args: wrote a file"
  [ "$(wc -l <stderr.txt)" -eq 1 ] && grep -q '^swc: error: ' stderr.txt ||
    fail "fixed-point $args: message: $(cat stderr.txt)"
done
"$SWC" fixed-point --model "$MODEL" --x0=-0.2,0.3,1.0,0.3 --out /nonexistent/dir/x.csv \
  2>/dev/null
[ "$?" -eq 2 ] || fail "unwritable --out: expected exit 2"
finish
