#!/usr/bin/env bash
# swc verify: a small run of both theorems on both models (every check passes: exit 0, one CSV
# row per check with ok = 1 and max_value <= tolerance), a failing run (a tolerance below what
# the integrator can reach: exit 1, file still written with ok = 0), bad input (exit 2, no file),
# and swc reduced (Fig. 4 start with R1 ends stopped_at_L+ with the accumulation in the comments).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/fig3.json"
HEADER="theorem,model,claim,samples,passed,failed_runs,max_value,tolerance,ok,events,worst"

"$SWC" verify --model "$MODEL" --qbar 0.3 --samples 40 --out v.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "verify: exit code $rc: $(cat stderr.txt)"
grep -qE '^swc verify: 14 of 14 checks passed' stderr.txt || fail "verify report: $(cat stderr.txt)"
[ "$(header_of v.csv)" = "$HEADER" ] || fail "header: $(header_of v.csv)"
[ "$(rows_of v.csv | wc -l)" -eq 14 ] || fail "expected 14 check rows"
rows_of v.csv | awk -F, 'NF != 11 || $9 != 1 || !($7 <= $8) || $4 < 20 || $5 != $4 { exit 1 }' ||
  fail "a check row is not passed or is malformed: $(rows_of v.csv)"
[ "$(rows_of v.csv | awk -F, '$1 == "3.1"' | wc -l)" -eq 4 ] || fail "expected 4 Theorem 3.1 rows"
contains v.csv "# command: " || fail "no provenance"
# The checks' wall times: one comment line, one value per row (not in the rows: not results).
[ "$(grep -c '^# seconds per check (row order): ' v.csv)" -eq 1 ] || fail "no timing line"
[ "$(grep '^# seconds per check' v.csv | cut -d: -f2 | tr ',' '\n' | grep -cE '^ ?[0-9]+\.[0-9]{3}$')" \
  -eq 14 ] || fail "timing line: $(grep '^# seconds' v.csv)"
# Two runs with the same arguments: byte-identical rows.
"$SWC" verify --model "$MODEL" --qbar 0.3 --samples 40 --out v2.csv 2>/dev/null || fail "second run"
cmp -s <(rows_of v.csv) <(rows_of v2.csv) || fail "two runs' rows differ"

# A return tolerance no integrator meets: the check fails, exit 1, the file says so.
"$SWC" verify --model "$MODEL" --samples 10 --dynamics reduced --return-tol 1e-18 --out f.csv \
  2>stderr.txt
rc=$?
[ "$rc" -eq 1 ] || fail "failing verify: exit code $rc (expected 1): $(cat stderr.txt)"
[ -f f.csv ] || fail "failing verify wrote no file"
[ "$(rows_of f.csv | wc -l)" -eq 7 ] || fail "failing verify: expected 7 check rows (reduced model)"
rows_of f.csv | awk -F, '$3 == "M_i1_period_one_return" && $9 == 0 { found = 1 } END { exit !found }' ||
  fail "the failed check is not marked ok = 0"
grep -q "FAILED Theorem 3.1" stderr.txt || fail "no FAILED line: $(cat stderr.txt)"

# Bad input: exit 2, one error line naming the parameter, no file.
for args in "--qbar 0.9" "--qbar nan" "--samples 0" "--dynamics both3" "--margin 0.7"; do
  # shellcheck disable=SC2086
  "$SWC" verify --model "$MODEL" $args --out bad.csv 2>stderr.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "verify $args: exit code $rc (expected 2)"
  [ ! -e bad.csv ] || fail "verify $args left a file"
  grep -qE '^swc: error: ' stderr.txt || fail "verify $args: $(cat stderr.txt)"
done
grep -q "margin" stderr.txt || fail "the margin error does not name the parameter: $(cat stderr.txt)"

# swc reduced: Fig. 4's start with R1 stops at L+ = (+-0.3, 0).
"$SWC" reduced --model "$MODEL" --qbar 0.3 --q0 -0.3 --p0 1.5 --reset impact --tmax 20 \
  --out r.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "reduced: exit code $rc: $(cat stderr.txt)"
grep -qE '^swc reduced: stopped_at_L\+ at t=' stderr.txt || fail "reduced report: $(cat stderr.txt)"
[ "$(header_of r.csv)" = "t,q,p,Hc" ] || fail "reduced header: $(header_of r.csv)"
grep -qE '^# accumulation: t_inf = [0-9.]+ s' r.csv || fail "no accumulation estimate in r.csv"
"$SWC" reduced --model "$MODEL" --q0 0.5 --out bad.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 2 ] && [ ! -e bad.csv ] && grep -q "q0" stderr.txt ||
  fail "reduced --q0 0.5: exit $rc: $(cat stderr.txt)"
finish
