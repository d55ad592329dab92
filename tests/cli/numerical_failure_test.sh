#!/usr/bin/env bash
# A numerical failure (here the event budget) exits 1, prints the reason and still writes the
# files, with the termination recorded in the summary.
source "$(dirname "$0")/lib.sh" "$@"

"$SWC" simulate --model "$SRC/data/models/fig5.json" --controller swc-pd --qbar 0.2 \
  --z0 0.2,-0.2,1.2,-0.2 --max-events 1 --out traj.csv --events-out events.csv --summary-out summary.json 2>stderr.txt
rc=$?
[ "$rc" -eq 1 ] || fail "exit code $rc, expected 1: $(cat stderr.txt)"
[ "$(wc -l <stderr.txt)" -eq 1 ] || fail "expected one line on stderr: $(cat stderr.txt)"
contains stderr.txt "swc simulate: max_events at t=" || fail "reason not printed: $(cat stderr.txt)"
for f in traj.csv events.csv summary.json; do [ -f "$f" ] || fail "$f not written"; done
python3 -c '
import json
s = json.load(open("summary.json"))
assert s["termination"] == "max_events", s["termination"]
assert s["physical"] is False
' || fail "summary.json does not record max_events"
finish
