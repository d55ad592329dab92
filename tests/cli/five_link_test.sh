#!/usr/bin/env bash
# The five-link robot (kind five_link, data/models/skipper.json) on the command line: simulate's
# columns and rows, energy conserved between impacts, the impact columns of the events file, E at
# rest and the ground reaction at an equilibrium against the geometry of issue 12 (computed here in
# awk, not by swc), --set, batch, and bad input (exit 2, one line naming the parameter, nothing
# written). The orbit subcommands on this kind: five_link_orbit_test.sh.
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/skipper.json"
mkdir out
# near A B RELTOL: |A - B| <= RELTOL max(|A|, |B|, 1e-300)
near() {
  awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d
    s = (a < 0 ? -a : a); u = (b < 0 ? -b : b); if (u > s) s = u; if (s < 1e-300) s = 1e-300
    exit !(d <= t * s) }'
}
STATE="q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5"
TRAJ_HEADER="t,$STATE,E,fn,ft"
EV_HEADER="t,guard,$(echo "$STATE" | sed 's/\([a-z0-9]*\)/\1_minus/g'),$(echo "$STATE" | sed 's/\([a-z0-9]*\)/\1_plus/g'),E_minus,E_plus,impulse_n,impulse_t,lock_impulse_q3,lock_impulse_q4,in_friction_cone,trailing_foot_vn,liftoff,kinetic_energy_loss"
# The model line: the file holds the issue's chosen defaults.
SKIPPER_JSON='{"kind":"five_link","r0":0.4,"m_h":1.0,"m_t":3.0,"c":0.2,"I_t":0.04,"m_u":0.8,"b_u":0.1,"I_u":0.004,"m_l":0.4,"d_l":0.15,"I_l":0.002,"k_l":2000.0,"c_l":0.0,"mu":0.7,"g":9.81,"slope":0.0}'

# --- simulate: a passive run (c_l = 0) from a forward lean with the swing leg retracted. ---
X0="0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0"
"$SWC" simulate --model "$MODEL" --controller none --x0 "$X0" --tmax 1 --rtol 1e-12 --atol 1e-12 \
  --out out/traj.csv --events-out out/ev.csv --summary-out out/run.json >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "simulate: exit $rc: $(cat stderr.txt)"
[ -s stdout.txt ] && fail "simulate wrote to stdout: $(cat stdout.txt)"
grep -qE '^swc simulate: (fell|reached_t_end) at t=' stderr.txt || fail "report: $(cat stderr.txt)"
[ "$(header_of out/traj.csv)" = "$TRAJ_HEADER" ] || fail "trajectory header: $(header_of out/traj.csv)"
grep -qxF "# model: $SKIPPER_JSON" out/traj.csv || fail "model line: $(grep '^# model' out/traj.csv)"
n=$(rows_of out/traj.csv | wc -l)
samples=$(awk -F': ' '/"samples"/ { gsub(/,/, "", $2); print $2 }' out/run.json)
[ "$n" -ge 20 ] && [ "$n" -eq "$samples" ] || fail "trajectory: $n rows, summary counts $samples samples"
rows_of out/traj.csv | awk -F, 'NF != 14 { exit 1 }' || fail "trajectory rows are not 14 columns wide"
# The first row is x0 itself.
[ "$(rows_of out/traj.csv | head -1 | cut -d, -f1-11 | awk -F, '{ for (i = 1; i <= 11; i++) printf "%s%.17g", (i > 1 ? "," : ""), $i; print "" }')" = \
  "$(echo "0,$X0" | awk -F, '{ for (i = 1; i <= 11; i++) printf "%s%.17g", (i > 1 ? "," : ""), $i; print "" }')" ] ||
  fail "first row is not x0: $(rows_of out/traj.csv | head -1)"

# Energy between impacts: an event records the states before and after it at the same t; split
# there. Within each stance phase E must stay at its first value to 1e-8 (relative).
rows_of out/traj.csv | awk -F, '
  NR == 1 || $1 == t { if (NR > 1) seg++; E0 = $12 }
  { t = $1; d = $12 - E0; if (d < 0) d = -d; if (d > worst) worst = d
    if (d > 1e-8 * (E0 < 0 ? -E0 : E0)) { printf "E drifts to %.17g from %.17g at t = %s\n", $12, E0, $1; bad = 1; exit } }
  END { printf "%d stance phases, max |E - E0| = %.3g J\n", seg + 1, worst; exit bad }' >energy.txt ||
  fail "energy not conserved between impacts: $(cat energy.txt)"
grep -q "stance phases" energy.txt && echo "energy: $(cat energy.txt)"

# --- events: impulses of each heel strike, terminal events without them. ---
[ "$(header_of out/ev.csv)" = "$EV_HEADER" ] || fail "events header: $(header_of out/ev.csv)"
nev=$(rows_of out/ev.csv | wc -l)
nstrikes=$(rows_of out/ev.csv | awk -F, '$2 == "heel_strike"' | wc -l)
[ "$nstrikes" -ge 1 ] || fail "no heel strike in the run: $(rows_of out/ev.csv | cut -d, -f1-2)"
grep -q "\"events\": $nev," out/run.json || fail "summary does not count $nev events"
grep -q "\"heel_strikes\": $nstrikes," out/run.json || fail "summary does not count $nstrikes heel strikes"
grep -q '"kind": "five_link"' out/run.json || fail "summary lacks the kind"
grep -q '"E0": ' out/run.json || fail "summary lacks E0"
# Columns: 1 t, 2 guard, 3-12 x-, 13-22 x+, 23 E-, 24 E+, 25 In, 26 It, 27 L3, 28 L4, 29 cone,
# 30 vn, 31 liftoff, 32 dT.
rows_of out/ev.csv | awk -F, '$2 == "heel_strike" {
    for (i = 23; i <= 32; i++) if ($i == "nan" || $i == "") { print "column " i " empty"; exit 1 }
    # The legs are relabelled: q+ = (q2-, q1-, q4-, q3-, q5-), and locked: qd3+ = qd4+ = 0.
    if ($13 != $4 || $14 != $3 || $15 != $6 || $16 != $5 || $17 != $7) { print "not relabelled"; exit 1 }
    if ($20 * $20 > 1e-24 || $21 * $21 > 1e-24) { print "legs not locked: " $20 ", " $21; exit 1 }
    # The cone and lift-off flags agree with the numbers (mu = 0.7).
    a = $26 < 0 ? -$26 : $26
    if ($29 != (($25 > 0 && a <= 0.7 * $25) ? 1 : 0)) { print "in_friction_cone " $29 " for " $25 ", " $26; exit 1 }
    if ($31 != ($30 > 0 ? 1 : 0)) { print "liftoff " $31 " for vn " $30; exit 1 }
    # Level ground: the stance foot stays the height datum, so E drops by exactly the kinetic
    # energy the impact takes (energies of the states vs the KKT formula), and never rises.
    if ($32 < 0) { print "kinetic energy rises: " $32; exit 1 }
    d = ($23 - $24) - $32; if (d < 0) d = -d; if (d > 1e-9 * $23) { print "E- - E+ = " $23 - $24 " vs " $32; exit 1 }
    n++ }
  $2 != "heel_strike" { for (i = 25; i <= 32; i++) if ($i != "nan") { print "terminal event with impact column " i; exit 1 } }
  END { if (n < 1) exit 1 }' >ev_check.txt || fail "events: $(cat ev_check.txt): $(rows_of out/ev.csv | head -2)"
# The first heel strike is the end of the first stance phase: E- equals E(x0).
E_first=$(rows_of out/traj.csv | head -1 | cut -d, -f12)
E_strike=$(rows_of out/ev.csv | awk -F, '$2 == "heel_strike" { print $23; exit }')
near "$E_strike" "$E_first" 1e-8 || fail "E at the first heel strike $E_strike, at t = 0 $E_first"
rows_of out/ev.csv | awk -F, '$2 == "heel_strike" { exit !($25 > 0) }' ||
  fail "the first heel strike has no upward foot impulse: $(rows_of out/ev.csv | head -1)"

# --- E at rest against the geometry of issue 12 (potential only: qd = 0), for m_t = 3 and 4. ---
# Heights with the stance foot at 0: hip y_h = q3 cos q1; stance shank CoM d_l cos q1; stance
# thigh CoM (q3 - b_u) cos q1; torso CoM y_h + c cos q5; swing thigh y_h - b_u cos q2; swing shank
# y_h - (q4 - d_l) cos q2. E = g sum m y + k_l/2 ((q3 - r0)^2 + (q4 - r0)^2).
REST="0.1,-0.1,0.39,0.37,0.05,0,0,0,0,0"
potential() {
  awk -v mt="$1" -v x="$REST" 'BEGIN { split(x, q, ","); g = 9.81; r0 = 0.4; mh = 1; c = 0.2
    mu = 0.8; bu = 0.1; ml = 0.4; dl = 0.15; k = 2000
    yh = q[3] * cos(q[1])
    V = g * (ml * dl * cos(q[1]) + mu * (q[3] - bu) * cos(q[1]) + mh * yh + mt * (yh + c * cos(q[5])) \
             + mu * (yh - bu * cos(q[2])) + ml * (yh - (q[4] - dl) * cos(q[2])))
    V += 0.5 * k * ((q[3] - r0) ^ 2 + (q[4] - r0) ^ 2); printf "%.17g\n", V }'
}
for mt in 3 4; do
  "$SWC" simulate --model "$MODEL" --set "m_t=$mt" --x0 "$REST" --tmax 0.01 --out out/rest.csv 2>stderr.txt ||
    fail "rest m_t=$mt: $(cat stderr.txt)"
  E=$(rows_of out/rest.csv | head -1 | cut -d, -f12)
  near "$E" "$(potential "$mt")" 1e-12 || fail "m_t=$mt: E at rest $E, geometry gives $(potential "$mt")"
  eval "E_mt$mt=$E"
done
near "$E_mt3" "$E_mt4" 1e-6 && fail "--set m_t=4 does not change E ($E_mt3, $E_mt4)"
# The difference is the extra torso's weight at its height: g (y_h + c cos q5).
near "$(awk -v a="$E_mt4" -v b="$E_mt3" 'BEGIN { printf "%.17g", a - b }')" \
  "$(awk -v x="$REST" 'BEGIN { split(x, q, ","); printf "%.17g", 9.81 * (q[3] * cos(q[1]) + 0.2 * cos(q[5])) }')" 1e-10 ||
  fail "E(m_t=4) - E(m_t=3) = $E_mt4 - $E_mt3 is not the extra torso's potential"

# --- Ground reaction at an equilibrium: all links vertical (the swing leg pointing up, q2 = pi),
# every spring carrying what it holds, at rest: no acceleration, so the ground carries the whole
# weight, F = (0, M g), M = 6.4 kg. Along the ground of slope s: fn = M g cos s, ft = -M g sin s.
read -r EQ < <(awk 'BEGIN { g = 9.81; k = 2000; r0 = 0.4; M = 6.4; ml = 0.4
  printf "0,%.17g,%.17g,%.17g,0,0,0,0,0,0\n", atan2(0, -1), r0 - (M - ml) * g / k, r0 - ml * g / k }')
for s in 0 0.1; do
  "$SWC" simulate --model "$MODEL" --set "slope=$s" --x0 "$EQ" --tmax 0.001 --out out/eq.csv 2>stderr.txt ||
    fail "equilibrium slope $s: $(cat stderr.txt)"
  IFS=, read -r fn ft < <(rows_of out/eq.csv | head -1 | cut -d, -f13,14)
  near "$fn" "$(awk -v s="$s" 'BEGIN { printf "%.17g", 6.4 * 9.81 * cos(s) }')" 1e-12 ||
    fail "slope $s: fn = $fn, expected M g cos s"
  ftx=$(awk -v s="$s" 'BEGIN { printf "%.17g", -6.4 * 9.81 * sin(s) }')
  awk -v a="$ft" -v b="$ftx" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-12 * 62.784) }' ||
    fail "slope $s: ft = $ft, expected -M g sin s = $ftx"
done

# --- batch: three states from CSV (columns shuffled), one row each; row k = simulate from it. ---
STATES=("0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0" "0.1,-0.1,0.39,0.37,0.05,0.5,0,0,0,0.2"
  "0.3,0.9,0.4,0.3,0,1,0,0,0,0")
{
  echo "# states of the five-link robot, qd5 first, a label column"
  echo "qd5,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,note"
  for x in "${STATES[@]}"; do echo "${x##*,},${x%,*},s"; done
} >states.csv
"$SWC" batch --model "$MODEL" --x0-csv states.csv --tmax 1 --out out/b.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "batch: exit $rc: $(cat stderr.txt)"
grep -qE '^swc batch: 3 trajectories' stderr.txt || fail "batch report: $(cat stderr.txt)"
[ "$(header_of out/b.csv)" = "index,termination,t_final,$STATE,events,heel_strikes,steps,E0,E" ] ||
  fail "batch header: $(header_of out/b.csv)"
[ "$(rows_of out/b.csv | wc -l)" -eq 3 ] || fail "batch: expected 3 rows, got $(rows_of out/b.csv | wc -l)"
rows_of out/b.csv | awk -F, '$1 != NR - 1 || NF != 18 { exit 1 }' || fail "batch: index or width"
canon() { awk -F, '{ for (i = 1; i <= NF; i++) printf "%s%.17g", (i > 1 ? "," : ""), $i; print "" }'; }
k=0
for x in "${STATES[@]}"; do
  "$SWC" simulate --model "$MODEL" --x0 "$x" --tmax 1 --out out/s.csv --summary-out out/s.json \
    2>stderr.txt || fail "simulate state $k: $(cat stderr.txt)"
  row=$(rows_of out/b.csv | sed -n "$((k + 1))p")
  # simulate's final state (the 10 numbers of "x_final") is batch's, bit for bit (same DOP853).
  xf=$(awk '/"x_final"/ { on = 1; next } on && /\]/ { exit } on { gsub(/[ ,]/, ""); printf "%s%s", (n++ ? "," : ""), $0 }' out/s.json)
  [ "$(echo "$row" | cut -d, -f4-13 | canon)" = "$(echo "$xf" | canon)" ] ||
    fail "batch row $k final state differs from simulate: $row vs $xf"
  [ "$(echo "$row" | cut -d, -f17 | canon)" = "$(rows_of out/s.csv | head -1 | cut -d, -f12 | canon)" ] ||
    fail "batch row $k: E0 $(echo "$row" | cut -d, -f17), simulate's E(0) $(rows_of out/s.csv | head -1 | cut -d, -f12)"
  [ "$(echo "$row" | cut -d, -f2)" = "$(awk -F'"' '/"termination"/ { print $4 }' out/s.json)" ] ||
    fail "batch row $k termination differs from simulate"
  [ "$(echo "$row" | cut -d, -f14)" = "$(awk -F': ' '/"events":/ { gsub(/,/, "", $2); print $2 }' out/s.json)" ] ||
    fail "batch row $k events differ from simulate"
  k=$((k + 1))
done
rm -rf out/*

# --- Bad input: exit 2, one line "swc: error: ..." with the parameter named, nothing written. ---
SIM=(simulate --model "$MODEL" --out out/t.csv --events-out out/e.csv --summary-out out/s.json)
expect_bad "--x0 '0.1,0.2,0.3,0.4' has 4 values: expected 10 comma-separated numbers $STATE" \
  "${SIM[@]}" --x0 0.1,0.2,0.3,0.4
expect_bad "missing initial state: give --x0 $STATE" "${SIM[@]}"
expect_bad "--x0: qd3 = 'x' is invalid" "${SIM[@]}" --x0 0,0,0.4,0.4,0,0,0,x,0,0
# The hip below the ground (q1 = 1.7 rad), the swing leg up out of the way: beyond 'fall'.
expect_bad "lies beyond the terminal guard 'fall'" "${SIM[@]}" --x0 1.7,3.14159,0.4,0.3,0,0,0,0,0,0
# The torso's CoM below the ground (q5 = 2.5 rad).
expect_bad "lies beyond the terminal guard 'torso_fall'" "${SIM[@]}" --x0 0,3.14159,0.1,0.3,2.5,0,0,0,0,0
# The swing foot below the ground, ahead of the stance foot: past the heel strike.
expect_bad "lies beyond the reset guard 'heel_strike'" "${SIM[@]}" --x0 0.1,-0.1,0.39,0.41,0,0,0,0,0,0
expect_bad "--x0 q3 = 0 is invalid: expected q3 > 0" "${SIM[@]}" --x0 0,0,0,0.4,0,0,0,0,0,0
expect_bad "--x0 q4 = -0.1 is invalid: expected q4 > 0" "${SIM[@]}" --x0 0,0,0.4,-0.1,0,0,0,0,0,0
X=(--x0 "$X0")
expect_bad "m_l = 0 is invalid: expected m_l > 0" "${SIM[@]}" "${X[@]}" --set m_l=0
expect_bad "k_l = -5 is invalid: expected k_l >= 0" "${SIM[@]}" "${X[@]}" --set k_l=-5
expect_bad "mu = 0 is invalid: expected mu > 0" "${SIM[@]}" "${X[@]}" --set mu=0
expect_bad "--set m_t=abc: m_t = 'abc' is invalid: expected a finite number" "${SIM[@]}" "${X[@]}" --set m_t=abc
expect_bad "unknown key 'm1' for kind five_link (expected one of r0, m_h, m_t, c, I_t, m_u, b_u, I_u, m_l, d_l, I_l, k_l, c_l, mu, g, slope)" \
  "${SIM[@]}" "${X[@]}" --set m1=5
expect_bad "the kind is set by the model file" "${SIM[@]}" "${X[@]}" --set kind=compass
# Under SWC (--controller swc-pd: simulate_five_link_swc.cc, tested in five_link_swc_test.sh) this
# passive start lies beyond the slip guard of the PD closed loop: refused, naming --x0.
expect_bad "--x0 = (0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0, 0, 0, 0, " "${SIM[@]}" "${X[@]}" --controller swc-pd
expect_bad "--qbar is not supported for kind five_link" "${SIM[@]}" "${X[@]}" --qbar 0.2
expect_bad "--kp is not supported for kind five_link" "${SIM[@]}" "${X[@]}" --kp 10
expect_bad "--z0 is not supported for kind five_link" "${SIM[@]}" --z0 0,0,0,0
# Bad model files, each key named.
mkdir models
echo '{"kind": "five_link", "m_t": 3, "L": 1}' >models/bad.json
expect_bad "unknown key 'L' for kind five_link" simulate --model models/bad.json "${X[@]}" --out out/t.csv
echo '{"kind": "five_link", "m_t": "3"}' >models/bad.json
expect_bad "m_t must be a number" simulate --model models/bad.json "${X[@]}" --out out/t.csv
echo '{"kind": "five_link", "I_t": 0, "m_t": 0}' >models/bad.json
expect_bad "I_t = 0 is invalid: expected I_t + m_t c^2 > 0" simulate --model models/bad.json "${X[@]}" --out out/t.csv
echo '{"kind": "fivelink"}' >models/bad.json
expect_bad 'kind = "fivelink" is invalid: expected one of compass, rimless_wheel, five_link' \
  simulate --model models/bad.json "${X[@]}" --out out/t.csv
# Subcommands without a five-link form name what they need and the file's kind.
NEEDS="needs a compass model (kind compass); $MODEL is kind five_link"
expect_bad "swc region $NEEDS" region --model "$MODEL" --out out/r.csv
expect_bad "swc verify $NEEDS" verify --model "$MODEL" --out out/v.csv
expect_bad "swc optimize $NEEDS" optimize --model "$MODEL" --out out/o.csv
expect_bad "swc fix-surface $NEEDS" fix-surface --model "$MODEL" --out out/f.csv
expect_bad "swc sweep $NEEDS" sweep --model "$MODEL" --out out/s.csv
expect_bad "swc reduced $NEEDS" reduced --model "$MODEL" --out out/d.csv
expect_bad "swc orbit $NEEDS" orbit --model "$MODEL" --out out/o.csv
# The orbit subcommands take kind five_link (tests/cli/five_link_orbit_test.sh); without a guess
# they say what they need.
expect_bad "--x0 is required for kind five_link: expected the guess $STATE just after the heel strike" \
  fixed-point --model "$MODEL" --out out/p.csv
expect_bad "--orbit / --x0: expected exactly one of them for kind five_link" floquet --model "$MODEL" --out out/q.csv
expect_bad "missing start: give --x0 $STATE (just after the heel strike) for kind five_link" \
  continue --model "$MODEL" --param slope --from 0 --to 0.1 --out out/c.csv
# batch: CSV states only, all ten columns, each state on the near side of every guard.
echo "q1,q2,qd1,qd2" >s4.csv
echo "0.1,-0.1,1,0" >>s4.csv
expect_bad "has no column q3: expected columns $STATE (any order)" batch --model "$MODEL" --x0-csv s4.csv --out out/b.csv
{ echo "$STATE"; echo "0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0"; echo "1.7,3.14159,0.4,0.3,0,0,0,0,0,0"; } >s10.csv
expect_bad "--x0-csv state 1 (q1,...,qd5) = (1.7," batch --model "$MODEL" --x0-csv s10.csv --out out/b.csv
expect_bad "lies beyond the terminal guard 'fall'" batch --model "$MODEL" --x0-csv s10.csv --out out/b.csv
expect_bad "--grid is not supported for kind five_link" batch --model "$MODEL" --grid q1=0:1:2 --out out/b.csv
expect_bad "missing initial states: give --x0-csv FILE with columns $STATE" batch --model "$MODEL" --out out/b.csv
expect_bad "--controller swc-exact is not supported for kind five_link" batch --model "$MODEL" \
  --x0-csv states.csv --controller swc-exact --out out/b.csv

finish
