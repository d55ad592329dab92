"""Speed control on the five-link robot (Hyon & Emura Sec. IV-V, Figs. 8-10): time
series, the limit-cycle family in the commanded speed, the global-convergence statistics.

Usage:
  speed.py series RUN [--events CSV] [--summary JSON] [--model JSON] [--mu MU] --out PNG [--title T]
      Fig. 8 (and Figs. 9-10 when the summary or the events name a wall): eight panels against t:
      the speed xdot with its command xdot_d and the mean speed of every step (events), the torso
      angle q5 with q5d, the leg angles q1, q2, the leg lengths q3, q4 (r0 dotted), the leg forces
      rho1, rho2, the hip torques tau1, tau2, the energy E (E_before/E_after of each exchange
      marked), the ground reaction fn, ft with the friction cone +-mu fn (violations marked);
      the wall's impact and removal times as vertical lines. RUN: a trajectory CSV or a directory
      (analysis/five_link_common.py: resolve_run and the column contract).
  speed.py family CSV [--mu MU] --out PNG [--title T]
      The limit cycles at a commanded speed, one row per gait of the continuation in xdot_d:
        xdot_d               the commanded speed [m/s]                              (required)
        q5_mean or q5d       the torso lean of the gait (mean q5 over the step) [rad] (required)
        max_abs_multiplier   the largest |Floquet multiplier| of the non-trivial ones (required)
        min_fn               the least normal ground force over the step [N]        (required)
        max_ft_over_fn       the worst |ft|/fn over the step                         (required)
        mean_speed           the gait's mean step speed [m/s] (optional; else xdot_d is plotted)
        froude               xdot^2/(g L_G) (optional; printed at the ground-reaction limit)
      Three panels against the speed: torso lean, max |multiplier| (with the unit circle), the
      ground-reaction margin (min fn, max |ft|/fn against mu); the limit speed (the first gait with
      min_fn <= 0 or max_ft_over_fn > mu, interpolated linearly from the last admissible one) is
      marked and printed.
  speed.py convergence CSV --out PNG [--title T]
      Global convergence from random starts, one row per start:
        law            the speed law (e.g. torso, leg, both)                          (required)
        outcome        reached, fell, lift_off (or lift-off), slip, or anything else  (required)
        settling_time  [s] for the starts that reached the commanded speed; empty or nan otherwise
      Left: the histogram of settling times per law; right: the fraction of each outcome per law.
  speed.py study OUTDIR
      Study `speed` (analysis/study_speed.sh): reads OUTDIR/speed_fig7a/, speed_fig7b/,
      speed_fig9/ (each `swc scenario NAME --out DIR`), and if present OUTDIR/speed_family.csv and
      OUTDIR/speed_convergence.csv; writes speed_fig7a_series.png, fig8_series.png (fig7b),
      fig10_wall.png (fig9), speed_family.png, speed_convergence.png and report_speed.md with the
      measured plateaus (the mean step speed of the last 5 steps before each command switch), the
      wall's stop and restart, and links to the GIFs and strips of five_link_anim.py
      (fig7a.gif, fig7b.gif, fig9.gif, fig7a_strip.png, fig7b_strip.png, fig9_strip.png) that exist.
Run with Debian's /usr/bin/python3 (python3-matplotlib, -numpy).
"""

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import five_link_common as fl  # noqa: E402
import plot_common as pc  # noqa: E402
from plot_common import plt  # noqa: E402

LAST_STEPS = 5  # steps averaged for a plateau's speed (5 consecutive steps)


# --- one trajectory ----------------------------------------------------------------------------

def friction(run, mu=None):
    if mu is not None:
        return float(mu)
    v = run.summary_value("mu")
    return v if v is not None else run.params.mu


def event_col(run, name):
    ev = run.events
    if ev is None or len(ev) == 0:
        return None
    col = fl.event_column_name(ev, name)
    return None if col is None else np.asarray(ev[col], dtype=float)


def exchange_rows(run):
    """The events rows that are exchanges (all rows without a kind column), sorted by t."""
    ev = run.events
    if ev is None or len(ev) == 0:
        return np.array([], dtype=int)
    label = fl.event_label_column(ev)
    if label is not None:
        keep = [i for i, k in enumerate(ev[label]) if fl.is_exchange(k)]
    else:
        keep = list(range(len(ev)))
    keep = np.array(keep, dtype=int)
    return keep[np.argsort(np.asarray(ev["t"], dtype=float)[keep])] if len(keep) else keep


def mark_times(ax, run, wall=True):
    """Exchanges as faint lines (up to 300), the wall's impact and removal."""
    ylim = ax.get_ylim()
    if 0 < len(run.exchange_t) <= 300:
        ax.vlines(run.exchange_t, 0, 1, transform=ax.get_xaxis_transform(), colors="0.7",
                  lw=0.4, zorder=0)
    if wall:
        _, t_imp, t_rem = run.wall()
        if t_imp is not None:
            ax.axvline(t_imp, color="C3", ls="--", lw=1.0, label=f"wall impact {t_imp:.2f} s")
        if t_rem is not None:
            ax.axvline(t_rem, color="C2", ls="--", lw=1.0, label=f"wall removed {t_rem:.2f} s")
    ax.set_ylim(ylim)


def broken(run, *cols):
    """Columns with NaN between the pre- and post-exchange samples (no line across a jump)."""
    jumps = np.flatnonzero(np.diff(run.seg) != 0)
    return [np.insert(np.asarray(c, dtype=float), jumps + 1, np.nan) for c in cols]


def figure_series(run, out, title="", mu=None):
    mu = friction(run, mu)
    t = run.t
    fig, axes = plt.subplots(4, 2, figsize=(12, 11), sharex=True)
    ax = axes[0, 0]
    ax.plot(t, run.col("xdot"), color="C0", lw=0.9, label=r"$\dot x$ (CoM)")
    if run.has("xdot_d"):
        ax.plot(t, run.col("xdot_d"), color="k", ls="--", lw=1.0, label=r"$\dot x_d$")
    rows = exchange_rows(run)
    ms = event_col(run, "mean_speed")
    if ms is not None and len(rows):
        te = np.asarray(run.events["t"], dtype=float)[rows]
        starts = np.concatenate(([t[0]], te[:-1]))
        ax.hlines(ms[rows], starts, te, colors="C1", lw=2.0, label="mean speed of each step")
    ax.set_ylabel("speed [m/s]")
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[0, 1]
    ax.plot(*broken(run, t, run.col("q5")), color="C4", lw=1.0, label="$q_5$ (torso)")
    if run.has("q5d"):
        ax.plot(t, run.col("q5d"), color="k", ls="--", lw=0.9, label=r"$q_{5d}$ (eq. 21)")
    ax.set_ylabel("torso angle [rad]")
    ax.legend(fontsize=7, loc="upper right")
    def pair(ax, series, ylabel, lw=0.9):
        """Two series (label, values or None) against t in C0 and C1, broken at the exchanges."""
        for (label, y), c in zip(series, ("C0", "C1")):
            if y is not None:
                ax.plot(*broken(run, t, y), color=c, lw=lw, label=label)
        ax.set_ylabel(ylabel)

    def column(name):
        return run.col(name) if run.has(name) else None

    pair(axes[1, 0], (("$q_1$ (stance)", run.q[0]), ("$q_2$ (swing)", run.q[1])),
         "leg angles [rad]")
    pair(axes[1, 1], (("$q_3$ (stance)", run.q[2]), ("$q_4$ (swing)", run.q[3])),
         "leg lengths [m]")
    axes[1, 1].axhline(run.params.r0, color="k", ls=":", lw=0.8, label="$r_0$")
    pair(axes[2, 0], ((r"$\rho_1$", column("rho1")), (r"$\rho_2$", column("rho2"))),
         "leg forces [N]", lw=0.8)
    pair(axes[2, 1], ((r"$\tau_1$", column("tau1")), (r"$\tau_2$", column("tau2"))),
         "hip torques [N m]", lw=0.8)
    for ax in (axes[1, 0], axes[1, 1], axes[2, 0], axes[2, 1]):
        ax.legend(fontsize=7, loc="upper right")
    ax = axes[3, 0]
    if run.has("E"):
        ax.plot(t, run.col("E"), color="C2", lw=1.0, label="E = T + V_g + V_s")
    eb, ea = event_col(run, "E_before"), event_col(run, "E_after")
    if eb is not None and ea is not None and len(rows):
        te = np.asarray(run.events["t"], dtype=float)[rows]
        ax.plot(te, eb[rows], "v", color="C3", ms=3, label="before exchange")
        ax.plot(te, ea[rows], "^", color="C0", ms=3, label="after exchange")
    ax.set_ylabel("energy [J]")
    ax.set_xlabel("time t [s]")
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[3, 1]
    if run.has("fn") and run.has("ft"):
        fn, ft = run.col("fn"), run.col("ft")
        bt, bfn, bft = broken(run, t, fn, ft)
        ax.plot(bt, bfn, color="C0", lw=0.9, label="$f_n$")
        ax.plot(bt, bft, color="C1", lw=0.9, label="$f_t$")
        ax.plot(bt, mu * bfn, color="k", ls=":", lw=0.7, label=rf"$\pm\mu f_n$, $\mu$ = {mu:g}")
        ax.plot(bt, -mu * bfn, color="k", ls=":", lw=0.7)
        bad = (fn <= 0) | (np.abs(ft) > mu * fn)
        if np.any(bad):
            ax.plot(t[bad], fn[bad], "x", color="r", ms=4,
                    label=f"lift-off or slip ({int(bad.sum())} samples)")
        margin = mu * fn - np.abs(ft)
        ax.set_title(f"least friction margin mu fn - |ft| = {np.min(margin):.3g} N, least fn = "
                     f"{np.min(fn):.3g} N", fontsize=8)
    ax.set_ylabel("ground reaction [N]")
    ax.set_xlabel("time t [s]")
    ax.legend(fontsize=7, loc="upper right")
    for i, a in enumerate(axes.ravel()):
        mark_times(a, run)
        a.grid(alpha=0.3)
    h, lab = axes[0, 0].get_legend_handles_labels()
    axes[0, 0].legend(h, lab, fontsize=7, loc="upper right")
    term = run.summary.get("termination") if isinstance(run.summary, dict) else None
    fig.suptitle((title + "\n" if title else "") + f"{len(run.exchange_t)} exchanges"
                 + (f", ends: {term}" if term else "") + " (grey: exchanges)", fontsize=10)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.05, top=0.93, hspace=0.22, wspace=0.2)
    pc.savefig(fig, out)


def plateaus(run):
    """Per constant-command stretch of xdot_d: (t_start, t_end, command, mean of the last
    LAST_STEPS steps' mean_speed ending in it, number of steps ending in it)."""
    if not run.has("xdot_d"):
        return []
    xd, t = run.col("xdot_d"), run.t
    cuts = np.flatnonzero(np.abs(np.diff(xd)) > 1e-12)
    starts = np.concatenate(([0], cuts + 1))
    ends = np.concatenate((cuts, [len(t) - 1]))
    rows = exchange_rows(run)
    ms = event_col(run, "mean_speed")
    te = np.asarray(run.events["t"], dtype=float)[rows] if len(rows) else np.array([])
    out = []
    for a, b in zip(starts, ends):
        ta, tb = float(t[a]), float(t[b])
        inside = (te > ta) & (te <= tb) if len(te) else np.array([], dtype=bool)
        speeds = ms[rows][inside] if ms is not None and len(te) else np.array([])
        last = float(np.mean(speeds[-LAST_STEPS:])) if len(speeds) >= LAST_STEPS else math.nan
        out.append((ta, tb, float(xd[a]), last, int(inside.sum()) if len(te) else 0))
    return out


def wall_account(run):
    """The wall's effect: (impact t, removal t, speed before impact (last steps), time after the
    impact when |xdot| first stays below 0.05 m/s until the removal, speed at the end)."""
    _, t_imp, t_rem = run.wall()
    rows = exchange_rows(run)
    ms = event_col(run, "mean_speed")
    te = np.asarray(run.events["t"], dtype=float)[rows] if len(rows) else np.array([])
    sp = ms[rows] if ms is not None and len(rows) else np.array([])
    before = math.nan
    if t_imp is not None and len(te):
        s = sp[te <= t_imp]
        before = float(np.mean(s[-LAST_STEPS:])) if len(s) else math.nan
    stop = math.nan
    if t_imp is not None and run.has("xdot"):
        t, v = run.t, np.abs(run.col("xdot"))
        end = t_rem if t_rem is not None else t[-1]
        m = (t >= t_imp) & (t <= end)
        idx = np.flatnonzero(m)
        slow = v[idx] < 0.05
        if len(idx) and slow[-1]:
            # the last fast sample before the end of the window
            fast = np.flatnonzero(~slow)
            k = fast[-1] + 1 if len(fast) else 0
            stop = float(t[idx[k]])
    after = math.nan
    if t_rem is not None and len(te):
        s = sp[te > t_rem]
        after = float(np.mean(s[-LAST_STEPS:])) if len(s) >= LAST_STEPS else math.nan
    return t_imp, t_rem, before, stop, after


# --- the family of limit cycles ----------------------------------------------------------------

def figure_family(path, out, mu=None, title=""):
    tab = pc.read_csv(path)
    for c in ("xdot_d", "max_abs_multiplier", "min_fn", "max_ft_over_fn"):
        if c not in tab:
            pc.fail(f"{path}: missing column '{c}' (speed.py's docstring lists the columns)")
    lean_col = "q5_mean" if "q5_mean" in tab else ("q5d" if "q5d" in tab else None)
    if lean_col is None:
        pc.fail(f"{path}: missing column 'q5_mean' (or 'q5d')")
    if len(tab) == 0:
        pc.fail(f"{path}: no data rows")
    mu = 0.7 if mu is None else float(mu)
    v = tab["mean_speed"] if "mean_speed" in tab else tab["xdot_d"]
    order = np.argsort(tab["xdot_d"])
    v, xd = v[order], tab["xdot_d"][order]
    lean, lam = tab[lean_col][order], tab["max_abs_multiplier"][order]
    fn, ratio = tab["min_fn"][order], tab["max_ft_over_fn"][order]
    vlabel = "mean step speed [m/s]" if "mean_speed" in tab else r"commanded speed $\dot x_d$ [m/s]"
    ok = (fn > 0) & (ratio <= mu)
    limit = None
    bad = np.flatnonzero(~ok & (xd > 0))
    if len(bad):
        j = bad[0]
        limit = float(v[j])
        if j > 0 and ok[j - 1]:
            # linear interpolation of the first crossing of fn = 0 or ratio = mu
            cands = []
            if fn[j] <= 0 < fn[j - 1]:
                cands.append(v[j - 1] + (v[j] - v[j - 1]) * fn[j - 1] / (fn[j - 1] - fn[j]))
            if ratio[j] > mu >= ratio[j - 1]:
                cands.append(v[j - 1] + (v[j] - v[j - 1]) * (mu - ratio[j - 1])
                             / (ratio[j] - ratio[j - 1]))
            if cands:
                limit = float(min(cands))
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    ax = axes[0]
    ax.plot(v, lean, "o-", ms=3, color="C4")
    ax.set_xlabel(vlabel)
    ax.set_ylabel(f"torso lean {lean_col} [rad]")
    ax.set_title("torso lean of the limit cycle", fontsize=9)
    ax = axes[1]
    stable = lam < 1.0
    ax.plot(v, lam, "-", color="0.5", lw=0.8)
    ax.plot(v[stable], lam[stable], "o", ms=3, color="C2", label="stable (all inside)")
    ax.plot(v[~stable], lam[~stable], "o", ms=3, color="C3", label="unstable")
    ax.axhline(1.0, color="k", ls="--", lw=0.8, label="unit circle")
    ax.set_xlabel(vlabel)
    ax.set_ylabel("max |multiplier|")
    ax.set_title("largest non-trivial Floquet multiplier", fontsize=9)
    ax.legend(fontsize=7)
    ax = axes[2]
    ax.plot(v, fn, "o-", ms=3, color="C0", label="least $f_n$ per step")
    ax.axhline(0.0, color="C0", ls=":", lw=0.8)
    ax.set_xlabel(vlabel)
    ax.set_ylabel("least normal force [N]", color="C0")
    ax2 = ax.twinx()
    ax2.plot(v, ratio, "s-", ms=3, color="C1", label="worst $|f_t|/f_n$")
    ax2.axhline(mu, color="C1", ls="--", lw=0.8, label=rf"$\mu$ = {mu:g}")
    ax2.set_ylabel("worst |ft|/fn", color="C1")
    txt = "ground-reaction limit: none in range"
    froude_limit = None
    if limit is not None:
        ax.axvline(limit, color="r", lw=1.0)
        txt = f"ground-reaction limit {limit:.3f} m/s"
        if "froude" in tab:
            # Fr = v^2 / (g L_G): the first gait past the limit's, scaled to the limit speed
            i = bad[0]
            froude_limit = float(tab["froude"][order][i]) * (limit / float(v[i])) ** 2
            txt += f" (Froude number {froude_limit:.3g})"
    ax.set_title(txt, fontsize=9)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper right")
    for a in axes:
        a.grid(alpha=0.3)
    fig.suptitle(title or f"limit cycles in the commanded speed ({len(v)} gaits, {path})",
                 fontsize=10)
    fig.tight_layout()
    pc.savefig(fig, out)
    print(f"family: {len(v)} gaits, speeds {v[0]:.3g} .. {v[-1]:.3g} m/s, max |multiplier| "
          f"{np.min(lam):.3g} .. {np.max(lam):.3g}; {txt}")
    return {"n": len(v), "vmin": float(v[0]), "vmax": float(v[-1]), "limit": limit,
            "stable": int(stable.sum()), "lam_max": float(np.max(lam)), "froude": froude_limit}


# --- convergence statistics --------------------------------------------------------------------

OUTCOMES = ["reached", "fell", "lift_off", "slip"]


def norm_outcome(s):
    return str(s).strip().lower().replace("-", "_").replace(" ", "_")


def read_convergence(path):
    tab = pc.read_csv(path)
    for c in ("law", "outcome", "settling_time"):
        if c not in tab:
            pc.fail(f"{path}: missing column '{c}' (speed.py's docstring lists the columns)")
    laws = [str(x).strip() for x in tab["law"]]
    outcomes = [norm_outcome(x) for x in tab["outcome"]]
    st = []
    for x in tab["settling_time"]:
        try:
            st.append(float(x))
        except ValueError:
            st.append(math.nan)
    return laws, outcomes, np.array(st, dtype=float)


def convergence_stats(path):
    laws, outcomes, st = read_convergence(path)
    names = list(dict.fromkeys(laws))
    kinds = OUTCOMES + sorted(set(outcomes) - set(OUTCOMES))
    stats = {}
    for law in names:
        m = np.array([x == law for x in laws])
        oc = [o for o, k in zip(outcomes, m) if k]
        times = st[m & np.array([o == "reached" for o in outcomes]) & np.isfinite(st)]
        stats[law] = {"n": int(m.sum()),
                      "fractions": {k: oc.count(k) / len(oc) for k in kinds},
                      "times": times}
    return names, kinds, stats


def figure_convergence(path, out, title=""):
    names, kinds, stats = convergence_stats(path)
    if not names:
        pc.fail(f"{path}: no data rows")
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    ax = axes[0]
    all_t = np.concatenate([stats[n]["times"] for n in names])
    bins = np.linspace(0.0, float(np.max(all_t)) * 1.02, 31) if len(all_t) else 10
    for i, n in enumerate(names):
        ts = stats[n]["times"]
        if len(ts):
            ax.hist(ts, bins=bins, histtype="step", lw=1.5, color=f"C{i}",
                    label=f"{n}: {len(ts)} reached, median {np.median(ts):.2f} s")
    ax.set_xlabel("settling time [s] (within 5% over 5 consecutive steps)")
    ax.set_ylabel("starts")
    ax.legend(fontsize=7)
    ax.set_title("settling times of the starts that reached the commanded speed", fontsize=9)
    ax = axes[1]
    w = 0.8 / max(len(names), 1)
    x = np.arange(len(kinds))
    for i, n in enumerate(names):
        fr = [stats[n]["fractions"][k] for k in kinds]
        ax.bar(x + (i - 0.5 * (len(names) - 1)) * w, fr, w, color=f"C{i}",
               label=f"{n} ({stats[n]['n']} starts)")
    ax.set_xticks(x)
    ax.set_xticklabels(kinds, fontsize=8)
    ax.set_ylabel("fraction of starts")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=7)
    ax.set_title("outcome per speed law", fontsize=9)
    for a in axes:
        a.grid(alpha=0.3)
    fig.suptitle(title or f"global convergence from random starts ({path})", fontsize=10)
    fig.tight_layout()
    pc.savefig(fig, out)
    for n in names:
        fr = ", ".join(f"{k} {100 * v:.1f} %" for k, v in stats[n]["fractions"].items() if v > 0)
        print(f"convergence {n}: {stats[n]['n']} starts: {fr}")
    return names, kinds, stats


# --- the study ---------------------------------------------------------------------------------

SCENARIOS = [
    ("fig7a", "speed_fig7a_series.png",
     "Fig. 7(a): 1.0 m/s from a standstill, integral action"),
    ("fig7b", "fig8_series.png", "Figs. 7(b), 8: 0.5 -> -0.5 -> 0.5 m/s"),
    ("fig9", "fig10_wall.png", "Figs. 9, 10: the wall during steady walking at 0.5 m/s"),
]


def fmt(v, spec=".4g"):
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def study(outdir):
    lines = ["## Speed control on the five-link robot (Sec. IV-V, Figs. 7-10)", ""]
    for name, png, label in SCENARIOS:
        d = os.path.join(outdir, f"speed_{name}")
        traj, events, summary = fl.resolve_run(d)
        run = fl.Run(traj, events, summary)
        figure_series(run, os.path.join(outdir, png), title=f"{label} (`swc scenario {name}`)")
        term = run.summary.get("termination") if isinstance(run.summary, dict) else None
        lines += [f"### {label}", "",
                  f"`swc scenario {name} --out speed_{name}`: {len(run.t)} samples, "
                  f"{len(run.exchange_t)} exchanges, t in [{run.t[0]:g}, {run.t[-1]:g}] s, "
                  f"ends: {term or 'n/a'}.", ""]
        pl = plateaus(run)
        if pl:
            lines += [f"| command [m/s] | from [s] | to [s] | steps | mean step speed, last "
                      f"{LAST_STEPS} steps [m/s] | relative error |", "|---|---|---|---|---|---|"]
            for ta, tb, cmd, last, nsteps in pl:
                err = (last - cmd) / abs(cmd) if cmd != 0 and not math.isnan(last) else math.nan
                lines.append(f"| {cmd:g} | {ta:.3g} | {tb:.3g} | {nsteps} | {fmt(last)} | "
                             f"{fmt(100 * err, '.2f') + ' %' if not math.isnan(err) else 'n/a'} |")
            lines.append("")
        if name == "fig9":
            t_imp, t_rem, before, stop, after = wall_account(run)
            lines += [f"Wall impact at {fmt(t_imp)} s (paper: 9.23 s), removed at {fmt(t_rem)} s; "
                      f"mean step speed before the impact {fmt(before)} m/s; |xdot| below "
                      f"0.05 m/s from {fmt(stop)} s until the removal (paper: about 12.5 s); "
                      f"mean step speed of the last {LAST_STEPS} steps after the removal "
                      f"{fmt(after)} m/s.", ""]
        lines += [f"![{name} series]({png})", ""]
        for extra in (f"{name}.gif", f"{name}_strip.png"):
            if os.path.isfile(os.path.join(outdir, extra)):
                lines += [f"![{name} animation]({extra})", ""]
    fam = os.path.join(outdir, "speed_family.csv")
    if os.path.isfile(fam):
        r = figure_family(fam, os.path.join(outdir, "speed_family.png"))
        lines += ["### Limit cycles in the commanded speed", "",
                  f"{r['n']} gaits, speeds {r['vmin']:.3g} .. {r['vmax']:.3g} m/s, {r['stable']} "
                  f"with every non-trivial multiplier inside the unit circle (largest |multiplier| "
                  f"{r['lam_max']:.3g}); ground-reaction limit speed "
                  f"{fmt(r['limit'], '.3f') + ' m/s' if r['limit'] is not None else 'not reached'}"
                  f"{', Froude number ' + fmt(r['froude'], '.3f') if r['froude'] is not None else ''}"
                  " (the paper: 1.33 m/s, Fr 0.45, on Skipper II's parameters).", "",
                  "![family](speed_family.png)", ""]
    else:
        lines += ["The limit-cycle family (speed_family.csv) was not produced in this run.", ""]
    conv = os.path.join(outdir, "speed_convergence.csv")
    if os.path.isfile(conv):
        names, kinds, stats = figure_convergence(conv, os.path.join(outdir,
                                                                    "speed_convergence.png"))
        lines += ["### Global convergence from random starts", "",
                  "| law | starts | " + " | ".join(kinds) + " | median settling time [s] |",
                  "|---|---|" + "---|" * len(kinds) + "---|"]
        for n in names:
            s = stats[n]
            med = float(np.median(s["times"])) if len(s["times"]) else math.nan
            lines.append(f"| {n} | {s['n']} | " + " | ".join(
                f"{100 * s['fractions'][k]:.1f} %" for k in kinds) + f" | {fmt(med, '.3g')} |")
        lines += ["", "![convergence](speed_convergence.png)", ""]
    else:
        lines += ["The convergence statistics (speed_convergence.csv) were not produced in this "
                  "run.", ""]
    path = os.path.join(outdir, "report_speed.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(path + ".tmp", path)
    print(f"wrote {path}")


# --- command line ------------------------------------------------------------------------------

def main(argv):
    ap = argparse.ArgumentParser(prog="speed.py", description=__doc__.strip().splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("series")
    s.add_argument("run")
    s.add_argument("--events")
    s.add_argument("--summary")
    s.add_argument("--model")
    s.add_argument("--mu", type=float)
    s.add_argument("--out", required=True)
    s.add_argument("--title", default="")
    f = sub.add_parser("family")
    f.add_argument("csv")
    f.add_argument("--mu", type=float)
    f.add_argument("--out", required=True)
    f.add_argument("--title", default="")
    c = sub.add_parser("convergence")
    c.add_argument("csv")
    c.add_argument("--out", required=True)
    c.add_argument("--title", default="")
    st = sub.add_parser("study")
    st.add_argument("outdir")
    a = ap.parse_args(argv[1:])
    if a.cmd == "series":
        traj, events, summary = fl.resolve_run(a.run, a.events, a.summary)
        run = fl.Run(traj, events, summary, a.model)
        figure_series(run, a.out, a.title, a.mu)
        for ta, tb, cmd, last, n in plateaus(run):
            print(f"plateau {cmd:g} m/s on [{ta:g}, {tb:g}] s: {n} steps, last {LAST_STEPS} "
                  f"steps' mean speed {fmt(last)} m/s")
    elif a.cmd == "family":
        figure_family(a.csv, a.out, a.mu, a.title)
    elif a.cmd == "convergence":
        figure_convergence(a.csv, a.out, a.title)
    else:
        study(a.outdir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
