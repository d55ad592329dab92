#!/usr/bin/env bash
# CSV inputs through the one reader (io/csv_reader.h): the same file with LF and with CRLF line
# ends, with and without a trailing newline, gives the same results in every command that reads
# CSV (batch --x0-csv, floquet --orbit, continue --orbit); a row whose status is not converged is
# never used as a start. The odd inputs themselves (empty, header only, NaN cells, quotes, wrong
# cell counts) are tested once, in tests/io/csv_reader_test.cc.
source "$(dirname "$0")/lib.sh" "$@"
FIG3="$SRC/data/models/fig3.json"
SLOPE="$SRC/data/models/compass_slope.json"
crlf() { sed 's/$/\r/' "$1" >"$2"; }
no_final_newline() { printf '%s' "$(cat "$1")" >"$2"; }

# batch --x0-csv
printf '# states\nq1,q2,qd1,qd2\n-0.2,0.2,1,-1\n-0.25,0.25,1.5,-1.5\n' >x0.csv
crlf x0.csv x0_crlf.csv
no_final_newline x0_crlf.csv x0_crlf_nonl.csv
for f in x0.csv x0_crlf.csv x0_crlf_nonl.csv; do
  "$SWC" batch --model "$FIG3" --tmax 0.5 --x0-csv "$f" --out "b_$f" 2>stderr.txt ||
    fail "batch --x0-csv $f: exit $?: $(cat stderr.txt)"
  [ "$(rows_of "b_$f" | wc -l)" -eq 2 ] || fail "batch --x0-csv $f: expected 2 rows"
done
cmp -s <(rows_of b_x0.csv) <(rows_of b_x0_crlf.csv) || fail "batch: CRLF rows differ from LF rows"
cmp -s <(rows_of b_x0.csv) <(rows_of b_x0_crlf_nonl.csv) ||
  fail "batch: CRLF rows without a final newline differ from LF rows"

# floquet --orbit: a fixed-point CSV of swc itself, and its CRLF copy.
"$SWC" fixed-point --model "$SLOPE" --x0=-0.2,0.3,1.0,0.3 --out gait.csv 2>stderr.txt ||
  fail "fixed-point: exit $?: $(cat stderr.txt)"
[ "$(rows_of gait.csv | wc -l)" -eq 1 ] || fail "fixed-point: expected one row"
crlf gait.csv gait_crlf.csv
for f in gait.csv gait_crlf.csv; do
  "$SWC" floquet --model "$SLOPE" --orbit "$f" --out "f_$f" >/dev/null 2>stderr.txt ||
    fail "floquet --orbit $f: exit $?: $(cat stderr.txt)"
  [ "$(rows_of "f_$f" | wc -l)" -eq 3 ] || fail "floquet --orbit $f: expected 3 multiplier rows"
done
cmp -s <(rows_of f_gait.csv) <(rows_of f_gait_crlf.csv) || fail "floquet: CRLF rows differ"

# continue --orbit: the CRLF gait file starts the same branch; a CRLF file whose only row failed
# is refused (the status column must be read through the '\r').
for f in gait.csv gait_crlf.csv; do
  "$SWC" continue --model "$SLOPE" --orbit "$f" --after-reset --param slope \
    --from 0.05235987755982988 --to 0.054 --ds 0.004 --max-points 3 --out "c_$f" 2>stderr.txt ||
    fail "continue --orbit $f: exit $?: $(cat stderr.txt)"
  [ "$(rows_of "c_$f" | wc -l)" -ge 2 ] || fail "continue --orbit $f: fewer than 2 rows"
done
cmp -s <(rows_of c_gait.csv) <(rows_of c_gait_crlf.csv) || fail "continue: CRLF rows differ"
printf 'q1,q2,qd1,qd2,status\r\n-0.2,0.3,1.1,0.3,failed\r\n' >failed_crlf.csv
"$SWC" continue --model "$SLOPE" --orbit failed_crlf.csv --after-reset --param slope --from 0.05 \
  --to 0.06 --out c_failed.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 2 ] || fail "continue --orbit with only a failed row: exit $rc, expected 2"
contains stderr.txt "has no converged data row" || fail "message: $(cat stderr.txt)"
[ -e c_failed.csv ] && fail "continue --orbit failed_crlf.csv wrote c_failed.csv"
finish
