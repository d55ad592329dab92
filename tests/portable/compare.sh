#!/usr/bin/env bash
# compare.sh NATIVE_PROBE PORTABLE_PROBE: both probes must succeed and print the same bytes.
set -euo pipefail
native=$("$1") || { echo "FAIL: the native probe failed" >&2; exit 1; }
portable=$("$2") || { echo "FAIL: the portable probe failed" >&2; exit 1; }
if [[ "$native" != "$portable" ]]; then
  echo "FAIL: the portable probe's output differs from the native one's:" >&2
  diff <(echo "$native") <(echo "$portable") | head -10 >&2
  exit 1
fi
echo "$portable" | grep width
echo "native and portable probes agree: $(echo "$portable" | wc -l) lines"
