"""Bifurcation diagrams from `swc continue`.

Usage:  /usr/bin/python3 analysis/bifurcation.py OUTDIR

Reads, from OUTDIR (written by analysis/study_continuation.sh):
  cont_slope.csv, cont_slope_bif.csv     the passive compass gait (F∘R1) continued in the slope,
                                         with the period-2 branch from the switch (branch >= 1)
  cont_q1.csv, cont_q1_bif.csv           the Fig. 3 symmetric family along q1* at fixed H0
  cont_H0.csv, cont_H0_bif.csv           the Fig. 3 symmetric family along H0 at fixed q1*
and writes into OUTDIR:
  bif_slope.png     stance angle q1 at touchdown and the multipliers' moduli against the slope
                    [deg]; solid: stable, dotted: unstable; special points marked
  bif_fig3.png      the two symmetric families: H0 against p2* at q1* fixed, q1* against p2*
                    at H0 fixed, with their folds
  report_continuation.md   the report section: the special points found, with their locations,
                    the multipliers' deviation from {1, 1, -1} along the symmetric families
"""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common as pc  # noqa: E402
from plot_common import plt  # noqa: E402

MARK = {"fold": ("o", "tab:red"), "period_doubling": ("s", "tab:purple"),
        "branch_point": ("^", "tab:green"), "neimark_sacker": ("D", "tab:orange")}


def segments(x, y, stable):
    """Split a branch into runs of equal stability."""
    runs, start = [], 0
    for i in range(1, len(x) + 1):
        if i == len(x) or stable[i] != stable[start]:
            runs.append((x[start:i + 1] if i < len(x) else x[start:i],
                         y[start:i + 1] if i < len(x) else y[start:i], stable[start]))
            start = i
    return runs


def converged(t):
    return np.array([s == "converged" for s in t["status"]])


def slope_diagram(outdir):
    t = pc.read_csv(os.path.join(outdir, "cont_slope.csv"))
    b = pc.read_csv(os.path.join(outdir, "cont_slope_bif.csv"))
    ok = converged(t)
    fig, (ax, am) = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
    for br in sorted(set(t["branch"][ok].astype(int))):
        m = ok & (t["branch"] == br)
        deg = np.degrees(t["param"][m])
        q1 = t["q1"][m]
        st = [s == "stable" for s in t["stability"][m]]
        lab = "period 1" if br == 0 else f"period {int(t['period'][m][0])} (switch)"
        col = "tab:blue" if br == 0 else "tab:orange"
        for xs, ys, s in segments(deg, q1, st):
            ax.plot(xs, ys, "-" if s else ":", color=col, lw=1.6, label=lab)
            lab = None
        mods = np.stack([np.hypot(t[f"lambda{k}_re"][m], t[f"lambda{k}_im"][m])
                         for k in (1, 2, 3)])
        for k in range(3):
            am.plot(deg, mods[k], "-" if br == 0 else "--", color=col, lw=1.2,
                    label=(f"|lambda| {'period 1' if br == 0 else 'period 2'}" if k == 0 else None))
    for i in range(len(b)):
        mk, c = MARK.get(b["type"][i], ("x", "k"))
        ax.plot(math.degrees(b["param"][i]), b["q1"][i], mk, color=c, ms=8,
                label=b["type"][i].replace("_", " "))
        am.axvline(math.degrees(b["param"][i]), color=c, lw=0.8, ls="--")
    am.axhline(1.0, color="k", lw=0.8)
    ax.set_ylabel("q1 at touchdown [rad]")
    am.set_ylabel("|multipliers| of the section map")
    am.set_xlabel("slope [deg]")
    am.set_yscale("log")
    h, l = ax.get_legend_handles_labels()
    seen = {}
    for hh, ll in zip(h, l):
        seen.setdefault(ll, hh)
    ax.legend(seen.values(), seen.keys(), fontsize=8)
    am.legend(fontsize=8)
    ax.set_title("Passive compass gait (F∘R1) continued in the slope; solid stable, dotted unstable")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "bif_slope.png"), dpi=130)
    plt.close(fig)


def family_diagram(outdir):
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, name, ycol, ylab in ((axs[0], "cont_H0", "H0", "H0 [J]"),
                                 (axs[1], "cont_q1", "q1", "q1* [rad]")):
        t = pc.read_csv(os.path.join(outdir, name + ".csv"))
        b = pc.read_csv(os.path.join(outdir, name + "_bif.csv"))
        ok = converged(t)
        ax.plot(t["p2"][ok], t["param"][ok], "-", color="tab:blue", lw=1.6)
        extra = os.path.join(outdir, name + "_up.csv")
        if os.path.isfile(extra):  # the same family continued the other way from the start
            u = pc.read_csv(extra)
            ax.plot(u["p2"][converged(u)], u["param"][converged(u)], "-", color="tab:blue", lw=1.6)
        for i in range(len(b)):
            mk, c = MARK.get(b["type"][i], ("x", "k"))
            ax.plot(b["p2"][i], b["param"][i], mk, color=c, ms=8,
                    label=b["type"][i].replace("_", " "))
        ax.set_xlabel("p2* [kg m^2/s]")
        ax.set_ylabel(ylab)
        fixed = [c for c in t.comments if "fixed" in c]
        ax.set_title(("along H0, " if ycol == "H0" else "along q1*, ") +
                     (fixed[0].split("period 1")[-1].strip() if fixed else ""), fontsize=9)
        if len(b):
            h, l = ax.get_legend_handles_labels()
            seen = {}
            for hh, ll in zip(h, l):
                seen.setdefault(ll, hh)
            ax.legend(seen.values(), seen.keys(), fontsize=8)
    fig.suptitle("Fig. 3 symmetric families of F∘R (m1 = 2, m2 = 1.2, L = 0.4, b = 0.2)")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "bif_fig3.png"), dpi=130)
    plt.close(fig)


def trivial_deviation(t):
    """max over converged rows of the distance of the multipliers to {1, 1, -1} (matched)."""
    ok = converged(t)
    worst = 0.0
    for i in np.nonzero(ok)[0]:
        lam = [complex(t[f"lambda{k}_re"][i], t[f"lambda{k}_im"][i]) for k in (1, 2, 3)]
        for target in (1.0, 1.0, -1.0):
            j = min(range(len(lam)), key=lambda n: abs(lam[n] - target))
            worst = max(worst, abs(lam[j] - target))
            lam.pop(j)
    return worst


def branch_summary(t, name):
    ok = converged(t)
    lines = []
    for br in sorted(set(t["branch"].astype(int))):
        m = t["branch"] == br
        mo = m & ok
        last = np.nonzero(m)[0][-1]
        lines.append(f"- {name}, branch {br} (period {int(t['period'][m][0])}): {int(mo.sum())} "
                     f"converged points, parameter {t['param'][mo].min():.6g} .. "
                     f"{t['param'][mo].max():.6g}, max residual {t['residual'][mo].max():.1e}; "
                     f"ends with status `{t['status'][last]}` at {t['param'][last]:.8g}")
    return lines


def special_lines(b, unit_deg=False):
    out = []
    for i in range(len(b)):
        mu = b["param"][i]
        where = (f"slope = {mu:.10f} rad = {math.degrees(mu):.8f} deg" if unit_deg
                 else f"{mu:.10f}")
        mult = ""
        if np.isfinite(b["mult1_re"][i]):
            mult = f", multiplier {b['mult1_re'][i]:.9f}{b['mult1_im'][i]:+.2g}i"
        out.append(f"  - {b['type'][i].replace('_', ' ')} (branch {int(b['branch'][i])}) at "
                   f"{where} (bracket {b['accuracy'][i]:.1e}){mult}, stability "
                   f"{b['stability_before'][i]} -> {b['stability_after'][i]}, state q = "
                   f"({b['q1'][i]:.6f}, {b['q2'][i]:.6f}), p = ({b['p1'][i]:.6f}, "
                   f"{b['p2'][i]:.6f}), T = {b['T'][i]:.6f} s")
    return out or ["  - none"]


def report(outdir):
    r = ["## Continuation and bifurcations", ""]
    t = pc.read_csv(os.path.join(outdir, "cont_slope.csv"))
    b = pc.read_csv(os.path.join(outdir, "cont_slope_bif.csv"))
    pd = [i for i in range(len(b)) if b["type"][i] == "period_doubling" and b["branch"][i] == 0]
    r.append("**Passive compass gait on a slope** (m1 = 10, m2 = 5, L = 1, b = 0.5, g = 9.81, "
             "heel-strike impact R1), continued in the slope from 0.5 deg by `swc continue` "
             "(pseudo-arclength, Jet Jacobians through the event time, DOP853 at 1e-13), with "
             "branch switching at the period doublings.")
    if pd:
        i = pd[0]
        r.append(f"The first period doubling is at **slope = {b['param'][i]:.10f} rad = "
                 f"{math.degrees(b['param'][i]):.8f} deg** (located to "
                 f"{b['accuracy'][i]:.1e} rad in the parameter; the multiplier that crosses is "
                 f"{b['mult1_re'][i]:.10f}). Below it the gait is stable, above it unstable.")
    r.append("")
    r += branch_summary(t, "slope")
    r.append("- special points:")
    r += special_lines(b, unit_deg=True)
    r += ["", "![bifurcation diagram in the slope](bif_slope.png)", ""]
    r.append("**Fig. 3 symmetric families** (m1 = 2, m2 = 1.2, L = 0.4, b = 0.2, mirror R, "
             "level ground), from the symmetric orbit with q1* = 0.5, continued along H0 at "
             "q1* = 0.5 (both directions) and along q1* at that orbit's energy.")
    dev = 0.0
    for name in ("cont_H0", "cont_H0_up", "cont_q1"):
        path = os.path.join(outdir, name + ".csv")
        if not os.path.isfile(path):
            continue
        t = pc.read_csv(path)
        b = pc.read_csv(os.path.join(outdir, name + "_bif.csv"))
        dev = max(dev, trivial_deviation(t))
        label = {"cont_H0": "along H0 (downwards first)", "cont_H0_up": "along H0 (upwards)",
                 "cont_q1": "along q1*"}[name]
        r += branch_summary(t, label)
        r.append("- special points:")
        r += special_lines(b)
    r += ["",
          f"At every converged symmetric orbit the section multipliers are {{1, 1, -1}} to "
          f"{dev:.1e}: F∘R is an involution of the section ((F∘R)^2 = id, because R∘F∘R = "
          "F^-1 by the reversibility of eq. 4), so its derivative at a fixed point is a "
          "reflection. No multiplier can cross the unit circle along these families: there are "
          "no period doublings, Neimark-Sacker points or multiplier-type branch points, and the "
          "orbits are neutrally stable, which is claim (1). The special points that remain are "
          "folds of the family in its parameter (turning points: extrema of H0 at fixed q1*, or "
          "of q1* at fixed H0), listed above; the families end where the orbit ceases to exist "
          "(the hip reaches the ground: `map_terminal`) or where the period grows without bound "
          "(`no_convergence`/`tangent_turned` near H0 = (m1 + 2 m2) g L = 17.2656 J, the energy "
          "of the equilibrium with the swing leg upright). Claim (2) (\"at most three-times "
          "bifurcations\") therefore holds only in the sense of turning points of the "
          "one-parameter families, where we find one per family here; in the sense of "
          "multiplier crossings symmetric orbits of the passive compass with the ideal reset R "
          "have none. The paper gives no details, so which sense it meant cannot be checked.",
          "", "![symmetric families](bif_fig3.png)", ""]
    with open(os.path.join(outdir, "report_continuation.md"), "w") as f:
        f.write("\n".join(r))


def main():
    if len(sys.argv) != 2:
        pc.fail(__doc__)
    outdir = sys.argv[1]
    slope_diagram(outdir)
    family_diagram(outdir)
    report(outdir)
    print("bifurcation.py: wrote bif_slope.png, bif_fig3.png and report_continuation.md")


if __name__ == "__main__":
    main()
