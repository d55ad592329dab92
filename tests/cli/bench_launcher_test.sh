#!/usr/bin/env bash
# swc bench is a launcher (apps/swc/bench.h): it execs the swc-bench beside swc with every
# argument unchanged, so help, output and exit code are swc-bench's; without a swc-bench beside
# it, exit 2 naming the path. Usage: bench_launcher_test.sh SWC SRC SWC_BENCH.
source "$(dirname "$0")/lib.sh" "$@"
BENCH="$3"
[ "$(dirname "$(realpath "$BENCH")")" = "$(dirname "$(realpath "$SWC")")" ] ||
  fail "swc-bench ($BENCH) is not beside swc ($SWC)"

"$SWC" bench --help >via_swc.txt 2>&1 || fail "swc bench --help exited $?"
"$BENCH" --help >direct.txt 2>&1 || fail "swc-bench --help exited $?"
cmp -s via_swc.txt direct.txt || fail "swc bench --help differs from swc-bench --help"
for opt in --n --rtol --atol --cvodes-rtol --cvodes-n --ref-n --scaling --out --compare-binary \
  --system --seed --t-end; do
  grep -qE -- "^ +$opt[ ,=]" direct.txt || fail "swc-bench --help does not list $opt"
done
contains direct.txt "atol = rtol/100 and with atol = rtol" || fail "swc-bench --help does not give both atol rules"
"$SWC" --help >top.txt 2>&1 || fail "swc --help exited $?"
grep -qE '^ +bench ' top.txt || fail "swc --help does not list bench"

# Bad input: the same line and exit code either way (swc-bench's error, swc's format).
"$SWC" bench --system five_link_swc --cvodes-rtol=-1 >o1.txt 2>e1.txt
rc1=$?
"$BENCH" --system five_link_swc --cvodes-rtol=-1 >o2.txt 2>e2.txt
rc2=$?
[ "$rc1" -eq 2 ] && [ "$rc2" -eq 2 ] || fail "bad --cvodes-rtol: exit $rc1 (swc bench), $rc2 (swc-bench), expected 2"
cmp -s e1.txt e2.txt || fail "bad --cvodes-rtol: stderr differs: $(cat e1.txt) / $(cat e2.txt)"
grep -q '^swc: error: cvodes-rtol = -1 is invalid' e1.txt || fail "bad --cvodes-rtol: $(cat e1.txt)"
[ ! -s o1.txt ] || fail "bad --cvodes-rtol wrote to stdout"

# Arguments and exit code pass through unchanged, to the swc-bench in swc's own directory.
mkdir lone fake
cp "$SWC" lone/swc && cp "$SWC" fake/swc || fail "cannot copy $SWC"
printf '#!/bin/sh\nfor a in "$@"; do printf "[%%s]\\n" "$a"; done\nexit 7\n' >fake/swc-bench
chmod +x fake/swc-bench
fake/swc bench --n 4 --out=a,b.csv "two words" "" --help -- x >args.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 7 ] || fail "swc bench with a fake swc-bench: exit $rc, expected its 7 ($(cat stderr.txt))"
printf '[%s]\n' --n 4 --out=a,b.csv "two words" "" --help -- x >want.txt
cmp -s args.txt want.txt || fail "swc bench passed $(tr '\n' ' ' <args.txt), expected $(tr '\n' ' ' <want.txt)"

# No swc-bench beside swc: exit 2, one error line naming it.
lone/swc bench --n 4 >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 2 ] || fail "swc bench without swc-bench: exit $rc, expected 2"
[ ! -s stdout.txt ] || fail "swc bench without swc-bench wrote to stdout"
[ "$(wc -l <stderr.txt)" -eq 1 ] || fail "swc bench without swc-bench: expected one line: $(cat stderr.txt)"
grep -q "^swc: error: .*$PWD/lone/swc-bench does not exist" stderr.txt ||
  fail "swc bench without swc-bench: $(cat stderr.txt)"
finish
