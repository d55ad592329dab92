#!/usr/bin/env bash
# Output paths: no output may name an input file (the model, --x0-csv, --from, --start), and no
# two outputs may name the same file, however the path is spelled: relative or absolute, "./",
# "..", a symbolic link, a hard link. Every refusal exits 2 with one line naming both options, and
# leaves every file as it was.
source "$(dirname "$0")/lib.sh" "$@"
mkdir d
cp "$SRC/data/models/fig5.json" d/m.json
cp "$SRC/data/models/compass_slope.json" d/slope.json
ln -s m.json d/link.json       # a symbolic link to the model
ln d/m.json d/hard.json        # a hard link to the model
ln -s t.csv d/dangling.csv     # a symbolic link to an output that does not exist yet
printf 'q1,q2,qd1,qd2\n-0.2,0.2,1,-1\n' >d/x0.csv
printf '# swc\nq1,q2,qd1,qd2,status\n-0.2,0.3,1.1,0.3,converged\n' >d/fp.csv
snapshot() { (cd d && find . -printf '%p %y %l\n' | sort && md5sum ./*.json ./*.csv 2>/dev/null); }
snapshot >before.txt

# refused EXPECTED ARGS...: exit 2, one line "swc: error: ..." containing EXPECTED, d/ unchanged.
refused() {
  local expected="$1"
  shift
  "$SWC" "$@" >stdout.txt 2>stderr.txt
  local rc=$?
  local what="swc $*"
  [ "$rc" -eq 2 ] || fail "$what: exit code $rc, expected 2 ($(cat stderr.txt))"
  [ "$(wc -l <stderr.txt)" -eq 1 ] || fail "$what: expected one line on stderr: $(cat stderr.txt)"
  grep -q '^swc: error: ' stderr.txt || fail "$what: no 'swc: error: ': $(cat stderr.txt)"
  contains stderr.txt "$expected" || fail "$what: message lacks '$expected': $(cat stderr.txt)"
  snapshot >after.txt
  cmp -s before.txt after.txt || fail "$what: touched files: $(diff before.txt after.txt)"
}
M=(--model d/m.json)
X0=(--x0 0.2,-0.2,1,-1)
ABS="$PWD/d/m.json"

# The model file, spelled every way, as the output of simulate.
refused "--summary-out 'd/m.json' names the input --model" simulate "${M[@]}" "${X0[@]}" --summary-out d/m.json
refused "input --model" simulate "${M[@]}" "${X0[@]}" --summary-out "$ABS"
refused "input --model" simulate --model "$ABS" "${X0[@]}" --out d/m.json
refused "input --model" simulate "${M[@]}" "${X0[@]}" --events-out ./d/m.json
refused "input --model" simulate "${M[@]}" "${X0[@]}" --summary-out d/../d/./m.json
refused "input --model" simulate "${M[@]}" "${X0[@]}" --summary-out d/link.json
refused "input --model" simulate --model d/link.json "${X0[@]}" --summary-out d/m.json
refused "input --model" simulate "${M[@]}" "${X0[@]}" --summary-out d/hard.json
# Two outputs naming one file.
refused "--events-out './d/t.csv' is the same file as --out" simulate "${M[@]}" "${X0[@]}" --out d/t.csv --events-out ./d/t.csv
refused "is the same file as --out" simulate "${M[@]}" "${X0[@]}" --out d/t.csv --summary-out d/dangling.csv
refused "is the same file as --out" simulate "${M[@]}" "${X0[@]}" --out "$PWD/d/t.csv" --summary-out d/../d/t.csv
refused "is the same file as --out" optimize "${M[@]}" --out d/o.csv --history-out ./d/o.csv
refused "is the same file as --out" continue --model d/slope.json --param slope --from 0.05 --to 0.06 --x0=-0.2,0.3,1.1,0.3 --out d/c.csv --bifurcations-out d/./c.csv

# Every other command that reads a model and writes a file.
refused "input --model" batch "${M[@]}" --grid q1=-0.2:-0.1:2 --manifold --out ./d/m.json
refused "input --model" fix-surface "${M[@]}" --out d/link.json
refused "input --model" orbit "${M[@]}" --out "$ABS"
refused "input --model" region "${M[@]}" --out d/m.json
refused "input --model" sweep "${M[@]}" --out d/m.json
refused "input --model" optimize "${M[@]}" --out d/o.csv --history-out d/m.json
refused "input --model" verify "${M[@]}" --out d/m.json
refused "input --model" reduced "${M[@]}" --out d/m.json
refused "input --model" fixed-point --model d/slope.json --x0=-0.2,0.3,1.1,0.3 --out d/slope.json
refused "input --model" floquet --model d/slope.json --x0=-0.2,0.3,1.1,0.3 --out ./d/slope.json
refused "input --model" continue --model d/slope.json --param slope --from 0.05 --to 0.06 --x0=-0.2,0.3,1.1,0.3 --out d/slope.json
# The other inputs.
refused "input --x0-csv" batch "${M[@]}" --x0-csv d/x0.csv --out ./d/x0.csv
refused "input --orbit" floquet --model d/slope.json --orbit d/fp.csv --out d/../d/fp.csv
refused "input --orbit" continue --model d/slope.json --param slope --from 0.05 --to 0.06 --orbit d/fp.csv --out d/fp.csv
refused "input --orbit" continue --model d/slope.json --param slope --from 0.05 --to 0.06 --orbit d/fp.csv --out d/c.csv --bifurcations-out "$PWD/d/fp.csv"

# Control: distinct files are accepted and written (the refusals above are about the names only).
"$SWC" simulate "${M[@]}" "${X0[@]}" --tmax 0.1 --out d/t.csv --summary-out d/s.json 2>stderr.txt ||
  fail "distinct outputs: exit $?: $(cat stderr.txt)"
[ -s d/t.csv ] && [ -s d/s.json ] || fail "distinct outputs: files not written"
cmp -s d/m.json "$SRC/data/models/fig5.json" || fail "the model file changed"
finish
