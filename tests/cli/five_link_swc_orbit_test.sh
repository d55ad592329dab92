#!/usr/bin/env bash
# The limit cycle of the speed-controlled five-link closed loop (apps/swc/five_link_swc_orbit.h,
# docs/speed-limit-cycles.md) on Skipper (data/models/skipper.json), torso control, xdot_d = 0.5:
#   * `swc fixed-point` from the settled run and from the measured --x0 (10 mechanical states)
#     give one orbit; residual <= 1e-10; every multiplier inside the unit circle; s = X = 0 after
#     the exchange; the mean step speed X/s equals xdot_d (integral action: the mean of v over a
#     period is xdot_d, and the mean of v is the mean CoM speed X/T);
#   * `swc floquet --compare`: the four routes agree, and with the fixed point's multipliers;
#   * `swc simulate` from a perturbed fixed point: its post-exchange state converges to the fixed
#     point to 1e-8; its trajectory's fn, ft over one step give the fixed point's min_fn and
#     max_ft_over_fn (same sample phases);
#   * `swc continue --param speed`: the ground-reaction columns, mean_speed = xdot_d on the branch,
#     the first row's controller states those of the fixed point;
#   * bad input exits 2 with nothing written.
source "$(dirname "$0")/lib.sh" "$@"
mkdir out
below() { awk -v a="$1" -v b="$2" 'BEGIN { num = "^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$"
  if (a !~ num) exit 1; exit !(a < b) }'; }
MODEL="$SRC/data/models/skipper.json"
LOOP=(--model "$MODEL" --controller swc-exact --speed-control torso --speed 0.5 --qbar 0.25)
S16="q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,v,q5d,w5d,I,s,X"
X0M="0,0,0.4,0.36,0,1,-1,0,0,0"  # the measured start of docs/speed-control.md

# --- the fixed point from the settled run (no --x0) ---
"$SWC" fixed-point "${LOOP[@]}" --out out/fp.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "fixed-point (settled guess): exit $rc: $(cat stderr.txt)"
[ "$(header_of out/fp.csv | cut -d, -f1-16)" = "$S16" ] || fail "header: $(header_of out/fp.csv)"
[ "$(col out/fp.csv status)" = converged ] || fail "status $(col out/fp.csv status)"
[ "$(col out/fp.csv section)" = exchange+ ] || fail "section $(col out/fp.csv section)"
below "$(col out/fp.csv residual)" 1e-10 || fail "residual $(col out/fp.csv residual) > 1e-10"
[ "$(col out/fp.csv rank)" = 16 ] || fail "rank $(col out/fp.csv rank) of 16"
[ "$(col out/fp.csv classification)" = stable ] || fail "class $(col out/fp.csv classification)"
for i in $(seq 1 15); do
  below "$(col out/fp.csv modulus$i)" 1 || fail "|lambda$i| = $(col out/fp.csv modulus$i) not < 1"
done
below "$(col out/fp.csv max_abs_multiplier)" 1 || fail "max |lambda| $(col out/fp.csv max_abs_multiplier)"
near "$(col out/fp.csv max_abs_multiplier)" "$(col out/fp.csv modulus1)" 0 || fail "max_abs_multiplier is not modulus1"
near "$(col out/fp.csv s)" 0 0 || fail "s = $(col out/fp.csv s) after the exchange"
near "$(col out/fp.csv X)" 0 0 || fail "X = $(col out/fp.csv X) after the exchange"
# Integral action: dI/dt = Gamma_I (xdot_d - v) closes over a period, so mean v = xdot_d; and
# dv/dt = (xdot_com - v)/T_v closes too, so mean v = mean xdot_com = X/T.
near "$(col out/fp.csv mean_speed)" 0.5 1e-8 || fail "mean_speed $(col out/fp.csv mean_speed), xdot_d 0.5"
# Froude number: mean_speed^2 / (g r0), g 9.81, r0 0.4.
FR=$(awk -v v="$(col out/fp.csv mean_speed)" 'BEGIN { printf "%.12g", v * v / (9.81 * 0.4) }')
near "$(col out/fp.csv froude)" "$FR" 1e-12 || fail "froude $(col out/fp.csv froude), expected $FR"
# The orbit's q5d near the simulation's measured 0.098 (docs/speed-control.md).
near "$(col out/fp.csv q5d)" 0.098 0.002 || fail "q5d $(col out/fp.csv q5d), simulated 0.098"
T=$(col out/fp.csv T)
# Four multipliers in closed form: swc-exact zeroes y'' + kd y' + kp y = 0 (kp 400, kd 40 = 2 sqrt(kp):
# critically damped, omega = 20) and the projection resets y' to 0, so every output channel
# returns y(T) = (1 + omega T) exp(-omega T) y(0) per step (up to the relabelling's sign).
LY=$(awk -v t="$T" 'BEGIN { w = 20; printf "%.15g", (1 + w * t) * exp(-w * t) }')
n_out=0
for i in $(seq 1 15); do near "$(col out/fp.csv modulus$i)" "$LY" 1e-9 && n_out=$((n_out + 1)); done
[ "$n_out" -eq 4 ] || fail "$n_out multipliers of modulus (1 + 20 T) exp(-20 T) = $LY, expected 4"
# Six more are zero: s, X (reset to 0) and the four output rates (projected to 0).
n_zero=0
for i in $(seq 1 15); do below "$(col out/fp.csv modulus$i)" 1e-8 && n_zero=$((n_zero + 1)); done
[ "$n_zero" -eq 6 ] || fail "$n_zero multipliers below 1e-8, expected 6 (s, X, four output rates)"

# --- the same orbit from the measured mechanical start ---
"$SWC" fixed-point "${LOOP[@]}" --x0="$X0M" --out out/fp2.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "fixed-point --x0: exit $rc: $(cat stderr.txt)"
for n in $(echo "$S16" | tr , ' ') T; do
  near "$(col out/fp2.csv "$n")" "$(col out/fp.csv "$n")" 1e-8 ||
    fail "two guesses: $n = $(col out/fp2.csv "$n") vs $(col out/fp.csv "$n")"
done

# --- walking backward: the mirror image (x -> -x on level ground) on exchange- ---
"$SWC" fixed-point --model "$MODEL" --controller swc-exact --speed-control torso --speed -0.5 \
  --qbar 0.25 --out out/back.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "fixed-point --speed -0.5: exit $rc: $(cat stderr.txt)"
[ "$(col out/back.csv section)" = exchange- ] || fail "backward: section $(col out/back.csv section)"
for n in q1 q2 q5 qd1 qd2 qd5 v q5d w5d I; do
  m=$(awk -v a="$(col out/fp.csv "$n")" 'BEGIN { printf "%.17g", -a }')
  near "$(col out/back.csv "$n")" "$m" 1e-8 || fail "backward: $n = $(col out/back.csv "$n"), mirror $m"
done
for n in q3 q4 qd3 qd4 T max_abs_multiplier min_fn max_ft_over_fn; do
  near "$(col out/back.csv "$n")" "$(col out/fp.csv "$n")" 1e-8 ||
    fail "backward: $n = $(col out/back.csv "$n"), forward $(col out/fp.csv "$n")"
done
near "$(col out/back.csv mean_speed)" -0.5 1e-8 || fail "backward: mean_speed $(col out/back.csv mean_speed)"

# --- a guess that does not converge is reported (exit 1, the row written with its status) ---
"$SWC" fixed-point "${LOOP[@]}" --settle 0.2 --out out/bad.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 1 ] || fail "fixed-point --settle 0.2: exit $rc, expected 1: $(cat stderr.txt)"
[ "$(col out/bad.csv status)" = guess_settle_no_exchange ] || fail "--settle 0.2: status $(col out/bad.csv status)"
"$SWC" fixed-point "${LOOP[@]}" --max-iterations 1 --out out/bad2.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 1 ] || fail "fixed-point --max-iterations 1: exit $rc, expected 1: $(cat stderr.txt)"
[ "$(col out/bad2.csv status)" = no_convergence ] || fail "--max-iterations 1: status $(col out/bad2.csv status)"
[ "$(col out/bad2.csv classification)" = none ] || fail "--max-iterations 1: multipliers of a failed solve"

# --- every Floquet route on the orbit from the file ---
"$SWC" floquet "${LOOP[@]}" --orbit out/fp.csv --compare --out out/fq.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "floquet --compare: exit $rc: $(cat stderr.txt)"
for m in jet fd cvodes; do
  d=$(awk -v m="$m" '$1 == m":" { for (i = 1; i <= NF; i++) if ($i == "lambda_saltation|") print $(i + 2) }' stdout.txt)
  d=${d%,}
  below "$d" 1e-6 || fail "floquet: $m differs from saltation by '$d': $(cat stdout.txt)"
done
[ "$(grep -c 'stable, max' stdout.txt)" -eq 4 ] || fail "floquet: not stable by all four routes: $(cat stdout.txt)"
# The saltation route's largest multiplier is the fixed point's (same route, --method saltation).
l1=$(awk -F, '!/^#/ && $7 == "saltation" && $1 == 1 { print $4 }' out/fq.csv)
near "$l1" "$(col out/fp.csv modulus1)" 1e-9 || fail "floquet |lambda1| $l1 vs fixed-point $(col out/fp.csv modulus1)"

# --- the simulation from a perturbed fixed point converges to it ---
X16=$(for n in $(echo "$S16" | tr , ' '); do col out/fp.csv "$n"; done | paste -sd,)
XP=$(echo "$X16" | awk -F, -v OFS=, '{ $6 += 1e-4; $14 += 1e-4; print }')
"$SWC" simulate "${LOOP[@]}" --x0="$XP" --tmax 60 --out out/sim.csv --events-out out/ev.csv \
  2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "simulate from the perturbed orbit: exit $rc: $(cat stderr.txt)"
# The last exchange's post state: the second of the two rows at the last event time.
LAST=$(awk -F, '!/^#/ { if (!h) { h = 1; next } if ($1 == pt) post = $0; pt = $1 } END { print post }' out/sim.csv)
[ -n "$LAST" ] || fail "simulate: no exchange in the trajectory"
i=0
for n in q1 q2 q3 q4 q5 qd1 qd2 qd3 qd4 qd5 v q5d w5d I; do
  c=$(header_of out/sim.csv | tr , '\n' | grep -nx "$n" | cut -d: -f1)
  v=$(echo "$LAST" | cut -d, -f"$c")
  near "$v" "$(col out/fp.csv "$n")" 1e-8 || fail "simulation vs fixed point: $n = $v vs $(col out/fp.csv "$n")"
done
ms=$(awk -F, '!/^#/ { if (!h) { h = 1; next } s = $5 } END { print s }' out/ev.csv)
near "$ms" 0.5 1e-8 || fail "simulation's last mean step speed $ms"

# --- the ground reaction over one step: the trajectory's fn, ft at the same phases ---
DT=$(awk -v t="$T" 'BEGIN { printf "%.17g", t / 400 }')
"$SWC" simulate "${LOOP[@]}" --x0="$X16" --tmax "$T" --dt "$DT" --out out/step.csv 2>stderr.txt ||
  fail "simulate one step: $(cat stderr.txt)"
FN=$(awk -F, '!/^#/ { if (!h) { for (i = 1; i <= NF; i++) { if ($i == "fn") a = i; if ($i == "ft") b = i } h = 1; m = 1e300; r = 0; next }
  if ($a < m) m = $a; if ($a > 0 && ($b < 0 ? -$b : $b) / $a > r) r = ($b < 0 ? -$b : $b) / $a }
  END { printf "%.12g %.12g", m, r }' out/step.csv)
near "${FN% *}" "$(col out/fp.csv min_fn)" 1e-5 || fail "min fn: trajectory ${FN% *}, fixed point $(col out/fp.csv min_fn)"
near "${FN#* }" "$(col out/fp.csv max_ft_over_fn)" 1e-7 ||
  fail "max |ft|/fn: trajectory ${FN#* }, fixed point $(col out/fp.csv max_ft_over_fn)"

# --- continuation in the commanded speed ---
"$SWC" continue "${LOOP[@]}" --x0="$X16" --param speed --from 0.5 --to 0.6 --ds 0.05 --ds-max 0.05 \
  --ground ignore --out out/fam.csv --bifurcations-out out/bif.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "continue --param speed: exit $rc: $(cat stderr.txt)"
for c in xdot_d q5_mean q5d max_abs_multiplier min_fn max_ft_over_fn mean_speed froude; do
  header_of out/fam.csv | tr , '\n' | grep -qx "$c" || fail "continue: no column $c"
done
rows=$(awk '!/^#/' out/fam.csv | tail -n +2 | wc -l)
[ "$rows" -ge 3 ] || fail "continue: $rows rows"
for r in $(seq 1 "$rows"); do
  [ "$(col out/fam.csv status "$r")" = converged ] || continue
  near "$(col out/fam.csv mean_speed "$r")" "$(col out/fam.csv xdot_d "$r")" 1e-8 ||
    fail "continue row $r: mean_speed $(col out/fam.csv mean_speed "$r") vs xdot_d $(col out/fam.csv xdot_d "$r")"
  near "$(col out/fam.csv xdot_d "$r")" "$(col out/fam.csv param "$r")" 0 || fail "continue row $r: xdot_d is not the param"
done
for n in v q5d w5d I; do  # continuous through the exchange: before = after
  near "$(col out/fam.csv "${n}_minus")" "$(col out/fp.csv "$n")" 1e-8 ||
    fail "continue start: ${n}_minus $(col out/fam.csv "${n}_minus") vs fixed point $(col out/fp.csv "$n")"
done
near "$(col out/fam.csv min_fn)" "$(col out/fp.csv min_fn)" 1e-8 || fail "continue start: min_fn"
contains stderr.txt "ground-reaction limit" || fail "continue: no ground-reaction limit line: $(cat stderr.txt)"

# --- bad input: exit 2, one line "swc: error: ...", nothing written ---
rm -rf out/*
SWCLOOP=(--model "$MODEL" --controller swc-exact --speed-control torso --qbar 0.25)
expect_bad "breakpoints: a limit cycle needs a constant command" continue "${SWCLOOP[@]}" \
  --speed-profile 0:0.5,10:0.7 --param speed --from 0.5 --to 0.6 --out out/c.csv
expect_bad "param = nope is invalid for the five-link SWC closed loop: expected one of" continue \
  "${SWCLOOP[@]}" --param nope --from 0.5 --to 0.6 --out out/c.csv
expect_bad "qbar = 2 is invalid" continue "${SWCLOOP[@]}" --param qbar --from 2 --to 2.1 --out out/c.csv
expect_bad "--ground = maybe: expected check or ignore" fixed-point "${SWCLOOP[@]}" --ground maybe \
  --out out/p.csv
expect_bad "--x0 '0,0,0.4' has 3 values: expected 16" fixed-point "${SWCLOOP[@]}" --x0=0,0,0.4 --out out/p.csv
expect_bad "--controller swc is not supported for kind five_link in swc fixed-point: expected none, swc-exact or swc-pd" fixed-point --model "$MODEL" --controller swc \
  --out out/p.csv
expect_bad "--reset is not supported for kind five_link" fixed-point "${SWCLOOP[@]}" --reset mirror --out out/p.csv
expect_bad "--settle = 0 is invalid" fixed-point "${SWCLOOP[@]}" --settle 0 --out out/p.csv
expect_bad "--speed-control is not supported for kind compass" fixed-point \
  --model "$SRC/data/models/compass_slope.json" --speed-control torso --x0=-0.2,0.3,1.1,0.3 --out out/p.csv
expect_bad "--speed is not supported for kind five_link" fixed-point --model "$MODEL" --speed 0.5 \
  --x0="$X0M" --out out/p.csv
finish
