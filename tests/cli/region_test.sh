#!/usr/bin/env bash
# swc region: a small grid on the manifold and off it (one row per initial state, the header,
# classes from the documented set, the hand-derivable classes at their states), bad input (exit 2,
# no file).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/fig3.json"
HEADER="grid,q,pc,y,ydot,q1,q2,qd1,qd2,class,termination,forward_steps,backward_steps,rocking_exchanges,time,t_final,Hc_final,amplitude,t_first_violation,min_normal_force,max_friction_ratio,max_abs_tau,detail"
CLASSES="stopped_after_steps stopped_after_rocking walks_backward falls contact_lost slips did_not_finish numerical_failure"

# q in {-0.25, 0, 0.25} x pc in {-0.9, 0.3, 3.2}; offsets y in {0, 0.1} x ydot {0} at (-0.1, 0.9).
"$SWC" region --model "$MODEL" --qbar 0.3 --q=-0.25:0.25:3 --pc=-0.9:3.2:3 --y 0:0.1:2 \
  --at=-0.1,0.9 --tmax 4 --out region.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "region: exit code $rc: $(cat stderr.txt)"
grep -q '^swc region: 11 initial states' stderr.txt || fail "report: $(cat stderr.txt)"
[ "$(header_of region.csv)" = "$HEADER" ] || fail "header: $(header_of region.csv)"
[ "$(rows_of region.csv | wc -l)" -eq 11 ] || fail "expected 11 rows"
[ "$(rows_of region.csv | awk -F, '$1 == "manifold"' | wc -l)" -eq 9 ] || fail "expected 9 manifold rows"
[ "$(rows_of region.csv | awk -F, '$1 == "offset"' | wc -l)" -eq 2 ] || fail "expected 2 offset rows"
rows_of region.csv | awk -F, -v cls="$CLASSES" 'BEGIN { n = split(cls, c, " "); for (i = 1; i <= n; ++i) ok[c[i]] = 1 }
  NF != 23 || !($10 in ok) { exit 1 }' || fail "a row has the wrong width or an unknown class"
# p_c = 3.2 at q = 0 is above the contact-loss momentum 2.97 at the top: contact lost at t = 0.
rows_of region.csv | awk -F, '$1 == "manifold" && $2 == 0 && $3 > 3.1 { f = ($10 == "contact_lost" && $19 == 0) } END { exit !f }' ||
  fail "(0, 3.2) is not contact_lost at t = 0"
# Under exact zeroing the reduced model is exact: (-0.25, 0.3), deep inside M_i2, rocks and stops
# with 0 forward steps; (-0.1, 0.9) above the separatrix walks forward and stops; y = 0.1 off the
# manifold is pulled back and does the same.
"$SWC" region --model "$MODEL" --qbar 0.3 --controller swc-exact --q=-0.25:-0.25:1 --pc 0.3:0.3:1 \
  --y 0:0.1:2 --at=-0.1,0.9 --tmax 4 --out exact.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "region swc-exact: exit code $rc: $(cat stderr.txt)"
[ "$(rows_of exact.csv | wc -l)" -eq 3 ] || fail "region swc-exact: expected 1 manifold + 2 offset rows"
rows_of exact.csv | awk -F, 'NR == 1 { f = ($10 == "stopped_after_rocking" && $12 == 0) } END { exit !f }' ||
  fail "(-0.25, 0.3) does not stop after rocking: $(rows_of exact.csv | head -1)"
[ "$(rows_of exact.csv | awk -F, '$1 == "offset" && $10 == "stopped_after_steps" && $12 >= 1' | wc -l)" -eq 2 ] ||
  fail "the offset rows do not walk and stop"
contains region.csv "# controller: swc-pd" || fail "no controller in the provenance"

# Bad input: exit 2, one line, no file.
for args in "--mu -1" "--q 0:0.5:3" "--pc 1:0:3" "--pc 0:1" "--tmax 0" "--controller none" \
  "--y 0:1:x" "--at 0.5,1 --y 0:0.1:2" "--sample-dt 0"; do
  # shellcheck disable=SC2086
  "$SWC" region --model "$MODEL" --qbar 0.3 $args --out bad.csv 2>stderr.txt
  rc=$?
  [ "$rc" -eq 2 ] || fail "region $args: exit code $rc, expected 2"
  [ -e bad.csv ] && fail "region $args: wrote a file"
  grep -q '^swc: error: ' stderr.txt || fail "region $args: message: $(cat stderr.txt)"
  [ "$(wc -l <stderr.txt)" -eq 1 ] || fail "region $args: more than one line: $(cat stderr.txt)"
done
finish
