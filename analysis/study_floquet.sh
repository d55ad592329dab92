# analysis/study_floquet.sh — study `floquet` of scripts/demo (sourced; defines study_floquet).
#
# (a) Claim (1) of Hyon & Emura on the Fig. 3 surface: the multipliers of F∘R at every converged
#     point of Fix(F∘R) (the fig3 study's fix-surface CSV, which carries them; computed here when
#     that file is missing), counted by class, with every point that has a multiplier strictly
#     inside the unit circle (or is hyperbolic, or whose analysis failed) listed.
# (b) The passive compass gait on a 3 degree slope (data/models/compass_slope.json: m1 = 10,
#     m2 = 5, L = 1, b = 0.5) by `swc fixed-point` with the heel-strike impact, its multipliers,
#     and `swc floquet --compare` (saltation, jet, central differences, CVODES) on it and on one
#     symmetric orbit of the Fig. 3 model.
# analysis/floquet.py draws the maps and writes report_floquet.md.
study_floquet() {
  local surface=$OUT/fig3_fix_surface.csv
  if [[ ! -f "$surface" ]] || ! grep -q '^q1,.*lambda1_re' "$surface"; then
    surface=$OUT/floquet_fix_surface.csv
    rm -f "$surface"
    run floquet_surface "$SWC" fix-surface --model data/models/fig3.json --out "$surface"
  fi
  rm -f "$OUT"/floquet_slope_gait.csv "$OUT"/floquet_slope_compare.{csv,txt} \
    "$OUT"/floquet_symmetric_compare.{csv,txt}
  run floquet_slope_gait "$SWC" fixed-point --model data/models/compass_slope.json \
    --reset impact --x0=-0.2,0.3,1.0,0.3 --out "$OUT/floquet_slope_gait.csv"
  log "floquet_slope_compare: swc floquet --orbit floquet_slope_gait.csv --compare"
  "$SWC" floquet --model data/models/compass_slope.json --reset impact \
    --orbit "$OUT/floquet_slope_gait.csv" --compare --out "$OUT/floquet_slope_compare.csv" \
    >"$OUT/floquet_slope_compare.txt" || die "floquet --compare (slope gait): exit code $?"
  cat "$OUT/floquet_slope_compare.txt"
  log "floquet_symmetric_compare: swc floquet --reset mirror --x0=-0.5,0.5,3.3,1.8 --compare"
  "$SWC" floquet --model data/models/fig3.json --reset mirror --x0=-0.5,0.5,3.3,1.8 \
    --compare --out "$OUT/floquet_symmetric_compare.csv" \
    >"$OUT/floquet_symmetric_compare.txt" || die "floquet --compare (symmetric): exit code $?"
  cat "$OUT/floquet_symmetric_compare.txt"
  plot analysis/floquet.py "$surface"
}
