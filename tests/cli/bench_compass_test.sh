#!/usr/bin/env bash
# swc bench (the compass workload) on a tiny workload, the CVODES sweep restricted to one rtol:
# every method and every CVODES configuration under both atol rules in the CSV, the batched and scalar errors equal
# (the paths are bitwise equal), the peer the one the rule picks from the CSV's own sweep rows,
# the headline ratio against that peer's re-timed row; --compare-binary puts another build's row
# in the table and tells whether its results are bit-identical (this binary: yes; a wrapper that
# changes --rtol: no; a failing one: exit 3, nothing written); bad input exits 2 with nothing
# written.
source "$(dirname "$0")/lib.sh" "$@"
mkdir out
"$SWC" bench --n 24 --ref-n 3 --cvodes-n 2 --cvodes-rtol 1e-9 --compare-binary "$SWC" --out out/b.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "bench: exit $rc: $(cat stderr.txt)"
val() { awk -F, -v f="$1" -v m="$2" '!/^#/ && $1 == f && $2 == m { print $4 }' out/b.csv; }
for m in batched__all_cores batched__all_cores__other_build batched__1_core scalar_DOP853_path__1_core \
  CVODES_one_at_a_time__1_core; do
  for f in wall cpu per_trajectory trajectories_per_s steps_per_s final_state_error; do
    [ -n "$(val "$f" "$m")" ] || fail "no $f row for $m"
  done
done
# Both atol rules at the one rtol: atol = rtol / 100 (1e-11) and atol = rtol (1e-09).
for c in bdf_newton adams_newton adams_fixed_point; do
  for atol in 1e-11 1e-09; do
    m="cvodes_${c}_rtol_1e-09_atol_${atol}"
    for f in wall cpu per_trajectory final_state_error terminations_differing rtol atol atol_rule ratio_over_batched_all_cores; do
      [ -n "$(val "$f" "$m")" ] || fail "no $f row for $m"
    done
    near "$(val atol "$m")" "$atol" 1e-24 || fail "atol of $m = $(val atol "$m"), expected $atol"
  done
  [ "$(val atol_rule "cvodes_${c}_rtol_1e-09_atol_1e-11")" = 0.01 ] || fail "atol_rule of $c (rtol/100) is not 0.01"
  [ "$(val atol_rule "cvodes_${c}_rtol_1e-09_atol_1e-09")" = 1 ] || fail "atol_rule of $c (rtol) is not 1"
done
rows=$(awk -F, '!/^#/ && $1 == "per_trajectory" && $2 ~ /^cvodes_/' out/b.csv | wc -l)
[ "$rows" -eq 6 ] || fail "the sweep has $rows CVODES rows, expected 3 configurations x 2 atol rules"
# The sweep is timed on the error set (--ref-n 3), the peer again on --cvodes-n 2.
[ "$(awk -F, '!/^#/ && $1 == "per_trajectory" && $2 == "cvodes_adams_newton_rtol_1e-09_atol_1e-11" { print $3 }' out/b.csv)" = 3 ] ||
  fail "the sweep rows are not on the 3 error-set trajectories"
[ "$(awk -F, '!/^#/ && $1 == "per_trajectory" && $2 == "CVODES_one_at_a_time__1_core" { print $3 }' out/b.csv)" = 2 ] ||
  fail "the CVODES row is not on the 2 --cvodes-n trajectories"
e1=$(val final_state_error batched__all_cores)
for m in batched__all_cores__other_build batched__1_core scalar_DOP853_path__1_core; do
  [ "$(val final_state_error "$m")" = "$e1" ] || fail "final_state_error of $m differs from the batched one ($e1)"
done
check_peer out/b.csv batched__all_cores
peer=$(awk -F, '!/^#/ && $1 == "peer" { print $2 }' out/b.csv)
[ "$(val final_state_error CVODES_one_at_a_time__1_core)" = "$(val final_state_error "$peer")" ] ||
  fail "the CVODES row's error is not the peer's ($peer)"
ratio=$(awk -F, -v p="$peer" '!/^#/ && $1 == "ratio_batched_all_cores_over_cvodes" && $2 == p { print $4 }' out/b.csv)
want=$(awk "BEGIN { printf \"%.17g\", $(val per_trajectory CVODES_one_at_a_time__1_core) / $(val per_trajectory batched__all_cores) }")
near "$ratio" "$want" "$(awk "BEGIN { print 1e-6 * $want }")" ||
  fail "ratio_batched_all_cores_over_cvodes = $ratio (method $peer?), expected CVODES / batched = $want"
near "$(awk -F, -v p="$peer" '!/^#/ && $1 == "cvodes_rtol" && $2 == p { print $4 }' out/b.csv)" 1e-9 1e-24 ||
  fail "no cvodes_rtol row of 1e-9 for the peer $peer"
[ "$(awk -F, -v p="$peer" '!/^#/ && $1 == "cvodes_atol" && $2 == p { print $4 }' out/b.csv)" = "$(val atol "$peer")" ] ||
  fail "the cvodes_atol row is not the peer's ($peer) atol"
for f in ratio_batched_all_cores_over_scalar ratio_batched_1_core_over_scalar \
  cpu_ratio_batched_all_cores_over_cvodes memory_per_trajectory rhs_flops fraction_of_peak_trig_weighted \
  ceiling_batched_all_cores_over_cvodes peak_sin_one_after_another peak_flops_scalar peak_sin_scalar \
  simd_lane_gain_fma simd_lane_gain_sin ratio_other_build_over_this_build; do
  [ -n "$(awk -F, -v f="$f" '!/^#/ && $1 == f { print $4 }' out/b.csv)" ] || fail "no $f row"
done
grep -q "^peer at matched accuracy: cvodes_" stdout.txt || fail "no peer line in the report"
grep -qE "^cvodes_adams_fixed_point_rtol_1e-09_atol_1e-11 +rtol/100 " stdout.txt ||
  fail "no Adams fixed-point row (atol = rtol/100) in the report"
grep -qE "^cvodes_bdf_newton_rtol_1e-09_atol_1e-09 +rtol " stdout.txt || fail "no BDF row (atol = rtol) in the report"
grep -q "load average at start" stdout.txt || fail "no load average in the report"
[ "$(val other_build_bit_identical batched_all_cores)" = 1 ] || fail "this binary against itself: not bit-identical"
width=$(grep -o 'SIMD width [0-9]*' stdout.txt | head -1 | awk '{ print $3 }')
[ "$(val other_build_width batched_all_cores)" = "$width" ] || fail "the other build's width is not this machine's ($width)"
grep -q "bit-identical results" stdout.txt || fail "no bit-identity line in the report"
# The CVODES ceiling is the ratio over the trig-weighted fraction.
ceil=$(awk -F, '!/^#/ && $1 == "ceiling_batched_all_cores_over_cvodes" { print $4 }' out/b.csv)
frac=$(awk -F, '!/^#/ && $1 == "fraction_of_peak_trig_weighted" { print $4 }' out/b.csv)
near "$ceil" "$(awk "BEGIN { printf \"%.17g\", $ratio / $frac }")" "$(awk "BEGIN { print 1e-9 * $ceil }")" ||
  fail "ceiling $ceil is not the ratio $ratio / the fraction $frac"

# A build whose results differ (a wrapper running this one at another rtol) is flagged.
{
  echo '#!/usr/bin/env bash'
  echo 'args=("$@")'
  echo 'for i in "${!args[@]}"; do [ "${args[$i]}" = --rtol ] && args[$((i + 1))]=1e-9; done'
  echo "exec \"$SWC\" \"\${args[@]}\""
} >other.sh
chmod +x other.sh
"$SWC" bench --n 24 --ref-n 3 --cvodes-n 2 --cvodes-rtol 1e-9 --compare-binary ./other.sh --out out/c.csv >stdout.txt 2>stderr.txt ||
  fail "bench --compare-binary other.sh: exit $?: $(cat stderr.txt)"
[ "$(awk -F, '!/^#/ && $1 == "other_build_bit_identical" { print $4 }' out/c.csv)" = 0 ] ||
  fail "a build at another rtol is reported bit-identical"
grep -q "RESULTS DIFFER" stdout.txt || fail "no RESULTS DIFFER in the report"
# A failing build: exit 3, its report quoted, nothing written.
printf '#!/bin/sh\necho broken build; exit 1\n' >broken.sh
chmod +x broken.sh
"$SWC" bench --n 24 --ref-n 3 --cvodes-n 2 --cvodes-rtol 1e-9 --compare-binary ./broken.sh --out out/d.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 3 ] || fail "bench --compare-binary broken.sh: exit $rc, expected 3"
grep -q "broken build" stderr.txt || fail "the failing build's report is not quoted: $(cat stderr.txt)"
[ ! -e out/d.csv ] || fail "bench with a failing --compare-binary wrote out/d.csv"

expect_bad "cvodes-n = 30 is invalid: expected 1 <= cvodes-n <= n" bench --n 24 --cvodes-n 30 --out out/b.csv
expect_bad "ref-n = 1 is invalid" bench --n 24 --ref-n 1 --out out/b.csv
expect_bad "ref-n = 64 is invalid: expected 2 <= ref-n <= n" bench --n 24 --out out/b.csv
expect_bad "cvodes-rtol = 1 is invalid" bench --n 24 --ref-n 3 --cvodes-rtol 1 --out out/b.csv
expect_bad "--t-end is not supported with --system compass" bench --t-end 3 --out out/b.csv
expect_bad "--compare-binary = ./nonexistent: expected an executable swc" bench --n 24 --ref-n 3 \
  --compare-binary ./nonexistent --out out/b.csv
expect_bad "--compare-binary is not supported with --system five_link" bench --system five_link \
  --compare-binary "$SWC" --out out/b.csv
finish
