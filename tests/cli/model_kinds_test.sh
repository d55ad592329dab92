#!/usr/bin/env bash
# Model kinds: a rimless-wheel model file runs in swc simulate (its steady gait checked against the
# closed form), every subcommand without a rimless-wheel form refuses it naming what it needs, and
# bad rimless-wheel files and --set values are rejected (exit 2, one line, nothing written).
source "$(dirname "$0")/lib.sh" "$@"
mkdir models out
RW=models/rw.json
echo '{"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8, "g": 9.81, "slope": 0.08}' >"$RW"
COMPASS="$SRC/data/models/compass_slope.json"
# Closed form (models/rimless_wheel.h): alpha = pi/8, K = 4 g/l sin(gamma) sin(alpha),
# omega* = sqrt(K)/sin(2 alpha) just before the impact, c omega* just after it.
read -r ALPHA WSTAR C < <(awk 'BEGIN { a = atan2(0, -1) / 8; K = 4 * 9.81 * sin(0.08) * sin(a)
  printf "%.17g %.17g %.17g\n", a, sqrt(K) / sin(2 * a), cos(2 * a) }')
X0=$(awk -v a="$ALPHA" -v w="$WSTAR" -v c="$C" 'BEGIN { printf "%.17g,%.17g", 0.08 - a, c * w }')

# simulate: from the gait's post-impact state every heel strike has omega- = omega*.
"$SWC" simulate --model "$RW" --x0="$X0" --tmax 10 --out out/traj.csv --events-out out/ev.csv \
  --summary-out out/run.json 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "simulate rimless wheel: exit $rc: $(cat stderr.txt)"
[ "$(header_of out/traj.csv)" = "t,phi,omega" ] || fail "trajectory header: $(header_of out/traj.csv)"
[ "$(header_of out/ev.csv)" = "t,guard,phi_minus,omega_minus,phi_plus,omega_plus" ] ||
  fail "events header: $(header_of out/ev.csv)"
n=$(rows_of out/ev.csv | wc -l)
[ "$n" -ge 5 ] || fail "expected >= 5 heel strikes in 10 s, got $n"
rows_of out/ev.csv | awk -F, -v w="$WSTAR" -v c="$C" -v a="$ALPHA" '
  { if ($2 != "heelstrike") exit 1
    d = $4 - w; if (d < 0) d = -d; if (d > 1e-8) exit 1
    d = $6 - c * $4; if (d < 0) d = -d; if (d > 1e-12) exit 1
    d = $3 - (0.08 + a); if (d < 0) d = -d; if (d > 1e-9) exit 1 }' ||
  fail "a heel strike is off the closed form omega- = $WSTAR: $(rows_of out/ev.csv | head -3)"
grep -q '"kind": "rimless_wheel"' out/run.json || fail "summary lacks the kind"
grep -q '"heelstrike": '"$n" out/run.json || fail "summary does not count $n heel strikes"
grep -q '^# model: {"kind":"rimless_wheel","m":1.0,"l":1.0,"spokes":8,"g":9.81,"slope":0.08}$' out/traj.csv ||
  fail "trajectory lacks the model line: $(head -4 out/traj.csv)"
# Too slow to pass the vertical: it rolls back onto its trailing spoke (fell, exit 0).
"$SWC" simulate --model "$RW" --x0=-0.3,0.2 --tmax 5 --summary-out out/slow.json 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "slow wheel: exit $rc: $(cat stderr.txt)"
grep -q '"termination": "fell"' out/slow.json || fail "slow wheel did not fall back: $(cat stderr.txt)"
# A compass file with an explicit kind reads as before.
echo '{"kind": "compass", "m1": 10, "m2": 5, "L": 1, "b": 0.5, "g": 9.81, "slope": 0.05235987755982988}' >models/c.json
"$SWC" simulate --model models/c.json --controller none --x0=-0.2,0.3,1.1,0.3 --tmax 1 \
  --summary-out out/c1.json 2>/dev/null || fail "compass file with kind: simulate failed"
"$SWC" simulate --model "$COMPASS" --controller none --x0=-0.2,0.3,1.1,0.3 --tmax 1 \
  --summary-out out/c2.json 2>/dev/null || fail "compass file: simulate failed"
[ "$(grep -v '"command"' out/c1.json | grep -v '"summary"')" = "$(grep -v '"command"' out/c2.json | grep -v '"summary"')" ] ||
  fail "kind compass and no kind differ"
rm -rf out/*

# expect_bad EXPECTED ARGS...: exit 2, one line "swc: error: ..." containing EXPECTED, nothing in
# out/ and nothing on stdout.

# Subcommands without a rimless-wheel form name what they need and the file's kind.
NEEDS="needs a compass model (kind compass); $RW is kind rimless_wheel"
expect_bad "swc region $NEEDS" region --model "$RW" --out out/r.csv
expect_bad "swc sweep $NEEDS" sweep --model "$RW" --out out/s.csv
expect_bad "swc optimize $NEEDS" optimize --model "$RW" --out out/o.csv
expect_bad "swc verify $NEEDS" verify --model "$RW" --out out/v.csv
expect_bad "swc reduced $NEEDS" reduced --model "$RW" --out out/d.csv
expect_bad "swc fix-surface $NEEDS" fix-surface --model "$RW" --out out/f.csv
expect_bad "swc orbit $NEEDS" orbit --model "$RW" --out out/o.csv
expect_bad "swc batch does not take kind rimless_wheel: expected a model of kind compass, five_link or tree" batch --model "$RW" --x0 0.2,-0.2,1.2,-0.2 --out out/b.csv
# simulate: the compass-only flags are refused for the wheel.
expect_bad "--controller is not supported for kind rimless_wheel" simulate --model "$RW" \
  --x0=-0.3,1.2 --controller none --out out/t.csv
expect_bad "--qbar is not supported for kind rimless_wheel" simulate --model "$RW" --x0=-0.3,1.2 \
  --qbar 0.2 --out out/t.csv
expect_bad "--z0 is not supported for kind rimless_wheel" simulate --model "$RW" --z0=-0.3,1.2,0,0 \
  --out out/t.csv
expect_bad "--x0 '0.1,0.2,0.3' has 3 values: expected 2 comma-separated numbers phi,omega" \
  simulate --model "$RW" --x0 0.1,0.2,0.3 --out out/t.csv
expect_bad "--x0 phi = 0.5 is invalid" simulate --model "$RW" --x0 0.5,1 --out out/t.csv
expect_bad "missing initial state: give --x0 phi,omega" simulate --model "$RW" --out out/t.csv

# Bad rimless-wheel files and --set values, each named.
wheel() { echo "{\"kind\": \"rimless_wheel\", $1}" >models/bad.json; }
wheel '"m": 1, "l": 1, "spokes": 8.5'
expect_bad "spokes = 8.5 is invalid: expected an integer 3 <= spokes <= 1000" simulate --model models/bad.json --x0=-0.3,1.2
wheel '"m": 1, "l": 1, "spokes": 2'
expect_bad "spokes = 2 is invalid" simulate --model models/bad.json --x0=-0.3,1.2
wheel '"m": 0, "l": 1, "spokes": 8'
expect_bad "m = 0 is invalid: expected m > 0" simulate --model models/bad.json --x0=-0.3,1.2
wheel '"m": 1, "l": 0, "spokes": 8'
expect_bad "l = 0 is invalid: expected l > 0" simulate --model models/bad.json --x0=-0.3,1.2
wheel '"m": 1, "l": 1, "spokes": 8, "slope": -0.1'
expect_bad "slope = -0.1 is invalid" simulate --model models/bad.json --x0=-0.3,1.2
wheel '"m": 1, "l": 1, "spokes": 8, "L": 1'
expect_bad "unknown key 'L' for kind rimless_wheel (expected one of m, l, spokes, g, slope)" simulate --model models/bad.json --x0=-0.3,1.2
wheel '"m": 1, "spokes": 8'
expect_bad "missing required key 'l'" simulate --model models/bad.json --x0=-0.3,1.2
wheel '"m": 1, "l": 1, "spokes": 8, "g": "9.81"'
expect_bad "g must be a number" simulate --model models/bad.json --x0=-0.3,1.2
echo '{"kind": "biped", "m": 1}' >models/bad.json
expect_bad 'kind = "biped" is invalid: expected one of compass, rimless_wheel' simulate --model models/bad.json --x0=-0.3,1.2
expect_bad "--set spokes = 7.5 is invalid" simulate --model "$RW" --set spokes=7.5 --x0=-0.3,1.2
expect_bad "unknown key 'b' for kind rimless_wheel" simulate --model "$RW" --set b=0.2 --x0=-0.3,1.2
expect_bad "the kind is set by the model file" simulate --model "$RW" --set kind=compass --x0=-0.3,1.2
expect_bad "slope = 2 is invalid" simulate --model "$RW" --set slope=2 --x0=-0.3,1.2
expect_bad "unknown key 'spokes' (expected one of m1, m2, L, b, g, slope)" simulate --model "$COMPASS" --set spokes=8 --x0=-0.2,0.3,1.1,0.3

finish
