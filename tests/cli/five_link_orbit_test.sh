#!/usr/bin/env bash
# The orbit subcommands on kind five_link (the five-link registration, lib/src/registry/kinds/five_link.cc): fixed-point, floquet and
# continue on
#   * the locked-leg robot (--legs locked) of the compass reduction on 3 degrees, whose gait and
#     multipliers are the compass's Goswami gait (README, docs/five-link-orbits.md §2: the values
#     below are the compass's, printed by `swc fixed-point` on data/models/compass_slope.json);
#   * the springy robot (k_l = 1e4, slope 0.05) of docs/five-link-orbits.md §4, its unstable gait
#     (found there by the library's pre-reset solve; here through the post-reset convention).
# Output columns in the five-link state names; bad input exits 2 with nothing written.
source "$(dirname "$0")/lib.sh" "$@"
mkdir out
# near A B TOL: A and B are numbers (not nan, not empty) and |A - B| <= TOL.
# col FILE NAME [ROW]: the value of column NAME in data row ROW (1-based, default 1).
# The compass reduction (issue 12): m_u = I_u = I_l = c = m_t = 0, m_h = m1, m_l = m2,
# d_l = L - b, r0 = L; compass_slope.json's m1 10, m2 5, L 1, b 0.5 on 3 degrees; I_t = 0.1.
RED='"kind": "five_link", "r0": 1, "m_h": 10, "m_t": 0, "c": 0, "I_t": 0.1, "m_u": 0, "b_u": 0, "I_u": 0, "m_l": 5, "d_l": 0.5, "I_l": 0'
echo "{$RED, \"k_l\": 2000, \"slope\": 0.05235987755982988}" >locked.json
echo "{$RED, \"k_l\": 10000, \"slope\": 0.05}" >springy.json
S10="q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5"
S6="q1,q2,q5,qd1,qd2,qd5"
lambdas() { for i in $(seq 1 $(($1 - 1))); do printf ',lambda%d_re,lambda%d_im' "$i" "$i"; done; }
moduli() { for i in $(seq 1 $(($1 - 1))); do printf ',modulus%d' "$i"; done; }
FP_TAIL="classification,certificate,floquet_status,iterations,rank,method"

# --- locked legs: the Goswami gait of the compass, from the README's guess, torso at rest. ---
"$SWC" fixed-point --model locked.json --legs locked --x0=-0.2,0.3,0,1.0,0.3,0 --out out/lfp.csv \
  2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "fixed-point --legs locked: exit $rc: $(cat stderr.txt)"
[ "$(header_of out/lfp.csv)" = "$S6,T,residual,status$(lambdas 6)$(moduli 6),$FP_TAIL" ] ||
  fail "locked fixed-point header: $(header_of out/lfp.csv)"
[ "$(col out/lfp.csv status)" = converged ] || fail "locked: status $(col out/lfp.csv status)"
# The compass's x* just after the impact and T (swc fixed-point on compass_slope.json).
for kv in q1=-0.2186688029 q2=0.3233885581 qd1=1.0923835899 qd2=0.3773739489 T=0.7343463912 \
  q5=0 qd5=0; do
  k=${kv%%=*}
  v=${kv#*=}
  near "$(col out/lfp.csv "$k")" "$v" 1e-9 || fail "locked: $k = $(col out/lfp.csv "$k"), compass $v"
done
# Multipliers: the compass's three (-0.1997261268 +- 0.5444760621 i, 0.1315726241) and the
# torso's defective pair at 1 (found to ~sqrt(eps)): 5 nontrivial in all.
near "$(col out/lfp.csv lambda1_re)" 1 1e-6 || fail "locked lambda1 $(col out/lfp.csv lambda1_re)"
near "$(col out/lfp.csv lambda2_re)" 1 1e-6 || fail "locked lambda2 $(col out/lfp.csv lambda2_re)"
near "$(col out/lfp.csv lambda3_re)" -0.1997261268 1e-9 || fail "locked lambda3 $(col out/lfp.csv lambda3_re)"
near "$(col out/lfp.csv lambda3_im)" 0.5444760621 1e-9 || fail "locked lambda3_im $(col out/lfp.csv lambda3_im)"
near "$(col out/lfp.csv lambda4_im)" -0.5444760621 1e-9 || fail "locked lambda4_im $(col out/lfp.csv lambda4_im)"
near "$(col out/lfp.csv lambda5_re)" 0.1315726241 1e-9 || fail "locked lambda5 $(col out/lfp.csv lambda5_re)"
[ "$(col out/lfp.csv rank)" = 4 ] || fail "locked: rank $(col out/lfp.csv rank) of the 4 free components"
grep -q "held at the guess: q5,qd5" out/lfp.csv || fail "locked: the note does not say q5,qd5 are held"

# floquet from that file, every route: the compass's pair by each.
"$SWC" floquet --model locked.json --legs locked --orbit out/lfp.csv --compare --out out/lfq.csv \
  >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "floquet --legs locked: exit $rc: $(cat stderr.txt)"
V6=$(echo "$S6" | tr , '\n' | awk '{ printf ",v_%s_re,v_%s_im", $1, $1 }')
[ "$(header_of out/lfq.csv)" = "index,re,im,modulus,exponent_re,exponent_im,method,classification,certificate,period,status$V6" ] ||
  fail "locked floquet header: $(header_of out/lfq.csv)"
[ "$(rows_of out/lfq.csv | wc -l)" -eq 20 ] || fail "locked floquet: $(rows_of out/lfq.csv | wc -l) rows, expected 4 routes x 5"
for m in saltation jet fd cvodes; do
  re=$(rows_of out/lfq.csv | awk -F, -v m="$m" '$7 == m && $1 == 3 { print $2 }')
  im=$(rows_of out/lfq.csv | awk -F, -v m="$m" '$7 == m && $1 == 3 { print $3 }')
  near "$re" -0.1997261268 1e-9 || fail "locked floquet $m: lambda3 = $re"
  near "$im" 0.5444760621 1e-9 || fail "locked floquet $m: lambda3_im = $im"
done

# --- springy legs (k_l = 1e4, slope 0.05): the unstable passive gait of docs §4. ---
# The guess: the library test's pre-strike guess (tests/orbits/five_link_springy_gait_test.cc)
# through one heel strike (swc simulate's events file), rounded to 6 digits.
X0S="-0.228589,0.331623,0.999825,1.000698,0,1.104064,0.372022,0,0,0"
"$SWC" fixed-point --model springy.json --x0="$X0S" --out out/sfp.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "fixed-point springy: exit $rc: $(cat stderr.txt)"
[ "$(header_of out/sfp.csv)" = "$S10,T,residual,status$(lambdas 10)$(moduli 10),$FP_TAIL" ] ||
  fail "springy fixed-point header: $(header_of out/sfp.csv)"
[ "$(col out/sfp.csv status)" = converged ] || fail "springy: status $(col out/sfp.csv status)"
near "$(col out/sfp.csv T)" 0.737219 1e-6 || fail "springy: T = $(col out/sfp.csv T), docs 0.737219"
near "$(col out/sfp.csv lambda1_re)" 1.391511086 1e-7 || fail "springy lambda1 $(col out/sfp.csv lambda1_re)"
near "$(col out/sfp.csv lambda1_im)" 1.661787934 1e-7 || fail "springy lambda1_im $(col out/sfp.csv lambda1_im)"
near "$(col out/sfp.csv modulus1)" 2.17 0.005 || fail "springy |lambda1| $(col out/sfp.csv modulus1)"
[ "$(col out/sfp.csv classification)" = unstable ] || fail "springy: class $(col out/sfp.csv classification)"
near "$(col out/sfp.csv qd3)" 0 1e-12 || fail "springy: qd3 = $(col out/sfp.csv qd3) after the strike (legs locked by the impact)"

# continue in the slope from that gait: the first point is the gait itself (exact G_mu: the
# springy robot is a JetParametrisedSystem).
X0C=$(rows_of out/sfp.csv | cut -d, -f1-10)
"$SWC" continue --model springy.json --param slope --from 0.05 --to 0.0505 --x0="$X0C" \
  --ds 0.0002 --ds-max 0.0002 --max-points 3 --out out/sc.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "continue springy: exit $rc: $(cat stderr.txt)"
FREE="q1_minus,q2_minus,q3_minus,q4_minus,q5_minus,qd1_minus,qd2_minus,qd3_minus,qd4_minus,qd5_minus"
header_of out/sc.csv | grep -q "^branch,index,param,$FREE,period,T,residual," ||
  fail "continue header: $(header_of out/sc.csv)"
[ "$(rows_of out/sc.csv | awk -F, '$1 == 0' | wc -l)" -ge 2 ] || fail "continue: fewer than 2 points: $(cat out/sc.csv)"
near "$(col out/sc.csv T)" "$(col out/sfp.csv T)" 1e-8 || fail "continue: T at slope 0.05 $(col out/sc.csv T) vs $(col out/sfp.csv T)"
near "$(col out/sc.csv param 2)" 0.05 0.0005 || fail "continue: second point at slope $(col out/sc.csv param 2)"
near "$(col out/sc.csv q1_minus)" 0.331621869224 1e-9 || fail "continue: q1- = $(col out/sc.csv q1_minus) (the gait's, before the strike)"
near "$(col out/sc.csv residual)" 0 1e-10 || fail "continue: residual $(col out/sc.csv residual)"

# --- Bad input: exit 2, one line "swc: error: ...", nothing written. ---
rm -rf out/*
FP=(fixed-point --model locked.json --out out/p.csv)
expect_bad "--legs = wobbly: expected springy or locked" "${FP[@]}" --legs wobbly --x0=-0.2,0.3,0,1,0.3,0
expect_bad "--x0 '-0.2,0.3,1,0.3' has 4 values: expected 6 comma-separated numbers $S6" \
  "${FP[@]}" --legs locked --x0=-0.2,0.3,1,0.3
expect_bad "has 6 values: expected 10 comma-separated numbers $S10" "${FP[@]}" --x0=-0.2,0.3,0,1,0.3,0
expect_bad "--hold = q3: 'q3' is not a state name: expected auto, none or names from $S6" \
  "${FP[@]}" --legs locked --hold q3 --x0=-0.2,0.3,0,1,0.3,0
expect_bad "--hold = q1,q1: 'q1' is listed twice" "${FP[@]}" --hold q1,q1 --x0="$X0S"
expect_bad "--reset is not supported for kind five_link" "${FP[@]}" --reset mirror --x0="$X0S"
expect_bad "--controller is not supported for kind five_link" "${FP[@]}" --controller none --x0="$X0S"
expect_bad "--legs is not supported for kind five_link: they are the passive robot's" "${FP[@]}" --controller swc-pd --legs locked --x0="$X0S"
expect_bad "--method = x: expected saltation, jet, fd or cvodes" "${FP[@]}" --method x --x0="$X0S"
expect_bad "--legs is not supported for kind compass" fixed-point --model "$SRC/data/models/compass_slope.json" \
  --legs locked --x0=-0.2,0.3,1.1,0.3 --out out/p.csv
expect_bad "--orbit / --x0: expected exactly one of them for kind five_link" floquet --model locked.json \
  --legs locked --x0=-0.2,0.3,0,1,0.3,0 --from out/none.csv
expect_bad "param = m1 is invalid for kind five_link: expected one of r0, m_h" continue --model springy.json \
  --param m1 --from 1 --to 2 --x0="$X0S" --out out/c.csv
expect_bad "m_l = 0 is invalid" continue --model springy.json --param m_l --from 0 --to 1 --x0="$X0S" --out out/c.csv
expect_bad "--fixed is not supported for kind five_link" continue --model springy.json --param slope \
  --from 0.05 --to 0.06 --fixed 1 --x0="$X0S" --out out/c.csv
finish
