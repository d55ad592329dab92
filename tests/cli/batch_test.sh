#!/usr/bin/env bash
# swc batch: grid and CSV inputs, one row per trajectory in input order, bad input (exit 2, no
# file), and bitwise agreement of the rows across widths and with swc simulate's final states.
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/fig3.json"
COMMON=(--model "$MODEL" --controller swc-pd --qbar 0.3 --tmax 1.5)
HEADER="index,termination,t_final,q1,q2,qd1,qd2,events,steps,H0,Hc"

# --- Grid: 2 x 3 states on the manifold (exact binary values); q1 varies slowest. ---
"$SWC" batch "${COMMON[@]}" --grid q1=-0.25:-0.125:2,qd1=0.5:1.5:3 --manifold --out grid.csv \
  >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "grid: exit code $rc: $(cat stderr.txt)"
[ -s stdout.txt ] && fail "grid: unexpected stdout: $(cat stdout.txt)"
[ "$(wc -l <stderr.txt)" -eq 1 ] || fail "grid: expected one line on stderr: $(cat stderr.txt)"
grep -qE '^swc batch: 6 trajectories \([0-9]+ lanes, [0-9]+ threads, .*\): [0-9]+ (reached_t_end|fell|zeno)' \
  stderr.txt || fail "grid: report line: $(cat stderr.txt)"
[ "$(header_of grid.csv)" = "$HEADER" ] || fail "grid header: $(header_of grid.csv)"
head -1 grid.csv | grep -qE '^# swc [0-9]+\.[0-9]+\.[0-9]+$' || fail "grid.csv: no version line"
# --threads 0 means the CPUs the process may use: one under `taskset -c 0`, the same rows.
if command -v taskset >/dev/null; then
  taskset -c 0 "$SWC" batch "${COMMON[@]}" --grid q1=-0.25:-0.125:2,qd1=0.5:1.5:3 --manifold \
    --threads 0 --out pinned.csv 2>stderr.txt || fail "taskset run: $(cat stderr.txt)"
  grep -qE '^swc batch: 6 trajectories \([0-9]+ lanes, 1 threads' stderr.txt ||
    fail "taskset -c 0 --threads 0: not one thread: $(cat stderr.txt)"
  cmp -s <(rows_of grid.csv) <(rows_of pinned.csv) || fail "taskset run: rows differ"
fi
contains grid.csv "# command: " || fail "grid.csv: no command line"
[ "$(rows_of grid.csv | wc -l)" -eq 6 ] || fail "grid: expected 6 rows, got $(rows_of grid.csv | wc -l)"
rows_of grid.csv | awk -F, '$1 != NR - 1 { exit 1 } NF != 11 { exit 1 }' ||
  fail "grid: index column not 0..5 or wrong width"

# --- CSV input: the same six states in reverse order, columns shuffled, comments, an extra
# column. Row k of the result must equal row 5-k of the grid result (same lanes arithmetic). ---
{
  echo "# initial states, reversed"
  echo "qd2,label,q1,q2,qd1"
  for q1 in -0.125 -0.25; do
    for qd1 in 1.5 1.0 0.5; do
      echo "$(awk -v v="$qd1" 'BEGIN { print -v }'),s,$q1,$(awk -v v="$q1" 'BEGIN { print -v }'),$qd1"
      echo "# between rows"
    done
  done
} >x0.csv
"$SWC" batch "${COMMON[@]}" --x0-csv x0.csv --out csv.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "csv: exit code $rc: $(cat stderr.txt)"
[ "$(rows_of csv.csv | wc -l)" -eq 6 ] || fail "csv: expected 6 rows"
paste -d'|' <(rows_of grid.csv | cut -d, -f2- | tac) <(rows_of csv.csv | cut -d, -f2-) |
  awk -F'|' '$1 != $2 { print "row " NR ": " $1 " vs " $2; bad = 1 } END { exit bad }' >&2 ||
  fail "csv rows are not the grid rows in reverse input order"

# --- Bitwise agreement: width 1 (the scalar path) and the widest width give the same table, and
# each row is swc simulate's run to the last bit (CSV cells have 17 digits, the JSON summary the
# shortest round-trip form: both give back the double exactly; -0 and +0 are told apart). ---
printf 'q1,q2,qd1,qd2\n-0.3,0.3,1.2,-1.2\n-0.28,0.29,2.5,-2.4\n-0.1,0.1,0.7,-0.7\n' >three.csv
for width in 1 0; do
  "$SWC" batch "${COMMON[@]}" --x0-csv three.csv --width "$width" --threads 2 --out w$width.csv \
    2>stderr.txt || fail "width $width: exit $?: $(cat stderr.txt)"
  [ "$(rows_of w$width.csv | wc -l)" -eq 3 ] || fail "width $width: expected 3 rows"
  for k in 1 2 3; do
    row="$(rows_of w$width.csv | sed -n "${k}p")"
    x0="$(sed -n "$((k + 1))p" three.csv)"
    "$SWC" simulate "${COMMON[@]}" --x0="$x0" --summary-out sim$k.json 2>stderr.txt ||
      fail "simulate $x0: exit $?: $(cat stderr.txt)"
    python3 - "$row" sim$k.json <<'PY' || fail "width $width row $k is not bitwise swc simulate's run"
import json, struct, sys
bits = lambda v: struct.pack("<d", float(v))
row = sys.argv[1].split(",")
s = json.load(open(sys.argv[2]))
assert row[1] == s["termination"], (row[1], s["termination"])
assert bits(row[2]) == bits(s["t_final"]), (row[2], s["t_final"])
for a, b in zip(row[3:7], s["x_final"]):
    assert bits(a) == bits(b), (row[3:7], s["x_final"])
PY
  done
done
cmp -s <(rows_of w1.csv) <(rows_of w0.csv) || fail "width 1 and the widest width differ: $(diff <(rows_of w1.csv) <(rows_of w0.csv))"

# --- Bad input: exit 2, one error line naming the problem, no output file. ---
mkdir bad
printf 'q1,q2,qd1,qd2\n-0.3,0.3,1,-1\n-0.3,0.3,1\n' >bad/short.csv
printf '# c\nq1,q2,qd1,qd2\n-0.3,0.3,1,-1\n-0.3,0.3,nan,-1\n' >bad/nan.csv
printf 'q1,q2,qd1\n-0.3,0.3,1\n' >bad/nocol.csv
batch_refused() {
  local expected="$1"
  shift
  expect_bad "$expected" batch "${COMMON[@]}" "$@" --out out/out.csv
}
batch_refused "line 3 has 3 cells: expected 4" --x0-csv bad/short.csv
batch_refused "line 4: qd1 = 'nan'" --x0-csv bad/nan.csv
batch_refused "no column qd2" --x0-csv bad/nocol.csv
batch_refused "cannot be read" --x0-csv bad/missing.csv
batch_refused "--grid 'w=0:1:3'" --grid w=0:1:3
batch_refused "integer 1 <= N <= 1e7" --grid q1=0:1:2.5
batch_refused "lists q2 with --manifold" --grid q2=0:1:3 --manifold
batch_refused "excludes --grid" --grid q1=0:1:3 --x0-csv x0.csv
batch_refused "missing initial states"
"$SWC" batch "${COMMON[@]}" --grid q1=0:1:3 >stdout.txt 2>stderr.txt
[ $? -eq 2 ] || fail "batch without --out: expected exit 2"
finish
