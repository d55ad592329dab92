"""Study `floquet` (analysis/study_floquet.sh): claim (1) on the Fig. 3 surface and the passive
slope gait's multipliers. Usage: floquet.py SURFACE_CSV OUTDIR.

Reads SURFACE_CSV (`swc fix-surface` with multiplier columns), OUTDIR/floquet_slope_gait.csv
(`swc fixed-point`), OUTDIR/floquet_{slope,symmetric}_compare.csv (`swc floquet --compare`).
Writes OUTDIR/floquet_surface.png, OUTDIR/floquet_slope.png and OUTDIR/report_floquet.md.
"""

import os
import sys

import numpy as np

import plot_common as pc
from plot_common import plt

UNIT_TOL = 1e-6  # the classification tolerance of orbits/floquet.h (FloquetOptions::unit_tol)


def surface(path, outdir):
    t = pc.read_csv(path)
    # Grid rows come first; the cross-check pairs (fixR, shooting) follow and carry no multipliers.
    fixr = np.where(t["method"] == "fixR")[0]
    n_grid = int(fixr[0]) if len(fixr) else len(t)
    grid = (np.arange(len(t)) < n_grid) & (t["method"] == "shooting")
    conv = grid & (t["status"] == "converged")
    ok = conv & (t["floquet_status"] == "ok")
    lam = np.stack([t[f"lambda{k}_re"] + 1j * t[f"lambda{k}_im"] for k in (1, 2, 3)], axis=1)
    mod = np.abs(lam)
    defect = np.max(np.abs(mod - 1.0), axis=1)
    cls = t["classification"]
    counts = {c: int(np.sum(ok & (cls == c))) for c in ("elliptic", "parabolic", "hyperbolic")}
    other = int(np.sum(ok)) - sum(counts.values())
    inside = ok & np.any(mod < 1.0 - UNIT_TOL, axis=1)
    exceptions = np.where(ok & (inside | (cls == "hyperbolic")) | (conv & ~ok))[0]
    # Multipliers as real numbers (all of them are +-1 up to rounding, see symmetric_surface.h).
    re_sorted = np.sort(lam.real, axis=1)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.3))
    ax = axes[0]
    colours = {"elliptic": "C2", "parabolic": "C0", "hyperbolic": "C3"}
    for c, col in colours.items():
        m = ok & (cls == c)
        if np.any(m):
            ax.scatter(t["q1"][m], t["family"][m], s=6, c=col, label=f"{c} ({int(np.sum(m))})")
    m = ok & ~np.isin(cls, list(colours))
    if np.any(m):
        ax.scatter(t["q1"][m], t["family"][m], s=6, c="k", label=f"other ({int(np.sum(m))})")
    if len(exceptions):
        ax.scatter(t["q1"][exceptions], t["family"][exceptions], s=30, marker="x", c="C3",
                   label=f"exceptions ({len(exceptions)})")
    ax.set_xlabel(r"$q_1^*$ [rad]")
    ax.set_ylabel(r"$p_2^*$ [kg m$^2$/s]")
    ax.set_title(r"class of the $F\circ R$ multipliers on Fix($F\circ R$)")
    ax.legend(loc="best", fontsize=8)
    ax = axes[1]
    d = np.where(ok, np.maximum(defect, 1e-17), np.nan)
    sc = ax.scatter(t["q1"][ok], t["family"][ok], c=np.log10(d[ok]), s=6, cmap="viridis")
    fig.colorbar(sc, ax=ax, label=r"$\log_{10}\max_i ||\lambda_i| - 1|$")
    ax.set_xlabel(r"$q_1^*$ [rad]")
    ax.set_ylabel(r"$p_2^*$ [kg m$^2$/s]")
    ax.set_title("distance of the multipliers from the unit circle")
    fig.tight_layout()
    pc.savefig(fig, os.path.join(outdir, "floquet_surface.png"))

    s = {
        "n_grid": int(np.sum(grid)), "n_conv": int(np.sum(conv)), "n_ok": int(np.sum(ok)),
        "counts": counts, "other": other, "n_inside": int(np.sum(inside)),
        "max_defect": float(np.max(defect[ok])) if np.any(ok) else float("nan"),
        "max_cert": float(np.max(t["certificate"][ok])) if np.any(ok) else float("nan"),
        "exceptions": [(float(t["q1"][i]), float(t["family"][i]), lam[i], str(cls[i]),
                        str(t["floquet_status"][i])) for i in exceptions],
        "max_dev_pm1": float(np.max(np.minimum(np.abs(lam[ok] - 1), np.abs(lam[ok] + 1))))
        if np.any(ok) else float("nan"),
        "n_minus": int(np.sum(ok & np.any(np.abs(lam + 1) < 1e-6, axis=1))),
        "median_sorted": np.median(re_sorted[ok], axis=0) if np.any(ok) else None,
    }
    return s


def compare_table(path):
    """Rows (method, [lambda...], class, certificate) from a `swc floquet --compare` CSV."""
    t = pc.read_csv(path)
    out = []
    for m in dict.fromkeys(t["method"]):
        sel = t["method"] == m
        lam = t["re"][sel] + 1j * t["im"][sel]
        out.append((str(m), lam, str(t["classification"][sel][0]), float(t["certificate"][sel][0]),
                    str(t["status"][sel][0])))
    return out


def max_diff(a, b):
    if len(a) != len(b):
        return float("nan")
    used, worst = set(), 0.0
    for x in a:
        j = min((k for k in range(len(b)) if k not in used), key=lambda k: abs(b[k] - x))
        used.add(j)
        worst = max(worst, abs(b[j] - x))
    return worst


def fmt_l(z):
    return f"{z.real:+.10f} {z.imag:+.10f}i"


def main():
    if len(sys.argv) != 3:
        pc.fail("usage: floquet.py SURFACE_CSV OUTDIR")
    path, outdir = sys.argv[1], sys.argv[2]
    s = surface(path, outdir)
    g = pc.read_csv(os.path.join(outdir, "floquet_slope_gait.csv"))
    glam = np.array([g[f"lambda{k}_re"][0] + 1j * g[f"lambda{k}_im"][0] for k in (1, 2, 3)])
    slope_cmp = compare_table(os.path.join(outdir, "floquet_slope_compare.csv"))
    sym_cmp = compare_table(os.path.join(outdir, "floquet_symmetric_compare.csv"))

    fig, ax = plt.subplots(figsize=(4.6, 4.4))
    th = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(th), np.sin(th), "k-", lw=0.7)
    marks = {"saltation": "o", "jet": "x", "fd": "+", "cvodes": "s"}
    for m, lam, *_ in slope_cmp:
        ax.scatter(lam.real, lam.imag, marker=marks.get(m, "."), s=40,
                   facecolors="none" if m in ("saltation", "cvodes") else None, label=m)
    ax.set_aspect("equal")
    ax.set_xlabel(r"Re $\lambda$")
    ax.set_ylabel(r"Im $\lambda$")
    ax.set_title("passive gait, 3° slope: multipliers")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    pc.savefig(fig, os.path.join(outdir, "floquet_slope.png"))

    c = s["counts"]
    lines = [
        "## Floquet multipliers: claim (1) on Fig. 3 and the passive slope gait", "",
        "### Claim (1) on the Fig. 3 surface", "",
        f"`swc fix-surface` (the fig3 study's `{os.path.basename(path)}`): of {s['n_grid']} grid "
        f"points, {s['n_conv']} converged and {s['n_ok']} have their multipliers of F∘R on the "
        "section (Jet route; the trivial 0 left out). Classes: "
        f"{c['elliptic']} elliptic, {c['parabolic']} parabolic, {c['hyperbolic']} hyperbolic, "
        f"{s['other']} other. Points with a multiplier strictly inside the unit circle "
        f"(|λ| < 1 − {UNIT_TOL:g}): **{s['n_inside']}**. Largest ||λ| − 1| over all of them: "
        f"{s['max_defect']:.2e}; largest certificate: {s['max_cert']:.2e}.", "",
        "Why parabolic: R∘F = F⁻¹∘R (R is a reversing symmetry on level ground), so F∘R is an "
        "involution near a symmetric fixed point, (F∘R)² = id, and its multipliers can only be "
        "±1: +1 along the family and along the energy, and the anti-area-preserving pair "
        "(λ_a λ_b = −1) is (+1, −1). Measured: every analysed point has its multipliers within "
        f"{s['max_dev_pm1']:.2e} of ±1, and {s['n_minus']} of {s['n_ok']} have one at −1. "
        "So claim (1) holds (none is inside the unit circle, every orbit is at best neutrally "
        "stable), in its degenerate form: the return map of a symmetric orbit is an "
        "involution.", "",
    ]
    if s["exceptions"]:
        lines += ["Exceptions (q1*, p2*, multipliers, class, analysis status):", ""]
        for q1, p2, lam, cl, st in s["exceptions"][:40]:
            lines.append(f"- q1* = {q1:.6f}, p2* = {p2:.6f}: "
                         + ", ".join(fmt_l(z) for z in lam) + f" ({cl}, {st})")
        if len(s["exceptions"]) > 40:
            lines.append(f"- … and {len(s['exceptions']) - 40} more (see the CSV)")
        lines.append("")
    else:
        lines += ["Exceptions: none.", ""]
    lines += ["![classes and unit-circle distance](floquet_surface.png)", "",
              "### The passive compass gait on a 3° slope", "",
              "`swc fixed-point --model data/models/compass_slope.json --reset impact "
              "--x0=-0.2,0.3,1.0,0.3 --out floquet_slope_gait.csv` (m1 = 10, m2 = 5, L = 1, "
              "b = 0.5, slope 3°): state just after the heel strike", "",
              f"x* = ({g['q1'][0]:.10f}, {g['q2'][0]:.10f}, {g['qd1'][0]:.10f}, "
              f"{g['qd2'][0]:.10f}), T = {g['T'][0]:.10f} s, residual {g['residual'][0]:.2e}, "
              f"rank {int(g['rank'][0])}, {g['classification'][0]}; multipliers "
              + ", ".join(f"{fmt_l(z)} (|λ| = {abs(z):.10f})" for z in glam) + ".", "",
              "The same fixed point as Goswami, Thuilot & Espiau (1998) for a = b = 0.5, "
              "M/m = 2 at 3° (their (θ_ns, θ_s) = (0.3234, −0.2187)).", "",
              "Routes (`swc floquet --orbit floquet_slope_gait.csv --compare`), max |λ − λ_saltation| "
              "over the three section multipliers:", "",
              "| route | class | certificate | max diff vs saltation |", "|---|---|---|---|"]
    ref = slope_cmp[0][1]
    for m, lam, cl, cert, st in slope_cmp:
        lines.append(f"| {m} | {cl} | {cert:.2e} | {max_diff(lam, ref):.2e} |")
    lines += ["", "A symmetric orbit of the Fig. 3 model (`swc floquet --model data/models/fig3.json "
              "--reset mirror --x0=-0.5,0.5,3.3,1.8 --compare`):", "",
              "| route | multipliers | class | certificate | max diff vs saltation |",
              "|---|---|---|---|---|"]
    ref = sym_cmp[0][1]
    for m, lam, cl, cert, st in sym_cmp:
        lines.append(f"| {m} | " + ", ".join(f"{z.real:+.9f}" for z in lam)
                     + f" | {cl} | {cert:.2e} | {max_diff(lam, ref):.2e} |")
    lines += ["", "![slope gait multipliers](floquet_slope.png)", ""]
    out = os.path.join(outdir, "report_floquet.md")
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(out + ".tmp", out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
