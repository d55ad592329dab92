# analysis/study_speed_convergence.sh — the global-convergence data of study `speed` (sourced;
# defines speed_convergence only). study_speed (analysis/study_speed.sh) calls it before its plots:
#
#   source analysis/study_speed_convergence.sh
#   speed_convergence
#
# It writes $OUT/speed_convergence.csv (one row per random start and law: law,outcome,
# settling_time,... — the columns of docs/speed-convergence.md, read by analysis/speed.py
# convergence) and $OUT/speed_convergence.json (per law: counts, fractions, settling-time
# quantiles, wall and CPU time). The demo's size: SPEED_CONVERGENCE_N starts per law (default
# 400; the README's figures are n = 10^4, see docs/speed-convergence.md), tmax 20 s, seed 1.
# Exit 1 of swc convergence (some runs failed numerically) is logged, not fatal: those rows are
# kept with outcome numerical_failure and counted in the summary.
speed_convergence() {
  local csv=$OUT/speed_convergence.csv json=$OUT/speed_convergence.json rc=0 start=$SECONDS
  local n=${SPEED_CONVERGENCE_N:-400}
  rm -f "$csv" "$json"
  log "speed_convergence: swc convergence --speed-control all --n $n --tmax 20 --out $csv"
  "$SWC" convergence --model data/models/skipper.json --controller swc-exact --speed-control all \
    --speed 0.5 --n "$n" --tmax 20 --seed 1 --out "$csv" --summary-out "$json" || rc=$?
  case $rc in
    0) log "speed_convergence: done in $((SECONDS - start)) s" ;;
    1) log "speed_convergence: some runs failed numerically (outcome numerical_failure; kept)" ;;
    2) die "swc convergence: bad input (exit 2); see the message above" ;;
    3) die "swc convergence: internal error (exit 3); see the message above" ;;
    *) die "swc convergence: exit code $rc" ;;
  esac
}
