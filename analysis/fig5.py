"""Fig. 5 of Hyon & Emura: the SWC-controlled compass biped, ideal reset vs impact reset.

Usage:  /usr/bin/python3 analysis/fig5.py OUTDIR

Reads, from OUTDIR, for CASE in (ideal, impact):
  fig5_CASE_traj.csv     columns t,q1,q2,p1,p2,qd1,qd2,H0,Hc,y,tau   [s, rad, kg m^2/s, rad/s, J, rad, N m]
  fig5_CASE_events.csv   columns t,guard,...  (guard "exchange+", "exchange-", ... ; terminal guards too;
                         files written before the column was named guard call it kind)
  fig5_CASE_summary.json optional: termination, message, qbar
and writes into OUTDIR:
  fig5_trajectory.png  q1, q2 vs t with the leg exchanges marked          (paper Fig. 5 (a),(b))
  fig5_energy.png      H0 (eq. 6) and Hc (eq. 13) vs t: Hc is piecewise constant
  fig5_phase.png       q1 vs p_c = p1 + p2 and q1 vs qd1, with the switching borders |q1| = qbar
  fig5_torque.png      hip torque tau and output y = q1 + q2 (eq. 11) vs t
  report_fig5.md       the report section (scripts/demo assembles report.md)
It also prints a short numerical account of each case (exchanges, Hc spread, final state).
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common as pc  # noqa: E402
from plot_common import plt  # noqa: E402

CASES = [
    ("ideal", "exact SWC, ideal reset R (conservative)", "C0"),
    ("impact", "exact SWC, impact R1 (dissipative)", "C3"),
    ("pd_impact", "PD (22) Kp=400 Kd=40, impact R1", "C2"),
]
DEFAULT_QBAR = 0.2


class Case:
    def __init__(self, outdir, key, label, color):
        self.key, self.label, self.color = key, label, color
        stem = os.path.join(outdir, f"fig5_{key}")
        self.traj = pc.read_csv(stem + "_traj.csv")
        self.events = pc.read_csv(stem + "_events.csv")
        self.summary = pc.read_json(stem + "_summary.json")
        if len(self.traj) == 0:
            pc.fail(f"{self.traj.path}: no data rows")
        self.t = self.traj["t"]
        column = "guard" if "guard" in self.events.columns else "kind"
        kinds = self.events[column] if len(self.events) else np.array([], dtype=str)
        times = self.events["t"] if len(self.events) else np.array([], dtype=float)
        is_exchange = np.array(
            [("exchange" in str(k)) or ("touchdown" in str(k)) for k in kinds], dtype=bool)
        self.exchange_t = np.asarray(times, dtype=float)[is_exchange] if len(kinds) else times
        self.other_events = [(float(t), str(k)) for t, k in zip(times, kinds) if
                             not (("exchange" in str(k)) or ("touchdown" in str(k)))]
        self.termination = pc.find_key(self.summary, "termination") if self.summary else None
        self.qbar = None
        if self.summary:
            q = pc.find_key(self.summary, "qbar")
            if isinstance(q, (int, float)):
                self.qbar = float(q)
        if self.qbar is None:
            self.qbar = pc.comment_value(self.traj, "qbar")
        # Zero-dynamics constants (swc/models/compass.h, CompassParams::Mc and ::Gc), if the
        # summary names the model: M_c = (m1 + 2 m2) L^2 - 2 m2 b L, G = (m1 + 2 m2) g L.
        self.Mc = self.Gc = None
        model = pc.find_key(self.summary, "model") if self.summary else None
        if isinstance(model, dict) and all(k in model for k in ("m1", "m2", "L", "b", "g")):
            m1, m2, L, b, g = (float(model[k]) for k in ("m1", "m2", "L", "b", "g"))
            self.Mc = (m1 + 2 * m2) * L * L - 2 * m2 * b * L
            self.Gc = (m1 + 2 * m2) * g * L

    def col(self, name):
        return self.traj[name]

    def title(self, sep=": "):
        n = len(self.exchange_t)
        s = f"{self.label}{sep}{n} leg exchange{'s' if n != 1 else ''}"
        if self.termination:
            s += f", ends: {self.termination}"
        return s


def broken_at_resets(case, *cols):
    """Copies of the columns with NaN inserted between the pre- and post-reset samples, so a
    line plot does not draw the jump q1 -> -q1 across the phase plane."""
    t = case.t
    q1 = case.col("q1")
    jump = np.flatnonzero((np.diff(t) <= 0.0) | (np.abs(np.diff(q1)) > 0.5 * max(case.qbar, 1e-3)))
    out = []
    for c in cols:
        c = np.asarray(c, dtype=float)
        out.append(np.insert(c, jump + 1, np.nan))
    return out


def mark_exchanges(ax, case, label=True):
    """Thin grey vertical lines at the leg exchanges; call after plotting the data (keeps ylim).
    Many exchanges (the Zeno tail of the impact case) become a shaded band, which is honest."""
    if len(case.exchange_t) == 0:
        return
    ylim = ax.get_ylim()
    ax.vlines(case.exchange_t, 0, 1, transform=ax.get_xaxis_transform(), colors="0.55",
              linewidth=0.6, alpha=0.6, zorder=0, label="leg exchange" if label else None)
    ax.set_ylim(ylim)


def segment_spread(case, name):
    """Largest max-min of column `name` over the flows between consecutive exchanges."""
    t, v = case.t, case.col(name)
    edges = np.concatenate(([-np.inf], np.sort(case.exchange_t), [np.inf]))
    worst, values = 0.0, []
    for a, b in zip(edges[:-1], edges[1:]):
        # samples strictly inside the segment (the pre/post-reset samples sit on its edges)
        m = (t > a) & (t < b)
        if m.sum() >= 2:
            worst = max(worst, float(np.ptp(v[m])))
            values.append(float(np.median(v[m])))
    return worst, values


def figure_trajectory(cases, outdir):
    fig, axes = plt.subplots(len(cases), 1, figsize=(9, 3.2 * len(cases)), sharex=True,
                             squeeze=False)
    for ax, c in zip(axes[:, 0], cases):
        ax.plot(c.t, c.col("q1"), color="C0", lw=1.2, label="$q_1$ (stance leg)")
        ax.plot(c.t, c.col("q2"), color="C1", lw=1.2, label="$q_2$ (swing leg)")
        for s in (+1, -1):
            ax.axhline(s * c.qbar, color="k", ls=":", lw=0.8)
        mark_exchanges(ax, c)
        ax.set_ylabel("angle [rad]")
        ax.set_title(c.title(), fontsize=10)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time t [s]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=9)
    fig.suptitle(r"Fig. 5: leg angles under SWC, $\bar q$ = %g rad (dotted: $\pm\bar q$)"
                 % cases[0].qbar)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    pc.savefig(fig, os.path.join(outdir, "fig5_trajectory.png"))


def figure_energy(cases, outdir):
    """H0 (left) and Hc (right), one row per case, each on its own scale so that the steps of
    Hc at the exchanges are visible; Hc panels carry the separatrix and L+ levels."""
    fig, axes = plt.subplots(len(cases), 2, figsize=(11, 3.3 * len(cases)), sharex=True,
                             squeeze=False)
    for row, c in zip(axes, cases):
        ax = row[0]
        ax.plot(c.t, c.col("H0"), color="C2", lw=1.2, label="$H_0$")
        mark_exchanges(ax, c)
        ax.set_ylabel("internal $H_0$ (eq. 6) [J]")
        ax.set_title(c.title(), fontsize=9)
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
        ax = row[1]
        ax.plot(c.t, c.col("Hc"), color="C4", lw=1.6, label="$H_c$")
        if c.Gc is not None:
            ax.axhline(c.Gc, color="k", ls="--", lw=0.8,
                       label="separatrix $H_c = (m_1+2m_2)gL$")
            ax.axhline(c.Gc * np.cos(c.qbar), color="r", ls=":", lw=1.2,
                       label=r"$H_c(L^+) = (m_1+2m_2)gL\cos\bar q$")
        mark_exchanges(ax, c, label=False)
        ax.set_ylabel("controlled $H_c$ (eq. 13) [J]")
        ax.set_title(f"{c.label}: $H_c$ piecewise constant", fontsize=9)
        ax.legend(loc="best", fontsize=7)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time t [s]")
    fig.suptitle("Fig. 5: internal and controlled Hamiltonians (grey: leg exchanges)")
    fig.tight_layout()
    pc.savefig(fig, os.path.join(outdir, "fig5_energy.png"))


def figure_phase(cases, outdir):
    fig, axes = plt.subplots(2, len(cases), figsize=(5.2 * len(cases), 8), squeeze=False)
    for j, c in enumerate(cases):
        q1, p1, p2, qd1 = (c.col(n) for n in ("q1", "p1", "p2", "qd1"))
        pcm = p1 + p2
        bq1, bpc, bqd1 = broken_at_resets(c, q1, pcm, qd1)
        for i, (y, by, ylabel) in enumerate(
                ((pcm, bpc, r"$p_c = p_1 + p_2$ [kg m$^2$/s]"),
                 (qd1, bqd1, r"$\dot q_1$ [rad/s]"))):
            ax = axes[i, j]
            ax.plot(bq1, by, color=c.color, lw=1.0)
            if i == 0 and c.Mc is not None:
                # Hc = pc^2 / (2 Mc) + G cos q1 = G: the separatrix through the saddle (0, 0).
                qs = np.linspace(-c.qbar, c.qbar, 201)
                ps = np.sqrt(2 * c.Mc * c.Gc * (1 - np.cos(qs)))
                ax.plot(qs, ps, color="0.3", ls="-.", lw=0.9, label="separatrix")
                ax.plot(qs, -ps, color="0.3", ls="-.", lw=0.9)
            for s in (+1, -1):
                ax.axvline(s * c.qbar, color="k", ls="--", lw=0.9)
            ax.axhline(0.0, color="0.6", lw=0.6)
            ax.plot(q1[0], y[0], "o", color="g", ms=6, label="start")
            ax.plot(q1[-1], y[-1], "s", color="k", ms=6, mfc="none", label="end")
            if c.key == "impact":
                ax.plot([c.qbar, -c.qbar], [0, 0], "x", color="r", ms=9, mew=2,
                        label=r"$L^+ = (\pm\bar q, 0)$")
            ax.set_xlabel("$q_1$ [rad]")
            ax.set_ylabel(ylabel)
            ax.set_title(f"{c.label}", fontsize=10)
            ax.legend(loc="best", fontsize=8)
            ax.grid(alpha=0.3)
    fig.suptitle(r"Fig. 5: phase portraits; dashed: switching borders $|q_1| = \bar q$ = %g rad"
                 % cases[0].qbar)
    fig.tight_layout()
    pc.savefig(fig, os.path.join(outdir, "fig5_phase.png"))


def figure_torque(cases, outdir):
    fig, axes = plt.subplots(2, len(cases), figsize=(5.2 * len(cases), 6.5), sharex=True,
                             squeeze=False)
    for j, c in enumerate(cases):
        for i, (name, color, ylabel) in enumerate(
                (("tau", "C5", r"hip torque $\tau$ [N m]"),
                 ("y", "C7", "output $y = q_1 + q_2$ [rad]"))):
            ax = axes[i, j]
            ax.plot(c.t, c.col(name), color=color, lw=1.0)
            mark_exchanges(ax, c, label=(i == 0))
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(c.title(sep="\n"), fontsize=9)
                if len(c.exchange_t):
                    ax.legend(loc="upper right", fontsize=8)
        axes[-1, j].set_xlabel("time t [s]")
    fig.suptitle("Fig. 5: SWC hip torque and the zeroed output (eq. 11)")
    fig.tight_layout()
    pc.savefig(fig, os.path.join(outdir, "fig5_torque.png"))


def report(c):
    spread, values = segment_spread(c, "Hc")
    h0_spread, _ = segment_spread(c, "H0")
    last = {n: float(c.col(n)[-1]) for n in ("t", "q1", "q2", "p1", "p2")}
    print(f"{c.key}: {len(c.t)} samples, t in [{c.t[0]:g}, {c.t[-1]:g}] s, "
          f"{len(c.exchange_t)} exchanges, termination: {c.termination}")
    if c.other_events:
        print(f"  other events: {c.other_events[:5]}{' ...' if len(c.other_events) > 5 else ''}")
    print(f"  Hc: largest spread within one flow segment {spread:.3g} J "
          f"(H0: {h0_spread:.3g} J); {len(values)} segments")
    if values:
        shown = ", ".join(f"{v:.6g}" for v in values[:8])
        print(f"  Hc per segment [J]: {shown}{' ...' if len(values) > 8 else ''}"
              f"{f', last {values[-1]:.6g}' if len(values) > 8 else ''}")
    print(f"  final state at t = {last['t']:.6g} s: q = ({last['q1']:.6g}, {last['q2']:.6g}), "
          f"p = ({last['p1']:.6g}, {last['p2']:.6g})")
    if c.Gc is not None:
        print(f"  reference: separatrix Hc = {c.Gc:.6g} J, Hc(L+) = {c.Gc * np.cos(c.qbar):.6g} J")


def write_fragment(cases, outdir):
    """The Fig. 5 section of the analysis report, with the figures measured above."""
    lines = ["## Fig. 5: the SWC-controlled compass from the paper's initial state", "",
             "Model m1 = 5 kg, m2 = 1.2 kg, L = 0.4 m, b = 0.2 m, qbar = %g rad, z0 = (0.2, -0.2, 1.2, "
             "-0.2) (`data/models/fig5.json`)." % cases[0].qbar, ""]
    c0 = cases[0]
    if c0.Mc is not None:
        p_sep = np.sqrt(2.0 * c0.Mc * c0.Gc * (1.0 - np.cos(0.2)))
        lines += [f"With the derived M_c = {c0.Mc:.4g} kg m^2 the separatrix at q = 0.2 is "
                  f"p_c = {p_sep:.4f} kg m^2/s; the paper's state has p_c = 1.0, below it, so "
                  "the robot rocks instead of walking (docs/derivation.md).", ""]
    lines += ["| run | exchanges | termination | H_c spread within a segment [J] | "
              "final H_c [J] | H_c at L+ = G cos qbar [J] |", "|---|---|---|---|---|---|"]
    for c in cases:
        spread, values = segment_spread(c, "Hc")
        final = values[-1] if values else float("nan")
        ref = c.Gc * np.cos(c.qbar) if c.Gc is not None else float("nan")
        lines.append(f"| {c.label} | {len(c.exchange_t)} | {c.termination} | {spread:.2e} | "
                     f"{final:.6g} | {ref:.6g} |")
    lines += ["", "![trajectory](fig5_trajectory.png)", "", "![energy](fig5_energy.png)", "",
              "![phase](fig5_phase.png)", "", "![torque](fig5_torque.png)", ""]
    path = os.path.join(outdir, "report_fig5.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(path + ".tmp", path)
    print(f"wrote {path}")


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    outdir = argv[1]
    cases = [Case(outdir, *spec) for spec in CASES]
    for c in cases:
        if c.qbar is None:
            print(f"fig5.py: note: no qbar in {c.key}'s summary or comments; using {DEFAULT_QBAR}")
            c.qbar = DEFAULT_QBAR
    for c in cases:
        report(c)
    figure_trajectory(cases, outdir)
    figure_energy(cases, outdir)
    figure_phase(cases, outdir)
    figure_torque(cases, outdir)
    write_fragment(cases, outdir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
