#!/usr/bin/env bash
# swc bench --system five_link on a tiny workload: every method and CVODES configuration in the
# CSV, the batched error the same on all cores and on one (bitwise: the paths are bitwise equal),
# a peer named; bad input exits 2 with nothing written.
source "$(dirname "$0")/lib.sh" "$@"
mkdir out
"$SWC" bench --system five_link --n 8 --cvodes-n 2 --cvodes-rtol 1e-8 --t-end 0.5 --out out/b.csv \
  >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "bench --system five_link: exit $rc: $(cat stderr.txt)"
val() { awk -F, -v f="$1" -v m="$2" '!/^#/ && $1 == f && $2 == m { print $4 }' out/b.csv; }
for m in batched_all_cores batched_1_core cvodes_bdf_newton_rtol_1e-08 cvodes_adams_newton_rtol_1e-08 \
  cvodes_adams_fixed_point_rtol_1e-08; do
  [ -n "$(val per_trajectory "$m")" ] || fail "no per_trajectory row for $m"
  [ -n "$(val final_state_error "$m")" ] || fail "no final_state_error row for $m"
done
e1=$(val final_state_error batched_all_cores)
e2=$(val final_state_error batched_1_core)
[ "$e1" = "$e2" ] || fail "batched errors differ: all cores $e1, 1 core $e2"
awk -F, '!/^#/ && $1 == "peer" { found = 1 } END { exit !found }' out/b.csv || fail "no peer row"
grep -q "^peer at matched accuracy: cvodes_" stdout.txt || fail "no peer line in the report"
grep -q "load average at start" stdout.txt || fail "no load average in the report"

expect_bad "--system = x: expected compass or five_link" bench --system x --out out/b.csv
expect_bad "--ref-n is not supported with --system five_link" bench --system five_link --ref-n 4 --out out/b.csv
expect_bad "--seed is not supported with --system compass" bench --seed 3 --out out/b.csv
expect_bad "cvodes-n = 20 is invalid: expected 2 <= cvodes-n <= n" bench --system five_link --n 10 \
  --cvodes-n 20 --out out/b.csv
expect_bad "t-end = 0 is invalid" bench --system five_link --t-end 0 --out out/b.csv
finish
