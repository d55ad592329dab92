# analysis/study_theorems.sh — Theorems 3.1 and 3.2 (swc verify, reduced and full model, 1000
# random states per region) for Fig. 3/4's robot at qbar = 0.3 and Fig. 5's at qbar = 0.2, and
# the phase portraits of Figs. 4 and 5 (analysis/phase.py). Sourced by scripts/demo; defines
# study_theorems only. Fig. 5's trajectories come from study fig5 (run before this one).
study_theorems() {
  local f
  for f in theorems_verify_fig3.csv theorems_verify_fig5.csv fig4_impact.csv fig4_ideal.csv \
    fig4_phase.png fig5_phase_portrait.png; do
    rm -f "$OUT/$f"
  done
  run verify_fig3 "$SWC" verify --model data/models/fig3.json --qbar 0.3 --samples 1000 \
    --seed 1 --out "$OUT/theorems_verify_fig3.csv"
  run verify_fig5 "$SWC" verify --model data/models/fig5.json --qbar 0.2 --samples 1000 \
    --seed 2 --out "$OUT/theorems_verify_fig5.csv"
  # Fig. 4: the reduced model from (q, p_c) = (-0.3, 1.5) with R1 (to L+) and with R (one period
  # of the symmetric orbit is shorter than 1 s).
  run fig4_impact "$SWC" reduced --model data/models/fig3.json --qbar 0.3 --q0 -0.3 --p0 1.5 \
    --reset impact --tmax 20 --dt 0.001 --out "$OUT/fig4_impact.csv"
  run fig4_ideal "$SWC" reduced --model data/models/fig3.json --qbar 0.3 --q0 -0.3 --p0 1.5 \
    --reset ideal --tmax 1 --dt 0.001 --out "$OUT/fig4_ideal.csv"
  plot analysis/phase.py
}
