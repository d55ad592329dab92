#!/usr/bin/env bash
# swc fix-surface and swc orbit: a small surface (every grid point keeps its row, converged rows
# have residual <= 1e-10, fixR/shooting cross-check pairs agree to 1e-8), one orbit, bad input
# (exit 2, no file) and a non-converged orbit (exit 1, status in the file).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/fig3.json"
HEADER="q1,q2,p1,p2,qd1,qd2,T,H0,family,residual,method,status,lambda1_re,lambda1_im,lambda2_re,lambda2_im,lambda3_re,lambda3_im,classification,certificate,floquet_status"
SMALL=(--n-q1 4 --n-family 5 --scan-n1 41 --scan-n2 81 --cross-checks 5)

"$SWC" fix-surface --model "$MODEL" "${SMALL[@]}" --out fix.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "fix-surface: exit code $rc: $(cat stderr.txt)"
grep -qE '^swc fix-surface: [0-9]+ of 20 grid points converged' stderr.txt ||
  fail "fix-surface report: $(cat stderr.txt)"
[ "$(header_of fix.csv)" = "$HEADER" ] || fail "header: $(header_of fix.csv)"
[ "$(rows_of fix.csv | wc -l)" -eq 30 ] || fail "expected 20 grid + 10 cross-check rows"
rows_of fix.csv | awk -F, 'NF != 21 { exit 1 } $12 == "converged" && !($10 <= 1e-10) { exit 1 }' ||
  fail "a converged row has residual > 1e-10 or a row has the wrong width"
[ "$(rows_of fix.csv | head -20 | awk -F, '$12 == "converged"' | wc -l)" -ge 10 ] ||
  fail "fewer than 10 of 20 grid points converged"
# Multipliers: every converged grid row has them (on the unit circle to 1e-6, a class, a
# certificate <= 1e-6); the others have NaN and not_computed.
rows_of fix.csv | head -20 | awk -F, '
  $12 == "converged" { if ($21 != "ok" || $19 == "none" || !($20 <= 1e-6)) exit 1
    for (k = 13; k <= 17; k += 2) { m = sqrt($k * $k + $(k + 1) * $(k + 1))
      if (m - 1 > 1e-6 || 1 - m > 1e-6) exit 1 } }
  $12 != "converged" { if ($13 != "nan" || $21 != "not_computed") exit 1 }' ||
  fail "multiplier columns wrong on the grid rows"
rows_of fix.csv | tail -10 | awk -F, '$21 != "not_computed" || $13 != "nan" { exit 1 }' ||
  fail "cross-check rows should have no multipliers"
# Cross-check pairs: a fixR row followed by its shooting row; converged pairs agree to 1e-8.
rows_of fix.csv | tail -10 | awk -F, '
  NR % 2 == 1 { if ($11 != "fixR") exit 1; for (k = 1; k <= 4; ++k) f[k] = $k; s = $12; next }
  { if ($11 != "shooting") exit 1
    if (s == "converged" && $12 == "converged") {
      d = 0; for (k = 1; k <= 4; ++k) d += ($k - f[k]) ^ 2
      if (sqrt(d) > 1e-8) exit 1 } }' || fail "cross-check pairs disagree or are malformed"

"$SWC" orbit --model "$MODEL" --q1 0.5 --out orbit.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "orbit: exit code $rc: $(cat stderr.txt)"
[ "$(header_of orbit.csv)" = "t,q1,q2,p1,p2,qd1,qd2,H0" ] || fail "orbit header"
[ "$(rows_of orbit.csv | wc -l)" -ge 100 ] || fail "orbit: fewer than 100 rows at dt = 0.002 s"
rows_of orbit.csv | awk -F, 'NR == 1 { h = $8; q = $2 } { if ($8 - h > 1e-9 || h - $8 > 1e-9) exit 1 }
  END { if (q + 0.5 > 1e-12 || q + 0.5 < -1e-12 || $2 - 0.5 > 1e-9 || 0.5 - $2 > 1e-9) exit 1 }' ||
  fail "orbit: H0 not conserved or the ends are not R(z*) and z*"

# Bad input: exit 2, no file.
for args in "--n-family 0" "--q1-max 2.0" "--tol -1" "--set slope=0.1"; do
  # shellcheck disable=SC2086
  "$SWC" fix-surface --model "$MODEL" $args --out bad.csv 2>stderr.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "fix-surface $args: exit code $rc, expected 2"
  [ -e bad.csv ] && fail "fix-surface $args: wrote a file"
  grep -q '^swc: error: ' stderr.txt || fail "fix-surface $args: message: $(cat stderr.txt)"
done
"$SWC" orbit --model "$MODEL" --q1 1.7 --out bad.csv 2>/dev/null
[ "$?" -eq 2 ] || fail "orbit --q1 1.7: expected exit 2"
[ -e bad.csv ] && fail "orbit --q1 1.7: wrote a file"

# A family parameter far outside the surface: reported (exit 1), the file says why.
"$SWC" orbit --model "$MODEL" --q1 0.5 --family 5.0 --out far.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 1 ] || fail "orbit --family 5: exit code $rc, expected 1: $(cat stderr.txt)"
contains far.csv "status " || fail "orbit --family 5: no status in the file"
[ "$(rows_of far.csv | wc -l)" -eq 0 ] || fail "orbit --family 5: unexpected rows"
finish
