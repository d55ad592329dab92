#!/usr/bin/env bash
# swc bench --system five_link_swc on a tiny workload (short runs, one CVODES rtol): every method
# and CVODES configuration under both atol rules in the CSV, the batched error the same on all cores and on one
# (bitwise), the peer the one the rule picks from the CSV's own rows, the rates and the fraction
# of peak, the outcomes adding up to n; bad input exits 2 naming the parameter, nothing written.
source "$(dirname "$0")/lib.sh" "$@"
mkdir out
"$SWC" bench --system five_link_swc --n 6 --cvodes-n 2 --cvodes-rtol 1e-8 --t-end 1.5 \
  --out out/b.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "bench --system five_link_swc: exit $rc: $(cat stderr.txt)"
val() { awk -F, -v f="$1" -v m="$2" '!/^#/ && $1 == f && $2 == m { print $4 }' out/b.csv; }
cv=()
for c in bdf_newton adams_newton adams_fixed_point; do
  cv+=("cvodes_${c}_rtol_1e-08_atol_1e-10" "cvodes_${c}_rtol_1e-08_atol_1e-08")
done
for m in batched_all_cores batched_1_core "${cv[@]}"; do
  for f in wall cpu per_trajectory final_state_error terminations_differing rtol atol ratio_over_batched_all_cores; do
    [ -n "$(val "$f" "$m")" ] || fail "no $f row for $m"
  done
done
for m in batched_all_cores batched_1_core; do
  for f in steps_per_s rhs_per_s; do
    v=$(val "$f" "$m")
    awk -v v="$v" 'BEGIN { exit !(v + 0 > 0) }' || fail "$f of $m = '$v', expected > 0"
  done
done
# The atol rules of the sweep: atol = rtol / 100 and atol = rtol, each named in the atol_rule row.
for c in bdf_newton adams_newton adams_fixed_point; do
  m="cvodes_${c}_rtol_1e-08_atol_1e-10"
  near "$(val atol "$m")" 1e-10 1e-24 || fail "atol of $m = $(val atol "$m"), expected rtol / 100 = 1e-10"
  [ "$(val atol_rule "$m")" = 0.01 ] || fail "atol_rule of $m = $(val atol_rule "$m"), expected 0.01"
  m="cvodes_${c}_rtol_1e-08_atol_1e-08"
  [ "$(val atol "$m")" = 1e-08 ] || fail "atol of $m = $(val atol "$m"), expected rtol = 1e-08"
  [ "$(val atol_rule "$m")" = 1 ] || fail "atol_rule of $m = $(val atol_rule "$m"), expected 1"
done
e1=$(val final_state_error batched_all_cores)
e2=$(val final_state_error batched_1_core)
[ "$e1" = "$e2" ] || fail "batched errors differ: all cores $e1, 1 core $e2"
check_peer out/b.csv batched_all_cores
for f in ratio_peer_over_batched_all_cores ratio_peer_over_batched_1_core \
  cpu_ratio_peer_over_batched_all_cores rhs_flops rhs_trig peak_flops fraction_of_peak_arithmetic \
  fraction_of_peak_trig_weighted exchanges_per_trajectory; do
  [ -n "$(awk -F, -v f="$f" '!/^#/ && $1 == f { print $4 }' out/b.csv)" ] || fail "no $f row"
done
total=$(awk -F, '!/^#/ && $1 ~ /^outcome_/ { s += $4 } END { print s + 0 }' out/b.csv)
[ "$total" = 6 ] || fail "the outcome rows add up to $total, expected n = 6"
grep -q "^peer at matched accuracy: cvodes_" stdout.txt || fail "no peer line in the report"
grep -q "load average at start" stdout.txt || fail "no load average in the report"
grep -q "torso speed law with integral action" stdout.txt || fail "the report does not describe the loop"

expect_bad "cvodes-n = 20 is invalid: expected 2 <= cvodes-n <= n" bench --system five_link_swc --n 10 \
  --cvodes-n 20 --out out/b.csv
expect_bad "n = 1 is invalid" bench --system five_link_swc --n 1 --out out/b.csv
expect_bad "t-end = 0 is invalid" bench --system five_link_swc --t-end 0 --out out/b.csv
expect_bad "cvodes-rtol = -1 is invalid" bench --system five_link_swc --cvodes-rtol=-1 --out out/b.csv
expect_bad "--ref-n is not supported with --system five_link_swc" bench --system five_link_swc --ref-n 4 \
  --out out/b.csv
expect_bad "--scaling is not supported with --system five_link_swc" bench --system five_link_swc --scaling \
  --out out/b.csv
finish
