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

finish() {
  if [ "$FAILURES" -ne 0 ]; then
    echo "$FAILURES failure(s)" >&2
    exit 1
  fi
  echo "all passed"
  exit 0
}
