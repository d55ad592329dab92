#!/usr/bin/env bash
# swc simulate for kind five_link under SWC with speed control (apps/swc/simulate_five_link_swc.cc):
# the trajectory and event columns, a torso-controlled walk from a leaning standstill that keeps
# y at zero and steps forward, x accumulating over the exchanges, and bad input (exit 2, one line
# naming the option, nothing written).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/skipper.json"
mkdir out
TRAJ_HEADER="t,x,xdot,xdot_d,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,v,q5d,w5d,I,rho1,rho2,tau1,tau2,E,fn,ft,y_max,Hz"
EV_HEADER="t,guard,step_time,step_length,mean_step_speed,v,xdot_d,q5d,rho_hat,push_impulse_n,push_impulse_t,push_in_friction_cone,impulse_n,impulse_t,impact_in_friction_cone,trailing_foot_vn,swing_foot_height,E_minus,E_plus,Hz_minus,Hz_plus,x_foot"

"$SWC" simulate --model "$MODEL" --controller swc-exact --speed-control torso --speed 0.5 \
  --qbar 0.25 --x0 0,0,0.4,0.36,0,1.0,-1.0,0,0,0 --tmax 4 --dt 0.01 \
  --out out/traj.csv --events-out out/ev.csv --summary-out out/run.json >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "simulate: exit $rc: $(cat stderr.txt)"
grep -qE '^swc simulate: reached_t_end at t=4 after [0-9]+ exchanges' stderr.txt ||
  fail "report: $(cat stderr.txt)"
[ "$(header_of out/traj.csv)" = "$TRAJ_HEADER" ] || fail "trajectory header: $(header_of out/traj.csv)"
[ "$(header_of out/ev.csv)" = "$EV_HEADER" ] || fail "events header: $(header_of out/ev.csv)"
rows_of out/traj.csv | awk -F, 'NF != 27 { exit 1 }' || fail "trajectory rows are not 27 wide"
nex=$(rows_of out/ev.csv | awk -F, '$2 == "exchange+"' | wc -l)
[ "$nex" -ge 5 ] || fail "only $nex forward exchanges in 4 s"
grep -q "\"exchanges\": $nex" out/run.json || fail "summary does not count $nex exchanges"
# y stays at zero (the exact law; the start is on the manifold: q4 = r_d(0) = 0.36, qd2 = -qd1).
rows_of out/traj.csv | awk -F, '$26 > 1e-8 { printf "y_max %s at t = %s\n", $26, $1; exit 1 }' ||
  fail "y not held at zero"
# x: the CoM moves forward by about the step lengths; the stance foot of the last row is the
# last event's x_foot, so x_final - x_foot is the CoM offset (|.| < r0).
xf=$(rows_of out/traj.csv | tail -1 | cut -d, -f2)
xfoot=$(rows_of out/ev.csv | tail -1 | awk -F, '{ print $22 }')
awk -v a="$xf" -v b="$xfoot" 'BEGIN { d = a - b; exit !(a > 1.0 && d < 0.4 && d > -0.4) }' ||
  fail "x_final $xf vs the stance foot at $xfoot"
# Each step's length is the swing foot's offset 2 r0 sin(qbar) at the exchange.
rows_of out/ev.csv | awk -F, '$2 == "exchange+" { d = $4 - 2 * 0.4 * sin(0.25); if (d < 0) d = -d
  if (d > 1e-8) { print "step length", $4; exit 1 } }' || fail "step length not 2 r0 sin(qbar)"

# Bad input: exit 2, a message naming the option, nothing written.
bad() {  # bad WHAT EXPECTED ARGS...: simulate ARGS is refused
  local expected="$2"
  shift 2
  expect_bad "$expected" simulate --model "$MODEL" "$@" --out out/t.csv --events-out out/e.csv
}
bad "profile out of order" "--speed-profile" --controller swc-exact --speed-control torso \
  --speed-profile 0:0.5,10:-0.5,5:0.5
bad "negative gamma1" "gamma1" --controller swc-exact --speed-control torso --gamma1 -1
bad "q5_max too large" "q5_max" --controller swc-exact --speed-control torso --q5-max 1.6
bad "speed control for the passive robot" "--speed-control" --controller none \
  --speed-control torso --x0 0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0
bad "q1 beyond qbar" "--x0 q1" --controller swc-exact --qbar 0.2 --x0 0.3,-0.3,0.4,0.4,0,0,0,0,0,0
bad "speed and profile" "--speed-profile" --controller swc-pd --speed 0.3 --speed-profile 0:0.5
finish
