#!/usr/bin/env python3
"""Test of analysis/five_link_anim.py and analysis/speed.py on a synthetic five-link trajectory.

The trajectory is a kinematic SWC-like gait written here from the geometry of
docs/five-link-model.md §1, body by body (not through the analysis scripts' closed-form CoM):
the stance leg at r0 (q3 = r0), the swing leg retracted in mid-swing and at r0 at both ends of
the step (q4 = r0 - 0.03 sin^2(pi s), s the phase of the step), q2 = -q1, the torso swaying about a
constant lean, q1 sweeping -qbar .. qbar at a constant rate in each step, and a leg exchange at
q1 = qbar that relabels (q1, q2, q3, q4) -> (q2, q1, q4, q3). The swing foot then lands at
p_h - r0 e(-qbar), so the stance foot advances by exactly 2 r0 sin(qbar) per exchange. The
trajectory holds the pre- and post-exchange samples at the same time, as swc writes them.

Checks:
  (1) the stance foot reconstructed from the CoM (foot_x = x - com_x_relative(q)) stays put within
      each stance phase and advances by 2 r0 sin(qbar) per exchange, to 1e-9, with the leg
      identity tracked from the events file and, without it, from the jumps of (q1, q2); the
      phases start at the exchange times, also with one sample per exchange (the post-exchange
      one, the event time strictly between two samples, the events labelled by guard, with a
      terminal event and swc's five-link column names); with a stance_x column the scripts use
      it (exact even under a wrong model file), and without it the same wrong model breaks the
      reconstruction (so the check can fail);
  (2) the GIFs have floor(T fps / playback) + 1 frames (Pillow), both legs and right leg only; the
      strip is written;
  (3) speed.py's study writes the Fig. 8 and Fig. 10 series, the family and the convergence plots
      and the report fragment; the fragment links the GIFs that exist and no others, and its
      convergence table has the fractions counted here from the synthetic outcomes.

  (4) with --swc: the closed-form CoM height of the analysis scripts against swc's five-link model
      (the energy at rest), to 1e-12.

Usage: five_link_plots_test.py [--part=anim|speed|com|all] [--swc=PATH] [WORKDIR]
  (--part: the animation checks (1, 2), the speed.py checks (3), the check against swc (4, needs
  --swc), or all (default; (4) only with --swc); WORKDIR: kept for inspection; default: a fresh
  temporary directory, removed after)
"""

import csv
import importlib
import json
import math
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "analysis"))

QBAR = 0.25     # rad
T_STEP = 0.5    # s per step
N_STEPS = 6     # stance phases
DT = 0.01       # sample interval [s]
Q5 = 0.12       # mean torso lean [rad]; q5 = Q5 + 0.05 sin(2 pi t / 1.3 s)
RETRACT = 0.03  # swing-leg retraction at mid-swing [m]: q4 = r0 - RETRACT sin^2(pi s)
FOOT0 = 0.3     # first stance foot [m]

failures = []


def check(cond, what):
    if cond:
        print(f"ok   {what}")
    else:
        print(f"FAIL {what}")
        failures.append(what)


def load_model():
    with open(os.path.join(ROOT, "data", "models", "skipper.json")) as f:
        return json.load(f)


def com_body_by_body(P, foot, q1, q2, q3, q4, q5):
    """CoM from the six bodies' positions (docs/five-link-model.md §1)."""
    def e(a):
        return (math.sin(a), math.cos(a))

    def add(p, s, v):
        return (p[0] + s * v[0], p[1] + s * v[1])

    hip = add(foot, q3, e(q1))
    swing = add(hip, -q4, e(q2))
    bodies = [(P["m_h"], hip), (P["m_t"], add(hip, P["c"], e(q5))),
              (P["m_u"], add(hip, -P["b_u"], e(q1))), (P["m_u"], add(hip, -P["b_u"], e(q2))),
              (P["m_l"], add(foot, P["d_l"], e(q1))), (P["m_l"], add(swing, P["d_l"], e(q2)))]
    m = sum(b[0] for b in bodies)
    return (sum(b[0] * b[1][0] for b in bodies) / m, sum(b[0] * b[1][1] for b in bodies) / m)


def gait(P):
    """Rows of the synthetic trajectory and its events."""
    r0 = P["r0"]
    step = 2.0 * r0 * math.sin(QBAR)
    w = 2.0 * QBAR / T_STEP
    n_per = int(round(T_STEP / DT))
    mtot = P["m_h"] + P["m_t"] + 2 * P["m_u"] + 2 * P["m_l"]
    rows, events = [], []
    for k in range(N_STEPS):
        foot = (FOOT0 + k * step, 0.0)
        for j in range(n_per + 1):
            t = k * T_STEP + j * DT
            s = j / n_per  # phase of the step, 0 .. 1
            q1 = -QBAR + w * (j * DT)
            q2 = -q1
            q4 = r0 - RETRACT * math.sin(math.pi * s) ** 2  # r0 at both ends of the swing
            q5 = Q5 + 0.05 * math.sin(2 * math.pi * t / 1.3)

            def com_x(dt):
                ss = s + dt / T_STEP
                return com_body_by_body(P, foot, q1 + w * dt, q2 - w * dt, r0,
                                        r0 - RETRACT * math.sin(math.pi * ss) ** 2,
                                        Q5 + 0.05 * math.sin(2 * math.pi * (t + dt) / 1.3))[0]

            x = com_x(0.0)
            xdot = (com_x(1e-6) - com_x(-1e-6)) / 2e-6
            rows.append({"t": t, "x": x, "xdot": xdot, "xdot_d": 0.5 if t < 1.5 else -0.5,
                         "q1": q1, "q2": q2, "q3": r0, "q4": q4, "q5": q5, "qd1": w, "qd2": -w,
                         "qd3": 0.0, "qd4": 0.0, "qd5": 0.0, "q5d": Q5,
                         "rho1": 5 * math.sin(3 * t), "rho2": -2.0, "tau1": math.cos(t),
                         "tau2": -math.cos(t), "E": 20.0 - 0.1 * k, "fn": mtot * P["g"],
                         "ft": 0.2 * mtot * P["g"] * math.sin(2 * math.pi * j / n_per),
                         "stance_x": foot[0]})
            if j == n_per and k < N_STEPS - 1:
                events.append({"t": t, "kind": "exchange", "step_length": step,
                               "mean_speed": step / T_STEP, "E_before": 20.0 - 0.1 * k,
                               "E_after": 20.0 - 0.1 * (k + 1)})
    return rows, events, step


def write_csv(path, rows, columns):
    with open(path, "w", newline="") as f:
        f.write("# synthetic five-link gait (tests/analysis/five_link_plots_test.py)\n")
        f.write(f"# qbar={QBAR} step_time={T_STEP}\n")
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([repr(r[c]) if isinstance(r[c], float) else r[c] for c in columns])


def read_feet(path):
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return list(csv.DictReader(lines))


def check_feet(path, step, label, expect_exact=True):
    feet = read_feet(path)
    check(len(feet) == N_STEPS, f"{label}: {N_STEPS} stance phases (got {len(feet)})")
    if len(feet) != N_STEPS:
        return
    steps = [float(r["step"]) for r in feet[1:]]
    spreads = [float(r["foot_x_spread"]) for r in feet]
    starts = [float(r["t_start"]) for r in feet]
    worst_step = max(abs(s - step) for s in steps)
    worst_spread = max(spreads)
    worst_foot = max(abs(float(r["foot_x"]) - (FOOT0 + k * step)) for k, r in enumerate(feet))
    if expect_exact:
        check(worst_step <= 1e-9, f"{label}: foot advances by 2 r0 sin(qbar) = {step:.12f} m per "
              f"exchange (worst error {worst_step:.2e})")
        check(worst_spread <= 1e-9, f"{label}: foot still within each phase (worst spread "
              f"{worst_spread:.2e})")
        check(worst_foot <= 1e-9, f"{label}: absolute foot positions (worst {worst_foot:.2e})")
        check(all(abs(s - k * T_STEP) < 1e-12 for k, s in enumerate(starts)),
              f"{label}: phases start at the exchanges")
    else:
        check(worst_spread > 1e-6 or worst_step > 1e-6,
              f"{label}: a wrong model breaks the reconstruction (spread {worst_spread:.2e}, "
              f"step error {worst_step:.2e})")


def gif_frames(path):
    from PIL import Image
    with Image.open(path) as im:
        return im.n_frames


def run_main(module, argv):
    mod = importlib.import_module(module)
    rc = mod.main([module + ".py"] + argv)
    check(rc == 0, f"{module} {' '.join(os.path.basename(a) for a in argv[:2])}... exits 0")


def exists(path):
    check(os.path.isfile(path) and os.path.getsize(path) > 0, f"wrote {os.path.basename(path)}")


# States at rest (qd = 0) for the check against swc: swing foot above the ground, legs near r0.
REST_STATES = [(0.12, -0.08, 0.4, 0.37, 0.05), (-0.2, 0.3, 0.4, 0.36, -0.3),
               (0.3, 0.1, 0.4, 0.35, 0.6), (0.05, -0.25, 0.38, 0.33, -0.4)]


def check_com_against_swc(work, swc):
    """(4) The analysis' closed-form CoM height against swc's rigid-body tree: at rest the energy
    of the first trajectory row is E = V_g + V_s = g m com_y(q) + k_l/2 ((q3-r0)^2 + (q4-r0)^2)
    (docs/five-link-model.md §2); com_y from five_link_common.com_relative, E from `swc simulate`
    (multibody CRBA/RNEA, lib/include/swc/models/five_link.h). Its x uses the same coefficients."""
    import subprocess

    import five_link_common as fl
    import plot_common as pc
    model = os.path.join(ROOT, "data", "models", "skipper.json")
    p, _ = fl.load_params(model)
    for k, q in enumerate(REST_STATES):
        x0 = ",".join(repr(v) for v in q) + ",0,0,0,0,0"
        out = os.path.join(work, f"rest{k}")
        cmd = [swc, "simulate", "--model", model, "--controller", "none", "--x0", x0,
               "--tmax", "0.001", "--out", out + "_traj.csv", "--events-out", out + "_ev.csv",
               "--summary-out", out + "_summary.json"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        check(r.returncode == 0,
              f"swc simulate at rest {x0}: exit {r.returncode} {r.stderr.strip()}")
        if r.returncode != 0:
            continue
        tab = pc.read_csv(out + "_traj.csv")
        E = float(tab["E"][0])
        _, cy = fl.com_relative(p, *q)
        Vs = 0.5 * p.k_l * ((q[2] - p.r0) ** 2 + (q[3] - p.r0) ** 2)
        ref = p.g * p.total_mass * cy + Vs
        check(abs(E - ref) <= 1e-12 * max(abs(ref), 1.0),
              f"E at rest {E!r} J = g m com_y + V_s {ref!r} J (difference {E - ref:.2e})")


def main(argv):
    args = argv[1:]
    part = "all"
    swc = None
    while args and args[0].startswith("--"):
        opt = args.pop(0)
        if opt.startswith("--part="):
            part = opt.split("=", 1)[1]
        elif opt.startswith("--swc="):
            swc = opt.split("=", 1)[1]
        else:
            print(f"unknown option {opt}")
            return 2
    if part not in ("anim", "speed", "com", "all"):
        print(f"unknown --part={part}: expected anim, speed, com or all")
        return 2
    if part == "com" and not swc:
        print("--part=com needs --swc=PATH (the swc executable)")
        return 2
    work = args[0] if args else tempfile.mkdtemp(prefix="swc_plots_")
    keep = bool(args)
    os.makedirs(work, exist_ok=True)
    P = load_model()
    rows, events, step = gait(P)
    cols = ["t", "x", "xdot", "xdot_d", "q1", "q2", "q3", "q4", "q5", "qd1", "qd2", "qd3", "qd4",
            "qd5", "q5d", "rho1", "rho2", "tau1", "tau2", "E", "fn", "ft"]
    ev_cols = ["t", "kind", "step_length", "mean_speed", "E_before", "E_after"]
    dirs = {name: os.path.join(work, name)
            for name in ("events", "jumps", "stance", "plain", "nodup_events", "nodup_jumps")}
    for d in dirs.values():
        os.makedirs(d, exist_ok=True)
    write_csv(os.path.join(dirs["events"], "traj.csv"), rows, cols)
    write_csv(os.path.join(dirs["events"], "events.csv"), events, ev_cols)
    write_csv(os.path.join(dirs["jumps"], "traj.csv"), rows, cols)
    write_csv(os.path.join(dirs["stance"], "traj.csv"), rows, cols + ["stance_x"])
    write_csv(os.path.join(dirs["plain"], "traj.csv"), rows, cols)
    # without the pre-exchange samples: the exchanges fall between samples
    exchange_t = {e["t"] for e in events}
    seen, single = set(), []
    for r in rows:
        if r["t"] in exchange_t and r["t"] not in seen:
            seen.add(r["t"])  # the first of the pair is the pre-exchange sample: drop it
            continue
        single.append(r)
    write_csv(os.path.join(dirs["nodup_events"], "traj.csv"), single, cols)
    # and the event times 0.4 DT before the post-exchange sample, strictly between two samples
    # (and with the column names of swc's five-link runs: guard, mean_step_speed, E_minus, E_plus)
    shifted = [{"t": e["t"] - 0.4 * DT, "guard": "exchange+", "step_length": e["step_length"],
                "mean_step_speed": e["mean_speed"], "E_minus": e["E_before"],
                "E_plus": e["E_after"]} for e in events]
    shifted.append({"t": T_STEP * N_STEPS - 0.5 * DT, "guard": "fall", "step_length": math.nan,
                    "mean_step_speed": math.nan, "E_minus": 1.0, "E_plus": 1.0})
    write_csv(os.path.join(dirs["nodup_events"], "events.csv"), shifted,
              ["t", "guard", "step_length", "mean_step_speed", "E_minus", "E_plus"])
    write_csv(os.path.join(dirs["nodup_jumps"], "traj.csv"), single, cols)
    wrong = dict(P, m_t=1.0, c=0.35)
    wrong_model = os.path.join(work, "wrong_model.json")
    with open(wrong_model, "w") as f:
        json.dump(wrong, f)
    summary = {"termination": "reached_t_end", "wall": {"x": 1.6, "t_remove": 2.2},
               "wall_impact_t": 1.7, "mu": 0.7}
    with open(os.path.join(dirs["events"], "summary.json"), "w") as f:
        json.dump(summary, f)

    if part in ("anim", "all"):
        check_anim(work, dirs, wrong_model, step)
    if part in ("speed", "all"):
        check_speed(work, dirs)
    if part == "com" or (part == "all" and swc):
        check_com_against_swc(work, swc)
    if not keep:
        shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


def check_anim(work, dirs, wrong_model, step):
    T = N_STEPS * T_STEP
    # 1. the stance foot by the two leg-identity routes, the stance_x column, a wrong model
    anim = "five_link_anim"
    run_main(anim, [dirs["events"], "--feet-out", os.path.join(work, "feet_events.csv"),
                    "--gif", os.path.join(work, "both.gif"), "--fps", "10", "--dpi", "50",
                    "--strip", os.path.join(work, "strip.png"), "--strip-dt", "0.25"])
    check_feet(os.path.join(work, "feet_events.csv"), step, "events route")
    run_main(anim, [dirs["jumps"], "--feet-out", os.path.join(work, "feet_jumps.csv"),
                    "--gif", os.path.join(work, "right.gif"), "--fps", "5", "--legs", "right",
                    "--dpi", "50",
                    "--playback", "0.5", "--t1", "2.0"])
    check_feet(os.path.join(work, "feet_jumps.csv"), step, "jump route (no events file)")
    run_main(anim, [dirs["stance"], "--model", wrong_model, "--feet-out",
                    os.path.join(work, "feet_stance.csv")])
    check_feet(os.path.join(work, "feet_stance.csv"), step, "stance_x column, wrong model")
    run_main(anim, [dirs["plain"], "--model", wrong_model, "--feet-out",
                    os.path.join(work, "feet_wrong.csv")])
    check_feet(os.path.join(work, "feet_wrong.csv"), step, "negative control", expect_exact=False)
    for name in ("nodup_events", "nodup_jumps"):
        feet = os.path.join(work, f"feet_{name}.csv")
        run_main(anim, [dirs[name], "--feet-out", feet])
        check_feet(feet, step, f"one sample per exchange ({name})")
    # 2. frame counts
    n_both = gif_frames(os.path.join(work, "both.gif"))
    check(n_both == int(math.floor(T * 10 + 1e-9)) + 1, f"both.gif: {n_both} frames, expected "
          f"{int(T * 10) + 1}")
    n_right = gif_frames(os.path.join(work, "right.gif"))
    check(n_right == int(math.floor(2.0 * 5 / 0.5 + 1e-9)) + 1,
          f"right.gif: {n_right} frames, expected {int(2.0 * 5 / 0.5) + 1}")
    exists(os.path.join(work, "strip.png"))


def check_speed(work, dirs):
    # 3. speed.py: the series (Figs. 8, 10), the family and the convergence plots, through the
    #    study (which runs the same functions as the series/family/convergence subcommands)
    family = os.path.join(work, "family.csv")
    with open(family, "w") as f:
        f.write("# synthetic family\nxdot_d,q5_mean,max_abs_multiplier,min_fn,max_ft_over_fn\n")
        for i in range(12):
            v = 0.1 * (i + 1)
            f.write(f"{v},{0.05 + 0.2 * v},{0.3 + 0.05 * i},{60 - 50 * v * v},{0.2 + 0.3 * v}\n")
    conv = os.path.join(work, "conv.csv")
    with open(conv, "w") as f:
        f.write("# synthetic convergence\nlaw,outcome,settling_time\n")
        for i in range(60):
            law = ("torso", "leg", "both")[i % 3]
            outcome = ("reached", "reached", "fell", "lift-off", "slip",
                       "not_reached")[(i // 3) % 6]
            st = f"{1.0 + 0.1 * i}" if outcome == "reached" else ""
            f.write(f"{law},{outcome},{st}\n")
    study = os.path.join(work, "study")
    for name in ("fig7a", "fig7b", "fig9"):
        shutil.copytree(dirs["events"], os.path.join(study, f"speed_{name}"))
    shutil.copy(family, os.path.join(study, "speed_family.csv"))
    shutil.copy(conv, os.path.join(study, "speed_convergence.csv"))
    with open(os.path.join(study, "fig7a.gif"), "wb") as f:
        f.write(b"GIF89a")  # the study only links the GIFs that exist
    run_main("speed", ["study", study])
    for png in ("speed_fig7a_series.png", "fig8_series.png", "fig10_wall.png", "speed_family.png",
                "speed_convergence.png", "report_speed.md"):
        exists(os.path.join(study, png))
    with open(os.path.join(study, "report_speed.md")) as f:
        report = f.read()
    check("![fig7a animation](fig7a.gif)" in report, "the report links the GIF that exists")
    check("fig7b.gif" not in report, "the report links no GIF that does not exist")
    # 60 starts, outcome (i // 3) % 6: per law 20 starts, reached for (i // 3) % 6 in {0, 1}
    for law, offset in (("torso", 0), ("leg", 1), ("both", 2)):
        idx = [i for i in range(60) if i % 3 == offset]
        reached = sum(1 for i in idx if (i // 3) % 6 in (0, 1))
        row = f"| {law} | {len(idx)} | {100.0 * reached / len(idx):.1f} % |"
        check(row in report, f"convergence row for {law}: {row}")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
