#!/usr/bin/env bash
# swc sweep: two values of qbar on a tiny grid (one row each, the columns, the exact-zeroing
# contraction equal to cos(2 qbar)), bad input (exit 2, no file).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/fig3.json"

"$SWC" sweep --model "$MODEL" --qbar-range 0.2:0.3:2 --q-frac=-0.5:0.5:2 --pc=-1:1:2 \
  --search-points 3 --search-rounds 1 --tmax 3 --out sweep.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "sweep: exit code $rc: $(cat stderr.txt)"
header_of sweep.csv | grep -q '^qbar,contraction_closed_form,contraction_exact,contraction_pd,' ||
  fail "header: $(header_of sweep.csv)"
[ "$(rows_of sweep.csv | wc -l)" -eq 2 ] || fail "expected 2 rows"
rows_of sweep.csv | awk -F, '{ c = cos(2 * $1); if ((c - $2) ^ 2 > 1e-28 || (c - $3) ^ 2 > 1e-16) exit 1 }' ||
  fail "contraction is not cos(2 qbar)"
rows_of sweep.csv | awk -F, '$NF != "ok" { exit 1 }' || fail "a row's status is not ok"

for args in "--qbar-range 0.1:0.9:3" "--qbar-range 0.3:0.1:3" "--kp 0" "--pc0 -1" "--search-points 2"; do
  # shellcheck disable=SC2086
  "$SWC" sweep --model "$MODEL" $args --out bad.csv 2>stderr.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "sweep $args: exit code $rc, expected 2"
  [ -e bad.csv ] && fail "sweep $args: wrote a file"
  grep -q '^swc: error: ' stderr.txt || fail "sweep $args: message: $(cat stderr.txt)"
done
finish
