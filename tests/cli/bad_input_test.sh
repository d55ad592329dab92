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
