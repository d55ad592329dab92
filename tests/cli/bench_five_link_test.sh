#!/usr/bin/env bash
# swc bench --system five_link on a tiny workload: every method and CVODES configuration under
# both atol rules in the CSV (at one rtol, then the whole sweep), the batched error the same on all cores and on one
# (bitwise: the paths are bitwise equal), the peer the one the rule picks from the CSV's own rows;
# bad input exits 2 with nothing written.
source "$(dirname "$0")/lib.sh" "$@"
mkdir out
"$SWC" bench --system five_link --n 8 --cvodes-n 2 --cvodes-rtol 1e-8 --t-end 0.5 --out out/b.csv \
  >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "bench --system five_link: exit $rc: $(cat stderr.txt)"
val() { awk -F, -v f="$1" -v m="$2" '!/^#/ && $1 == f && $2 == m { print $4 }' "${3:-out/b.csv}"; }
cv=()
for c in bdf_newton adams_newton adams_fixed_point; do
  cv+=("cvodes_${c}_rtol_1e-08_atol_1e-10" "cvodes_${c}_rtol_1e-08_atol_1e-08")
done
for m in batched_all_cores batched_1_core "${cv[@]}"; do
  for f in per_trajectory final_state_error terminations_differing rtol atol ratio_over_batched_all_cores; do
    [ -n "$(val "$f" "$m")" ] || fail "no $f row for $m"
  done
done
for m in "${cv[@]}"; do
  [ "$(val rtol "$m")" = "1e-08" ] || fail "rtol row of $m is not 1e-08"
done
[ "$(val atol cvodes_adams_newton_rtol_1e-08_atol_1e-08)" = "1e-08" ] || fail "atol row of adams_newton (atol = rtol) is not 1e-08"
e1=$(val final_state_error batched_all_cores)
e2=$(val final_state_error batched_1_core)
[ "$e1" = "$e2" ] || fail "batched errors differ: all cores $e1, 1 core $e2"
check_peer out/b.csv batched_all_cores
grep -q "^peer at matched accuracy: cvodes_" stdout.txt || fail "no peer line in the report"
grep -q "load average at start" stdout.txt || fail "no load average in the report"

# The whole sweep: 3 configurations x 2 atol rules x rtol 1e-6 .. 1e-13.
"$SWC" bench --system five_link --n 4 --cvodes-n 2 --t-end 0.3 --out out/s.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "bench --system five_link (sweep): exit $rc: $(cat stderr.txt)"
rows=$(awk -F, '!/^#/ && $1 == "per_trajectory" && $2 ~ /^cvodes_/' out/s.csv | wc -l)
[ "$rows" -eq 48 ] || fail "the sweep has $rows CVODES rows, expected 48"
for c in bdf_newton adams_newton adams_fixed_point; do
  for e in 6 7 8 9 10 11 12 13; do
    for m in "$(printf 'cvodes_%s_rtol_1e-%02d_atol_1e-%02d' "$c" "$e" $((e + 2)))" \
      "$(printf 'cvodes_%s_rtol_1e-%02d_atol_1e-%02d' "$c" "$e" "$e")"; do
      [ -n "$(val per_trajectory "$m" out/s.csv)" ] || fail "no sweep row $m"
    done
  done
done
check_peer out/s.csv batched_all_cores

expect_bad "--system = x: expected compass, five_link or five_link_swc" bench --system x --out out/b.csv
expect_bad "--ref-n is not supported with --system five_link" bench --system five_link --ref-n 4 --out out/b.csv
expect_bad "--seed is not supported with --system compass" bench --seed 3 --out out/b.csv
expect_bad "cvodes-n = 20 is invalid: expected 2 <= cvodes-n <= n" bench --system five_link --n 10 \
  --cvodes-n 20 --out out/b.csv
expect_bad "t-end = 0 is invalid" bench --system five_link --t-end 0 --out out/b.csv
finish
