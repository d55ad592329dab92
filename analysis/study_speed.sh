# analysis/study_speed.sh — study `speed` of scripts/demo (sourced; defines study_speed only).
#
# Speed control on the five-link robot (Hyon & Emura Sec. IV-V): the scenarios of Figs. 7-10 as
# animated GIFs and stick-figure strips (analysis/five_link_anim.py), the time series of Figs. 8
# and 10, the limit-cycle family and the convergence statistics (analysis/speed.py study), and
# report_speed.md.
#
# In scripts/demo's STUDIES. The commands it runs (apps/swc/scenario.cc, docs/speed-control.md
# section 11):
#
#   swc scenario fig7a --out DIR   1.0 m/s from a standstill, integral action       (Fig. 7(a))
#   swc scenario fig7b --out DIR   0.5 -> -0.5 -> 0.5 m/s                          (Figs. 7(b), 8)
#   swc scenario fig9  --out DIR   the wall during steady walking at 0.5 m/s, then removed
#                                                                                   (Figs. 9, 10)
# Each writes into DIR (created if missing):
#   a trajectory CSV (traj.csv, trajectory.csv or the one *traj*.csv): '#' provenance lines, then
#     t,x,xdot,xdot_d,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,q5d,rho1,rho2,tau1,tau2,E,fn,ft
#     (x, xdot: the centre of mass; optional stance_x, stance_y: the stance foot, absolute);
#   an events CSV (events.csv or the one *events*.csv), one row per exchange with at least
#     t,step_length,mean_speed,E_before,E_after (an optional kind column may add other events,
#     e.g. a kind containing "wall" at the wall impact);
#   a summary JSON (summary.json or the one *summary*.json): termination, message, and for fig9
#     the wall: wall_x (or "wall": {"x", "t_remove"}), wall_impact_t, wall_remove_t;
#   with simulate's exit codes: 0 physical outcome, 1 numerical failure, 2 bad input, 3 internal.
# Then the limit cycles continued in xdot_d ($OUT/speed_family.csv, `swc continue --param speed`,
# docs/speed-limit-cycles.md) and the global-convergence statistics ($OUT/speed_convergence.csv,
# `swc convergence`, analysis/study_speed_convergence.sh), plotted and reported by
# analysis/speed.py study.
study_speed() {
  local name dir rc start
  for name in fig7a fig7b fig9; do
    dir=$OUT/speed_$name
    rm -rf "$dir"
    rm -f "$OUT/$name.gif" "$OUT/${name}_strip.png"
    log "speed_$name: swc scenario $name --out $dir"
    rc=0
    start=$SECONDS
    "$SWC" scenario "$name" --out "$dir" || rc=$?
    case $rc in
      0) log "speed_$name: done in $((SECONDS - start)) s" ;;
      1) die "scenario $name: numerical failure (exit 1); summary:
$(cat "$dir"/*summary*.json 2>/dev/null)" ;;
      2) die "scenario $name: bad input (exit 2); see the message above" ;;
      3) die "scenario $name: internal error (exit 3); see the message above" ;;
      *) die "scenario $name: exit code $rc" ;;
    esac
  done
  rm -f "$OUT"/speed_fig7a_series.png "$OUT"/fig8_series.png "$OUT"/fig10_wall.png \
    "$OUT"/speed_family.png "$OUT"/speed_convergence.png
  # Fig. 7: only the right leg, as in the paper; (b) in three rows (forward, backward, forward)
  run anim_fig7a "$PYTHON" analysis/five_link_anim.py "$OUT/speed_fig7a" --legs right \
    --gif "$OUT/fig7a.gif" --fps 12 --strip "$OUT/fig7a_strip.png" \
    --title "Fig. 7(a): 1.0 m/s from a standstill (right leg only)"
  run anim_fig7b "$PYTHON" analysis/five_link_anim.py "$OUT/speed_fig7b" --legs right \
    --gif "$OUT/fig7b.gif" --fps 12 --playback 2 --strip "$OUT/fig7b_strip.png" --strip-rows 3 \
    --title "Fig. 7(b): 0.5 -> -0.5 -> 0.5 m/s (right leg only, 2x speed)"
  run anim_fig9 "$PYTHON" analysis/five_link_anim.py "$OUT/speed_fig9" \
    --gif "$OUT/fig9.gif" --fps 12 --playback 2 --strip "$OUT/fig9_strip.png" --strip-rows 2 \
    --title "Fig. 9: the wall at 0.5 m/s (2x speed)"
  # The limit cycles continued in xdot_d past the ground-reaction limit (docs/speed-limit-cycles.md)
  run speed_family "$SWC" continue --model data/models/skipper.json --controller swc-exact \
    --speed-control torso --speed 0.5 --qbar 0.25 --param speed --from 0.5 --to 1.8 --ds 0.05 \
    --ds-max 0.05 --ground ignore --out "$OUT/speed_family.csv"
  # Global convergence from random starts (docs/speed-convergence.md)
  # shellcheck source=analysis/study_speed_convergence.sh
  source analysis/study_speed_convergence.sh
  speed_convergence
  plot analysis/speed.py study
}
