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

# refused EXPECTED ARGS...: lib.sh's expect_bad on ARGS plus $OUTS (by default all three outputs in
# out/), and nothing written into the working directory either.
DEFAULT_OUTS="--out out/t.csv --events-out out/e.csv --summary-out out/s.json"
OUTS="$DEFAULT_OUTS"
refused() {
  local expected="$1"
  shift
  # shellcheck disable=SC2086
  expect_bad "$expected" "$@" $OUTS
  [ -z "$(ls -A . | grep -vxE 'models|out|stdout.txt|stderr.txt')" ] ||
    fail "swc $*: left files behind: $(ls -A .)"
}

# Model parameters, from the file and from --set.
refused "m1 = 0" simulate --model "$MODEL" --set m1=0 $X0
refused "m1 = -1" simulate --model "$MODEL" --set m1=-1 $X0
refused "m2 = 0" simulate --model "$MODEL" --set m2=0 $X0
refused "b = -0.1" simulate --model "$MODEL" --set b=-0.1 $X0
refused "b = 0.5" simulate --model "$MODEL" --set b=0.5 $X0
refused "L = 0" simulate --model "$MODEL" --set L=0 $X0
refused "L = -0.4" simulate --model "$MODEL" --set L=-0.4 $X0
refused "m1" simulate --model "$MODEL" --set m1=nan $X0
refused "b" simulate --model "$MODEL" --set b=inf $X0
refused "b" simulate --model "$MODEL" --set b=0.2x $X0
refused "unknown key 'M'" simulate --model "$MODEL" --set M=5 $X0
refused "KEY=VALUE" simulate --model "$MODEL" --set b $X0
refused "unknown key 'q'" simulate --model models/unknown_key.json $X0
refused "malformed.json" simulate --model models/malformed.json $X0
refused "line 2" simulate --model models/malformed.json $X0
refused "'b'" simulate --model models/missing_b.json $X0
refused "m2" simulate --model models/string.json $X0
refused "nope.json" simulate --model models/nope.json $X0
refused "--model" simulate $X0
# b = 0 (no swing-leg inertia, M(q) singular) is refused by the model check, so by every command
# that reads a model, not only by those that build the closed loop.
echo '{"m1": 5, "m2": 1.2, "L": 0.4, "b": 0}' >models/b0.json
B0="--model models/b0.json"
SLOPE_X0="--x0=-0.2,0.3,1.1,0.3"
refused "b = 0 is invalid: expected 0 < b <= L" simulate $B0 $X0
refused "b = 0 is invalid" simulate --model "$MODEL" --set b=0 $X0
OUTS="--out out/o.csv"
refused "b = 0 is invalid" batch $B0 --grid q1=-0.2:-0.1:2 --manifold
refused "b = 0 is invalid" fix-surface $B0
refused "b = 0 is invalid" orbit $B0
refused "b = 0 is invalid" region $B0
refused "b = 0 is invalid" sweep $B0
refused "b = 0 is invalid" optimize $B0
refused "b = 0 is invalid" verify $B0
refused "b = 0 is invalid" reduced $B0
refused "b = 0 is invalid" fixed-point $B0 $SLOPE_X0
refused "b = 0 is invalid" floquet $B0 $SLOPE_X0
refused "b = 0 is invalid" continue $B0 --param slope --from 0.05 --to 0.06 $SLOPE_X0
refused "b = 0 is invalid" continue --model "$MODEL" --param b --from 0 --to 0.1 $SLOPE_X0
OUTS="$DEFAULT_OUTS"
# Controller.
refused "qbar = 0" simulate --model "$MODEL" --controller swc-pd --qbar 0 $X0
refused "qbar = 1.6" simulate --model "$MODEL" --controller swc-pd --qbar 1.6 $X0
refused "qbar = -0.2" simulate --model "$MODEL" --controller swc-pd --qbar=-0.2 $X0
refused "qbar = nan" simulate --model "$MODEL" --controller swc-pd --qbar nan $X0
refused "kp" simulate --model "$MODEL" --controller swc-pd --kp inf $X0
refused "kd" simulate --model "$MODEL" --controller swc-pd --kd nan $X0
refused "kp" simulate --model "$MODEL" --controller swc-pd --kp=-1 $X0
refused "--controller" simulate --model "$MODEL" --controller pid $X0
refused "--reset" simulate --model "$MODEL" --reset elastic $X0
# Initial state.
refused "--x0" simulate --model "$MODEL" --x0 0.2,-0.2,1
refused "3 values" simulate --model "$MODEL" --x0 0.2,-0.2,1
refused "5 values" simulate --model "$MODEL" --x0 0.2,-0.2,1,-1,0
refused "--z0" simulate --model "$MODEL" --z0 0.2,-0.2
refused "qd2" simulate --model "$MODEL" --x0 0.2,-0.2,1,nan
refused "p1" simulate --model "$MODEL" --z0 0.2,-0.2,inf,-0.2
refused "q1" simulate --model "$MODEL" --x0 abc,-0.2,1,-1
refused "--x0" simulate --model "$MODEL" --x0 0.2,-0.2,1,-1 --z0 0.2,-0.2,1,-1
refused "--x0" simulate --model "$MODEL"
# Initial states beyond a guard: the hip below the ground (terminal guard 'fall'), |q1| > qbar
# under SWC (reset guards 'exchange+' and 'exchange-'). One library check (hybrid/initial_state.h)
# in the scalar, batch and orbit paths.
SLOPE="$SRC/data/models/compass_slope.json"
refused "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall'" simulate --model "$MODEL" --controller none --x0 2.0,-2.0,0,0
refused "--z0 (as q1,q2,qd1,qd2) = (2, -2, " simulate --model "$MODEL" --controller none --z0 2.0,-2.0,0,0
refused "beyond the reset guard 'exchange+'" simulate --model "$MODEL" --controller swc-pd --x0 0.35,-0.35,1,-1
refused "beyond the reset guard 'exchange-'" simulate --model "$MODEL" --controller swc-pd --x0=-0.35,0.35,1,-1
OUTS="--out out/o.csv"
refused "--grid state 2 (q1,q2,qd1,qd2) = (0.4, -0.4, 0, " batch --model "$MODEL" --controller swc-pd --grid q1=0.2:0.4:3 --manifold
printf 'q1,q2,qd1,qd2\n-0.2,0.2,1,-1\n2,-2,0,0\n' >models/beyond.csv
refused "--x0-csv state 1 (q1,q2,qd1,qd2) = (2, -2, 0, 0) is invalid: it lies beyond the reset guard 'exchange+'" batch --model "$MODEL" --controller swc-pd --x0-csv models/beyond.csv
refused "guard 'fall'" batch --model "$MODEL" --controller none --x0-csv models/beyond.csv
refused "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall'" fixed-point --model "$SLOPE" --x0 2.0,-2.0,0,0
refused "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall'" floquet --model "$SLOPE" --x0 2.0,-2.0,0,0
refused "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall'" continue --model "$SLOPE" --param slope --from 0.05 --to 0.06 --x0 2.0,-2.0,0,0
OUTS="$DEFAULT_OUTS"
# Control: a state on the exchange surface (q1 = qbar) is where a reset puts it: accepted.
"$SWC" simulate --model "$MODEL" --controller swc-pd --x0 0.3,-0.3,1,-1 --tmax 0.01 \
  >stdout.txt 2>stderr.txt ||
  fail "simulate on the surface q1 = qbar: exit $?: $(cat stderr.txt)"

# Sizes that cannot finish or fit in memory, refused before anything runs, with the bound.
refused "dt = 1e-300 is invalid: expected dt = 0 (every step) or dt >= tmax / 1e7 = 5e-07" simulate --model "$MODEL" $X0 --dt 1e-300
refused "dt >= tmax / 1e7 = 5e-07" simulate --model "$MODEL" $X0 --dt 1e-7
OUTS="--out out/o.csv"
refused "dt = 1e-300 is invalid: expected dt = 0 (every step) or dt >= tmax / 1e7 = 1e-06" reduced --model "$MODEL" --dt 1e-300
refused "dt = 1e-12 is invalid: expected dt >= 1e-6" orbit --model "$MODEL" --dt 1e-12
refused "sample_dt = 1e-12 is invalid: expected sample_dt >= tmax / 1e7" region --model "$MODEL" --sample-dt 1e-12
refused "threads = 100000 is invalid: expected 0 <= threads <= " batch --model "$MODEL" --grid q1=-0.2:-0.1:2 --manifold --threads 100000
refused "threads = 100000 is invalid" region --model "$MODEL" --threads 100000
refused "threads = 100000 is invalid" sweep --model "$MODEL" --threads 100000
refused "threads = 100000 is invalid" fix-surface --model "$MODEL" --threads 100000
refused "threads = 100000 is invalid" optimize --model "$MODEL" --threads 100000
refused "threads = 100000 is invalid" verify --model "$MODEL" --threads 100000
refused "threads = -1 is invalid" batch --model "$MODEL" --grid q1=-0.2:-0.1:2 --manifold --threads=-1
refused "grid size = 1e+08 is invalid: expected the product of the N of every axis <= 1e7" batch --model "$MODEL" --grid q1=-0.2:-0.1:10000,qd1=0.5:1:10000 --manifold
refused "grid size = 1e+08 is invalid: expected --q n x --pc n" region --model "$MODEL" --q -0.2:0.2:10000 --pc -1:1:10000
refused "n_q1 x n_family <= 1e7 grid points" fix-surface --model "$MODEL" --n-q1 10000 --n-family 10000
refused "scan_n1 x scan_n2 <= 1e7 scan points" fix-surface --model "$MODEL" --scan-n1 10000 --scan-n2 10000
refused "<= 1e7" sweep --model "$MODEL" --qbar-range 0.1:0.5:100 --q-frac -0.5:0.5:1000 --pc -1:1:1000
refused "q_frac n x pc n x max_evaluations <= 1e7" optimize --model "$MODEL" --q-frac -0.5:0.5:1000 --pc -1:1:1000
refused "samples = 2e+09 is invalid: expected 1 <= samples <= 1e7" verify --model "$MODEL" --samples 2000000000
OUTS="$DEFAULT_OUTS"

# Integrator options.
refused "tmax" simulate --model "$MODEL" $X0 --tmax 0
refused "tmax" simulate --model "$MODEL" $X0 --tmax inf
refused "rtol" simulate --model "$MODEL" $X0 --rtol 0
refused "atol" simulate --model "$MODEL" $X0 --atol nan
refused "dt" simulate --model "$MODEL" $X0 --dt=-0.1
refused "max-events" simulate --model "$MODEL" $X0 --max-events 0
refused "--integrator" simulate --model "$MODEL" $X0 --integrator euler
# Options and outputs.
refused "--frobnicate" simulate --model "$MODEL" $X0 --frobnicate
refused "--frobnicate" --frobnicate
refused "--kp" --kp 3
OUTS=""
refused "subcommand"
OUTS="$DEFAULT_OUTS"
OUTS="--events-out out/e.csv --summary-out out/s.json"
refused "missing_dir" simulate --model "$MODEL" $X0 --out missing_dir/t.csv
refused "--out" simulate --model "$MODEL" $X0 --out out
OUTS="--out out/t.csv --summary-out out/s.json"
refused "--events-out" simulate --model "$MODEL" $X0 --events-out out/../out/t.csv
OUTS="$DEFAULT_OUTS"
finish
