"""Phase portraits of SWC (paper Figs. 4 and 5) and the theorem-check section of the report.

Usage:  /usr/bin/python3 analysis/phase.py OUTDIR

Reads, from OUTDIR:
  fig4_impact.csv, fig4_ideal.csv     `swc reduced` runs: t,q,p,Hc (comments: Mc, G, qbar, the
                                      termination and the accumulation estimates)
  fig5_ideal_traj.csv, fig5_impact_traj.csv   `swc simulate` runs of study fig5 (optional):
                                      t,q1,q2,p1,p2,qd1,qd2,H0,Hc,y,tau
  theorems_verify_fig3.csv, theorems_verify_fig5.csv   `swc verify` (one row per check)
and writes into OUTDIR:
  fig4_phase.png     the reduced phase plane (q, p_c): the run with R1 converging to L+, the
                     symmetric orbit with R, the separatrix p_c^2 = 2 Mc G (1 - cos q), the
                     exchange lines |q| = qbar and L+ = (+-qbar, 0)
  fig5_phase_portrait.png   the same plane for Fig. 5's robot and runs (p_c = p1 + p2)
  report_theorems.md the report section (scripts/demo assembles report.md)
"""

import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common as pc  # noqa: E402
from plot_common import plt  # noqa: E402


# Fig. 5's robot (m1 = 5, m2 = 1.2, L = 0.4, b = 0.2, g = 9.81): M_c and G of Prop. 3.1 (derived).
MC5 = (5 + 2 * 1.2) * 0.4 ** 2 - 2 * 1.2 * 0.2 * 0.4
G5 = (5 + 2 * 1.2) * 9.81 * 0.4


def comment_text(table, prefix):
    for line in table.comments:
        if line.startswith(prefix):
            return line[len(prefix):].strip()
    return ""


def reduced_constants(table):
    """(Mc, G) from a `swc reduced` CSV, or from the model JSON comment of a simulate CSV."""
    mc, g = pc.comment_value(table, "Mc"), pc.comment_value(table, "G")
    if mc is not None and g is not None:
        return mc, g
    m1, m2, L, b, grav = (pc.comment_value(table, k) for k in ("m1", "m2", "L", "b", "g"))
    if None in (m1, m2, L, b, grav):
        pc.fail(f"{table.path}: no model parameters in the comments")
    return (m1 + 2 * m2) * L * L - 2 * m2 * b * L, (m1 + 2 * m2) * grav * L


def draw_frame(ax, mc, g, qbar, pmax):
    q = np.linspace(-1.25 * qbar, 1.25 * qbar, 401)
    ps = np.sqrt(2 * mc * g * (1 - np.cos(q)))
    ax.plot(q, ps, "k-.", lw=1.0, label="separatrix $p_c^2 = 2M_cG(1-\\cos q)$")
    ax.plot(q, -ps, "k-.", lw=1.0)
    for s in (-1, 1):
        ax.axvline(s * qbar, color="0.4", lw=0.8, ls=":")
    ax.plot([-qbar, qbar], [0, 0], "o", color="C3", ms=6, label="$L^+ = (\\pm\\bar q, 0)$")
    ax.set_xlim(-1.25 * qbar, 1.25 * qbar)
    ax.set_ylim(-1.1 * pmax, 1.1 * pmax)
    ax.set_xlabel("q = q1 [rad]")
    ax.set_ylabel("$p_c = p_1 + p_2$ [kg m$^2$/s]")
    ax.grid(alpha=0.3)


def plot_segments(ax, q, p, qbar, **kw):
    """Plot a hybrid trajectory without the jump lines across the exchange."""
    jumps = np.where(np.abs(np.diff(q)) > qbar)[0] + 1
    first = True
    for seg in np.split(np.arange(len(q)), jumps):
        if len(seg) == 0:
            continue
        ax.plot(q[seg], p[seg], **(kw if first else {k: v for k, v in kw.items() if k != "label"}))
        first = False


def fig4(outdir, notes):
    imp = pc.read_csv(os.path.join(outdir, "fig4_impact.csv"))
    ide = pc.read_csv(os.path.join(outdir, "fig4_ideal.csv"))
    mc, g = reduced_constants(imp)
    qbar = pc.comment_value(imp, "qbar")
    fig, ax = plt.subplots(figsize=(7, 5))
    pmax = max(np.max(np.abs(imp["p"])), np.max(np.abs(ide["p"])))
    draw_frame(ax, mc, g, qbar, pmax)
    plot_segments(ax, ide["q"], ide["p"], qbar, color="C0", lw=2.2, ls="--",
                  label="ideal reset R: symmetric orbit")
    plot_segments(ax, imp["q"], imp["p"], qbar, color="C3", lw=1.2, label="impact R1: to $L^+$")
    ax.plot(imp["q"][0], imp["p"][0], "ks", ms=5, label="start (-0.3, 1.5)")
    ax.set_title(f"Fig. 4: reduced SWC model, qbar = {qbar:g} (Mc = {mc:.3f}, G = {g:.3f})")
    ax.legend(fontsize=8, loc="lower right")
    pc.savefig(fig, os.path.join(outdir, "fig4_phase.png"))
    ps_qbar = math.sqrt(2 * mc * g * (1 - math.cos(qbar)))
    # Momentum magnitudes at the exchanges: jumps in q.
    jumps = np.where(np.abs(np.diff(imp["q"])) > qbar)[0]
    p_before = np.abs(imp["p"][jumps])
    walking = int(np.sum(p_before > ps_qbar))
    notes.append(
        f"- **Fig. 4** (reduced model, qbar = {qbar:g}, start (q, p_c) = (-0.3, 1.5)). The caption "
        f"gives no robot parameters; we use Fig. 3's robot (m1 = 2, m2 = 1.2, L = 0.4, b = 0.2), "
        f"M_c = {mc:.4f} kg m², G = {g:.4f} N m. The separatrix at |q| = qbar is "
        f"p_s = {ps_qbar:.4f}, so the start (p_c = 1.5) lies in M_i1 (region I) and walks. With R "
        f"it is a period-one symmetric orbit (H_c = {ide['Hc'][0]:.6f} J, spread "
        f"{np.ptp(ide['Hc']):.1e} J over {len(ide['t'])} samples). With R1 (p_c -> cos(2 qbar) "
        f"p_c = {math.cos(2 * qbar):.4f} p_c per exchange) it takes {walking} forward steps "
        f"above the separatrix (exchange momenta {', '.join(f'{v:.3f}' for v in p_before[:5])}, "
        f"...), then rocks in region II ∪ IV and ends "
        f"{comment_text(imp, 'termination:').split(':')[0]}; "
        f"{comment_text(imp, 'accumulation:')} (H_c(L+) = G cos qbar = {g * math.cos(qbar):.6f} J). "
        f"With Fig. 5's robot (m1 = 5: M_c = {MC5:.3f}, G = {G5:.4f}) the separatrix at q = 0.3 "
        f"is {math.sqrt(2 * MC5 * G5 * (1 - math.cos(0.3))):.3f} > 1.5: the same start would "
        f"rock from the first instant.")


def fig5(outdir, notes):
    paths = {k: os.path.join(outdir, f"fig5_{k}_traj.csv") for k in ("ideal", "impact")}
    if not all(os.path.isfile(p) for p in paths.values()):
        notes.append("- Fig. 5 phase portrait: skipped (study fig5's trajectories are missing).")
        return
    ide, imp = pc.read_csv(paths["ideal"]), pc.read_csv(paths["impact"])
    mc, g = reduced_constants(imp)
    qbar = 0.2
    pci, pcm = ide["p1"] + ide["p2"], imp["p1"] + imp["p2"]
    fig, ax = plt.subplots(figsize=(7, 5))
    draw_frame(ax, mc, g, qbar, max(np.max(np.abs(pci)), np.max(np.abs(pcm))))
    plot_segments(ax, ide["q1"], pci, qbar, color="C0", lw=2.2, ls="--",
                  label="exact SWC, ideal reset R")
    plot_segments(ax, imp["q1"], pcm, qbar, color="C3", lw=1.2, label="exact SWC, impact R1")
    ax.plot(imp["q1"][0], pcm[0], "ks", ms=5, label="start: z0 = (0.2, -0.2, 1.2, -0.2)")
    ax.set_title(f"Fig. 5 robot (m1 = 5): phase plane, qbar = {qbar:g}")
    ax.legend(fontsize=8, loc="lower right")
    pc.savefig(fig, os.path.join(outdir, "fig5_phase_portrait.png"))
    ps_qbar = math.sqrt(2 * mc * g * (1 - math.cos(qbar)))
    region = "M_i2 (rocks)" if abs(pcm[0]) < ps_qbar else "M_i1 (walks)"
    notes.append(
        f"- **Fig. 5** (m1 = 5, qbar = 0.2, z0 = (0.2, -0.2, 1.2, -0.2)): p_c(0) = {pcm[0]:.4f}, "
        f"p_s(0.2) = {ps_qbar:.4f} with the derived M_c = {mc:.4f}: the start is in {region}. "
        f"Fig. 5(a) shows forward walking; with the derived model the ideal-reset run is the "
        f"period-two rocking orbit of Theorem 3.1 whenever the start is in M_i2 (in the plot: "
        f"q1 spans [{np.min(ide['q1']):.3f}, {np.max(ide['q1']):.3f}] rad, H_c spread "
        f"{np.ptp(ide['Hc']):.1e} J), and the R1 run ends at H_c = {imp['Hc'][-1]:.6f} J "
        f"(G cos qbar = {g * math.cos(qbar):.6f} J).")


def verify_section(outdir, name, label, lines):
    path = os.path.join(outdir, f"theorems_verify_{name}.csv")
    t = pc.read_csv(path)
    prefix = "seconds per check (row order):"
    times = [c[len(prefix):].split(",") for c in t.comments if c.startswith(prefix)]
    if len(times) != 1 or len(times[0]) != len(t):
        pc.fail(f"{path}: expected one '# {prefix}' line with {len(t)} values")
    seconds = [float(v) for v in times[0]]
    lines.append(f"\n**{label}** (`{os.path.basename(path)}`):\n")
    lines.append("| theorem | model | claim | passed / samples | max | tolerance | events | s |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for i in range(len(t)):
        lines.append(
            f"| {t['theorem'][i]} | {t['model'][i]} | {t['claim'][i]} | "
            f"{int(t['passed'][i])} / {int(t['samples'][i])} | {t['max_value'][i]:.2e} | "
            f"{t['tolerance'][i]:.0e} | {int(t['events'][i])} | {seconds[i]:.2f} |")
    ok = int(np.sum(t["ok"]))
    lines.append(f"\n{ok} of {len(t)} checks passed.")


def main(argv):
    if len(argv) != 2:
        pc.fail("usage: phase.py OUTDIR")
    outdir = argv[1]
    notes = []
    fig4(outdir, notes)
    fig5(outdir, notes)
    lines = [
        "## Theorems 3.1 and 3.2 (swc verify) and the phase portraits (Figs. 4, 5)",
        "",
        "Regions from the derived separatrix p_c² = 2 M_c G (1 − cos q) (the paper prints "
        "(1 + cos q), which misses the saddle, and an M_c too small by m2 L²): "
        "M_i1 = {|q| ≤ q̄, H_c > G} walks, M_i2 = {|q| ≤ q̄, H_c < G} rocks, "
        "L+ = {(±q̄, ∓q̄, 0, 0)} at H_c = G cos q̄. Theorem 3.1 (ideal reset R): every sampled "
        "state returns to itself after one (M_i1) or two (M_i2) exchanges; the residual is "
        "|x(t_return) − x0|_∞ in the model's state, at the return to a section through x0 "
        "transverse to the flow (x_s = x_s(0) for the component s moving fastest at x0). "
        "Theorem 3.2 (impact R1): H_c is constant "
        "between exchanges, drops at each by exactly p_c⁺ = cos(2q̄) p_c⁻, and the run ends by "
        "the Zeno accumulation detector (termination `stopped_at_L+`) at L+; from the exchange "
        "surface the estimated accumulation time is compared with the closed-form series "
        "Σ_k T(cos(2q̄)^k P0) (T by quadrature). Random states with a fixed seed, away from the "
        "separatrix by 2 % of G(1 − cos q̄) in energy; the full model is the 4-DOF compass under "
        "exact output zeroing, started on y = ẏ = 0.",
    ]
    verify_section(outdir, "fig3", "Fig. 3/4 robot (m1 = 2), qbar = 0.3", lines)
    verify_section(outdir, "fig5", "Fig. 5 robot (m1 = 5), qbar = 0.2", lines)
    lines += ["", "Phase portraits:", ""] + notes + [
        "",
        "![Fig. 4 phase portrait](fig4_phase.png)",
    ]
    if os.path.isfile(os.path.join(outdir, "fig5_phase_portrait.png")):
        lines.append("![Fig. 5 phase portrait](fig5_phase_portrait.png)")
    path = os.path.join(outdir, "report_theorems.md")
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv)
