#!/usr/bin/env bash
# --columns of swc simulate, batch, fixed-point, floquet and continue: for every model kind and
# route (the compass passive and under SWC, the rimless wheel, the five-link robot springy, locked
# and under SWC with speed control, a tree), the columns it prints are the headers of the CSVs the
# same command writes (a quick run: a failed solve writes its row with its status); it writes
# nothing, checks the arguments as the run does (bad input exits 2) and is refused beside an
# output option.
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

# --- batch, fixed-point, floquet, continue ---
# written_columns SUBCOMMAND NAME "ROLE=OPTION ..." ARGS...: `swc SUBCOMMAND ARGS --columns`, run
# in the empty directory NAME, exits 0, prints nothing on stderr, writes no file anywhere under
# the test's directory and prints "ROLE: <header>" for each ROLE, the header of the file that
# `swc SUBCOMMAND ARGS OPTION NAME/ROLE.csv ...` writes (exit 0 or 1).
written_columns() {
  local sub="$1" name="$1_$2" roles="$3" ro
  shift 3
  mkdir "$name"
  local before after
  before=$(find "$WORK" -path "$WORK/$name" -prune -o -print | sort)
  (cd "$name" && "$SWC" "$sub" "$@" --columns >columns.txt 2>stderr.txt) ||
    fail "$sub $name --columns: exit $?: $(cat "$name/stderr.txt")"
  after=$(find "$WORK" -path "$WORK/$name" -prune -o -print | sort)
  [ "$before" = "$after" ] || fail "$sub $name --columns wrote $(comm -13 <(echo "$before") <(echo "$after"))"
  [ -z "$(ls -A "$name" | grep -vxE 'columns.txt|stderr.txt')" ] || fail "$sub $name --columns wrote files"
  [ -s "$name/stderr.txt" ] && fail "$sub $name --columns: stderr $(cat "$name/stderr.txt")"
  local outs=()
  for ro in $roles; do outs+=("${ro#*=}" "$name/${ro%%=*}.csv"); done
  "$SWC" "$sub" "$@" "${outs[@]}" >/dev/null 2>"$name/stderr.txt" ||
    [ $? -eq 1 ] || fail "$sub $name: exit $?: $(cat "$name/stderr.txt")"
  : >"$name/written.txt"
  for ro in $roles; do
    printf '%s: %s\n' "${ro%%=*}" "$(header_of "$name/${ro%%=*}.csv")" >>"$name/written.txt"
  done
  cmp -s "$name/columns.txt" "$name/written.txt" ||
    fail "$sub $name: --columns printed $(cat "$name/columns.txt"), the files have $(cat "$name/written.txt")"
  n=$((n + 1))
}
RED='"kind": "five_link", "r0": 1, "m_h": 10, "m_t": 0, "c": 0, "I_t": 0.1, "m_u": 0, "b_u": 0, "I_u": 0, "m_l": 5, "d_l": 0.5, "I_l": 0'
echo "{$RED, \"k_l\": 2000, \"slope\": 0.05235987755982988}" >"$WORK/locked.json"
echo "{$RED, \"k_l\": 10000, \"slope\": 0.05}" >"$WORK/springy.json"
echo '{"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8, "g": 9.81, "slope": 0.08}' >"$WORK/rw.json"
printf 'q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5\n%s\n' "$FL_X0" >"$WORK/q.csv"
printf 'stance_angle,hip,stance_angle_dot,hip_dot\n-0.2,0.5,1.0,-0.7\n' >"$WORK/theta.csv"
SLOPE="$D/compass_slope.json"
CTREE="$D/compass_slope_tree.json"
CL=(--model "$D/fig3.json" --controller swc-exact --reset mirror --qbar 0.3)
SWC5=(--model "$D/skipper.json" --speed-control torso --speed 0.5 --qbar 0.25)
X0S="-0.228589,0.331623,0.999825,1.000698,0,1.104064,0.372022,0,0,0"
X0M="0,0,0.4,0.36,0,1,-1,0,0,0"
T="table=--out"
O="orbit=--out"
M="multipliers=--out"
B="branch=--out bifurcations=--bifurcations-out"

written_columns batch compass "$T" --model "$D/fig5.json" --qbar 0.2 --grid q1=-0.2:-0.1:2 \
  --manifold --tmax 0.2
written_columns batch compass_none "$T" --model "$SLOPE" --controller none --grid q1=-0.2:-0.1:2 \
  --tmax 0.2
written_columns batch five_link "$T" --model "$D/skipper.json" --x0-csv "$WORK/q.csv" --tmax 0.1
written_columns batch tree "$T" --model "$CTREE" --x0-csv "$WORK/theta.csv" --tmax 0.1

written_columns fixed-point compass "$O" --model "$SLOPE" --x0=-0.2,0.3,1.0,0.3 --max-iterations 1
written_columns fixed-point compass_exact "$O" "${CL[@]}" --x0=-0.3,0.31,2.5,-2.4 --max-iterations 1
written_columns fixed-point compass_pd "$O" --model "$D/fig5.json" --controller swc-pd --qbar 0.2 \
  --x0=-0.2,0.2,1.2,-1.2 --max-iterations 1
written_columns fixed-point wheel "$O" --model "$WORK/rw.json"
written_columns fixed-point springy "$O" --model "$WORK/springy.json" --x0="$X0S" --max-iterations 1
written_columns fixed-point locked "$O" --model "$WORK/locked.json" --legs locked \
  --x0=-0.2,0.3,0,1.0,0.3,0 --max-iterations 1
written_columns fixed-point five_link_exact "$O" "${SWC5[@]}" --controller swc-exact --x0="$X0M" \
  --max-iterations 1
written_columns fixed-point five_link_pd "$O" "${SWC5[@]}" --controller swc-pd --settle 0.2
written_columns fixed-point tree "$O" --model "$CTREE" --x0=-0.2,0.5,1.0,-0.7 --max-iterations 1

written_columns floquet compass "$M" --model "$SLOPE" --x0=-0.2,0.3,1.0,0.3 --max-iterations 1
written_columns floquet compass_exact "$M" "${CL[@]}" --x0=-0.3,0.31,2.5,-2.4 --max-iterations 1
written_columns floquet wheel "$M" --model "$WORK/rw.json" --compare
written_columns floquet springy "$M" --model "$WORK/springy.json" --x0="$X0S" --max-iterations 1
written_columns floquet locked "$M" --model "$WORK/locked.json" --legs locked \
  --x0=-0.2,0.3,0,1.0,0.3,0 --max-iterations 1
written_columns floquet five_link_exact "$M" "${SWC5[@]}" --controller swc-exact --x0="$X0M" \
  --max-iterations 1
written_columns floquet tree "$M" --model "$CTREE" --x0=-0.2,0.5,1.0,-0.7 --max-iterations 1

CONT=(--max-points 2 --ds 0.004)
written_columns continue compass "$B" --model "$SLOPE" --x0=-0.2,0.3,1.1,0.3 --param slope \
  --from 0.05235987755982988 --to 0.06 "${CONT[@]}"
written_columns continue compass_family "$B" --model "$D/fig3.json" --reset mirror --param H0 \
  --x0=-0.3,0.3,1.2,-1.2 --from 0.5 --to 0.6 "${CONT[@]}"
written_columns continue compass_exact "$B" "${CL[@]}" --x0=-0.3,0.31,2.5,-2.4 --param qbar \
  --from 0.3 --to 0.31 "${CONT[@]}"
written_columns continue wheel "$B" --model "$WORK/rw.json" --param slope --from 0.08 --to 0.15 \
  "${CONT[@]}"
written_columns continue springy "$B" --model "$WORK/springy.json" --x0="$X0S" --param slope \
  --from 0.05 --to 0.0505 --max-points 2 --ds 0.0002
written_columns continue locked "$B" --model "$WORK/locked.json" --legs locked \
  --x0=-0.2,0.3,0,1.0,0.3,0 --param slope --from 0.05235987755982988 --to 0.06 "${CONT[@]}"
written_columns continue five_link_exact "$B" "${SWC5[@]}" --controller swc-exact --x0="$X0M" \
  --param speed --from 0.5 --to 0.6 --ground ignore --max-points 2 --ds 0.05
written_columns continue tree "$B" --model "$CTREE" --x0=-0.2,0.5,1.1,-0.8 --param slope \
  --from 0.05235987755982988 --to 0.06 "${CONT[@]}"
echo "--columns equals the written headers in $n runs"

# The help of each subcommand offers --columns and sends the reader to it for the exact list.
for sub in simulate batch fixed-point floquet continue; do
  "$SWC" "$sub" --help >help.txt 2>&1 || fail "swc $sub --help exited $?"
  grep -qE -- '^ +--columns ' help.txt || fail "swc $sub --help does not list --columns"
  [ "$sub" = simulate ] || contains help.txt "--columns prints the exact list" ||
    fail "swc $sub --help does not point to --columns for the columns"
done

mkdir refused
cd refused
expect_bad "--columns" simulate --model "$D/fig5.json" --qbar 0.2 --z0 0.2,-0.2,1.2,-0.2 \
  --columns --out t.csv
[ -e t.csv ] && fail "--columns with --out wrote t.csv"
expect_bad "--columns" batch --model "$D/fig5.json" --grid q1=-0.2:-0.1:2 --columns --out out/t.csv
expect_bad "--columns" fixed-point --model "$SLOPE" --x0=-0.2,0.3,1.0,0.3 --columns --out out/t.csv
expect_bad "--columns" floquet --model "$SLOPE" --x0=-0.2,0.3,1.0,0.3 --columns --out out/t.csv
for o in --out --bifurcations-out; do
  expect_bad "--columns" continue --model "$WORK/rw.json" --param slope --from 0.08 --to 0.15 \
    --columns "$o" out/t.csv
done
# --columns checks the arguments as the run does; without it --out is still required.
expect_bad "missing initial states" batch --model "$D/fig5.json" --columns
expect_bad "--x0 is required for kind compass" fixed-point --model "$SLOPE" --columns
expect_bad "--x0 is required for kind tree" fixed-point --model "$CTREE" --columns
expect_bad "--x0 '1,2' has 2 values" fixed-point "${SWC5[@]}" --controller swc-exact --x0=1,2 \
  --columns
expect_bad "--orbit 'nothere.csv'" floquet --model "$SLOPE" --orbit nothere.csv --columns
expect_bad "param = m1 is invalid for kind rimless_wheel" continue --model "$WORK/rw.json" \
  --param m1 --from 0.08 --to 0.15 --columns
expect_bad "missing start" continue --model "$CTREE" --param slope --from 0.05 --to 0.06 --columns
expect_bad "--out is required" batch --model "$D/fig5.json" --grid q1=-0.2:-0.1:2
expect_bad "--out is required" fixed-point --model "$SLOPE" --x0=-0.2,0.3,1.0,0.3
expect_bad "--out is required" continue --model "$WORK/rw.json" --param slope --from 0.08 --to 0.15
cd ..
finish
