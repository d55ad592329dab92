#!/usr/bin/env bash
# The rimless wheel (kind rimless_wheel) in the orbit commands, against the closed forms of
# models/rimless_wheel.h: alpha = pi / spokes, K = (4 g / l) sin(gamma) sin(alpha),
# omega* = sqrt(K) / sin(2 alpha) just before the impact (c omega* after it, c = cos(2 alpha)),
# multiplier cos^2(2 alpha), period T = int_{gamma-alpha}^{gamma+alpha} dphi / omega(phi).
source "$(dirname "$0")/lib.sh" "$@"
echo '{"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8, "g": 9.81, "slope": 0.08}' >rw.json
# closed PHI_MINUS OMEGA_MINUS PHI OMEGA MULT T for slope $1 (T by Simpson, n = 20000).
closed() {
  awk -v gam="$1" 'BEGIN { a = atan2(0, -1) / 8; c = cos(2 * a); K = 4 * 9.81 * sin(gam) * sin(a)
    w = sqrt(K) / sin(2 * a); lo = gam - a; hi = gam + a; n = 20000; h = (hi - lo) / n
    for (i = 0; i <= n; i++) { p = lo + i * h; f = 1 / sqrt(c * c * w * w + 2 * 9.81 * (cos(lo) - cos(p)))
      s += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) }
    printf "%.17g %.17g %.17g %.17g %.17g %.17g\n", hi, w, lo, c * w, c * c, s * h / 3 }'
}
read -r PM WM P0 W0 MULT T0 < <(closed 0.08)
# near A B TOL: |A - B| <= TOL
FP_HEADER="phi,omega,phi_minus,omega_minus,T,residual,status,lambda1_re,lambda1_im,modulus1,classification,certificate,floquet_status,iterations,rank,method"

# fixed-point with no --x0 (the energy balance's guess) and from a guess far from it.
for guess in "" "--x0=-0.2,1.5"; do
  # shellcheck disable=SC2086
  "$SWC" fixed-point --model rw.json $guess --out fp.csv 2>stderr.txt
  rc=$?
  what="fixed-point ${guess:-(default guess)}"
  [ "$rc" -eq 0 ] || fail "$what: exit $rc: $(cat stderr.txt)"
  [ "$(header_of fp.csv)" = "$FP_HEADER" ] || fail "$what: header $(header_of fp.csv)"
  [ "$(rows_of fp.csv | wc -l)" -eq 1 ] || fail "$what: expected one row, got $(rows_of fp.csv | wc -l)"
  IFS=, read -r phi omega phim omegam T res status l_re l_im mod cls cert fstat it rank method < <(rows_of fp.csv)
  [ "$status" = "converged" ] || fail "$what: status $status"
  near "$omegam" "$WM" 1e-9 || fail "$what: omega- = $omegam, closed form $WM"
  near "$omega" "$W0" 1e-9 || fail "$what: omega+ = $omega, closed form $W0"
  near "$phim" "$PM" 1e-12 || fail "$what: phi- = $phim, expected $PM"
  near "$phi" "$P0" 1e-12 || fail "$what: phi+ = $phi, expected $P0"
  near "$l_re" "$MULT" 1e-9 || fail "$what: multiplier $l_re, closed form $MULT"
  near "$l_im" 0 1e-12 || fail "$what: multiplier imaginary part $l_im"
  near "$T" "$T0" 1e-8 || fail "$what: T = $T, quadrature $T0"
  [ "$cls" = "stable" ] && [ "$rank" = "2" ] && [ "$fstat" = "ok" ] ||
    fail "$what: class $cls, rank $rank, floquet $fstat"
  near "$cert" 0 1e-9 || fail "$what: certificate $cert"
done
contains stderr.txt "just after the impact" || fail "fixed-point report: $(cat stderr.txt)"

# floquet --compare from the fixed-point file: one row per route, each the closed form.
"$SWC" floquet --model rw.json --orbit fp.csv --compare --out fl.csv >stdout.txt 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "floquet: exit $rc: $(cat stderr.txt)"
[ "$(rows_of fl.csv | wc -l)" -eq 3 ] || fail "floquet: expected 3 rows, got $(rows_of fl.csv | wc -l)"
rows_of fl.csv | awk -F, -v m="$MULT" '{ d = $2 - m; if (d < 0) d = -d; tol = ($7 == "fd") ? 1e-6 : 1e-9
  if (d > tol || $11 != "ok" || $8 != "stable") exit 1 }' ||
  fail "floquet: a route is off cos^2(2 alpha) = $MULT: $(rows_of fl.csv)"
[ "$(rows_of fl.csv | cut -d, -f7 | tr '\n' ' ')" = "saltation jet fd " ] ||
  fail "floquet routes: $(rows_of fl.csv | cut -d, -f7)"

# continue in the slope from 0.08 to 0.15: every converged row on the closed form at its slope.
"$SWC" continue --model rw.json --param slope --from 0.08 --to 0.15 --ds 0.02 --out br.csv \
  --bifurcations-out bif.csv 2>stderr.txt
rc=$?
[ "$rc" -eq 0 ] || fail "continue: exit $rc: $(cat stderr.txt)"
[ "$(header_of br.csv)" = "branch,index,param,phi_minus,omega_minus,period,T,residual,map_residual,iterations,stability,type,status,lambda1_re,lambda1_im,lambda2_re,lambda2_im" ] ||
  fail "continue header: $(header_of br.csv)"
n=$(rows_of br.csv | wc -l)
[ "$n" -ge 4 ] || fail "continue: expected >= 4 rows, got $n"
[ "$(rows_of br.csv | awk -F, '$13 == "converged"' | wc -l)" -eq "$n" ] ||
  fail "continue: not every row converged: $(rows_of br.csv | cut -d, -f13 | sort | uniq -c)"
while IFS=, read -r _ _ mu phim omegam _ T res _ _ stab _ _ l1 _ l2 _; do
  read -r pm wm _ _ mult _ < <(closed "$mu")
  near "$omegam" "$wm" 1e-9 || fail "continue at slope $mu: omega- = $omegam, closed form $wm"
  near "$phim" "$pm" 1e-9 || fail "continue at slope $mu: phi- = $phim, expected $pm"
  near "$l1" "$mult" 1e-9 || fail "continue at slope $mu: lambda1 = $l1, expected $mult"
  near "$l2" 0 1e-9 || fail "continue at slope $mu: lambda2 = $l2, expected the section's 0"
  [ "$stab" = "stable" ] || fail "continue at slope $mu: $stab"
done < <(rows_of br.csv)
rows_of br.csv | tail -1 | awk -F, '{ exit !($12 == "end" && $3 > 0.15 - 1e-12) }' ||
  fail "continue: the branch does not end at slope 0.15: $(rows_of br.csv | tail -1)"
[ "$(rows_of bif.csv | wc -l)" -eq 0 ] || fail "continue: special points on a stable branch"

# Bad input: exit 2, one error line, no file.
bad() {
  local expected="$1"
  shift
  expect_bad "$expected" "$@" --out out/bad.csv
}
bad "--reset is not supported for kind rimless_wheel" fixed-point --model rw.json --reset mirror
bad "--method cvodes is not supported for kind rimless_wheel" fixed-point --model rw.json --method cvodes
bad "--x0 '1,2,3,4' has 4 values: expected 2" fixed-point --model rw.json --x0 1,2,3,4
bad "param = m is invalid for kind rimless_wheel" continue --model rw.json --param m --from 1 --to 2
bad "param = spokes is invalid" continue --model rw.json --param spokes --from 8 --to 9
bad "param = alpha is invalid for kind rimless_wheel: expected slope, l or g" continue --model rw.json --param alpha --from 0.3 --to 0.4
bad "slope = 2 is invalid" continue --model rw.json --param slope --from 2 --to 1
bad "--fixed is not supported" continue --model rw.json --param slope --from 0.08 --to 0.1 --fixed 1
bad "--orbit 'nope.csv' cannot be read" floquet --model rw.json --orbit nope.csv

finish
