#!/usr/bin/env bash
# swc under mpirun: the data rows of 2-rank runs of region, fix-surface, sweep, batch and verify
# are byte-identical to one-process runs; rank 0 alone writes and reports, its provenance records
# the run; a rank killed in the middle ends the run with no output and the journal kept, which a
# one-process --resume completes to the same rows; bad input under mpirun: exit 2, nothing
# written. Arguments: binary, source dir, mpirun.
source "$(dirname "$0")/lib.sh" "$@"
MPIRUN="$3"
MODEL="$SRC/data/models/fig3.json"
if [ "$(id -u)" -eq 0 ]; then  # Open MPI refuses root unless told (docs/cluster.md)
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
mpi() { "$MPIRUN" --oversubscribe -np "$@"; }

# data FILE: the header and the data rows of FILE (every line but the '#' provenance).
data() { grep -v '^#' "$1"; }

# same_rows NAME ARGS...: swc ARGS --out one.csv in one process, then on 2 ranks x 1 thread.
same_rows() {
  local name="$1"
  shift
  "$SWC" "$@" --out "$name.1.csv" 2>"$name.1.err" || fail "$name, 1 process: $(cat "$name.1.err")"
  mpi 2 "$SWC" "$@" --threads 1 --out "$name.2.csv" >"$name.2.out" 2>"$name.2.err" ||
    fail "$name, 2 ranks: $(cat "$name.2.err")"
  [ "$(rows_of "$name.1.csv" | wc -l)" -gt 0 ] || fail "$name: no rows"
  cmp -s <(data "$name.1.csv") <(data "$name.2.csv") ||
    fail "$name: data rows differ between 1 process and 2 ranks"
  contains "$name.2.csv" "# run: 2 processes (MPI (" || fail "$name: no run provenance line"
  contains "$name.1.csv" "# run:" && fail "$name: a one-process run has an MPI provenance line"
  [ "$(grep -c "^swc $name" "$name.2.err")" -eq "$(grep -c "^swc $name" "$name.1.err")" ] ||
    fail "$name: expected the report lines of one process (rank 0's): $(cat "$name.2.err")"
  [ -s "$name.2.out" ] && fail "$name: wrote to stdout"
  ls ./*.journal >/dev/null 2>&1 && fail "$name: a journal was left behind"
}

same_rows region region --model "$MODEL" --qbar 0.3 --q -0.27:0.27:30 --pc -3:3:30
same_rows fix-surface fix-surface --model "$MODEL" --n-q1 4 --n-family 5 --scan-n1 41 \
  --scan-n2 81 --cross-checks 5
same_rows sweep sweep --model "$MODEL" --qbar-range 0.15:0.35:3 --q-frac -0.5:0.5:3 --pc -1:1:3 \
  --search-points 3 --search-rounds 1 --tmax 2
same_rows batch batch --model "$SRC/data/models/fig5.json" --controller swc-pd --qbar 0.2 \
  --grid q1=-0.2:-0.1:11,qd1=0.8:1.6:41 --manifold
same_rows verify verify --model "$MODEL" --qbar 0.3 --samples 40

# A rank killed in the middle: the run fails, rank 0 writes nothing, the journal stays; a
# one-process --resume completes it with the rows of an uninterrupted run.
BIG=(region --model "$MODEL" --qbar 0.3 --q -0.27:0.27:40 --pc -3:3:40)
"$SWC" "${BIG[@]}" --out ref.csv 2>/dev/null || fail "reference region run"
mpi 2 "$SWC" "${BIG[@]}" --threads 1 --out killed.csv >/dev/null 2>killed.err &
launcher=$!
victim=""
for _ in $(seq 1 100); do  # find rank 1 (its environment says so)
  for p in $(pgrep -f -- "--out killed.csv" || true); do
    if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then
      victim=$p
    fi
  done
  [ -n "$victim" ] && [ -s killed.csv.journal ] && break
  sleep 0.1
done
if [ -z "$victim" ]; then
  fail "rank 1 not found"
else
  sleep 0.5
  kill -KILL "$victim"
fi
wait "$launcher"
rc=$?
[ "$rc" -ne 0 ] || fail "a run with a killed rank exited 0"
[ -e killed.csv ] && fail "a run with a killed rank wrote its output"
[ -s killed.csv.journal ] || fail "the journal of the failed run is gone"
"$SWC" "${BIG[@]}" --out killed.csv --resume 2>resume.err || fail "resume: $(cat resume.err)"
contains resume.err "resuming from killed.csv.journal" || fail "resume note: $(cat resume.err)"
cmp -s <(grep -v '^#' ref.csv) <(grep -v '^#' killed.csv) ||
  fail "rows after a killed rank and --resume differ from an uninterrupted run"
[ -e killed.csv.journal ] && fail "journal not deleted after the resumed run finished"

# More threads than the launcher's binding leaves a rank (Open MPI binds one or two ranks to one
# core each): a warning, and the same rows.
mpi 1 --bind-to core "$SWC" region --model "$MODEL" --qbar 0.3 --q -0.27:0.27:30 --pc -3:3:30 \
  --threads 2 --out bound.csv 2>bound.err || fail "bound run: $(cat bound.err)"
contains bound.err "warning: 2 threads per process, but the launcher lets this process use 1 CPU" ||
  fail "no binding warning: $(cat bound.err)"
cmp -s <(rows_of region.1.csv) <(rows_of bound.csv) || fail "bound run: rows differ"

# Bad input under mpirun: every rank refuses it, exit 2, nothing written.
mkdir -p out
mpi 2 "$SWC" region --model "$MODEL" --qbar 0.3 --q -0.5:0.5:3 --out out/bad.csv >/dev/null \
  2>bad.err
rc=$?
[ "$rc" -eq 2 ] || fail "bad input under mpirun: exit $rc, expected 2: $(cat bad.err)"
contains bad.err "--q" || fail "bad input message: $(cat bad.err)"
[ -z "$(ls -A out)" ] || fail "bad input under mpirun left files: $(ls -A out)"
finish
