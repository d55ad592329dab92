#!/usr/bin/env bash
# swc continue: a short continuation of the passive compass gait in the slope (rows, residuals,
# multipliers, the special-points file), a symmetric family of Fig. 3 in H0 (its fold), bad input
# (exit 2, no file) and a start that does not converge (exit 1, the failed start row kept).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/compass_slope.json"
FIG3="$SRC/data/models/fig3.json"
HEADER="branch,index,param,q1,q2,p1,p2,period,T,residual,map_residual,iterations,stability,type,status,lambda1_re,lambda1_im,lambda2_re,lambda2_im,lambda3_re,lambda3_im"
BHEADER="param,type,branch,q1,q2,p1,p2,period,T,mult1_re,mult1_im,mult2_re,mult2_im,symmetry,symmetry_breaking,accuracy,located,residual,map_residual,stability_before,stability_after"
# The 3 degree gait, just after the impact (relaxed onto the stable gait by --relax).
GAIT=(--model "$MODEL" --x0=-0.2,0.3,1.1,0.3 --relax 40)

"$SWC" continue "${GAIT[@]}" --after-reset --param slope --from 0.05235987755982988 --to 0.06 --ds 0.004 \
  --out br.csv --bifurcations-out bif.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "slope continuation: exit code $rc: $(cat stderr.txt)"
[ "$(header_of br.csv)" = "$HEADER" ] || fail "branch header: $(header_of br.csv)"
[ "$(header_of bif.csv)" = "$BHEADER" ] || fail "bifurcation header: $(header_of bif.csv)"
[ "$(rows_of br.csv | wc -l)" -ge 3 ] || fail "fewer than 3 branch rows"
# converged rows: residual <= 1e-10, slope inside [from, to], 21 cells, stable (|lambda| < 1 at
# these slopes, well below the first period doubling)
rows_of br.csv | awk -F, 'NF != 21 { exit 1 }
  $15 == "converged" { if (!($10 <= 1e-10)) exit 1; if ($3 < 0.0523598775 || $3 > 0.06 + 1e-12) exit 1
                       if ($13 != "stable") exit 1 }' ||
  fail "a converged row has residual > 1e-10, a parameter outside the range or is not stable"
# the last row ends the branch at the bound
rows_of br.csv | tail -1 | awk -F, '{ if ($14 != "end" || $3 < 0.06 - 1e-12) exit 1 }' ||
  fail "the branch does not end at slope = 0.06: $(rows_of br.csv | tail -1)"
# touchdown on the section: q1 + q2 = 2 slope
rows_of br.csv | awk -F, '$15 == "converged" { d = $4 + $5 - 2 * $3; if (d > 1e-12 || d < -1e-12) exit 1 }' ||
  fail "a row is not on the touchdown section"
[ "$(rows_of bif.csv | wc -l)" -eq 0 ] || fail "special points between 3.0 and 3.4 deg: $(rows_of bif.csv)"

# A symmetric family of Fig. 3 along H0 at q1* = 0.5 from the orbit of swc orbit: it has a fold
# (the minimum of H0 along the family); the trivial multipliers are {1, 1, -1}. The start is the
# orbit's first row (t = 0, just after the reset), as --x0 is in every orbit command.
"$SWC" orbit --model "$FIG3" --q1 0.5 --out orbit.csv 2>/dev/null || fail "orbit failed"
Z=$(rows_of orbit.csv | head -1 | awk -F, '{ printf "%.17g,%.17g,%.17g,%.17g", $2, $3, $6, $7 }')
ZT=$(rows_of orbit.csv | tail -1 | awk -F, '{ printf "%.17g,%.17g,%.17g,%.17g", $2, $3, $6, $7 }')
H=$(rows_of orbit.csv | tail -1 | awk -F, '{ printf "%.17g", $8 }')
# (--fixed 0.5: the flow from the post-reset state reaches touchdown at q1 = 0.5 to the
# integrator's tolerance, not to the bit.)
"$SWC" continue --model "$FIG3" --reset mirror --param H0 --x0="$Z" --fixed 0.5 --from "$H" \
  --to "$(awk -v h="$H" 'BEGIN { printf "%.17g", h - 3 }')" \
  --hi "$(awk -v h="$H" 'BEGIN { printf "%.17g", h + 0.5 }')" --ds 0.05 --max-points 60 \
  --out fam.csv --bifurcations-out fambif.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "family continuation: exit code $rc: $(cat stderr.txt)"
[ "$(rows_of fam.csv | wc -l)" -ge 10 ] || fail "family continuation: fewer than 10 rows"
rows_of fam.csv | awk -F, '$15 == "converged" { if (!($11 <= 1e-9)) exit 1; if ($13 != "neutral") exit 1
  if ($4 != 0.5) exit 1 }' || fail "a family row is not a neutral symmetric orbit at q1* = 0.5"
rows_of fambif.csv | awk -F, '$2 == "fold" { n++ } END { if (n < 1) exit 1 }' ||
  fail "no fold along the H0 family: $(cat stderr.txt)"
# The same family from its touchdown state (the orbit's last row) with --before-reset: the same
# first point.
"$SWC" continue --model "$FIG3" --reset mirror --param H0 --x0="$ZT" --before-reset --fixed 0.5 --from "$H" \
  --to "$(awk -v h="$H" 'BEGIN { printf "%.17g", h - 3 }')" --max-points 2 --out fam2.csv 2>stderr.txt ||
  fail "family from the touchdown state with --before-reset: $(cat stderr.txt)"
[ "$(rows_of fam.csv | wc -l)" -ge 2 ] && [ "$(rows_of fam2.csv | wc -l)" -ge 1 ] ||
  fail "family rows: $(rows_of fam.csv | wc -l), $(rows_of fam2.csv | wc -l)"
paste -d, <(rows_of fam.csv | head -1) <(rows_of fam2.csv | head -1) | awk -F, '
  { for (i = 4; i <= 7; i++) { d = $i - $(i + 21); if (d < 0) d = -d; if (d > 1e-9) exit 1 } }' ||
  fail "the start from --before-reset differs: $(rows_of fam.csv | head -1) vs $(rows_of fam2.csv | head -1)"
# --x0 is the state after the reset by default: --after-reset is accepted and changes nothing.
"$SWC" continue "${GAIT[@]}" --param slope --from 0.05235987755982988 --to 0.06 --ds 0.004 \
  --out br_default.csv 2>/dev/null || fail "slope continuation without --after-reset failed"
[ "$(rows_of br_default.csv)" = "$(rows_of br.csv)" ] ||
  fail "--after-reset changed the branch"

# Bad input: exit 2, one error line, no file.
bad() { expect_bad "" continue "$@" --out out/bad.csv; }
bad "${GAIT[@]}" --param mass --from 0.05 --to 0.06
bad "${GAIT[@]}" --param slope --from 0.05 --to 0.05
bad "${GAIT[@]}" --param slope --from 0.05 --to 0.06 --period 0
bad "${GAIT[@]}" --param slope --from 0.05 --to 0.06 --ds -1
bad "${GAIT[@]}" --param slope --from 0.05 --to 0.06 --reset sideways
bad "${GAIT[@]}" --param q1 --from 0.5 --to 0.6
bad "${GAIT[@]}" --param m2 --from -1 --to 5
bad --model "$MODEL" --param slope --from 0.05 --to 0.06
bad "${GAIT[@]}" --param slope --from nan --to 0.06
bad "${GAIT[@]}" --after-reset --before-reset --param slope --from 0.05 --to 0.06
bad --model "$MODEL" --start br.csv --before-reset --param slope --from 0.05 --to 0.06

# A start that does not converge: exit 1, the file holds the failed start row.
"$SWC" continue --model "$MODEL" --x0=0.9,-0.8,30,-40 --param slope --from 0.05 --to 0.06 \
  --out fail.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 1 ] || fail "non-converged start: expected exit 1, got $rc: $(cat stderr.txt)"
[ "$(rows_of fail.csv | wc -l)" -eq 1 ] || fail "non-converged start: expected one row"
rows_of fail.csv | awk -F, '{ if ($15 == "converged" || $14 != "start") exit 1 }' ||
  fail "the failed start row: $(rows_of fail.csv)"

finish
