#!/usr/bin/env bash
# swc floquet: one orbit from a swc fixed-point CSV and solved on the spot; --compare (saltation,
# jet, fd, cvodes agree to 1e-7 on the passive slope gait); a file point that is not a fixed point
# (status not_closed, exit 1); bad input (exit 2, no file).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/compass_slope.json"

"$SWC" fixed-point --model "$MODEL" --x0=-0.2,0.3,1.0,0.3 --out gait.csv 2>/dev/null ||
  fail "fixed-point: exit code $?"

"$SWC" floquet --model "$MODEL" --orbit gait.csv --compare --out cmp.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "floquet --compare: exit code $rc: $(cat stderr.txt)"
[ "$(header_of cmp.csv)" = "index,re,im,modulus,exponent_re,exponent_im,method,classification,certificate,period,status,v_q1_re,v_q1_im,v_q2_re,v_q2_im,v_p1_re,v_p1_im,v_p2_re,v_p2_im" ] ||
  fail "header: $(header_of cmp.csv)"
[ "$(rows_of cmp.csv | wc -l)" -eq 12 ] || fail "expected 3 multipliers x 4 routes"
for m in saltation jet fd cvodes; do
  [ "$(rows_of cmp.csv | awk -F, -v m=$m '$7 == m && $8 == "stable" && $11 == "ok"' | wc -l)" -eq 3 ] ||
    fail "route $m: not 3 stable ok rows"
  grep -qE "^ *$m: stable" stdout.txt || fail "route $m missing in the report: $(cat stdout.txt)"
done
# Every route agrees with saltation to 1e-7 (same index = same multiplier: distinct moduli or a
# conjugate pair, ordered alike).
rows_of cmp.csv | awk -F, '
  $7 == "saltation" { re[$1] = $2; im[$1] = $3; next }
  { d = sqrt(($2 - re[$1]) ^ 2 + ($3 - im[$1]) ^ 2); if (!(d <= 1e-7)) exit 1 }' ||
  fail "routes disagree by > 1e-7: $(cat stdout.txt)"
# The exponents are log(lambda) / T: real part log|lambda| / T < 0 for a stable gait.
rows_of cmp.csv | awk -F, '{ if (!($5 < 0) || ($5 - log($4) / $10) ^ 2 > 1e-20) exit 1 }' ||
  fail "exponents are not log(lambda)/T"
# Each row carries its unit eigenvector (q1, q2, p1, p2), re/im interleaved in columns 12..19.
rows_of cmp.csv | awk -F, '{ n = 0; for (c = 12; c <= 19; ++c) n += $c * $c; if ((n - 1) ^ 2 > 1e-20) exit 1 }' ||
  fail "eigenvector columns are not unit vectors"
grep -q 'max |lambda - lambda_saltation|' stdout.txt || fail "no differences printed"

# Solved on the spot, one route.
"$SWC" floquet --model "$MODEL" --x0=-0.2,0.3,1.0,0.3 --method cvodes --out one.csv >stdout.txt \
  2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "floquet --x0: exit code $rc: $(cat stderr.txt)"
[ "$(rows_of one.csv | awk -F, '$7 == "cvodes" && $11 == "ok"' | wc -l)" -eq 3 ] ||
  fail "floquet --x0 --method cvodes: rows: $(rows_of one.csv)"

# A file point that is not a fixed point: not_closed, exit 1, the CSV written with the status.
{ echo "q1,q2,qd1,qd2,status"; echo "-0.2,0.30471975511965977,1.0,0.3,converged"; } >notfix.csv
"$SWC" floquet --model "$MODEL" --orbit notfix.csv --out nc.csv >/dev/null 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "not a fixed point: exit code $rc, expected 1"
[ "$(rows_of nc.csv | wc -l)" -eq 1 ] || fail "not a fixed point: expected one row"
rows_of nc.csv | awk -F, '$11 != "not_closed" { exit 1 }' || fail "not_closed row: $(cat nc.csv)"
# A guess that does not converge: exit 1.
"$SWC" floquet --model "$MODEL" --x0=-0.2,0.3,1.0,0.3 --max-iterations 1 --out nc2.csv \
  >/dev/null 2>&1
[ "$?" -eq 1 ] || fail "non-converging guess: expected exit 1"
[ "$(rows_of nc2.csv | wc -l)" -eq 1 ] || fail "non-converging guess: expected one row"
rows_of nc2.csv | awk -F, '$11 == "ok" { exit 1 }' || fail "non-converging guess row"

# Bad input: exit 2, one error line, no file.
{ echo "q1,q2,qd1,qd2,status"; echo "-0.2,0.3,1.0,0.3,no_convergence"; } >failed.csv
{ echo "q1,q2,qd1"; echo "-0.2,0.3,1.0"; } >narrow.csv
{ echo "q1,q2,qd1,qd2"; echo "-0.2,abc,1.0,0.3"; } >garbage.csv
for args in "" "--from gait.csv --x0=-0.2,0.3,1,0.3" "--from gait.csv --row 1" \
  "--from gait.csv --row -1" "--from missing.csv" "--from failed.csv" "--from narrow.csv" \
  "--from garbage.csv" "--from gait.csv --method magic" "--from gait.csv --period 0" \
  "--x0=1,2" "--from gait.csv --set b=2"; do
  # shellcheck disable=SC2086
  "$SWC" floquet --model "$MODEL" $args --out bad.csv >/dev/null 2>stderr.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "floquet $args: exit code $rc, expected 2"
  [ -e bad.csv ] && fail "floquet $args: wrote a file"
  [ "$(wc -l <stderr.txt)" -eq 1 ] && grep -q '^swc: error: ' stderr.txt ||
    fail "floquet $args: message: $(cat stderr.txt)"
done
finish
