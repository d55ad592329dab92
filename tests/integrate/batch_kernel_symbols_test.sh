#!/usr/bin/env bash
# The library's per-ISA step kernels (the generated batch_kernel_*_<isa>.cc) are compiled with
# -mavx2 -mfma or -mavx512f, while the rest of a portable build targets the baseline. If such an
# object defined an externally visible symbol that baseline code also defines (an inline function
# or template instantiation on double, say), the linker could keep the AVX copy for every caller,
# and a CPU without AVX would fault in code that never asked for it. So: every externally visible
# function (nm types T, W, i: global, weak, indirect) defined by a kernel object must carry its
# instruction set in its demangled name — the xsimd architecture of its Batch type, or the kernel
# tag IsaAvx2/IsaAvx512. (Data symbols, such as the Butcher tableau's inline constants, hold the
# same bytes whatever the instruction set: any copy serves.)
#
# Usage: batch_kernel_symbols_test.sh OBJECT... (each named *_avx2.* or *_avx512.*; arguments may
#        also be ;-separated CMake lists); with --self-test BASELINE_OBJECT the check must FAIL on a
#        baseline object (it can fail).
set -euo pipefail
args=()
for a in "$@"; do
  IFS=';' read -ra parts <<<"$a"
  args+=("${parts[@]}")
done
set -- "${args[@]}"

check() {  # check OBJECT MARKER_REGEX: prints the offending symbols, returns 1 if any
  local obj=$1 marker=$2 bad
  bad=$(nm --defined-only -C "$obj" | awk '$2 ~ /^[TWi]$/ { $1 = ""; $2 = ""; print }' |
        grep -Ev -- "$marker" || true)
  if [[ -n $bad ]]; then
    echo "$obj: externally visible functions without the instruction set in their name:" >&2
    echo "$bad" | head -20 >&2
    return 1
  fi
  return 0
}

marker_of() {
  case $1 in
    *_avx512.*) echo 'xsimd::avx512f|IsaAvx512' ;;
    *_avx2.*) echo 'xsimd::fma3<xsimd::avx2>|IsaAvx2' ;;
    *) echo "cannot tell the instruction set of $1 from its name" >&2; exit 2 ;;
  esac
}

if [[ ${1:-} == --self-test ]]; then
  if check "$2" 'xsimd::fma3<xsimd::avx2>|IsaAvx2' 2>/dev/null; then
    echo "self-test: the check passed a baseline object ($2): it cannot fail" >&2
    exit 1
  fi
  echo "self-test: the check rejects the baseline object $2"
  exit 0
fi

[[ $# -ge 1 ]] || { echo "usage: $0 OBJECT..." >&2; exit 2; }
status=0
n=0
for obj in "$@"; do
  marker=$(marker_of "$obj")
  count=$(nm --defined-only -C "$obj" | awk '$2 ~ /^[TWi]$/' | wc -l)
  [[ $count -ge 1 ]] || { echo "$obj defines no external function: not a kernel object?" >&2; status=1; }
  check "$obj" "$marker" || status=1
  n=$((n + 1))
done
[[ $status -eq 0 ]] && echo "$n kernel objects: every external function carries its instruction set"
exit $status
