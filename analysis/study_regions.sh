# analysis/study_regions.sh — study `regions` of scripts/demo (sourced; defines study_regions).
#
# The SWC closed loop on Fig. 3's robot with the impact R1: the class of every initial state of a
# grid on the manifold (q, p_c) and off it (y, ydot) at (q, p_c) = (-0.1, 0.9) (`swc region`),
# under exact output zeroing and under the PD of eq. (22) at swc's default gains (Kp = 400,
# Kd = 40; the paper gives no values, only "relatively high gains", Sec. V-A); a sweep of qbar (`swc sweep`: contraction and energy under the PD and exact zeroing,
# classes and disturbances under exact zeroing); and a short NLopt design of (qbar, Kp, Kd) for the
# PD under a torque bound (`swc optimize`). analysis/regions.py draws the maps and writes
# report_regions.md.
study_regions() {
  local model=data/models/fig3.json
  local grid=(--qbar 0.3 --q=-0.285:0.285:20 --pc=-3.5:3.5:29 --y=-0.3:0.3:15 --ydot=-6:6:15
    --at=-0.1,0.9 --mu 0.7 --tmax 5)
  rm -f "$OUT"/regions_exact.csv "$OUT"/regions_pd.csv "$OUT"/regions_sweep.csv \
    "$OUT"/regions_design.csv "$OUT"/regions_design_history.csv
  run regions_exact "$SWC" region --model "$model" --controller swc-exact "${grid[@]}" \
    --out "$OUT/regions_exact.csv"
  run regions_pd "$SWC" region --model "$model" --controller swc-pd --kp 400 --kd 40 "${grid[@]}" \
    --out "$OUT/regions_pd.csv"
  run regions_sweep "$SWC" sweep --model "$model" --controller swc-exact --kp 400 --kd 40 \
    --qbar-range 0.1:0.5:9 --q-frac=-0.9:0.9:7 --pc=-3:3:11 --mu 0.7 --tmax 5 \
    --out "$OUT/regions_sweep.csv"
  run regions_design "$SWC" optimize --model "$model" --tau-max 40 --max-evals 16 \
    --kp-bounds 5:400 --kd-bounds 0.2:20 --start 0.3,30,1 \
    --out "$OUT/regions_design.csv" --history-out "$OUT/regions_design_history.csv"
  plot analysis/regions.py
}
