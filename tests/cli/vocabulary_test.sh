#!/usr/bin/env bash
# One word per concept across subcommands: the mirror reset R (eq. 9) is `ideal` in simulate,
# batch, region, sweep, verify and reduced and `mirror` in fixed-point, floquet and continue; each
# accepts the other's word for it, with the same results.
source "$(dirname "$0")/lib.sh" "$@"
FIG3="$SRC/data/models/fig3.json"
mkdir out

SIM=(simulate --model "$FIG3" --controller swc-exact --qbar 0.3 --z0 0.2,-0.2,1.5,0.1 --tmax 1)
"$SWC" "${SIM[@]}" --reset ideal --out out/a.csv 2>/dev/null || fail "simulate --reset ideal"
"$SWC" "${SIM[@]}" --reset mirror --out out/b.csv 2>/dev/null || fail "simulate --reset mirror"
cmp -s <(rows_of out/a.csv) <(rows_of out/b.csv) || fail "simulate: mirror and ideal differ"

FP=(fixed-point --model "$FIG3" --x0=-0.5,0.5,3.3,1.8)
"$SWC" "${FP[@]}" --reset mirror --out out/m.csv 2>/dev/null || fail "fixed-point --reset mirror"
"$SWC" "${FP[@]}" --reset ideal --out out/i.csv 2>/dev/null || fail "fixed-point --reset ideal"
cmp -s <(rows_of out/m.csv) <(rows_of out/i.csv) || fail "fixed-point: mirror and ideal differ"

FQ=(floquet --model "$FIG3" --x0=-0.5,0.5,3.3,1.8)
"$SWC" "${FQ[@]}" --reset mirror >fm.txt 2>&1 || fail "floquet --reset mirror: $(cat fm.txt)"
"$SWC" "${FQ[@]}" --reset ideal >fi.txt 2>&1 || fail "floquet --reset ideal: $(cat fi.txt)"
cmp -s fm.txt fi.txt || fail "floquet: mirror and ideal differ"
expect_bad "reset = none is invalid" continue --model "$FIG3" --reset none --param H0 \
  --x0=-0.5,0.5,3.3,1.8 --from 1 --to 2 --out out/x.csv

expect_bad "--reset" simulate --model "$FIG3" --reset bogus --z0 0,0,0,0 --out out/x.csv
expect_bad "--reset = bogus: expected impact, mirror (or ideal) or none" fixed-point --model "$FIG3" \
  --reset bogus --x0=-0.5,0.5,3.3,1.8 --out out/x.csv
finish
