#!/usr/bin/env bash
# swc region --resume: killed with SIGKILL at random points (several times), resumed, the rows are
# byte-identical to an uninterrupted run; a damaged last journal record (torn or corrupted) is cut
# and its block redone; a journal of other arguments or of another swc version, or an existing
# journal without --resume, is refused with exit 2 and nothing written; the progress line (forced,
# quiet, on a terminal, never on stdout).
source "$(dirname "$0")/lib.sh" "$@"
MODEL="$SRC/data/models/fig3.json"
RUN=(region --model "$MODEL" --qbar 0.3 --q -0.27:0.27:32 --pc -3:3:32)  # 4 blocks of 256

start=$(date +%s.%N)
"$SWC" "${RUN[@]}" --out ref.csv 2>/dev/null || fail "uninterrupted run"
duration=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
[ -e ref.csv.journal ] && fail "a finished run left its journal"

# kill_at SECONDS ARGS...: starts swc ARGS, SIGKILLs it after SECONDS unless it finished first;
# returns 0 if the kill ended it. That is read from the exit status (128 + 9), not from kill's
# own: kill succeeds also on a run that has finished but not yet been reaped.
kill_at() {
  local t="$1"
  shift
  "$SWC" "$@" >/dev/null 2>>kills.err &
  local pid=$!
  sleep "$t"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  [ $? -eq 137 ]
}

# Several kills at random fractions of the run's duration, each resuming the last.
RANDOM=$$
killed=0
resumed_with_blocks=0
for k in 1 2 3 4; do
  t=$(awk -v d="$duration" -v r="$RANDOM" 'BEGIN { printf "%.3f", d * (0.15 + 0.6 * r / 32767) }')
  args=("${RUN[@]}" --out out.csv)
  [ "$k" -gt 1 ] && args+=(--resume)
  rm -f out.csv  # a run that finished before its kill wrote it
  if kill_at "$t" "${args[@]}"; then
    killed=$((killed + 1))
    # The output appears whole or not at all: a kill after its rename leaves it complete.
    if [ -e out.csv ]; then
      cmp -s <(rows_of ref.csv) <(rows_of out.csv) ||
        fail "kill $k (at $t s): a partial output after a kill"
    fi
  fi
done
grep -q "resuming from out.csv.journal: [1-9]" kills.err && resumed_with_blocks=1
[ "$killed" -ge 2 ] || fail "only $killed of 4 runs were killed before they finished"
[ "$resumed_with_blocks" -eq 1 ] || fail "no resumed run found finished blocks: $(cat kills.err)"
"$SWC" "${RUN[@]}" --out out.csv --resume 2>resume.err || fail "final resume: $(cat resume.err)"
cmp -s <(rows_of ref.csv) <(rows_of out.csv) || fail "rows after kills and --resume differ"
[ "$(header_of ref.csv)" = "$(header_of out.csv)" ] || fail "header after resume differs"
[ -e out.csv.journal ] && fail "journal left after the resumed run finished"

# records FILE: the number of complete records in a journal (header included).
records() {
  python3 - "$1" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
pos = n = 0
while pos + 17 <= len(data):
    (k,) = struct.unpack_from("<Q", data, pos + 5)
    if pos + 17 + k > len(data):
        break
    pos += 17 + k
    n += 1
print(n)
PY
}
# A journal with at least one finished block, for the damage and refusal checks: a run killed
# late (earlier if it finished first).
make_journal() {
  local f
  for f in 0.75 0.6 0.45 0.3; do
    rm -f j.csv j.csv.journal
    t=$(awk -v d="$duration" -v f="$f" 'BEGIN { printf "%.3f", d * f }')
    if kill_at "$t" "${RUN[@]}" --out j.csv && [ -s j.csv.journal ] &&
      [ "$(records j.csv.journal)" -ge 2 ]; then
      return 0
    fi
  done
  return 1
}
# damage MODE: rewrites j.csv.journal with its last record torn (cut in the middle) or corrupted
# (one payload byte flipped, so that its CRC fails).
damage() {
  python3 - "$1" <<'PY'
import struct, sys
data = open("j.csv.journal", "rb").read()
pos, starts = 0, []
while pos < len(data):
    (n,) = struct.unpack_from("<Q", data, pos + 5)
    starts.append(pos)
    pos += 4 + 1 + 8 + n + 4
last = starts[-1]
assert len(starts) >= 2, "expected a header and a block"
if sys.argv[1] == "torn":
    data = data[: last + (len(data) - last) // 2]
else:
    b = bytearray(data)
    b[last + 13 + 20] ^= 0x40
    data = bytes(b)
open("j.csv.journal", "wb").write(data)
PY
}
for mode in torn corrupted; do
  if make_journal; then
    damage "$mode" || fail "could not damage the journal ($mode)"
    "$SWC" "${RUN[@]}" --out j.csv --resume 2>j.err || fail "resume of a $mode journal: $(cat j.err)"
    contains j.err "a damaged last record" || fail "$mode record not reported: $(cat j.err)"
    cmp -s <(rows_of ref.csv) <(rows_of j.csv) || fail "rows after a $mode record differ"
  else
    fail "no journal with finished blocks for the $mode check"
  fi
done

# Refusals: exit 2, one error line, the output not written, the journal left as it was.
if make_journal; then
  cp j.csv.journal saved.journal
  refused() {
    local expected="$1"
    shift
    "$SWC" "$@" >stdout.txt 2>stderr.txt
    local rc=$?
    [ "$rc" -eq 2 ] || fail "$*: exit $rc, expected 2: $(cat stderr.txt)"
    contains stderr.txt "$expected" || fail "$*: message lacks '$expected': $(cat stderr.txt)"
    [ -e j.csv ] && fail "$*: wrote the output"
    cmp -s j.csv.journal saved.journal || fail "$*: changed the journal"
    [ -s stdout.txt ] && fail "$*: wrote to stdout"
  }
  refused "pass --resume to continue it" "${RUN[@]}" --out j.csv
  refused "different run (arguments --pc" region --model "$MODEL" --qbar 0.3 --q -0.27:0.27:32 \
    --pc -3:3:33 --out j.csv --resume
  # Another swc version: the header's swc_version rewritten (and its CRC recomputed).
  python3 - <<'PY'
import struct, zlib
data = open("j.csv.journal", "rb").read()
(n,) = struct.unpack_from("<Q", data, 5)
payload = data[13 : 13 + n].replace(b'"swc_version":"', b'"swc_version":"0.0.0-')
head = b"H" + struct.pack("<Q", len(payload)) + payload
rec = b"SWCJ" + head + struct.pack("<I", zlib.crc32(head))
open("j.csv.journal", "wb").write(rec + data[13 + n + 4 :])
PY
  cp j.csv.journal saved.journal
  refused "different run (swc_version" "${RUN[@]}" --out j.csv --resume
  refused "needs --out" verify --model "$MODEL" --samples 5 --resume
  rm -f j.csv.journal saved.journal
else
  fail "no journal for the refusal checks"
fi

# Progress: --progress on stderr (not a terminal: whole lines), never on stdout; --quiet and the
# default off a terminal show none; on a terminal one line rewritten with carriage returns.
SMALL=(region --model "$MODEL" --qbar 0.3 --q -0.27:0.27:5 --pc -3:3:5)
"$SWC" "${SMALL[@]}" --out p.csv --progress >stdout.txt 2>stderr.txt || fail "--progress run"
contains stderr.txt "swc region: states 25/25 (100.0 %)" || fail "--progress: $(cat stderr.txt)"
[ -s stdout.txt ] && fail "--progress wrote to stdout"
"$SWC" "${SMALL[@]}" --out p.csv --quiet 2>stderr.txt || fail "--quiet run"
contains stderr.txt "states 25/25" && fail "--quiet showed progress"
"$SWC" "${SMALL[@]}" --out p.csv 2>stderr.txt || fail "default run"
contains stderr.txt "states 25/25" && fail "progress shown off a terminal without --progress"
"$SWC" "${SMALL[@]}" --out p.csv --progress --quiet 2>stderr.txt
[ $? -eq 2 ] || fail "--progress with --quiet accepted"
if command -v script >/dev/null; then
  script -qec "$SWC ${SMALL[*]} --out p.csv" /dev/null >tty.txt 2>&1 </dev/null ||
    fail "run on a terminal: $(cat tty.txt)"
  grep -q $'\r' tty.txt && contains tty.txt "states 25/25 (100.0 %)" ||
    fail "no progress line on a terminal: $(cat -v tty.txt)"
fi
finish
