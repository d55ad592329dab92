"""The five-link robot's geometry and the trajectory bookkeeping shared by five_link_anim.py and
speed.py (the trajectory/event CSV contract).

Geometry (docs/five-link-model.md §1, lib/include/swc/models/five_link.h): every angle from the
upward vertical, positive towards +x; e(a) = (sin a, cos a); with the stance foot at F,
  hip        p_h  = F + q3 e(q1)               (point mass m_h)
  swing foot p_sw = p_h - q4 e(q2)
  torso CoM  p_t  = p_h + c e(q5)              (m_t)
  thighs     p_h - b_u e(q1), p_h - b_u e(q2)  (m_u each; the hip-fixed upper part of each leg)
  shanks     F + d_l e(q1),   p_sw + d_l e(q2) (m_l each; the sliding lower part, with the foot)
so the centre of mass relative to the stance foot is, with m = m_h + m_t + 2 m_u + 2 m_l,
  m (com - F) = [(m_h + m_t + 2 m_u + m_l) q3 - m_u b_u + m_l d_l] e(q1)
              + [m_l d_l - m_u b_u - m_l q4] e(q2) + m_t c e(q5)
(the coefficients of the gravity potential V_g of docs/five-link-model.md §2, with sin for x).
The ground is the line through the world origin descending by `slope` in +x:
y = -x tan(slope).

Trajectory CSV: '#' comment lines, then a header with at least
  t,x,xdot,xdot_d,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,q5d,rho1,rho2,tau1,tau2,E,fn,ft
x, xdot: the CoM's absolute horizontal position and velocity. Optional columns stance_x (and
stance_y): the stance foot's absolute position; without stance_x the foot is reconstructed as
x - com_x_relative(q), without stance_y it is put on the ground line. A leg exchange relabels
(q1, q2, q3, q4) -> (q2, q1, q4, q3); the trajectory may hold the pre- and the post-exchange
sample at the same t.
Events CSV: one row per exchange with at least t, step_length, mean_speed, E_before, E_after
(also read under the names mean_step_speed, E_minus, E_plus; an optional `kind` or `guard` column: rows whose label does not name an exchange, touchdown or
heel strike are other events, e.g. the wall's).
"""

import glob
import json
import math
import os

import numpy as np

import plot_common as pc

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_MODEL = os.path.join(ROOT, "data", "models", "skipper.json")

# docs/five-link-model.md §6
DEFAULT_PARAMS = {"r0": 0.4, "m_h": 1.0, "m_t": 3.0, "c": 0.2, "I_t": 0.04, "m_u": 0.8,
                  "b_u": 0.1, "I_u": 0.004, "m_l": 0.4, "d_l": 0.15, "I_l": 0.002, "k_l": 2000.0,
                  "c_l": 0.0, "mu": 0.7, "g": 9.81, "slope": 0.0}

TRAJ_COLUMNS = ["t", "x", "xdot", "xdot_d", "q1", "q2", "q3", "q4", "q5", "qd1", "qd2", "qd3",
                "qd4", "qd5", "q5d", "rho1", "rho2", "tau1", "tau2", "E", "fn", "ft"]
EVENT_COLUMNS = ["t", "step_length", "mean_speed", "E_before", "E_after"]


class Params(dict):
    """The robot's parameters by name (attribute access too)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError as e:
            raise AttributeError(name) from e

    @property
    def total_mass(self):
        return self.m_h + self.m_t + 2.0 * self.m_u + 2.0 * self.m_l


def load_params(model_path=None, summary=None, comments=()):
    """Parameters from a model file (kind five_link), else from a summary's "model" object if it
    carries them, else from a '# model: {...}' comment line of the trajectory (as swc simulate
    writes it), else from data/models/skipper.json. Returns (Params, where they came from)."""
    source, values = None, None
    if model_path:
        if not os.path.isfile(model_path):
            pc.fail(f"{model_path}: no such model file")
        with open(model_path) as f:
            values = json.load(f)
        if values.get("kind", "five_link") != "five_link":
            pc.fail(f"{model_path}: kind '{values.get('kind')}', expected five_link")
        source = model_path
    elif summary is not None:
        m = pc.find_key(summary, "model")
        if isinstance(m, dict) and all(k in m for k in ("r0", "m_t", "c")):
            values, source = m, "the summary's model"
        elif isinstance(m, str) and os.path.isfile(os.path.join(ROOT, m)):
            with open(os.path.join(ROOT, m)) as f:
                values, source = json.load(f), os.path.join(ROOT, m)
    if values is None:
        for line in comments:
            if line.startswith("model:"):
                try:
                    m = json.loads(line[len("model:"):].strip())
                except ValueError:
                    continue
                if isinstance(m, dict) and m.get("kind", "five_link") == "five_link":
                    values, source = m, "the trajectory's '# model:' line"
                    break
    if values is None:
        with open(DEFAULT_MODEL) as f:
            values, source = json.load(f), DEFAULT_MODEL
    p = Params(DEFAULT_PARAMS)
    for k in DEFAULT_PARAMS:
        if k in values and isinstance(values[k], (int, float)):
            p[k] = float(values[k])
    return p, source


def e(a):
    return np.sin(a), np.cos(a)


def com_relative(p, q1, q2, q3, q4, q5):
    """The centre of mass relative to the stance foot, (x, y) [m] (module docstring)."""
    a1 = (p.m_h + p.m_t + 2.0 * p.m_u + p.m_l) * q3 - p.m_u * p.b_u + p.m_l * p.d_l
    a2 = p.m_l * p.d_l - p.m_u * p.b_u - p.m_l * q4
    a5 = p.m_t * p.c
    m = p.total_mass
    return ((a1 * np.sin(q1) + a2 * np.sin(q2) + a5 * np.sin(q5)) / m,
            (a1 * np.cos(q1) + a2 * np.cos(q2) + a5 * np.cos(q5)) / m)


def body_points(p, foot, q1, q2, q3, q4, q5):
    """Points of the stick figure for one sample, stance foot at `foot` = (x, y): a dict of (x, y)
    with keys foot1 (stance foot), knee1 (the thigh/shank split of the stance leg: the thigh's
    lower end, hip - thigh length along the leg), hip, knee2, foot2 (swing foot), torso (CoM),
    head (the torso's end, 2 c from the hip, or r0/2 if c = 0)."""
    fx, fy = foot
    s1, c1 = e(q1)
    s2, c2 = e(q2)
    s5, c5 = e(q5)
    hip = (fx + q3 * s1, fy + q3 * c1)
    foot2 = (hip[0] - q4 * s2, hip[1] - q4 * c2)
    thigh = thigh_length(p)
    knee1 = (hip[0] - thigh * s1, hip[1] - thigh * c1)
    knee2 = (hip[0] - thigh * s2, hip[1] - thigh * c2)
    torso_len = 2.0 * p.c if p.c > 0 else 0.5 * p.r0
    return {"foot1": (fx, fy), "knee1": knee1, "hip": hip, "knee2": knee2, "foot2": foot2,
            "torso": (hip[0] + p.c * s5, hip[1] + p.c * c5),
            "head": (hip[0] + torso_len * s5, hip[1] + torso_len * c5)}


def thigh_length(p):
    """Drawn length of the hip-fixed thigh segment: twice its CoM distance b_u, at most 0.6 r0
    (the model has no thigh length; this only places the visible split of the prismatic leg)."""
    return min(max(2.0 * p.b_u, 0.3 * p.r0), 0.6 * p.r0)


# Events columns by their contract name, with the names swc's speed-controlled five-link runs
# write (registry/five_link_swc_run.h) as aliases.
EVENT_ALIASES = {"mean_speed": ("mean_speed", "mean_step_speed"),
                 "E_before": ("E_before", "E_minus"), "E_after": ("E_after", "E_plus")}


def event_column_name(events, name):
    """The column of `events` holding the contract column `name` (or one of its aliases), or
    None."""
    for n in EVENT_ALIASES.get(name, (name,)):
        if n in events:
            return n
    return None


def event_label_column(events):
    """The events' column that names each event: kind, else guard (swc simulate's five-link
    events), else None (then every row is an exchange)."""
    for name in ("kind", "guard"):
        if name in events:
            return name
    return None


def is_exchange(label):
    """Whether an event label names a leg exchange (exchange, touchdown, heel strike)."""
    s = str(label)
    return ("exchange" in s) or ("touchdown" in s) or ("strike" in s)


class Run:
    """One simulation: trajectory, events (optional), summary (optional), the robot's parameters,
    and derived per-sample quantities: seg (exchange count), foot_x, foot_y (stance foot)."""

    def __init__(self, traj_path, events_path=None, summary_path=None, model_path=None):
        self.traj = pc.read_csv(traj_path)
        missing = [c for c in ("t", "x", "q1", "q2", "q3", "q4", "q5") if c not in self.traj]
        if missing:
            pc.fail(f"{traj_path}: missing column(s) {', '.join(missing)}")
        if len(self.traj) == 0:
            pc.fail(f"{traj_path}: no data rows")
        self.events = pc.read_csv(events_path) if events_path else None
        if self.events is not None and len(self.events) and "t" not in self.events:
            pc.fail(f"{events_path}: no column 't'")
        self.summary = pc.read_json(summary_path) if summary_path else None
        self.params, self.params_source = load_params(model_path, self.summary,
                                                      self.traj.comments)
        self.t = self.traj["t"]
        self.q = [self.traj[f"q{i}"] for i in range(1, 6)]
        self.exchange_t, self.other_events = self._split_events()
        self.seg = self._segments()
        self.foot_x, self.foot_y, self.foot_source = self._stance_foot()
        cx, cy = com_relative(self.params, *self.q)
        self.com_x = self.traj["x"] if "x" in self.traj else self.foot_x + cx
        self.com_y = self.foot_y + cy

    def col(self, name, default=None):
        if name in self.traj:
            return self.traj[name]
        if default is None:
            pc.fail(f"{self.traj.path}: no column '{name}'")
        return np.full(len(self.t), float(default))

    def has(self, name):
        return name in self.traj

    def _split_events(self):
        ev = self.events
        if ev is None or len(ev) == 0:
            return np.array([], dtype=float), []
        times = np.asarray(ev["t"], dtype=float)
        label = event_label_column(ev)
        if label is None:
            return np.sort(times), []
        kinds = [str(k) for k in ev[label]]
        is_ex = np.array([is_exchange(k) for k in kinds], dtype=bool)
        others = [(float(t), k) for t, k, x in zip(times, kinds, is_ex) if not x]
        return np.sort(times[is_ex]), others

    def _segments(self):
        """seg[i]: the number of exchanges before sample i. From the events' times when there
        are events (the jump is put where |q1| changes most within a sample of each event time),
        else from the jumps of the relabelling (q1, q2) -> (q2, q1) in the samples."""
        t, q1, q2 = self.t, self.q[0], self.q[1]
        n = len(t)
        dq1 = np.abs(np.diff(q1))
        boundaries = []  # index b: samples b+1.. are after the exchange
        if self.events is not None and len(self.exchange_t):
            dts = np.diff(t)
            h = float(np.median(dts[dts > 0])) if np.any(dts > 0) else 0.0
            for te in self.exchange_t:
                lo = max(int(np.searchsorted(t, te - 0.5 * h - 1e-12, side="left")) - 1, 0)
                hi = min(int(np.searchsorted(t, te + 0.5 * h + 1e-12, side="right")), n - 1)
                if hi <= lo:
                    # the event lies past the last sample (the run ended on it) or before the first
                    if te >= t[-1]:
                        continue
                    hi = lo + 1
                b = lo + int(np.argmax(dq1[lo:hi])) if hi > lo else lo
                swapped = (abs(q1[b + 1] - q2[b]) + abs(q2[b + 1] - q1[b])
                           <= abs(q1[b + 1] - q1[b]) + abs(q2[b + 1] - q2[b]))
                if b + 1 == n - 1 and not swapped:
                    continue  # the run ended on the event: no post-exchange sample
                if b not in boundaries:
                    boundaries.append(b)
        else:
            if n > 1:
                typical = float(np.median(dq1)) if len(dq1) else 0.0
                swap = np.abs(q1[1:] - q2[:-1]) + np.abs(q2[1:] - q1[:-1])
                keep = np.abs(q1[1:] - q1[:-1]) + np.abs(q2[1:] - q2[:-1])
                big = dq1 > max(10.0 * typical, 1e-3)
                boundaries = list(np.flatnonzero(big & (swap < 0.25 * keep)))
        seg = np.zeros(n, dtype=int)
        for b in sorted(boundaries):
            seg[b + 1:] += 1
        return seg

    def _stance_foot(self):
        p = self.params
        if "stance_x" in self.traj:
            fx = np.asarray(self.traj["stance_x"], dtype=float)
            src = "the stance_x column"
        else:
            cx, _ = com_relative(p, *self.q)
            fx = self.traj["x"] - cx
            src = "x - com_x_relative(q) (model geometry)"
        if "stance_y" in self.traj:
            fy = np.asarray(self.traj["stance_y"], dtype=float)
        else:
            fy = -fx * math.tan(p.slope)
        return fx, fy, src

    def foot_table(self):
        """Per stance phase k: (k, t_start, t_end, samples, median foot_x, foot_x spread)."""
        rows = []
        for k in np.unique(self.seg):
            m = self.seg == k
            fx = self.foot_x[m]
            rows.append((int(k), float(self.t[m][0]), float(self.t[m][-1]), int(m.sum()),
                         float(np.median(fx)), float(np.ptp(fx))))
        return rows

    def right_leg_is_stance(self):
        """Per sample: True where the 'right' leg (the stance leg of the first sample) stands."""
        return (self.seg % 2) == 0

    def summary_value(self, *keys):
        """The first number found in the summary under any of `keys` (nested), else None."""
        if self.summary is None:
            return None
        for k in keys:
            v = pc.find_key(self.summary, k)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                return float(v)
        return None

    def wall(self):
        """(wall_x, impact_t, remove_t) from the summary or the events (None where unknown).
        Summary keys looked for: wall_x (or a "wall" object with x), wall_impact_t (or
        wall_contact_t, impact_t), wall_remove_t (or t_remove, remove_t); event kinds containing
        "wall" (the first such time as the impact when the summary has none)."""
        wx = self.summary_value("wall_x", "x_wall")
        w = pc.find_key(self.summary, "wall") if self.summary else None
        if wx is None and isinstance(w, dict):
            v = w.get("x")
            wx = float(v) if isinstance(v, (int, float)) else None
        elif wx is None and isinstance(w, (int, float)) and not isinstance(w, bool):
            wx = float(w)
        t_imp = self.summary_value("wall_impact_t", "wall_contact_t", "impact_t")
        t_rem = self.summary_value("wall_remove_t", "t_remove", "remove_t")
        if isinstance(w, dict):
            for key, name in (("impact_t", "imp"), ("contact_t", "imp"), ("t_remove", "rem"),
                              ("remove_t", "rem")):
                v = w.get(key)
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    if name == "imp" and t_imp is None:
                        t_imp = float(v)
                    if name == "rem" and t_rem is None:
                        t_rem = float(v)
        if t_imp is None:
            walls = [t for t, k in self.other_events if "wall" in k]
            if walls:
                t_imp = min(walls)
        return wx, t_imp, t_rem


def resolve_run(path, events=None, summary=None):
    """(trajectory, events, summary) paths for a run given as a trajectory CSV or a directory.
    In a directory: the trajectory is traj.csv, trajectory.csv or the one *traj*.csv; the events
    events.csv or the one *events*.csv; the summary summary.json or the one *summary*.json.
    Explicit events/summary arguments win; a missing events/summary file gives None."""
    if os.path.isdir(path):
        d = path

        def pick(names, pattern):
            for n in names:
                if os.path.isfile(os.path.join(d, n)):
                    return os.path.join(d, n)
            found = sorted(glob.glob(os.path.join(d, pattern)))
            return found[0] if len(found) == 1 else None

        traj = pick(["traj.csv", "trajectory.csv"], "*traj*.csv")
        if traj is None:
            pc.fail(f"{d}: no trajectory CSV (traj.csv, trajectory.csv or one *traj*.csv)")
        events = events or pick(["events.csv"], "*events*.csv")
        summary = summary or pick(["summary.json"], "*summary*.json")
        return traj, events, summary
    if not os.path.isfile(path):
        pc.fail(f"{path}: no such file or directory")
    stem = path[:-len("_traj.csv")] if path.endswith("_traj.csv") else None
    if events is None and stem and os.path.isfile(stem + "_events.csv"):
        events = stem + "_events.csv"
    if summary is None and stem and os.path.isfile(stem + "_summary.json"):
        summary = stem + "_summary.json"
    return path, events, summary
