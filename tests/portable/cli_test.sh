#!/usr/bin/env bash
# A portable build (-DSWC_NATIVE=OFF: baseline x86-64 for everything but the library's per-ISA
# step kernels) against the native build: the same batch width is picked at run time, and the
# data rows of `swc batch` (compass and five-link robot) and `swc region` are byte-identical.
#
# Usage: bash tests/portable/cli_test.sh build/bin/swc build-portable/bin/swc .
# after a full portable build (cmake -S . -B build-portable -G Ninja -DSWC_NATIVE=OFF, then
# cmake --build build-portable --target swc_cli: about 15 min on 2 cores, so not in CI, which
# builds the smaller probe of this directory instead).
set -uo pipefail
NATIVE=$(realpath "$1") PORTABLE=$(realpath "$2") SRC=$(realpath "$3")
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }
rows() { grep -v '^#' "$1"; }

run_both() {  # run_both NAME ARGS...: runs both binaries, compares data rows and the lane width
  local name=$1
  shift
  "$NATIVE" "$@" --out "native_$name.csv" 2>"native_$name.err" || fail "$name: native: $(cat "native_$name.err")"
  "$PORTABLE" "$@" --out "portable_$name.csv" 2>"portable_$name.err" ||
    fail "$name: portable: $(cat "portable_$name.err")"
  cmp -s <(rows "native_$name.csv") <(rows "portable_$name.csv") ||
    fail "$name: data rows differ between the native and the portable build"
  local wn wp
  wn=$(grep -oE '\([0-9]+ lanes' "native_$name.err" || true)
  wp=$(grep -oE '\([0-9]+ lanes' "portable_$name.err" || true)
  [ "$wn" = "$wp" ] || fail "$name: lane width native '$wn', portable '$wp'"
  echo "$name: $(rows "native_$name.csv" | tail -n +2 | wc -l) data rows identical; ${wp:-width not reported}"
}

run_both compass batch --model "$SRC/data/models/fig3.json" --controller swc-pd --qbar 0.3 \
  --tmax 2 --grid q1=-0.3:-0.1:5,qd1=0.6:2.4:13 --manifold
{
  echo "q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5"
  for d in 0 1 2 3 4 5 6 7; do
    awk -v d="$d" 'BEGIN { printf "%.4f,%.4f,0.4,0.38,0.05,%.3f,0,0,0,0\n", 0.12 + 0.002 * d, -0.08 - 0.002 * d, 0.3 + 0.01 * d }'
  done
} >x0_five_link.csv
run_both five_link batch --model "$SRC/data/models/skipper.json" --x0-csv x0_five_link.csv --tmax 1.5
run_both region region --model "$SRC/data/models/fig3.json" --qbar 0.3 --q -0.2:0.2:5 \
  --pc -2:2:7 --tmax 3
echo "portable and native builds agree"
