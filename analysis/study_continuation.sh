# Study "continuation", sourced by scripts/demo: defines study_continuation only.
#
# (a) Passive walking: the compass gait (m1 = 10, m2 = 5, L = 1, b = 0.5, g = 9.81,
#     data/models/compass_slope.json) with the heel-strike impact R1, continued in the slope.
#     The gait at 3 deg (relaxed from a guess) is continued down to 0.5 deg, and from there up
#     to 6.5 deg with branch switching at the period doublings onto the period-2 branch.
# (b) The Fig. 3 symmetric families (data/models/fig3.json, mirror R, level ground) from the
#     symmetric orbit with q1* = 0.5: along H0 at fixed q1* = 0.5, and along q1* at the fixed
#     energy of that orbit. Every fold, branch point, PD and NS goes into the report.
#     bifurcation.py draws the diagrams and writes report_continuation.md.
study_continuation() {
  local m=data/models/compass_slope.json f=data/models/fig3.json
  local s3=0.05235987755982988 s05=0.008726646259971648 s65=0.11344640137963143
  # (a)
  run cont_down "$SWC" continue --model "$m" --x0=-0.2,0.3,1.1,0.3 --relax 60 \
    --param slope --from "$s3" --to "$s05" --ds 0.02 --ds-max 0.5 \
    --out "$OUT/cont_slope_down.csv"
  # the converged point at 0.5 deg (the last converged row) as the start of the upward run: a
  # touchdown state of a branch, so the file keeps a branch column (--orbit then reads it as the
  # state before the reset, as a continue branch CSV)
  awk -F, '!/^#/ { if (n++ == 0) next; if ($15 == "converged") last = $4 "," $5 "," $6 "," $7 }
    END { print "branch,q1,q2,p1,p2"; print "0," last }' "$OUT/cont_slope_down.csv" \
    >"$OUT/cont_slope_start.csv"
  run cont_slope "$SWC" continue --model "$m" --orbit "$OUT/cont_slope_start.csv" \
    --param slope --from "$s05" --to "$s65" --ds 0.02 --ds-max 0.2 --switch \
    --out "$OUT/cont_slope.csv" --bifurcations-out "$OUT/cont_slope_bif.csv"
  # (b)
  run cont_orbit "$SWC" orbit --model "$f" --q1 0.5 --out "$OUT/cont_orbit.csv"
  local z h
  z=$(awk '!/^#/ { if (n++) last = $0 } END { split(last, c, ","); printf "%.17g,%.17g,%.17g,%.17g", c[2], c[3], c[6], c[7] }' "$OUT/cont_orbit.csv")
  h=$(awk '!/^#/ { if (n++) last = $0 } END { split(last, c, ","); printf "%.17g", c[8] }' "$OUT/cont_orbit.csv")
  run cont_H0 "$SWC" continue --model "$f" --reset mirror --param H0 --before-reset --x0="$z" \
    --from "$h" --to 0 --hi 60 --ds 0.05 --ds-max 0.5 --max-points 400 --switch \
    --out "$OUT/cont_H0.csv" --bifurcations-out "$OUT/cont_H0_bif.csv"
  run cont_H0_up "$SWC" continue --model "$f" --reset mirror --param H0 --before-reset --x0="$z" \
    --from "$h" --to 60 --ds 0.05 --ds-max 0.5 --max-points 400 --switch \
    --out "$OUT/cont_H0_up.csv" --bifurcations-out "$OUT/cont_H0_up_bif.csv"
  run cont_q1 "$SWC" continue --model "$f" --reset mirror --param q1 --before-reset --x0="$z" \
    --from 0.5 \
    --to 1.5 --lo 0.01 --ds 0.01 --ds-max 0.05 --max-points 400 --switch \
    --out "$OUT/cont_q1.csv" --bifurcations-out "$OUT/cont_q1_bif.csv"
  plot analysis/bifurcation.py
}
