"""Fig. 3 of Hyon & Emura: symmetric orbits Fix(F∘R) of the passive compass biped.

Usage:  /usr/bin/python3 analysis/fig3.py OUTDIR

Reads, from OUTDIR:
  fig3_fix_surface.csv  `swc fix-surface` output: q1,q2,p1,p2,qd1,qd2,T,H0,family,residual,method,status
  fig3_orbit.csv        `swc orbit --q1 0.5` output: t,q1,q2,p1,p2,qd1,qd2,H0
and writes into OUTDIR:
  fig3a_surface.png  p1* and p2* against q1* (q2* = -q1* omitted, as in the paper), coloured by
                     the family parameter p2*; the Fix(R)-route cross-check points as crosses;
                     non-converged grid points as grey dots                      (paper Fig. 3(a))
  fig3a_surface_H0.png  H0 and the period T against q1*, coloured by p2*
  fig3b_orbit.png    the phase portrait of the symmetric orbit for q1* = 0.5: (q1, p1) and (q2, p2),
                     and (q, qd), from R(z*) to z*; the mirror R maps it onto itself (Fig. 3(b))
  report_fig3.md     the report section (scripts/demo assembles report.md)
It prints the counts (converged / total, q1* range, max residual).
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common as pc  # noqa: E402
from plot_common import plt  # noqa: E402


def surface(outdir):
    t = pc.read_csv(os.path.join(outdir, "fig3_fix_surface.csv"))
    method, status = t["method"], t["status"]
    ok = status == "converged"
    grid = ok & (method == "shooting")
    fixr = ok & (method == "fixR")
    bad = ~ok & (method == "shooting")
    n_shoot = int(np.sum(method == "shooting"))
    summary = (f"{int(np.sum(grid))} of {n_shoot} shooting rows (grid and cross-checks) converged; "
               f"q1* in [{t['q1'][grid].min():.4g}, {t['q1'][grid].max():.4g}]; "
               f"max residual {t['residual'][grid].max():.2e}; {int(np.sum(fixr))} Fix(R) points")
    print(f"fig3: {int(np.sum(grid))} of {n_shoot} shooting rows (grid and cross-checks) converged; "
          f"q1* in [{t['q1'][grid].min():.4g}, {t['q1'][grid].max():.4g}]; "
          f"max residual {t['residual'][grid].max():.2e}; {int(np.sum(fixr))} Fix(R) points")

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    vmin, vmax = np.nanmin(t["family"][grid]), np.nanmax(t["family"][grid])
    for ax, col, label in ((axes[0], "p1", r"$p_1^*$ [kg m$^2$/s]"),
                           (axes[1], "p2", r"$p_2^*$ [kg m$^2$/s]")):
        sc = ax.scatter(t["q1"][grid], t[col][grid], c=t["family"][grid], s=5, cmap="viridis",
                        vmin=vmin, vmax=vmax, label="shooting (converged)")
        ax.scatter(t["q1"][fixr], t[col][fixr], marker="x", s=14, c="C3", linewidths=0.8,
                   label="Fix(R) route")
        if np.any(bad):
            q = t["q1"][bad]
            y = t[col][bad] if col == "p2" else np.full(q.shape, np.nan)
            ax.scatter(q, y, s=6, c="0.6", label="not converged")
        ax.set_xlabel(r"$q_1^*$ [rad]  ($q_2^* = -q_1^*$)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=8)
    fig.colorbar(sc, ax=axes, label=r"family parameter $p_2^*$ [kg m$^2$/s]")
    fig.suptitle(r"Fix$(F\circ R)$ of the passive compass ($m_1$=2, $m_2$=1.2, $b$=0.2, $L$=0.4)")
    fig.savefig(os.path.join(outdir, "fig3a_surface.png"), dpi=150)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    for ax, col, label in ((axes[0], "H0", r"$H_0$ [J]"), (axes[1], "T", r"period $T$ [s]")):
        sc = ax.scatter(t["q1"][grid], t[col][grid], c=t["family"][grid], s=5, cmap="viridis")
        ax.set_xlabel(r"$q_1^*$ [rad]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    fig.colorbar(sc, ax=axes, label=r"family parameter $p_2^*$ [kg m$^2$/s]")
    fig.savefig(os.path.join(outdir, "fig3a_surface_H0.png"), dpi=150)
    plt.close(fig)
    return summary


def orbit(outdir):
    o = pc.read_csv(os.path.join(outdir, "fig3_orbit.csv"))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    ax = axes[0]
    ax.plot(o["q1"], o["p1"], "C0", label=r"stance leg $(q_1, p_1)$")
    ax.plot(o["q2"], o["p2"], "C1", label=r"swing leg $(q_2, p_2)$")
    for q, p, c in ((o["q1"], o["p1"], "C0"), (o["q2"], o["p2"], "C1")):
        ax.plot(q[0], p[0], "o", color=c, mfc="none")
        ax.plot(q[-1], p[-1], "s", color=c)
    ax.set_xlabel(r"$q$ [rad]")
    ax.set_ylabel(r"$p$ [kg m$^2$/s]")
    ax.legend(fontsize=8, title=r"circle: $R(z^*)$, square: $z^*$", title_fontsize=8)
    ax.grid(True, alpha=0.3)
    ax = axes[1]
    ax.plot(o["q1"], o["qd1"], "C0", label=r"$(q_1, \dot q_1)$")
    ax.plot(o["q2"], o["qd2"], "C1", label=r"$(q_2, \dot q_2)$")
    ax.set_xlabel(r"$q$ [rad]")
    ax.set_ylabel(r"$\dot q$ [rad/s]")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    q1s = o["q1"][-1]
    fig.suptitle(rf"Symmetric orbit for $q_1^* = {q1s:.3g}$: period {o['t'][-1]:.4f} s, "
                 rf"$H_0$ = {o['H0'][0]:.4f} J (spread {np.ptp(o['H0']):.1e})")
    fig.savefig(os.path.join(outdir, "fig3b_orbit.png"), dpi=150)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        pc.fail("usage: fig3.py OUTDIR")
    outdir = sys.argv[1]
    summary = surface(outdir)
    orbit(outdir)
    lines = ["## Fig. 3: symmetric orbits Fix(F∘R) of the passive compass", "",
             "Model m1 = 2 kg, m2 = 1.2 kg, L = 0.4 m, b = 0.2 m (`data/models/fig3.json`), mirror "
             "reset R on level ground; `swc fix-surface` (shooting over (q1*, p2*), Fix(R) "
             "cross-checks) and `swc orbit --q1 0.5`.", "", f"Measured: {summary}.", "",
             "![surface](fig3a_surface.png)", "", "![energy and period](fig3a_surface_H0.png)", "",
             "![orbit](fig3b_orbit.png)", ""]
    path = os.path.join(outdir, "report_fig3.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(path + ".tmp", path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
