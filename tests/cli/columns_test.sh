#!/usr/bin/env bash
# swc simulate --columns: for every model kind and the controllers it takes in simulate, the
# columns it prints are the headers of the trajectory and events CSVs the same run writes; it
# writes nothing itself and is refused beside an output option.
source "$(dirname "$0")/lib.sh" "$@"
D="$SRC/data/models"
FL_X0="0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0"
TREE_X0="0.12,0.4,-0.07,-0.2,0.38,0.3,0,-0.3,-0.3,0"
n=0
same_columns() {  # name, then the simulate arguments
  local name="$1"
  shift
  mkdir "$name"
  "$SWC" simulate "$@" --columns >"$name/columns.txt" 2>"$name/stderr.txt" ||
    fail "$name --columns: exit $?: $(cat "$name/stderr.txt")"
  [ -z "$(ls -A "$name" | grep -vxE 'columns.txt|stderr.txt')" ] || fail "$name --columns wrote files"
  "$SWC" simulate "$@" --out "$name/traj.csv" --events-out "$name/ev.csv" 2>"$name/stderr.txt" ||
    [ $? -eq 1 ] || fail "$name: exit $?: $(cat "$name/stderr.txt")"
  printf 'trajectory: %s\nevents: %s\n' "$(header_of "$name/traj.csv")" "$(header_of "$name/ev.csv")" \
    >"$name/written.txt"
  cmp -s "$name/columns.txt" "$name/written.txt" ||
    fail "$name: --columns printed $(cat "$name/columns.txt"), the files have $(cat "$name/written.txt")"
  n=$((n + 1))
}
same_columns compass_pd --model "$D/fig5.json" --controller swc-pd --qbar 0.2 --z0 0.2,-0.2,1.2,-0.2 --tmax 0.5
same_columns compass_exact --model "$D/fig5.json" --controller swc-exact --qbar 0.2 --z0 0.2,-0.2,1.2,-0.2 --tmax 0.5
same_columns compass_none --model "$D/compass_slope.json" --controller none --x0=-0.2,0.3,1.0,0.3 --tmax 0.5
same_columns wheel --model "$D/rw.json" --x0=-0.1,1 --tmax 0.5
same_columns five_link --model "$D/skipper.json" --controller none --x0 "$FL_X0" --tmax 0.2
same_columns five_link_exact --model "$D/skipper.json" --controller swc-exact --x0 "$FL_X0" --tmax 0.2
same_columns five_link_pd_standstill --model "$D/skipper.json" --controller swc-pd --tmax 0.2
same_columns five_link_wall --model "$D/skipper.json" --controller swc-exact --x0 "$FL_X0" --tmax 0.2 \
  --wall 4.65,16
same_columns tree --model "$D/skipper_tree.json" --x0 "$TREE_X0" --tmax 0.2
echo "--columns equals the written headers in $n runs"

mkdir refused
cd refused
expect_bad "--columns" simulate --model "$D/fig5.json" --qbar 0.2 --z0 0.2,-0.2,1.2,-0.2 \
  --columns --out t.csv
[ -e t.csv ] && fail "--columns with --out wrote t.csv"
cd ..
finish
