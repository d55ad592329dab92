#!/usr/bin/env bash
# Bad input: exit 2, one line "swc: error: ..." naming the parameter, nothing on stdout and no
# output file at all.
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/fig5.json"
mkdir models out
echo '{"m1": 5, "m2": 1.2, "L": 0.4, "b": 0.2, "q": 1}' >models/unknown_key.json
printf '{"m1": 5, "m2": 1.2,\n "L": 0.4, "b": }\n' >models/malformed.json
echo '{"m1": 5, "m2": 1.2, "L": 0.4}' >models/missing_b.json
echo '{"m1": 5, "m2": "1.2", "L": 0.4, "b": 0.2}' >models/string.json
X0="--x0 0.2,-0.2,1,-1"

# expect_bad EXPECTED_SUBSTRING ARGS...: run swc with ARGS plus $OUTS (by default all three
# outputs in out/).
DEFAULT_OUTS="--out out/t.csv --events-out out/e.csv --summary-out out/s.json"
OUTS="$DEFAULT_OUTS"
expect_bad() {
  local expected="$1"
  shift
  # shellcheck disable=SC2086
  "$SWC" "$@" $OUTS >stdout.txt 2>stderr.txt
  local rc=$?
  local what="swc $*"
  [ "$rc" -eq 2 ] || fail "$what: exit code $rc, expected 2 ($(cat stderr.txt))"
  [ -s stdout.txt ] && fail "$what: wrote to stdout: $(cat stdout.txt)"
  [ "$(wc -l <stderr.txt)" -eq 1 ] || fail "$what: expected one line on stderr, got: $(cat stderr.txt)"
  grep -q '^swc: error: ' stderr.txt || fail "$what: message lacks 'swc: error: ': $(cat stderr.txt)"
  contains stderr.txt "$expected" || fail "$what: message lacks '$expected': $(cat stderr.txt)"
  [ -z "$(ls -A out)" ] && [ -z "$(ls -A . | grep -vxE 'models|out|stdout.txt|stderr.txt')" ] ||
    fail "$what: left files behind: $(ls -A out .)"
  rm -rf out/* 2>/dev/null
}

# Model parameters, from the file and from --set.
expect_bad "m1 = 0" simulate --model "$MODEL" --set m1=0 $X0
expect_bad "m1 = -1" simulate --model "$MODEL" --set m1=-1 $X0
expect_bad "m2 = 0" simulate --model "$MODEL" --set m2=0 $X0
expect_bad "b = -0.1" simulate --model "$MODEL" --set b=-0.1 $X0
expect_bad "b = 0.5" simulate --model "$MODEL" --set b=0.5 $X0
expect_bad "L = 0" simulate --model "$MODEL" --set L=0 $X0
expect_bad "L = -0.4" simulate --model "$MODEL" --set L=-0.4 $X0
expect_bad "m1" simulate --model "$MODEL" --set m1=nan $X0
expect_bad "b" simulate --model "$MODEL" --set b=inf $X0
expect_bad "b" simulate --model "$MODEL" --set b=0.2x $X0
expect_bad "unknown key 'M'" simulate --model "$MODEL" --set M=5 $X0
expect_bad "KEY=VALUE" simulate --model "$MODEL" --set b $X0
expect_bad "unknown key 'q'" simulate --model models/unknown_key.json $X0
expect_bad "malformed.json" simulate --model models/malformed.json $X0
expect_bad "line 2" simulate --model models/malformed.json $X0
expect_bad "'b'" simulate --model models/missing_b.json $X0
expect_bad "m2" simulate --model models/string.json $X0
expect_bad "nope.json" simulate --model models/nope.json $X0
expect_bad "--model" simulate $X0
# b = 0 (no swing-leg inertia, M(q) singular) is refused by the model check, so by every command
# that reads a model, not only by those that build the closed loop.
echo '{"m1": 5, "m2": 1.2, "L": 0.4, "b": 0}' >models/b0.json
B0="--model models/b0.json"
SLOPE_X0="--x0=-0.2,0.3,1.1,0.3"
expect_bad "b = 0 is invalid: expected 0 < b <= L" simulate $B0 $X0
expect_bad "b = 0 is invalid" simulate --model "$MODEL" --set b=0 $X0
OUTS="--out out/o.csv"
expect_bad "b = 0 is invalid" batch $B0 --grid q1=-0.2:-0.1:2 --manifold
expect_bad "b = 0 is invalid" fix-surface $B0
expect_bad "b = 0 is invalid" orbit $B0
expect_bad "b = 0 is invalid" region $B0
expect_bad "b = 0 is invalid" sweep $B0
expect_bad "b = 0 is invalid" optimize $B0
expect_bad "b = 0 is invalid" verify $B0
expect_bad "b = 0 is invalid" reduced $B0
expect_bad "b = 0 is invalid" fixed-point $B0 $SLOPE_X0
expect_bad "b = 0 is invalid" floquet $B0 $SLOPE_X0
expect_bad "b = 0 is invalid" continue $B0 --param slope --from 0.05 --to 0.06 $SLOPE_X0
expect_bad "b = 0 is invalid" continue --model "$MODEL" --param b --from 0 --to 0.1 $SLOPE_X0
OUTS="$DEFAULT_OUTS"
# Controller.
expect_bad "qbar = 0" simulate --model "$MODEL" --qbar 0 $X0
expect_bad "qbar = 1.6" simulate --model "$MODEL" --qbar 1.6 $X0
expect_bad "qbar = -0.2" simulate --model "$MODEL" --qbar=-0.2 $X0
expect_bad "qbar = nan" simulate --model "$MODEL" --qbar nan $X0
expect_bad "kp" simulate --model "$MODEL" --kp inf $X0
expect_bad "kd" simulate --model "$MODEL" --kd nan $X0
expect_bad "kp" simulate --model "$MODEL" --kp=-1 $X0
expect_bad "--controller" simulate --model "$MODEL" --controller pid $X0
expect_bad "--reset" simulate --model "$MODEL" --reset elastic $X0
# Initial state.
expect_bad "--x0" simulate --model "$MODEL" --x0 0.2,-0.2,1
expect_bad "3 values" simulate --model "$MODEL" --x0 0.2,-0.2,1
expect_bad "5 values" simulate --model "$MODEL" --x0 0.2,-0.2,1,-1,0
expect_bad "--z0" simulate --model "$MODEL" --z0 0.2,-0.2
expect_bad "qd2" simulate --model "$MODEL" --x0 0.2,-0.2,1,nan
expect_bad "p1" simulate --model "$MODEL" --z0 0.2,-0.2,inf,-0.2
expect_bad "q1" simulate --model "$MODEL" --x0 abc,-0.2,1,-1
expect_bad "--x0" simulate --model "$MODEL" --x0 0.2,-0.2,1,-1 --z0 0.2,-0.2,1,-1
expect_bad "--x0" simulate --model "$MODEL"
# Initial states beyond a guard: the hip below the ground (terminal guard 'fall'), |q1| > qbar
# under SWC (reset guards 'exchange+' and 'exchange-'). One library check (hybrid/initial_state.h)
# in the scalar, batch and orbit paths.
SLOPE="$SRC/data/models/compass_slope.json"
expect_bad "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall'" simulate --model "$MODEL" --controller none --x0 2.0,-2.0,0,0
expect_bad "--z0 (as q1,q2,qd1,qd2) = (2, -2, " simulate --model "$MODEL" --controller none --z0 2.0,-2.0,0,0
expect_bad "beyond the reset guard 'exchange+'" simulate --model "$MODEL" --x0 0.35,-0.35,1,-1
expect_bad "beyond the reset guard 'exchange-'" simulate --model "$MODEL" --x0=-0.35,0.35,1,-1
OUTS="--out out/o.csv"
expect_bad "--grid state 2 (q1,q2,qd1,qd2) = (0.4, -0.4, 0, " batch --model "$MODEL" --grid q1=0.2:0.4:3 --manifold
printf 'q1,q2,qd1,qd2\n-0.2,0.2,1,-1\n2,-2,0,0\n' >models/beyond.csv
expect_bad "--x0-csv state 1 (q1,q2,qd1,qd2) = (2, -2, 0, 0) is invalid: it lies beyond the reset guard 'exchange+'" batch --model "$MODEL" --x0-csv models/beyond.csv
expect_bad "guard 'fall'" batch --model "$MODEL" --controller none --x0-csv models/beyond.csv
expect_bad "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall'" fixed-point --model "$SLOPE" --x0 2.0,-2.0,0,0
expect_bad "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall'" floquet --model "$SLOPE" --x0 2.0,-2.0,0,0
expect_bad "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall'" continue --model "$SLOPE" --param slope --from 0.05 --to 0.06 --x0 2.0,-2.0,0,0
OUTS="$DEFAULT_OUTS"
# Control: a state on the exchange surface (q1 = qbar) is where a reset puts it: accepted.
"$SWC" simulate --model "$MODEL" --x0 0.3,-0.3,1,-1 --tmax 0.01 >stdout.txt 2>stderr.txt ||
  fail "simulate on the surface q1 = qbar: exit $?: $(cat stderr.txt)"

# Sizes that cannot finish or fit in memory, refused before anything runs, with the bound.
expect_bad "dt = 1e-300 is invalid: expected dt = 0 (every step) or dt >= tmax / 1e7 = 5e-07" simulate --model "$MODEL" $X0 --dt 1e-300
expect_bad "dt >= tmax / 1e7 = 5e-07" simulate --model "$MODEL" $X0 --dt 1e-7
OUTS="--out out/o.csv"
expect_bad "dt = 1e-300 is invalid: expected dt = 0 (every step) or dt >= tmax / 1e7 = 1e-06" reduced --model "$MODEL" --dt 1e-300
expect_bad "dt = 1e-12 is invalid: expected dt >= 1e-6" orbit --model "$MODEL" --dt 1e-12
expect_bad "sample_dt = 1e-12 is invalid: expected sample_dt >= tmax / 1e7" region --model "$MODEL" --sample-dt 1e-12
expect_bad "threads = 100000 is invalid: expected 0 <= threads <= " batch --model "$MODEL" --grid q1=-0.2:-0.1:2 --manifold --threads 100000
expect_bad "threads = 100000 is invalid" region --model "$MODEL" --threads 100000
expect_bad "threads = 100000 is invalid" sweep --model "$MODEL" --threads 100000
expect_bad "threads = 100000 is invalid" fix-surface --model "$MODEL" --threads 100000
expect_bad "threads = 100000 is invalid" optimize --model "$MODEL" --threads 100000
expect_bad "threads = 100000 is invalid" verify --model "$MODEL" --threads 100000
expect_bad "threads = -1 is invalid" batch --model "$MODEL" --grid q1=-0.2:-0.1:2 --manifold --threads=-1
expect_bad "grid size = 1e+08 is invalid: expected the product of the N of every axis <= 1e7" batch --model "$MODEL" --grid q1=-0.2:-0.1:10000,qd1=0.5:1:10000 --manifold
expect_bad "grid size = 1e+08 is invalid: expected --q n x --pc n" region --model "$MODEL" --q -0.2:0.2:10000 --pc -1:1:10000
expect_bad "n_q1 x n_family <= 1e7 grid points" fix-surface --model "$MODEL" --n-q1 10000 --n-family 10000
expect_bad "scan_n1 x scan_n2 <= 1e7 scan points" fix-surface --model "$MODEL" --scan-n1 10000 --scan-n2 10000
expect_bad "<= 1e7" sweep --model "$MODEL" --qbar-range 0.1:0.5:100 --q-frac -0.5:0.5:1000 --pc -1:1:1000
expect_bad "q_frac n x pc n x max_evaluations <= 1e7" optimize --model "$MODEL" --q-frac -0.5:0.5:1000 --pc -1:1:1000
expect_bad "samples = 2e+09 is invalid: expected 1 <= samples <= 1e7" verify --model "$MODEL" --samples 2000000000
OUTS="$DEFAULT_OUTS"

# Integrator options.
expect_bad "tmax" simulate --model "$MODEL" $X0 --tmax 0
expect_bad "tmax" simulate --model "$MODEL" $X0 --tmax inf
expect_bad "rtol" simulate --model "$MODEL" $X0 --rtol 0
expect_bad "atol" simulate --model "$MODEL" $X0 --atol nan
expect_bad "dt" simulate --model "$MODEL" $X0 --dt=-0.1
expect_bad "max-events" simulate --model "$MODEL" $X0 --max-events 0
expect_bad "--integrator" simulate --model "$MODEL" $X0 --integrator euler
# Options and outputs.
expect_bad "--frobnicate" simulate --model "$MODEL" $X0 --frobnicate
expect_bad "--frobnicate" --frobnicate
expect_bad "--kp" --kp 3
OUTS=""
expect_bad "subcommand"
OUTS="$DEFAULT_OUTS"
OUTS="--events-out out/e.csv --summary-out out/s.json"
expect_bad "missing_dir" simulate --model "$MODEL" $X0 --out missing_dir/t.csv
expect_bad "--out" simulate --model "$MODEL" $X0 --out out
OUTS="--out out/t.csv --summary-out out/s.json"
expect_bad "--events-out" simulate --model "$MODEL" $X0 --events-out out/../out/t.csv
OUTS="$DEFAULT_OUTS"
finish
