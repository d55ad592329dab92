#!/usr/bin/env bash
# swc --help, swc --version and swc simulate --help: exit 0, and every option is explained.
source "$(dirname "$0")/lib.sh" "$@"

"$SWC" --help >top.txt 2>&1 || fail "swc --help exited $?"
for word in simulate --version --help-all "Exit codes"; do
  contains top.txt "$word" || fail "swc --help does not mention $word"
done

"$SWC" --version >version.txt 2>&1 || fail "swc --version exited $?"
grep -qE '^swc [0-9]+\.[0-9]+\.[0-9]+$' version.txt || fail "swc --version printed: $(cat version.txt)"

"$SWC" simulate --help >sim.txt 2>&1 || fail "swc simulate --help exited $?"
for opt in --model --set --controller --kp --kd --reset --qbar --x0 --z0 --tmax --integrator \
  --rtol --atol --dt --max-events --out --events-out --summary-out; do
  grep -qE -- "^ +$opt[ ,=]" sim.txt || fail "swc simulate --help does not list $opt"
done
# Units and defaults are part of the explanation.
for text in "N m/rad" "N m s/rad" "[rad]" "[s]" "=impact" "=400" "=40" "=0.3" "=5" \
  "none,swc-exact,swc-pd" "ideal,impact" "dop853,cvodes"; do
  contains sim.txt "$text" || fail "swc simulate --help does not mention '$text'"
done

# The default --controller: none (passive) in simulate and batch; swc-pd in region (SWC only).
for sub in simulate:none batch:none region:swc-pd; do
  "$SWC" "${sub%:*}" --help >sub.txt 2>&1 || fail "swc ${sub%:*} --help exited $?"
  contains sub.txt "--controller TEXT:{none,swc-exact,swc-pd}=${sub#*:}" ||
    fail "swc ${sub%:*} --help: $(grep -- '--controller TEXT' sub.txt)"
done

"$SWC" --help-all >all.txt 2>&1 || fail "swc --help-all exited $?"
contains all.txt --summary-out || fail "swc --help-all does not list the simulate options"
finish
