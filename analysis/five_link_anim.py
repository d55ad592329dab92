"""Fig. 7 of Hyon & Emura: the five-link robot as a stick figure, animated (GIF) and as a strip.

Usage:
  /usr/bin/python3 analysis/five_link_anim.py RUN [options]
RUN is a trajectory CSV (the contract of analysis/five_link_common.py) or a directory holding
one (`swc scenario NAME --out DIR`: traj.csv / *traj*.csv, events.csv / *events*.csv,
summary.json / *summary*.json). Options:
  --events CSV      the exchange events (default: beside the trajectory, see above); without them
                    the leg identity is tracked from the relabelling jumps of (q1, q2)
  --summary JSON    the run's summary (wall position and times, the model)
  --model JSON      a five_link model file (default: the summary's model, else
                    data/models/skipper.json); its geometry and masses place the stance foot
                    when the trajectory has no stance_x column (foot_x = x - com_x_relative(q))
  --gif PATH        write the animation (Pillow, loops forever)
  --strip PATH      write a strip of stick figures at regular intervals (Fig. 7)
  --fps F           GIF frames per second of playback (default 20)
  --playback S      simulated seconds per second of playback (default 1: real time)
  --t0 A --t1 B     the time window (default: the whole run)
  --legs both|right both legs (default), or only the right leg as in Fig. 7 ("right": the leg
                    standing at the first sample; its identity swaps at every exchange)
  --view W          width of the view that follows the robot [m] (default 5 r0)
  --dpi D           GIF resolution (default 80; the figure is 6 in wide)
  --strip-dt DT     interval between the strip's figures [s] (default: 12 figures per row)
  --strip-rows N    split the window into N rows, one after the other in time (default 1)
  --feet-out CSV    write the stance phases: phase,t_start,t_end,samples,foot_x,foot_x_spread,step
  --title TEXT      a title for the GIF and the strip
The GIF has floor((t1 - t0) fps / playback + 1e-9) + 1 frames, frame k showing the last sample at
or before t0 + k playback / fps (after an exchange: the post-exchange sample). The camera keeps
the centre of mass at the centre of the view. Drawn: the ground (slope from the model, ticks every
0.1 m), both legs (the thigh thick from the hip down to the split, the shank thin from the split to
the foot: the prismatic leg as two segments), the torso from the hip through its CoM, the hip, the
centre of mass and the thin line from the stance foot to it (not the paper's virtual pendulum:
Fig. 7 draws "the virtual pendulum between ZMP and CoG", and "ZMP is shifted from the supporting
point"; the point-foot model has no ZMP apart from the stance foot, so the line starts there), the
wall while it stands, a time stamp with the commanded and actual speed (xdot_d, xdot).
"""

import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import five_link_common as fl  # noqa: E402
import plot_common as pc  # noqa: E402
from plot_common import plt  # noqa: E402

RIGHT, LEFT = "#c0392b", "#2471a3"  # leg colours
TORSO = "0.25"


def pose_segments(run, i, legs):
    """Line data of sample i: a list of (name, [(x, y), ...], colour, width)."""
    p = run.params
    q = [run.q[j][i] for j in range(5)]
    pts = fl.body_points(p, (run.foot_x[i], run.foot_y[i]), *q)
    right_stance = bool(run.right_leg_is_stance()[i])
    stance_col, swing_col = (RIGHT, LEFT) if right_stance else (LEFT, RIGHT)
    out = []
    show_stance = legs == "both" or right_stance
    show_swing = legs == "both" or not right_stance
    if show_swing:
        out.append(("swing_shank", [pts["foot2"], pts["knee2"]], swing_col, 1.6))
        out.append(("swing_thigh", [pts["knee2"], pts["hip"]], swing_col, 4.0))
    if show_stance:
        out.append(("stance_shank", [pts["foot1"], pts["knee1"]], stance_col, 1.6))
        out.append(("stance_thigh", [pts["knee1"], pts["hip"]], stance_col, 4.0))
    out.append(("torso", [pts["hip"], pts["head"]], TORSO, 3.0))
    return out, pts


def ground_y(run, x):
    return -np.asarray(x, dtype=float) * math.tan(run.params.slope)


def frame_indices(run, t0, t1, fps, playback):
    n = int(math.floor((t1 - t0) * fps / playback + 1e-9)) + 1
    times = t0 + np.arange(n) * (playback / fps)
    idx = np.searchsorted(run.t, times, side="right") - 1
    return times, np.clip(idx, 0, len(run.t) - 1)


def fig_extent(run):
    p = run.params
    top = p.r0 * 1.05 + (2.0 * p.c if p.c > 0 else 0.5 * p.r0) + 0.1 * p.r0
    return -0.12 * p.r0, top


def speed_text(run, i, t, digits=2):
    parts = [f"t = {t:{digits + 4}.{digits}f} s"]
    if run.has("xdot_d"):
        parts.append(f"commanded {run.col('xdot_d')[i]:+.2f} m/s")
    if run.has("xdot"):
        parts.append(f"actual {run.col('xdot')[i]:+.2f} m/s")
    return "   ".join(parts)


def write_gif(run, path, t0, t1, fps, playback, legs, view, dpi, title):
    from PIL import Image

    times, idx = frame_indices(run, t0, t1, fps, playback)
    ylo, yhi = fig_extent(run)
    # the axes hold the view at equal scale; a band above it the time stamp (and the title)
    width_in = 6.0
    axes_h = width_in * (yhi - ylo) / view
    band = 0.45 if title else 0.25
    fig = plt.figure(figsize=(width_in, axes_h + band), dpi=dpi)
    ax = fig.add_axes((0.0, 0.0, 1.0, axes_h / (axes_h + band)))
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_ylim(ylo, yhi)
    if title:
        fig.text(0.5, 1.0 - 0.02 / (axes_h + band), title, ha="center", va="top", fontsize=9)
    ground, = ax.plot([], [], color="0.3", lw=1.2)
    ticks, = ax.plot([], [], color="0.55", lw=0.8)
    wall, = ax.plot([], [], color="0.1", lw=4, solid_capstyle="butt")
    pendulum, = ax.plot([], [], color="k", lw=0.7)
    lines = {}
    for name in ("swing_shank", "swing_thigh", "stance_shank", "stance_thigh", "torso"):
        lines[name], = ax.plot([], [], lw=1, solid_capstyle="round")
    knees, = ax.plot([], [], "o", ms=3, color="k", mfc="w", mew=0.8)
    hip, = ax.plot([], [], "o", ms=6, color="k")
    com, = ax.plot([], [], "o", ms=6, mfc="y", mec="k", mew=1.0)
    stamp = fig.text(0.01, (axes_h + 0.02) / (axes_h + band), "", va="bottom", fontsize=8,
                     family="monospace")
    wx, _, t_rem = run.wall()
    frames, palette = [], None
    digits = max(2, int(math.ceil(-math.log10(playback / fps) - 1e-9)))
    for tf, i in zip(times, idx):
        cx = float(run.com_x[i])
        xlo, xhi = cx - 0.5 * view, cx + 0.5 * view
        ax.set_xlim(xlo, xhi)
        ground.set_data([xlo, xhi], ground_y(run, [xlo, xhi]))
        tx = np.arange(math.ceil(xlo / 0.1), math.floor(xhi / 0.1) + 1) * 0.1
        ty = ground_y(run, tx)
        d = 0.04 * run.params.r0
        ticks.set_data(np.column_stack([tx, tx - d, np.full_like(tx, np.nan)]).ravel(),
                       np.column_stack([ty, ty - 2 * d, np.full_like(ty, np.nan)]).ravel())
        if wx is not None and (t_rem is None or tf < t_rem):
            wall.set_data([wx, wx], [float(ground_y(run, wx)), yhi])
        else:
            wall.set_data([], [])
        segs, pts = pose_segments(run, i, legs)
        shown = set()
        for name, xy, colour, width in segs:
            ln = lines[name]
            ln.set_data([a for a, _ in xy], [b for _, b in xy])
            ln.set_color(colour)
            ln.set_linewidth(width)
            shown.add(name)
        for name, ln in lines.items():
            if name not in shown:
                ln.set_data([], [])
        kx = [pts[k][0] for k in ("knee1", "knee2")
              if ("stance_thigh" in shown if k == "knee1" else "swing_thigh" in shown)]
        ky = [pts[k][1] for k in ("knee1", "knee2")
              if ("stance_thigh" in shown if k == "knee1" else "swing_thigh" in shown)]
        knees.set_data(kx, ky)
        hip.set_data([pts["hip"][0]], [pts["hip"][1]])
        com.set_data([run.com_x[i]], [run.com_y[i]])
        pendulum.set_data([run.foot_x[i], run.com_x[i]], [run.foot_y[i], run.com_y[i]])
        # the stamp changes from frame to frame (Pillow merges identical consecutive frames)
        stamp.set_text(speed_text(run, i, tf, digits))
        fig.canvas.draw()
        rgb = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[:, :, :3])
        if palette is None:
            palette = rgb.quantize(colors=64)
        frames.append(rgb.quantize(palette=palette))
    plt.close(fig)
    tmp = path + ".tmp.gif"
    frames[0].save(tmp, save_all=True, append_images=frames[1:], loop=0,
                   duration=max(int(round(1000.0 / fps)), 10), optimize=False)
    os.replace(tmp, path)
    print(f"wrote {path} ({len(frames)} frames at {fps:g} fps, {playback:g} s of motion per "
          f"second, t in [{t0:g}, {t1:g}] s)")
    return len(frames)


def write_strip(run, path, t0, t1, dt, rows, legs, title):
    ylo, yhi = fig_extent(run)
    edges = np.linspace(t0, t1, rows + 1)
    spans = []
    for r in range(rows):
        ts = np.arange(edges[r], edges[r + 1] + 1e-9 if r == rows - 1 else edges[r + 1] - 1e-12,
                       dt)
        idx = np.clip(np.searchsorted(run.t, ts, side="right") - 1, 0, len(run.t) - 1)
        xs = [x for i in idx for x in (run.foot_x[i], fl.body_points(
            run.params, (run.foot_x[i], run.foot_y[i]), *[run.q[j][i] for j in range(5)])
            ["foot2"][0], run.com_x[i])]
        pad = 0.6 * run.params.r0
        spans.append((ts, idx, min(xs) - pad, max(xs) + pad))
    width_m = max(s[3] - s[2] for s in spans)
    row_h = 2.4  # inches of axes height per row
    fig_w = min(max(row_h * width_m / (yhi - ylo) + 0.6, 5.0), 18.0)
    fig, axes = plt.subplots(rows, 1, figsize=(fig_w, row_h * rows + (0.5 if title else 0.2)),
                             squeeze=False)
    cmap = plt.get_cmap("viridis")
    for ax, (ts, idx, xlo, xhi) in zip(axes[:, 0], spans):
        xhi = xlo + width_m
        ax.set_aspect("equal")
        ax.set_xlim(xlo, xhi)
        ax.set_ylim(ylo, yhi)
        ax.plot([xlo, xhi], ground_y(run, [xlo, xhi]), color="0.3", lw=1.0)
        for k, (tf, i) in enumerate(zip(ts, idx)):
            shade = cmap(0.85 * k / max(len(ts) - 1, 1))
            segs, pts = pose_segments(run, i, legs)
            for name, xy, colour, width in segs:
                ax.plot([a for a, _ in xy], [b for _, b in xy], color=shade,
                        lw=0.55 * width, alpha=0.9, solid_capstyle="round")
            ax.plot([run.foot_x[i], run.com_x[i]], [run.foot_y[i], run.com_y[i]], color="k",
                    lw=0.5)
            ax.plot([run.com_x[i]], [run.com_y[i]], "o", ms=2.5, color="k")
        ax.set_yticks([])
        ax.set_xlabel("x [m]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.set_title(f"t = {ts[0]:.2f} ... {ts[-1]:.2f} s, every {dt:.3g} s (dark: early, light: "
                     f"late); thin black: stance foot to CoM", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    pc.savefig(fig, path)


def write_feet(run, path):
    rows = run.foot_table()
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        f.write(f"# five_link_anim.py: stance phases of {run.traj.path}; foot from "
                f"{run.foot_source}; model {run.params_source}\n")
        w = csv.writer(f)
        w.writerow(["phase", "t_start", "t_end", "samples", "foot_x", "foot_x_spread", "step"])
        prev = None
        for k, ta, tb, n, fx, spread in rows:
            w.writerow([k, repr(ta), repr(tb), n, repr(fx), repr(spread),
                        repr(fx - prev) if prev is not None else ""])
            prev = fx
    os.replace(tmp, path)
    print(f"wrote {path} ({len(rows)} stance phases)")


def parse(argv):
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--events")
    ap.add_argument("--summary")
    ap.add_argument("--model")
    ap.add_argument("--gif")
    ap.add_argument("--strip")
    ap.add_argument("--fps", type=float, default=20.0)
    ap.add_argument("--playback", type=float, default=1.0)
    ap.add_argument("--t0", type=float)
    ap.add_argument("--t1", type=float)
    ap.add_argument("--legs", choices=["both", "right"], default="both")
    ap.add_argument("--view", type=float)
    ap.add_argument("--dpi", type=float, default=80.0)
    ap.add_argument("--strip-dt", type=float)
    ap.add_argument("--strip-rows", type=int, default=1)
    ap.add_argument("--feet-out")
    ap.add_argument("--title", default="")
    a = ap.parse_args(argv)
    if not (a.gif or a.strip or a.feet_out):
        ap.error("nothing to do: give --gif, --strip and/or --feet-out")
    for name in ("fps", "playback", "dpi"):
        if not getattr(a, name) > 0:
            ap.error(f"--{name} must be > 0, got {getattr(a, name)}")
    if a.strip_rows < 1:
        ap.error(f"--strip-rows must be >= 1, got {a.strip_rows}")
    if a.strip_dt is not None and not a.strip_dt > 0:
        ap.error(f"--strip-dt must be > 0, got {a.strip_dt}")
    return a


def main(argv):
    a = parse(argv[1:])
    traj, events, summary = fl.resolve_run(a.run, a.events, a.summary)
    run = fl.Run(traj, events, summary, a.model)
    t0 = float(run.t[0]) if a.t0 is None else a.t0
    t1 = float(run.t[-1]) if a.t1 is None else a.t1
    if not t1 > t0:
        pc.fail(f"empty time window [{t0}, {t1}]")
    view = a.view if a.view else 5.0 * run.params.r0
    print(f"{traj}: {len(run.t)} samples, {int(run.seg[-1])} exchanges "
          f"({'events file' if events else 'jumps of q1, q2'}), stance foot from "
          f"{run.foot_source}, model {run.params_source}")
    if a.feet_out:
        write_feet(run, a.feet_out)
    if a.gif:
        write_gif(run, a.gif, t0, t1, a.fps, a.playback, a.legs, view, a.dpi, a.title)
    if a.strip:
        dt = a.strip_dt if a.strip_dt else (t1 - t0) / (12.0 * a.strip_rows)
        write_strip(run, a.strip, t0, t1, dt, a.strip_rows, a.legs, a.title)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
