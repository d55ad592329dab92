#!/usr/bin/env bash
# Model files of kind tree on the command line (data/models/skipper_tree.json, compass_tree.json):
# simulate's columns by the file's joint names, energy conserved between impacts, the heel strike
# relabelled by the file's matrix, the run against kind five_link from the same state (event times
# and energies), a tree without relabelling stopping at heel strike, and bad input (exit 2, one line
# naming the key, nothing written).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/skipper_tree.json"
mkdir out
J="stance_ankle,stance_leg,torso_hip,swing_hip,swing_leg"
JD="stance_ankle_dot,stance_leg_dot,torso_hip_dot,swing_hip_dot,swing_leg_dot"
STATE="$J,$JD"

# --- The five-link example of docs/models.md in the tree's joint coordinates ---
# q = (0.12, -0.08, 0.4, 0.38, 0.05), qd = (0.3, 0, 0, 0, 0); theta = (q1, q3, q5 - q1, q2 - q1, q4).
X0="0.12,0.4,-0.07,-0.2,0.38,0.3,0,-0.3,-0.3,0"
"$SWC" simulate --model "$MODEL" --controller none --x0 "$X0" --tmax 1 --rtol 1e-12 --atol 1e-12 \
  --out out/traj.csv --events-out out/ev.csv --summary-out out/run.json >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "simulate: exit $rc: $(cat stderr.txt)"
[ -s stdout.txt ] && fail "simulate wrote to stdout: $(cat stdout.txt)"
grep -qE '^swc simulate: (fell|reached_t_end) at t=' stderr.txt || fail "report: $(cat stderr.txt)"
echo "report: $(cat stderr.txt)"
[ "$(header_of out/traj.csv)" = "t,$STATE,E,fn,ft" ] || fail "trajectory header: $(header_of out/traj.csv)"
grep -q '^# model: {"kind":"tree",' out/traj.csv || fail "model line: $(grep '^# model' out/traj.csv)"
rows_of out/traj.csv | awk -F, 'NF != 14 { exit 1 }' || fail "trajectory rows are not 14 columns wide"
grep -q '"kind": "tree"' out/run.json || fail "summary lacks the kind"
grep -q '"E0": ' out/run.json || fail "summary lacks E0"
# The model line is itself a model file: rerun from it gives the same trajectory.
sed -n 's/^# model: //p' out/traj.csv | head -1 >line.json
"$SWC" simulate --model line.json --x0 "$X0" --tmax 1 --rtol 1e-12 --atol 1e-12 --out out/traj2.csv \
  2>/dev/null || fail "rerun from the model line failed"
cmp -s <(rows_of out/traj.csv) <(rows_of out/traj2.csv) || fail "rerun from the model line differs"

# Energy between impacts (an event records the states before and after it at the same t).
rows_of out/traj.csv | awk -F, '
  NR == 1 || $1 == t { if (NR > 1) seg++; E0 = $12 }
  { t = $1; d = $12 - E0; if (d < 0) d = -d; if (d > worst) worst = d
    if (d > 1e-8 * (E0 < 0 ? -E0 : E0)) { printf "E drifts to %.17g from %.17g at t = %s\n", $12, E0, $1; bad = 1; exit } }
  END { printf "%d stance phases, max |E - E0| = %.3g J\n", seg + 1, worst; exit bad }' >energy.txt ||
  fail "energy not conserved between impacts: $(cat energy.txt)"
echo "energy: $(cat energy.txt)"

# Events: t, guard, 10 minus, 10 plus, E-, E+, In, It, L(stance_leg), L(swing_leg), cone, vn, liftoff, dT.
EVH="t,guard,$(echo "$STATE" | sed 's/\([a-z_]*\)/\1_minus/g'),$(echo "$STATE" | sed 's/\([a-z_]*\)/\1_plus/g'),E_minus,E_plus,impulse_n,impulse_t,lock_impulse_stance_leg,lock_impulse_swing_leg,in_friction_cone,trailing_foot_vn,liftoff,kinetic_energy_loss"
[ "$(header_of out/ev.csv)" = "$EVH" ] || fail "events header: $(header_of out/ev.csv)"
rows_of out/ev.csv | awk -F, '$2 == "heel_strike" {
    # theta+ = R theta- with R of the file: (t0 + t3, t4, t2 - t3, -t3, t1); legs locked.
    e = 1e-12
    if (($13 - ($3 + $6))^2 > e || $14 != $7 || ($15 - ($5 - $6))^2 > e || $16 != -$6 || $17 != $4) { print "not relabelled"; exit 1 }
    if ($19 * $19 > 1e-24 || $22 * $22 > 1e-24) { print "legs not locked: " $19 ", " $22; exit 1 }
    if ($32 < 0) { print "kinetic energy rises: " $32; exit 1 }
    d = ($23 - $24) - $32; if (d < 0) d = -d; if (d > 1e-9 * $23) { print "E- - E+ = " $23 - $24 " vs " $32; exit 1 }
    n++ }
  $2 != "heel_strike" { for (i = 25; i <= 32; i++) if ($i != "nan") { print "fall with impact column " i; exit 1 } }
  END { if (n < 1) { print "no heel strike"; exit 1 } }' >ev_check.txt || fail "events: $(cat ev_check.txt)"

# --- The same run as kind five_link: the same events at the same times, the same energies. ---
"$SWC" simulate --model "$SRC/data/models/skipper.json" --controller none \
  --x0 0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0 --tmax 1 --rtol 1e-12 --atol 1e-12 \
  --events-out out/ev5.csv 2>/dev/null || fail "five_link run failed"
paste -d, <(rows_of out/ev.csv | cut -d, -f1,2,23) <(rows_of out/ev5.csv | cut -d, -f1,2,23) |
  awk -F, 'NF != 6 { print "event count differs"; exit 1 }
    { dt = $1 - $4; if (dt < 0) dt = -dt; dE = $3 - $6; if (dE < 0) dE = -dE
      if ($2 != $5 || dt > 1e-9 || dE > 1e-9) { print "event " NR ": " $0; exit 1 } n++ }
    END { printf "%d events agree with kind five_link\n", n }' >cmp.txt || fail "tree vs five_link: $(cat cmp.txt)"
[ "$(rows_of out/ev.csv | wc -l)" -eq "$(rows_of out/ev5.csv | wc -l)" ] || fail "event counts differ"
echo "$(cat cmp.txt)"

# --- Without impact.relabel the run stops at the first heel strike. ---
sed 's/, "relabel": \[\[.*\]\]}/}/' "$MODEL" >norelabel.json
grep -q relabel norelabel.json && fail "test setup: relabel not removed"
"$SWC" simulate --model norelabel.json --x0 "$X0" --tmax 1 --events-out out/ev1.csv 2>stderr.txt ||
  fail "no-relabel run: $(cat stderr.txt)"
contains stderr.txt "stopped at the heel strike" || fail "no-relabel report: $(cat stderr.txt)"
[ "$(rows_of out/ev1.csv | wc -l)" -eq 1 ] && [ "$(rows_of out/ev1.csv | cut -d, -f2)" = heel_strike ] ||
  fail "no-relabel events: $(rows_of out/ev1.csv)"
rm -rf out/*

# --- The compass tree runs (relabel [[1, 1], [0, -1]]). ---
"$SWC" simulate --model "$SRC/data/models/compass_tree.json" --x0 -0.1,0.4,1.0,-2.0 --tmax 2 \
  --out out/c.csv 2>stderr.txt || fail "compass tree: $(cat stderr.txt)"
[ "$(header_of out/c.csv)" = "t,stance_angle,hip,stance_angle_dot,hip_dot,E,fn,ft" ] ||
  fail "compass tree header: $(header_of out/c.csv)"
rm -rf out/*

# --- Bad input: exit 2, one line "swc: error: ...", nothing written. ---
SIM=(simulate --model "$MODEL" --out out/t.csv --events-out out/e.csv --summary-out out/s.json)
expect_bad "missing initial state: give --x0 $STATE" "${SIM[@]}"
expect_bad "has 4 values: expected 10 comma-separated numbers $STATE" "${SIM[@]}" --x0 0.1,0.2,0.3,0.4
expect_bad "--controller swc-pd is not supported for kind tree" "${SIM[@]}" --controller swc-pd --x0 "$X0"
expect_bad "--z0 is not supported for kind tree" "${SIM[@]}" --z0 0,0,0,0
expect_bad "unknown key 'm_t' for kind tree" "${SIM[@]}" --x0 "$X0" --set m_t=4
expect_bad "mu = 0 is invalid: expected mu > 0" "${SIM[@]}" --x0 "$X0" --set mu=0
expect_bad "lies beyond the terminal guard 'torso_fall'" "${SIM[@]}" --x0 0,0.1,3.14159,0,0.4,0,0,0,0,0
sed 's/"mass": 0.8, "com": \[0, -0.1, 0\], "inertia": 0.004}/"mass": -0.8, "com": [0, -0.1, 0], "inertia": 0.004}/' "$MODEL" >neg.json
expect_bad "'stance_thigh': mass = -0.8 is invalid: expected mass >= 0" simulate --model neg.json --x0 "$X0"
sed 's/"parent": "stance_thigh", "joint": {"name": "swing_hip"/"parent": "swing_shank", "joint": {"name": "swing_hip"/' "$MODEL" >cycle.json
expect_bad "the parents form a cycle" simulate --model cycle.json --x0 "$X0"
sed 's/"axis": \[0, 1, 0\]/"axes": [0, 1, 0]/' "$MODEL" >key.json
expect_bad "unknown key 'axes' in bodies[1].joint" simulate --model key.json --x0 "$X0"
expect_bad "swc region needs a compass model (kind compass)" region --model "$MODEL" --out out/r.csv
finish
