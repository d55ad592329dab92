"""Region maps, the qbar sweep and the NLopt design of the SWC closed loop (study `regions`).

Usage: regions.py OUTDIR    (reads OUTDIR/regions_{exact,pd}.csv, regions_sweep.csv, regions_design.csv,
                             regions_design_history.csv, written by analysis/study_regions.sh)
Writes:
  regions_{exact,pd}_manifold.png  class over (q, p_c) on y = ydot = 0, with the separatrix
  regions_{exact,pd}_offset.png    class over (y, ydot) at the given (q, p_c)
  regions_sweep.png      contraction per exchange vs cos(2 qbar), class fractions, disturbances
  report_regions.md      the report section (scripts/demo assembles report.md)
"""

import os
import sys

import numpy as np

import plot_common as pc
from plot_common import plt

CLASSES = ["stopped_after_steps", "stopped_after_rocking", "walks_backward", "falls",
           "contact_lost", "slips", "did_not_finish", "numerical_failure"]
COLORS = ["#2ca02c", "#98df8a", "#1f77b4", "#d62728", "#ff7f0e", "#9467bd", "#7f7f7f", "#000000"]


def class_map(ax, x, y, cls, xlabel, ylabel):
    xs, ys = np.unique(x), np.unique(y)
    grid = np.full((len(ys), len(xs)), np.nan)
    for xi, yi, c in zip(x, y, cls):
        grid[np.searchsorted(ys, yi), np.searchsorted(xs, xi)] = CLASSES.index(c)
    from matplotlib.colors import BoundaryNorm, ListedColormap
    cmap = ListedColormap(COLORS)
    norm = BoundaryNorm(np.arange(-0.5, len(CLASSES) + 0.5), cmap.N)
    dx = (xs[1] - xs[0]) / 2 if len(xs) > 1 else 0.5
    dy = (ys[1] - ys[0]) / 2 if len(ys) > 1 else 0.5
    ax.imshow(grid, origin="lower", aspect="auto", cmap=cmap, norm=norm,
              extent=[xs[0] - dx, xs[-1] + dx, ys[0] - dy, ys[-1] + dy], interpolation="nearest")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    present = sorted(set(cls), key=CLASSES.index)
    handles = [plt.Rectangle((0, 0), 1, 1, color=COLORS[CLASSES.index(c)]) for c in present]
    ax.legend(handles, present, loc="upper left", fontsize=7, framealpha=0.8)


def fractions(cls):
    n = len(cls)
    return {c: (np.sum(cls == c) / n if n else 0.0) for c in CLASSES}


def fmt_fractions(fr):
    return ", ".join(f"{c} {100 * v:.1f} %" for c, v in fr.items() if v > 0)


def region_maps(out, name, label):
    """Maps of OUTDIR/regions_NAME.csv; returns (table, manifold mask, offset mask, model)."""
    t = pc.read_csv(os.path.join(out, f"regions_{name}.csv"))
    qbar = pc.comment_value(t, "qbar")
    man = t["grid"] == "manifold"
    off = t["grid"] == "offset"
    cls = t["class"]
    model = {k: pc.comment_value(t, k) for k in ("m1", "m2", "L", "b", "g")}
    if model["g"] is None:
        model["g"] = 9.81
    fig, ax = plt.subplots(figsize=(7, 5))
    class_map(ax, t["q"][man], t["pc"][man], cls[man], "q [rad]", "p_c [kg m²/s]")
    if None not in model.values():
        m1, m2, L, b, g = (model[k] for k in ("m1", "m2", "L", "b", "g"))
        Mc = (m1 + 2 * m2) * L * L - 2 * m2 * b * L
        G = (m1 + 2 * m2) * g * L
        qq = np.linspace(-qbar, qbar, 200)
        sep = np.sqrt(2 * Mc * G * (1 - np.cos(qq)))
        ax.plot(qq, sep, "k--", lw=1)
        ax.plot(qq, -sep, "k--", lw=1)
        pstar = Mc * np.sqrt((m1 + 2 * m2) * g / (m1 * L + 2 * m2 * (L - b)))
        ax.axhline(pstar, color="k", lw=0.8, ls=":")
        ax.axhline(-pstar, color="k", lw=0.8, ls=":")
    ax.set_title(f"{label}, impact R1, qbar = {qbar:g}: class over (q, p_c) on y = ẏ = 0\n"
                 "dashed: separatrix; dotted: contact-loss momentum at q = 0", fontsize=9)
    pc.savefig(fig, os.path.join(out, f"regions_{name}_manifold.png"))
    if np.any(off):
        fig, ax = plt.subplots(figsize=(7, 5))
        class_map(ax, t["y"][off], t["ydot"][off], cls[off], "y = q1 + q2 [rad]", "ẏ [rad/s]")
        ax.set_title(f"{label}: off the manifold at (q, p_c) = ({t['q'][off][0]:g}, "
                     f"{t['pc'][off][0]:g}), qbar = {qbar:g}", fontsize=9)
        pc.savefig(fig, os.path.join(out, f"regions_{name}_offset.png"))
    return t, man, off, model, qbar


def main():
    if len(sys.argv) != 2:
        pc.fail("usage: regions.py OUTDIR")
    out = sys.argv[1]
    maps = {name: region_maps(out, name, label) for name, label in
            (("exact", "exact output zeroing"), ("pd", "PD (22), Kp = 400, Kd = 40"))}
    t, man, off, model, qbar = maps["exact"]
    m1, m2, L, b = (model[k] for k in ("m1", "m2", "L", "b"))

    s = pc.read_csv(os.path.join(out, "regions_sweep.csv"))
    fig, axs = plt.subplots(1, 3, figsize=(16, 4.2), gridspec_kw={"wspace": 0.55})
    qb = s["qbar"]
    axs[0].plot(qb, s["contraction_closed_form"], "k-", label="cos(2 qbar)")
    axs[0].plot(qb, s["contraction_exact"], "bo", mfc="none", label="exact zeroing")
    axs[0].plot(qb, s["contraction_pd"], "rx", label="PD (22)")
    axs[0].set_xlabel("qbar [rad]")
    axs[0].set_ylabel("p_c+ / p_c- at the exchange")
    axs[0].legend(fontsize=8)
    bottom = np.zeros(len(qb))
    width = (qb[1] - qb[0]) * 0.8 if len(qb) > 1 else 0.05
    for c, col in zip(CLASSES, COLORS):
        v = s["frac_" + c]
        if np.any(v > 0):
            axs[1].bar(qb, v, width, bottom=bottom, color=col, label=c)
            bottom += v
    axs[1].set_xlabel("qbar [rad]")
    axs[1].set_ylabel("class fraction of the grid")
    axs[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    axs[2].plot(qb, s["dpc_plus"], "o-", label="+Δp_c")
    axs[2].plot(qb, s["dpc_minus"], "s-", label="−Δp_c")
    axs[2].plot(qb, s["dy_plus"], "^-", label="+Δy")
    axs[2].plot(qb, s["dy_minus"], "v-", label="−Δy")
    axs[2].set_xlabel("qbar [rad]")
    axs[2].set_ylabel("largest safe disturbance [kg m²/s] / [rad]")
    axs[2].legend(fontsize=8)
    fig.subplots_adjust(left=0.05, right=0.98, bottom=0.13, top=0.95)
    pc.savefig(fig, os.path.join(out, "regions_sweep.png"))

    d = pc.read_csv(os.path.join(out, "regions_design.csv"))
    h = pc.read_csv(os.path.join(out, "regions_design_history.csv"))
    start = h["safe_fraction"][0]
    k = int(np.argmin(np.abs(h["qbar"] - d["qbar"][0]) + np.abs(h["kp"] - d["kp"][0]) +
                      np.abs(h["kd"] - d["kd"][0])))
    best_classes = ", ".join(f"{c} {int(h['n_' + c][k])}" for c in CLASSES if h["n_" + c][k] > 0)

    lines = ["## Invariance regions, qbar sweep and NLopt design (full model, impact R1)", "",
             f"`swc region`, `swc sweep` and `swc optimize` on Fig. 3's robot "
             f"(m1 = {m1:g}, m2 = {m2:g}, L = {L:g}, b = {b:g}), mu = 0.7; classes and criteria in "
             "`lib/include/swc/analysis/region.h`. Exact output zeroing (the reduced model made "
             "exact) and the model-free PD of eq. (22) at swc's default gains Kp = 400, Kd = 40 "
             "(the paper gives no values: \"K_p > 0 and K_d > 0 are relatively high gains\", "
             "Sec. V-A).", ""]
    for name, label in (("exact", "Exact zeroing"), ("pd", "PD (22), Kp = 400, Kd = 40")):
        t, man, off, _, qb_ = maps[name]
        cls = t["class"]
        lines += [f"**{label}, on the manifold** (qbar = {qb_:g}, {np.sum(man)} states over "
                  f"(q, p_c)): {fmt_fractions(fractions(cls[man]))}.", "",
                  f"![{name} manifold](regions_{name}_manifold.png)", ""]
        if np.any(off):
            lines += [f"**{label}, off the manifold** ({np.sum(off)} states over (y, ẏ) at "
                      f"(q, p_c) = ({t['q'][off][0]:g}, {t['pc'][off][0]:g})): "
                      f"{fmt_fractions(fractions(cls[off]))}.", "",
                      f"![{name} offset](regions_{name}_offset.png)", ""]
        if name == "pd":
            tau = t["max_abs_tau"][man]
            lines += [f"Under the PD the largest |τ| along a run is {np.median(tau):.0f} N m "
                      f"(median over the grid; max {np.max(tau):.0f} N m): the impact makes ẏ "
                      "jump, the derivative term answers with Kd |ẏ+|, and the reaction needs the "
                      "new stance foot to pull on the ground (contact lost) or exceeds the friction "
                      "cone (slips), mostly at the first exchange.", ""]
    sw_controller = "unknown"
    for c in s.comments:
        if c.startswith("controller:"):
            sw_controller = c.split(":", 1)[1].split("(")[0].strip()
    err_exact = np.max(np.abs(s["contraction_exact"] - s["contraction_closed_form"]))
    err_pd = np.max(np.abs(s["contraction_pd"] - s["contraction_closed_form"]))
    lines += [f"**qbar sweep** ({len(qb)} values, {qb[0]:g} to {qb[-1]:g} rad): the contraction "
              f"p_c+/p_c- per exchange agrees with cos(2 qbar) to {err_exact:.1e} under exact zeroing "
              f"and to {err_pd:.1e} under the PD (its tracking offset at the exchange). The columns "
              "from 'ref. steps' on (class and steps from the reference state, time to stop, safe "
              "fraction of the grid, largest safe disturbances) are under the sweep's controller, "
              f"{sw_controller}.", "",
              "| qbar | cos 2qbar | PD | ΔH_c PD [J] | ΔH_c closed form [J] | ref. steps | stop time [s] "
              "| safe fraction | +Δp_c | −Δp_c | +Δy | −Δy |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for i in range(len(qb)):
        lines.append(
            f"| {qb[i]:.3f} | {s['contraction_closed_form'][i]:.4f} | {s['contraction_pd'][i]:.4f} "
            f"| {s['dHc_pd'][i]:.4f} | {s['dHc_closed_form'][i]:.4f} | {int(s['ref_forward_steps'][i])} "
            f"({s['ref_class'][i]}) | {s['ref_stop_time'][i]:.3f} | {s['safe_fraction'][i]:.3f} "
            f"| {s['dpc_plus'][i]:.3f} | {s['dpc_minus'][i]:.3f} | {s['dy_plus'][i]:.3f} "
            f"| {s['dy_minus'][i]:.3f} |")
    lines += ["", "![sweep](regions_sweep.png)", "",
              f"**NLopt design** ({d['status'][0]}, {int(d['evaluations'][0])} evaluations): "
              f"qbar = {d['qbar'][0]:.4f} rad, Kp = {d['kp'][0]:.1f} N m/rad, Kd = {d['kd'][0]:.2f} "
              f"N m s/rad, safe fraction {d['safe_fraction'][0]:.3f} (start {start:.3f}) with "
              f"max |τ| = {d['max_abs_tau'][0]:.2f} N m "
              f"({'within' if d['feasible'][0] == 1 else 'NOT within'} the bound). The safe fraction "
              "is a grid count, piecewise constant in the parameters, so the local derivative-free "
              "search stops on a plateau: the design is the best evaluated point, not a proven "
              f"optimum. Its classes on the design grid: {best_classes}. did_not_finish does not "
              "count as safe (a run still going at tmax has shown nothing).", ""]
    path = os.path.join(out, "report_regions.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(path + ".tmp", path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
