# Shared helpers of the CLI tests. Usage: source lib.sh "$@"  (binary, source dir, ...).
set -u
SWC="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/swc_cli.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1
FAILURES=0

fail() {
  echo "FAIL: $*" >&2
  FAILURES=$((FAILURES + 1))
}

# contains FILE TEXT: FILE contains TEXT as a fixed string.
contains() { grep -qF -- "$2" "$1"; }

# header_of FILE: the CSV header (the first line that is not a '#' provenance line).
header_of() { awk '!/^#/ { print; exit }' "$1"; }
# rows_of FILE: the CSV's data rows (after the header, '#' lines skipped).
rows_of() { awk '!/^#/ { if (n++) print }' "$1"; }

# col FILE NAME [ROW]: the value of column NAME in data row ROW (default 1) of a CSV.
col() {
  awk -F, -v name="$2" -v row="${3:-1}" '!/^#/ { if (!h) { for (i = 1; i <= NF; i++) if ($i == name) c = i; h = 1; next }
    if (++n == row) { print $c; exit } }' "$1"
}

# near A B TOL: |A - B| <= TOL, both numbers. Anything else (empty, nan, inf, text) is not near:
# awk alone would take "nan" <= TOL as true.
near() {
  awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { num = "^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$"
    if (a !~ num || b !~ num) exit 1; d = a - b; if (d < 0) d = -d; exit !(d <= t) }'
}

# expect_bad EXPECTED ARGS...: `swc ARGS` is refused as bad input: exit 2, nothing on stdout, one
# 'swc: error: ' line on stderr containing EXPECTED, nothing written into ./out (which the
# outputs of ARGS should name; it is emptied before and after).
expect_bad() {
  local expected="$1"
  shift
  mkdir -p out
  rm -rf out/* 2>/dev/null
  "$SWC" "$@" >stdout.txt 2>stderr.txt
  local rc=$?
  local what="swc $*"
  [ "$rc" -eq 2 ] || fail "$what: exit code $rc, expected 2 ($(cat stderr.txt))"
  [ -s stdout.txt ] && fail "$what: wrote to stdout: $(cat stdout.txt)"
  [ "$(wc -l <stderr.txt)" -eq 1 ] || fail "$what: expected one line on stderr: $(cat stderr.txt)"
  grep -q '^swc: error: ' stderr.txt || fail "$what: no 'swc: error: ': $(cat stderr.txt)"
  contains stderr.txt "$expected" || fail "$what: message lacks '$expected': $(cat stderr.txt)"
  [ -z "$(ls -A out)" ] || fail "$what: left files behind: $(ls -A out)"
  rm -rf out/* 2>/dev/null
}

finish() {
  if [ "$FAILURES" -ne 0 ]; then
    echo "$FAILURES failure(s)" >&2
    exit 1
  fi
  echo "all passed"
  exit 0
}

# check_peer CSV BATCHED: the bench CSV's `peer` row names the CVODES configuration that the peer
# rule of bench/harness/bench_peer.h picks from the CSV's own sweep rows (cvodes_*): the fastest
# (per_trajectory) with terminations_differing 0 and final_state_error <= that of method BATCHED,
# value 1; when there is none, value 0 and the one with the fewest terminations differing, then
# the smallest error. Prints nothing; fails with what differs.
check_peer() {
  local got
  got=$(awk -F, -v b="$2" '!/^#/ {
      if ($2 == b && $1 == "final_state_error") target = $4 + 0
      if ($2 ~ /^cvodes_/) {
        names[$2] = 1
        if ($1 == "per_trajectory") pt[$2] = $4 + 0
        if ($1 == "final_state_error") err[$2] = $4 + 0
        if ($1 == "terminations_differing") dif[$2] = $4 + 0
      }
      if ($1 == "peer") { peer = $2; val = $4 }
    }
    END {
      if (target == "" || peer == "") { print "no " b " error or no peer row"; exit }
      best = ""
      for (m in names) if (dif[m] == 0 && err[m] <= target && (best == "" || pt[m] < pt[best])) best = m
      matched = best != "" ? 1 : 0
      if (!matched)
        for (m in names)
          if (best == "" || dif[m] < dif[best] || (dif[m] == dif[best] && err[m] < err[best])) best = m
      if (best != peer || matched != val + 0)
        print "peer row " peer " (matched " val "), expected " best " (matched " matched ")"
    }' "$1")
  [ -z "$got" ] || fail "check_peer $1: $got"
}
