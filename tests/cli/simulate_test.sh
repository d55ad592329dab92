#!/usr/bin/env bash
# The paper's Fig. 5 run (impact reset, SWC-PD): all three outputs, with the right layout; and
# the passive robot as the default --controller of simulate and batch. Third argument: the
# integrator (dop853 or cvodes).
source "$(dirname "$0")/lib.sh" "$@"
INTEGRATOR="$3"

"$SWC" simulate --model "$SRC/data/models/fig5.json" --controller swc-pd --qbar 0.2 \
  --z0 0.2,-0.2,1.2,-0.2 --tmax 3 --integrator "$INTEGRATOR" --out traj.csv --events-out events.csv \
  --summary-out summary.json >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "exit code $rc: $(cat stderr.txt)"
[ -s stdout.txt ] && fail "unexpected stdout: $(cat stdout.txt)"
[ "$(wc -l <stderr.txt)" -eq 1 ] || fail "expected one line on stderr, got: $(cat stderr.txt)"
grep -qE '^swc simulate: (reached_t_end|fell|zeno|stopped_at_L\+) at t=[0-9.e+-]+ after [0-9]+ events \([0-9]+ steps\)' stderr.txt ||
  fail "summary line: $(cat stderr.txt)"
contains stderr.txt "wrote traj.csv, events.csv, summary.json" || fail "files not listed: $(cat stderr.txt)"

# header_of FILE: the first line that is not a '#' comment; comments must all come first.
check_csv() {
  local file="$1" header="$2"
  [ -f "$file" ] || { fail "$file not written"; return; }
  [ "$(header_of "$file")" = "$header" ] || fail "$file header: $(header_of "$file")"
  head -1 "$file" | grep -qE '^# swc [0-9]+\.[0-9]+\.[0-9]+$' || fail "$file: no version line"
  contains "$file" "# command: " && contains "$file" " simulate --model " ||
    fail "$file: no command line"
  contains "$file" '# model: {"m1":5.0,"m2":1.2,"L":0.4,"b":0.2,"g":9.81,"slope":0.0}' ||
    fail "$file: no model line"
  contains "$file" "# controller: swc-pd" || fail "$file: no controller line"
  # No comment after the header; every data row as wide as the header.
  awk -F, -v file="$file" '
    !/^#/ && !h { h = NF; next }
    h && /^#/ { print file ": comment after the header"; bad = 1 }
    h && NF != h { print file ": row " NR " has " NF " fields, header " h; bad = 1 }
    END { exit bad }' "$file" >&2 || fail "$file: malformed rows"
  [ "$(grep -vc '^#' "$file")" -ge 2 ] || fail "$file has no data rows"
}
check_csv traj.csv "t,q1,q2,p1,p2,qd1,qd2,H0,Hc,y,tau"
check_csv events.csv "t,guard,q1_minus,q2_minus,p1_minus,p2_minus,q1_plus,q2_plus,p1_plus,p2_plus,Hc_minus,Hc_plus,impulse_n,impulse_t,trailing_foot_vn,liftoff"

# The first trajectory row is the initial state, with 17 significant digits.
first="$(awk '!/^#/ { n++ } n == 2 { print; exit }' traj.csv)"
case "$first" in
  0,0.20000000000000001,-0.20000000000000001,*) ;;
  *) fail "first trajectory row: $first" ;;
esac
# Events are leg exchanges with impact columns filled in (liftoff 0 or 1).
awk -F, '!/^#/ && n++ && $2 ~ /^exchange/ && $16 != "0" && $16 != "1" { bad = 1 } END { exit bad }' \
  events.csv || fail "exchange events without a liftoff flag"
grep -qE '^[^#][^,]*,exchange[+-],' events.csv || fail "no leg exchange recorded"

[ -f summary.json ] || fail "summary.json not written"
python3 - "$INTEGRATOR" <<'PY' || fail "summary.json content"
import json, sys
s = json.load(open("summary.json"))
assert s["termination"] in ("reached_t_end", "fell", "zeno", "stopped_at_L+"), s["termination"]
assert s["physical"] is True
assert s["integrator"]["backend"] == sys.argv[1]
assert s["controller"] == "swc-pd" and s["reset"] == "impact"
assert s["qbar"] == 0.2 and s["kp"] == 400 and s["kd"] == 40
assert s["model"] == {"m1": 5, "m2": 1.2, "L": 0.4, "b": 0.2, "g": 9.81, "slope": 0}
assert s["counts"]["events"] >= 1 and s["counts"]["steps"] > 0
assert "impacts_without_liftoff" in s["counts"]
assert len(s["x_final"]) == 4 and s["t_final"] > 0
assert s["outputs"] == {"trajectory": "traj.csv", "events": "events.csv", "summary": "summary.json"}
PY
# Nothing else was left in the directory (no temporaries).
left="$(ls -A | grep -vxE 'traj.csv|events.csv|summary.json|stdout.txt|stderr.txt')"
[ -z "$left" ] || fail "unexpected files: $left"

# Without --controller, simulate and batch run the passive robot (controller none) for every kind
# that takes one (the rimless wheel takes none): each table records "# controller: none", and the
# compass's default run is its --controller none run, row for row.
D="$SRC/data/models"
mkdir defaults
printf 'q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5\n0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0\n' >defaults/five.csv
printf 'stance_angle,hip,stance_angle_dot,hip_dot\n-0.1,0.4,1,-2\n' >defaults/tree.csv
passive_by_default() { # NAME ARGS...: swc ARGS --out defaults/NAME.csv, which says controller none
  local name="$1"
  shift
  "$SWC" "$@" --out "defaults/$name.csv" 2>defaults/stderr.txt ||
    fail "$name without --controller: exit $?: $(cat defaults/stderr.txt)"
  grep -q '^# controller: none' "defaults/$name.csv" ||
    fail "$name without --controller: $(grep '^# controller' "defaults/$name.csv")"
}
C5=(--model "$D/fig5.json" --x0 0.2,-0.2,1,-1 --tmax 0.5)
passive_by_default compass_simulate simulate "${C5[@]}" --summary-out defaults/compass.json
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["controller"]; sys.exit(c != "none")' \
  defaults/compass.json || fail "compass simulate without --controller: summary controller not none"
"$SWC" simulate "${C5[@]}" --controller none --out defaults/none.csv 2>defaults/stderr.txt ||
  fail "compass simulate --controller none: $(cat defaults/stderr.txt)"
cmp -s <(rows_of defaults/compass_simulate.csv) <(rows_of defaults/none.csv) ||
  fail "compass simulate without --controller is not its --controller none run"
passive_by_default compass_batch batch --model "$D/fig5.json" --grid q1=-0.2:-0.1:2 --manifold \
  --tmax 0.5
passive_by_default five_link_simulate simulate --model "$D/skipper.json" \
  --x0 0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0 --tmax 0.05
passive_by_default five_link_batch batch --model "$D/skipper.json" --x0-csv defaults/five.csv \
  --tmax 0.05
passive_by_default tree_simulate simulate --model "$D/compass_tree.json" --x0=-0.1,0.4,1,-2 \
  --tmax 0.05
passive_by_default tree_batch batch --model "$D/compass_tree.json" --x0-csv defaults/tree.csv \
  --tmax 0.05
finish
