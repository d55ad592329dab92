#!/usr/bin/env python3
"""Independent SymPy derivation of the five-link robot of Hyon & Emura, Fig. 6 (Skipper II).

A test oracle for lib/include/swc/models/five_link.h: it shares no code with the C++ rigid-body
layer. Everything is derived here from the Cartesian positions of the bodies (docs/five-link-model.md):

  e(a)   = (sin a, cos a)                 unit vector at angle a from the upward vertical, + towards +x
  foot   = (x_f, y_f)                     stance foot; (0, 0) in the pinned model
  p_h    = foot + q3 e(q1)                hip (point mass m_h)
  p_sw   = p_h - q4 e(q2)                 swing foot
  torso  = p_h + c e(q5)                  mass m_t, inertia I_t, angle q5
  thighs = p_h - b_u e(q1), p_h - b_u e(q2)          mass m_u, inertia I_u, angles q1, q2
  shanks = foot + d_l e(q1), p_sw + d_l e(q2)        mass m_l, inertia I_l, angles q1, q2

Gravity g along -y; the stance foot is at height 0 (V_gravity = g sum m_i y_i, y up). The ground is
the line through the stance foot descending by `slope` in +x: normal n = (sin s, cos s), tangent
t = (cos s, -sin s). Springs: Q_spring = (0, 0, k_l (r0 - q3) - c_l qd3, k_l (r0 - q4) - c_l qd4, 0),
V_spring = k_l/2 ((q3 - r0)^2 + (q4 - r0)^2). Inputs u = (rho1, rho2, tau1, tau2):
Q_u = (tau1, tau2, rho1, rho2, -(tau1 + tau2)).

Lagrange: M(q) qdd + h(q, qd) = Q_spring + Q_u,
  h = (d(M qd)/dq) qd - dT/dq + dV_gravity/dq.
Ground reaction on the stance foot: F = m_tot (a_com - g_vec), g_vec = (0, -g); fn = F.n (> 0 pushes
the robot up), ft = F.t (along the ground in its +x, downhill, direction).

Heel strike on extended coordinates q_e = (x_f, y_f, q1..q5): M_e dqe = J_c^T Lambda,
J_c qe+ = 0, rows: the swing foot's velocity (x, y) and qd3, qd4 (legs locked). Before the impact the
stance foot is at rest: qe- = (0, 0, qd-). Reported: qd+ (the last five entries of qe+, before
relabelling), the foot impulse (normal, tangential) as for F, the locking impulses (Lambda_3,
Lambda_4), and the relabelled state (q2, q1, q4, q3, q5, qd2+, qd1+, qd4+, qd3+, qd5+).

Usage: python3 five_link_oracle.py --out five_link_oracle.json
"""

import argparse
import json
import os
import random
import sys
import tempfile

import mpmath
import sympy as sp

DPS = 40  # working precision (decimal digits); the JSON carries 30 significant digits

PARAM_NAMES = ["r0", "m_h", "m_t", "c", "I_t", "m_u", "b_u", "I_u", "m_l", "d_l", "I_l", "k_l",
               "c_l", "mu", "g", "slope"]

DEFAULTS = {"r0": "0.4", "m_h": "1.0", "m_t": "3.0", "c": "0.2", "I_t": "0.04", "m_u": "0.8",
            "b_u": "0.1", "I_u": "0.004", "m_l": "0.4", "d_l": "0.15", "I_l": "0.002",
            "k_l": "2000", "c_l": "0", "mu": "0.7", "g": "9.81", "slope": "0"}


def derive():
    """Derives every quantity once, symbolically; returns mpmath-evaluable functions."""
    P = {n: sp.Symbol(n, real=True) for n in PARAM_NAMES}
    q = sp.symbols("q1:6", real=True)
    qd = sp.symbols("qd1:6", real=True)
    u = sp.symbols("rho1 rho2 tau1 tau2", real=True)
    xf, yf, xfd, yfd = sp.symbols("x_f y_f xd_f yd_f", real=True)
    q1, q2, q3, q4, q5 = q

    def e(a):
        return sp.Matrix([sp.sin(a), sp.cos(a)])

    def bodies(foot):
        """(mass, position, inertia, angle) of every body, positions as functions of q (and foot)."""
        ph = foot + q3 * e(q1)
        psw = ph - q4 * e(q2)
        return [
            (P["m_h"], ph, 0, q1),
            (P["m_t"], ph + P["c"] * e(q5), P["I_t"], q5),
            (P["m_u"], ph - P["b_u"] * e(q1), P["I_u"], q1),
            (P["m_u"], ph - P["b_u"] * e(q2), P["I_u"], q2),
            (P["m_l"], foot + P["d_l"] * e(q1), P["I_l"], q1),
            (P["m_l"], psw + P["d_l"] * e(q2), P["I_l"], q2),
        ], ph, psw

    def kinetic(bs, coords, rates):
        Tk = 0
        for m, p, inertia, ang in bs:
            v = p.jacobian(coords) * sp.Matrix(rates)
            w = sp.Matrix([ang]).jacobian(coords) * sp.Matrix(rates)
            Tk += sp.Rational(1, 2) * m * (v.dot(v)) + sp.Rational(1, 2) * inertia * w[0] ** 2
        return sp.expand(Tk)

    def mass_matrix(Tk, rates):
        n = len(rates)
        return sp.Matrix(n, n, lambda i, j: sp.diff(Tk, rates[i], rates[j]))

    # --- pinned model -----------------------------------------------------------------------
    foot0 = sp.Matrix([0, 0])
    bs, ph, psw = bodies(foot0)
    qv, qdv = sp.Matrix(q), sp.Matrix(qd)
    Tk = kinetic(bs, q, qd)
    M = mass_matrix(Tk, qd)
    Vg = sum(m * P["g"] * p[1] for m, p, _, _ in bs)
    Vs = sp.Rational(1, 2) * P["k_l"] * ((q3 - P["r0"]) ** 2 + (q4 - P["r0"]) ** 2)
    Mqd = M * qdv
    h = Mqd.jacobian(q) * qdv - sp.Matrix([sp.diff(Tk, qi) for qi in q]) + \
        sp.Matrix([sp.diff(Vg, qi) for qi in q])
    Qs = sp.Matrix([0, 0, P["k_l"] * (P["r0"] - q3) - P["c_l"] * qd[2],
                    P["k_l"] * (P["r0"] - q4) - P["c_l"] * qd[3], 0])
    rho1, rho2, tau1, tau2 = u
    Qu = sp.Matrix([tau1, tau2, rho1, rho2, -(tau1 + tau2)])
    mtot = sum(m for m, _, _, _ in bs)
    com = sum((m * p for m, p, _, _ in bs), sp.zeros(2, 1)) / mtot
    Jcom = com.jacobian(q)
    vcom = Jcom * qdv
    acom_bias = vcom.jacobian(q) * qdv  # a_com = Jcom qdd + acom_bias
    s = P["slope"]
    n_hat = sp.Matrix([sp.sin(s), sp.cos(s)])
    t_hat = sp.Matrix([sp.cos(s), -sp.sin(s)])
    torso = bs[1][1]
    heights = sp.Matrix([psw.dot(n_hat), ph.dot(n_hat), torso.dot(n_hat)])

    # --- extended model (stance foot free) ----------------------------------------------------
    qe = (xf, yf) + tuple(q)
    qed = (xfd, yfd) + tuple(qd)
    bse, _, psw_e = bodies(sp.Matrix([xf, yf]))
    Me = mass_matrix(kinetic(bse, qe, qed), qed)
    Jc = psw_e.jacobian(qe).col_join(sp.Matrix([[0, 0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 0, 1, 0]]))
    # Me and Jc do not depend on (x_f, y_f); substitute 0 to be sure.
    Me = Me.subs({xf: 0, yf: 0})
    Jc = Jc.subs({xf: 0, yf: 0})

    args = list(q) + list(qd) + list(u) + [P[n] for n in PARAM_NAMES]
    lam = lambda expr: sp.lambdify(args, expr, modules="mpmath")  # noqa: E731
    return {
        "M": lam(M), "h": lam(h), "Q_spring": lam(Qs), "Q_u": lam(Qu), "T": lam(Tk),
        "V_gravity": lam(Vg), "V_spring": lam(Vs), "com": lam(com), "Jcom": lam(Jcom),
        "acom_bias": lam(acom_bias), "mtot": lam(mtot), "n": lam(n_hat), "t": lam(t_hat),
        "heights": lam(heights), "Me": lam(Me), "Jc": lam(Jc),
    }


class Num(str):
    """A number's decimal text (30 significant digits), written into the JSON unquoted."""


def to_json(obj, indent=0):
    """JSON text of obj, with every Num written as a bare number (json.dump would round it)."""
    pad = " " * indent
    if isinstance(obj, Num):
        return str(obj)
    if isinstance(obj, dict):
        items = [f'{pad} {json.dumps(k)}: {to_json(v, indent + 1)}' for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(obj, list):
        return "[" + ", ".join(to_json(v, indent + 1) for v in obj) + "]"
    return json.dumps(obj)


def evaluate(F, params, qv, qdv, uv):
    a = qv + qdv + uv + [params[n] for n in PARAM_NAMES]
    M = mpmath.matrix(F["M"](*a))
    h = mpmath.matrix(F["h"](*a))
    Qs = mpmath.matrix(F["Q_spring"](*a))
    Qu = mpmath.matrix(F["Q_u"](*a))
    qdd = mpmath.lu_solve(M, Qs + Qu - h)
    com = mpmath.matrix(F["com"](*a))
    Jcom = mpmath.matrix(F["Jcom"](*a))
    vcom = Jcom * mpmath.matrix(qdv)
    acom = Jcom * qdd + mpmath.matrix(F["acom_bias"](*a))
    mtot = F["mtot"](*a)
    g = params["g"]
    Fv = mtot * (acom - mpmath.matrix([0, -g]))
    n_hat = mpmath.matrix(F["n"](*a))
    t_hat = mpmath.matrix(F["t"](*a))
    fn = (Fv.T * n_hat)[0]
    ft = (Fv.T * t_hat)[0]
    heights = mpmath.matrix(F["heights"](*a))

    # KKT impact, [Me -Jc^T; Jc 0] [qe+; Lambda] = [Me qe-; 0].
    Me = mpmath.matrix(F["Me"](*a))
    Jc = mpmath.matrix(F["Jc"](*a))
    K = mpmath.zeros(11, 11)
    for i in range(7):
        for j in range(7):
            K[i, j] = Me[i, j]
    for r in range(4):
        for j in range(7):
            K[7 + r, j] = Jc[r, j]
            K[j, 7 + r] = -Jc[r, j]
    qem = mpmath.matrix([0, 0] + qdv)
    rhs = mpmath.zeros(11, 1)
    pm = Me * qem
    for i in range(7):
        rhs[i] = pm[i]
    sol = mpmath.lu_solve(K, rhs)
    qep = [sol[i] for i in range(7)]
    Lam = [sol[7 + i] for i in range(4)]
    foot_n = Lam[0] * n_hat[0] + Lam[1] * n_hat[1]
    foot_t = Lam[0] * t_hat[0] + Lam[1] * t_hat[1]
    qdp = qep[2:]
    xplus = [qv[1], qv[0], qv[3], qv[2], qv[4], qdp[1], qdp[0], qdp[3], qdp[2], qdp[4]]

    # Self-checks of the oracle itself (independent of the C++ code): the constraint holds and
    # kinetic energy does not rise.
    Jv = Jc * mpmath.matrix(qep)
    assert max(abs(x) for x in Jv) < mpmath.mpf(10) ** (-(DPS - 8)), "KKT constraint violated"
    Tm = (mpmath.matrix(qem).T * Me * mpmath.matrix(qem))[0] / 2
    Tp = (mpmath.matrix(qep).T * Me * mpmath.matrix(qep))[0] / 2
    assert Tp <= Tm * (1 + mpmath.mpf(10) ** (-(DPS - 8))), "impact raised kinetic energy"
    Tk = F["T"](*a)
    Tq = (mpmath.matrix(qdv).T * M * mpmath.matrix(qdv))[0] / 2
    assert abs(Tk - Tq) <= abs(Tk) * mpmath.mpf(10) ** (-(DPS - 8)) + mpmath.mpf(10) ** (-(DPS - 8))

    def num(x):
        return Num(mpmath.nstr(mpmath.mpf(x), 30, min_fixed=-4, max_fixed=6))

    def vec(v):
        return [num(x) for x in v]

    return {
        "params": {k: num(v) for k, v in params.items()},
        "q": vec(qv), "qd": vec(qdv), "u": vec(uv),
        "M": [[num(M[i, j]) for j in range(5)] for i in range(5)],
        "h": vec(h), "Q_spring": vec(Qs), "Q_u": vec(Qu), "qdd": vec(qdd),
        "T": num(Tk), "V_gravity": num(F["V_gravity"](*a)), "V_spring": num(F["V_spring"](*a)),
        "com": vec(com), "com_velocity": vec(vcom), "fn": num(fn), "ft": num(ft),
        "swing_foot_height": num(heights[0]), "hip_height": num(heights[1]),
        "torso_com_height": num(heights[2]),
        "impact": {"qd_plus": vec(qdp), "foot_velocity_plus": vec(qep[:2]),
                   "foot_impulse": [num(foot_n), num(foot_t)], "lock_impulse": vec(Lam[2:]),
                   "T_minus": num(Tm), "T_plus": num(Tp), "x_plus_relabelled": vec(xplus)},
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="JSON file to write")
    ap.add_argument("--cases", type=int, default=12, help="random states per parameter set")
    ap.add_argument("--seed", type=int, default=20261217)
    args = ap.parse_args()
    mpmath.mp.dps = DPS
    F = derive()
    rng = random.Random(args.seed)

    def mpf(x):
        return mpmath.mpf(x)

    defaults = {k: mpf(v) for k, v in DEFAULTS.items()}
    r0 = rng.uniform(0.35, 0.5)
    rand = {"r0": r0, "m_h": rng.uniform(0.5, 2.0), "m_t": rng.uniform(1.0, 4.0),
            "c": rng.uniform(0.05, 0.3), "I_t": rng.uniform(0.01, 0.08),
            "m_u": rng.uniform(0.3, 1.2), "b_u": rng.uniform(0.05, 0.15),
            "I_u": rng.uniform(0.001, 0.01), "m_l": rng.uniform(0.1, 0.6),
            "d_l": rng.uniform(0.05, 0.2), "I_l": rng.uniform(0.0005, 0.005),
            "k_l": rng.uniform(500.0, 3000.0), "c_l": rng.uniform(1.0, 20.0),
            "mu": rng.uniform(0.4, 1.0), "g": rng.uniform(9.0, 10.0), "slope": 0.05}
    # Round the random parameters to 12 digits so that their decimal text is exact in double too.
    rand = {k: mpf(mpmath.nstr(mpf(v), 12)) for k, v in rand.items()}
    cases = []
    for params in (defaults, rand):
        for _ in range(args.cases):
            qv = [mpf(rng.uniform(-0.6, 0.6)), mpf(rng.uniform(-0.6, 0.6)),
                  mpf(rng.uniform(0.3, 0.45)), mpf(rng.uniform(0.3, 0.45)),
                  mpf(rng.uniform(-0.6, 0.6))]
            qdv = [mpf(rng.uniform(-2.0, 2.0)) for _ in range(5)]
            uv = [mpf(rng.uniform(-5.0, 5.0)) for _ in range(4)]
            cases.append(evaluate(F, params, qv, qdv, uv))
    doc = {"generator": "tests/models/five_link_oracle.py", "precision_digits": DPS,
           "seed": args.seed, "cases": cases}
    out = os.path.abspath(args.out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    # Write atomically: a reader never sees half a file.
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(out), suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(to_json(doc) + "\n")
    os.replace(tmp, out)
    print(f"five_link_oracle: {len(cases)} cases written to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
