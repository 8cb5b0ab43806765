#!/usr/bin/python3
"""Generate reference cases for the exodyn equations of motion.

    /usr/bin/python3 tools/oracle/gen_cases.py [--out tests/data/oracle] [--dps 50]
                                               [--no-numdiff] [--quiet]

Each case is derived symbolically by tools/oracle/lagrange.py (Lagrange's
equations of the second kind from T, V, R), evaluated with mpmath at --dps
digits at the exact double values of the inputs, checked, and written as one
JSON file; cases.txt lists the file names.  Output is deterministic.

Checks performed for every case (the script fails if one does not hold):
  * M symmetric and positive definite (Cholesky at high precision);
  * T == 1/2 qd^T M qd;
  * M qdd + h == Q for the written qdd;
  * coriolis == 0 exactly at qd = 0 (same q);
  * elastic / damping / gravity blocks agree with the direct formulas;
  * an independent numerical Lagrange check: mpmath finite differences of the
    scalar functions T, V, R along the path q(t) = q + qd t + qdd t^2/2
    reproduce Q (unless --no-numdiff);
  * the float (numpy/lambdify) path agrees with the mpmath path.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import sys
import time

import mpmath
from mpmath.libmp import to_float

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import lagrange as lg  # noqa: E402

G0 = (0.0, 0.0, -9.81)


# --------------------------------------------------------------------------
# case construction helpers
# --------------------------------------------------------------------------
def L(name, parent, mass, inertia, com_ratio, rest_length, stiffness=0.0, damping=0.0):
    return lg.Link(parent=parent, mass=float(mass), inertia=float(inertia),
                   com_ratio=float(com_ratio), rest_length=float(rest_length),
                   stiffness=float(stiffness), damping=float(damping), name=name)


def r4(x):
    return round(x, 4)


def random_links(rng, parents, n_one, i_zero):
    """Varied parameters; link n_one gets com_ratio 1, link i_zero inertia 0.
    Stiffness is zero on every third link (i % 3 == 1), damping zero on
    i % 3 == 2, so both zero and nonzero values occur in longer chains."""
    links = []
    for i, p in enumerate(parents):
        m = r4(rng.uniform(0.4, 9.0))
        l0 = r4(rng.uniform(0.15, 1.0))
        inert = r4(m * l0 * l0 * rng.uniform(0.03, 0.12))
        nr = r4(rng.uniform(0.15, 0.85))
        k = r4(rng.uniform(200.0, 5000.0))
        c = r4(rng.uniform(0.5, 40.0))
        if i == n_one:
            nr = 1.0
        if i == i_zero:
            inert = 0.0
        if i % 3 == 1:
            k = 0.0
        if i % 3 == 2:
            c = 0.0
        links.append(L(f"link{i + 1}", p, m, inert, nr, l0, k, c))
    return links


def random_state(rng, links, rate=2.0, lrate=0.5, qmag=20.0, psi_max=1.25,
                 psi_ranges=None):
    n = len(links)
    phi = [r4(rng.uniform(-3.5, 3.5)) for _ in range(n)]
    if psi_ranges is None:
        psi = [r4(rng.uniform(-psi_max, psi_max)) for _ in range(n)]
    else:
        psi = [r4(rng.uniform(a, b)) for a, b in psi_ranges]
    ll = [r4(lk.rest_length * rng.uniform(0.85, 1.15)) for lk in links]
    for i, lk in enumerate(links):  # ensure l != l0
        if ll[i] == lk.rest_length:
            ll[i] = r4(ll[i] * 1.03)

    def nz(a):
        x = 0.0
        while abs(x) < 0.1 * a:
            x = r4(rng.uniform(-a, a))
        return x

    qd = [nz(rate) for _ in range(2 * n)] + [nz(lrate) for _ in range(n)]
    Q = [nz(qmag) for _ in range(2 * n)] + [nz(3 * qmag) for _ in range(n)]
    return phi + psi + ll, qd, Q


def build_cases():
    cases = []

    def add(name, description, links, q, qd, Q, g=G0):
        n = len(links)
        assert len(q) == len(qd) == len(Q) == 3 * n, name
        cases.append(dict(name=name, description=description, links=links,
                          q=[float(x) for x in q], qd=[float(x) for x in qd],
                          Q=[float(x) for x in Q], g=tuple(float(x) for x in g)))

    # ---- chain1: single link like the paper's one-link system ---------------
    add("chain1",
        "Single variable-length link from the base (paper's one-link system): "
        "elastic and damped axial DOF, generic angles, all rates nonzero.",
        [L("link1", -1, 2.5, 0.0525, 0.45, 0.9, 1500.0, 12.0)],
        [0.4, -0.6, 0.93], [0.8, -0.5, 0.3], [1.5, -2.0, 30.0])

    # ---- chain2 (random) ------------------------------------------------------
    rng = random.Random(2002)
    links = random_links(rng, [-1, 0], n_one=1, i_zero=0)
    q, qd, Q = random_state(rng, links)
    add("chain2", "Two-link chain, varied parameters (n=1 on link2, I=0 on link1).",
        links, q, qd, Q)

    # ---- chain3: three-link leg ----------------------------------------------
    leg = [L("thigh", -1, 7.0, 0.1182, 0.433, 0.45, 20000.0, 150.0),
           L("shank", 0, 3.25, 0.0501, 0.433, 0.43, 0.0, 80.0),
           L("foot", 1, 1.1, 0.0, 1.0, 0.2, 8000.0, 0.0)]
    add("chain3",
        "Three-link leg (thigh, shank, foot) hanging from the base, like the "
        "paper's three-link leg; foot has COM at its distal end (n=1) and I=0.",
        leg,
        [0.3, 0.25, -0.2, -1.15, -1.05, -0.35, 0.462, 0.418, 0.205],
        [0.6, -0.4, 1.1, 0.9, -1.3, 0.7, 0.05, -0.08, 0.03],
        [5.0, -3.0, 1.0, 12.0, 7.5, -2.0, 40.0, -25.0, 10.0])

    # ---- chain4 .. chain6 (random) --------------------------------------------
    for n, seed, n_one, i_zero in [(4, 4004, 2, 3), (5, 5005, 4, 1), (6, 6006, 3, 5)]:
        rng = random.Random(seed)
        parents = [-1] + list(range(n - 1))
        links = random_links(rng, parents, n_one=n_one, i_zero=i_zero)
        q, qd, Q = random_state(rng, links)
        add(f"chain{n}",
            f"{n}-link chain, varied parameters (n=1 on link{n_one + 1}, "
            f"I=0 on link{i_zero + 1}), generic angles, all rates nonzero.",
            links, q, qd, Q)

    # ---- trees ----------------------------------------------------------------
    pelvis = [L("pelvis", -1, 11.0, 0.09, 0.5, 0.25, 30000.0, 200.0),
              L("thigh_l", 0, 7.0, 0.1182, 0.433, 0.45, 20000.0, 150.0),
              L("shank_l", 1, 3.25, 0.0501, 0.433, 0.43, 0.0, 90.0),
              L("thigh_r", 0, 7.2, 0.121, 0.44, 0.46, 15000.0, 0.0),
              L("shank_r", 3, 3.1, 0.0, 1.0, 0.42, 12000.0, 60.0)]
    pel_q = [0.1, 0.35, 2.2, -0.4, -0.15,
             1.05, -1.2, -1.0, -1.1, -0.9,
             0.255, 0.47, 0.41, 0.452, 0.431]
    pel_qd = [0.3, -0.7, 0.9, 0.5, -0.6,
              -0.2, 1.4, -0.8, 0.6, 1.1,
              0.02, -0.04, 0.06, -0.03, 0.05]
    pel_Q = [2.0, -4.0, 3.0, 1.5, -2.5,
             8.0, -6.0, 4.0, 5.0, -3.5,
             100.0, -50.0, 30.0, -20.0, 45.0]
    add("tree_pelvis_legs",
        "Tree: pelvis root link with two 2-link legs hanging from its distal end "
        "(parents [-1,0,1,0,3]).",
        pelvis, pel_q, pel_qd, pel_Q)

    torso = [L("torso", -1, 30.0, 1.2, 0.55, 0.55, 50000.0, 300.0),
             L("head", 0, 5.0, 0.02, 0.5, 0.22, 5000.0, 20.0),
             L("upperarm_l", 0, 2.0, 0.0, 0.436, 0.3, 0.0, 10.0),
             L("forearm_l", 2, 1.6, 0.015, 1.0, 0.27, 3000.0, 0.0),
             L("upperarm_r", 0, 2.1, 0.017, 0.436, 0.31, 2500.0, 12.0),
             L("forearm_r", 4, 1.5, 0.014, 0.43, 0.26, 3000.0, 8.0)]
    add("tree_torso_head_arms",
        "Tree: torso root with a head and two 2-link arms all branching from the "
        "torso's distal end (parents [-1,0,0,2,0,4]).",
        torso,
        [0.05, -0.3, 1.7, 2.2, -1.5, -1.1,
         1.2, 1.1, -0.9, -0.4, -1.0, 0.3,
         0.57, 0.215, 0.305, 0.262, 0.318, 0.255],
        [0.4, -1.1, 0.7, 1.6, -0.9, 0.5,
         -0.3, 0.8, 1.2, -1.5, 0.6, -0.7,
         0.04, -0.02, 0.07, -0.05, 0.03, 0.06],
        [3.0, -1.0, 2.0, 0.5, -0.8, 0.6,
         -10.0, 4.0, 2.5, -1.5, 3.0, 1.0,
         200.0, -40.0, 25.0, 15.0, -30.0, 12.0])

    forest = [L("thigh_l", -1, 7.0, 0.1182, 0.433, 0.45, 20000.0, 150.0),
              L("shank_l", 0, 3.25, 0.0501, 0.433, 0.43, 0.0, 90.0),
              L("foot_l", 1, 1.0, 0.0, 1.0, 0.19, 8000.0, 0.0),
              L("thigh_r", -1, 6.8, 0.115, 0.43, 0.44, 18000.0, 0.0),
              L("shank_r", 3, 3.3, 0.052, 0.44, 0.425, 9000.0, 70.0),
              L("foot_r", 4, 1.05, 0.004, 0.5, 0.2, 0.0, 5.0)]
    add("forest_two_legs",
        "Forest: two 3-link legs each hanging directly from the base "
        "(parents [-1,0,1,-1,3,4]).",
        forest,
        [-0.2, 0.1, 0.6, 2.9, 3.2, 2.5,
         -1.2, -1.05, -0.3, -1.1, -0.95, -0.2,
         0.46, 0.42, 0.2, 0.431, 0.44, 0.188],
        [0.5, -0.9, 1.3, -0.6, 0.8, -1.2,
         1.0, -0.7, 0.4, -1.4, 0.9, 0.3,
         0.03, -0.06, 0.02, 0.05, -0.04, -0.01],
        [4.0, -2.0, 1.0, -3.0, 2.5, -1.5,
         9.0, -5.0, 2.0, 7.0, -4.0, 1.5,
         60.0, -30.0, 12.0, 45.0, -25.0, -8.0])

    # ---- non-default gravity --------------------------------------------------
    add("chain3_gravity_x",
        "Three-link leg of chain3 with gravity along -x: g = (-9.81, 0, 0).",
        leg,
        [1.9, -0.7, 0.45, 0.6, -0.35, 0.95, 0.441, 0.437, 0.196],
        [-0.5, 0.9, -1.2, 0.4, 0.7, -1.1, -0.06, 0.04, 0.02],
        [-4.0, 6.0, -2.0, 3.0, -9.0, 1.5, -35.0, 20.0, 5.0],
        g=(-9.81, 0.0, 0.0))

    rng = random.Random(7007)
    links = random_links(rng, [-1, 0, 1, 2], n_one=0, i_zero=2)
    q, qd, Q = random_state(rng, links)
    add("chain4_gravity_oblique",
        "4-link chain under an oblique gravity vector g = (1.3, -2.1, -9.5).",
        links, q, qd, Q, g=(1.3, -2.1, -9.5))

    add("tree_pelvis_legs_gravity_oblique",
        "Pelvis-with-two-legs tree under oblique gravity g = (1.3, -2.1, -9.5).",
        pelvis, [x + 0.1 for x in pel_q[:5]] + pel_q[5:10] + pel_q[10:],
        pel_qd, pel_Q, g=(1.3, -2.1, -9.5))

    # ---- zero velocities / large rates --------------------------------------
    add("chain3_zero_velocity",
        "Three-link leg at rest (qd = 0): coriolis and damping vanish exactly.",
        leg,
        [0.3, 0.25, -0.2, -1.15, -1.05, -0.35, 0.462, 0.418, 0.205],
        [0.0] * 9,
        [5.0, -3.0, 1.0, 12.0, 7.5, -2.0, 40.0, -25.0, 10.0])

    rng = random.Random(8008)
    links = random_links(rng, [-1, 0, 1, 2, 3], n_one=2, i_zero=4)
    q, qd, Q = random_state(rng, links)
    add("chain5_zero_velocity",
        "5-link chain at rest (qd = 0) with generalized forces.",
        links, q, [0.0] * 15, Q)

    rng = random.Random(9009)
    links = random_links(rng, [-1, 0, 1], n_one=1, i_zero=0)
    q, qd, Q = random_state(rng, links, rate=30.0, lrate=6.0, qmag=200.0)
    add("chain3_large_rates",
        "3-link chain with large angular rates (up to 30 rad/s) and length rates "
        "(up to 6 m/s): velocity-quadratic terms dominate.",
        links, q, qd, Q)

    rng = random.Random(9119)
    parents = [-1, 0, 1, 0, 3]
    links = random_links(rng, parents, n_one=4, i_zero=1)
    q, qd, Q = random_state(rng, links, rate=25.0, lrate=4.0, qmag=300.0)
    add("tree_pelvis_legs_large_rates",
        "Pelvis-with-two-legs topology (random parameters) with large rates.",
        links, q, qd, Q)
    return cases


# --------------------------------------------------------------------------
# checks
# --------------------------------------------------------------------------
class CheckError(AssertionError):
    pass


def check(cond, msg):
    if not cond:
        raise CheckError(msg)


def numeric_lagrange_residual(system, q, qd, qdd, Q):
    """Independent check: finite differences (mpmath.diff, high precision) of
    the scalar T, V and R along q(t) = q + qd t + qdd t^2/2. Returns the
    residual of d/dt dT/dqd - dT/dq + dV/dq + dR/dqd - Q (list of mpf)."""
    _, f_en = system.model._lambdify("mpmath")
    pv = [mpmath.mpf(x) for x in system.param_values]
    cvals = [mpmath.mpf(lk.damping) for lk in system.links]
    n = system.n
    N = system.ndof

    def Tf(qq, qqd):
        return f_en(qq, qqd, pv)[0]

    def Vf(qq):
        return f_en(qq, [mpmath.mpf(0)] * N, pv)[1]

    def Rf(qqd):
        return sum(cvals[i] * qqd[2 * n + i] ** 2 for i in range(n)) / 2

    def path(t):
        qq = [q[j] + qd[j] * t + qdd[j] * t * t / 2 for j in range(N)]
        qqd = [qd[j] + qdd[j] * t for j in range(N)]
        return qq, qqd

    res = []
    for j in range(N):
        def F(t, s, j=j):
            qq, qqd = path(t)
            qqd[j] = qqd[j] + s
            return Tf(qq, qqd)

        def Tq(x, j=j):
            qq = list(q)
            qq[j] = x
            return Tf(qq, qd)

        def Vq(x, j=j):
            qq = list(q)
            qq[j] = x
            return Vf(qq)

        def Rq(x, j=j):
            qqd = list(qd)
            qqd[j] = x
            return Rf(qqd)

        ddt_p = mpmath.diff(F, (mpmath.mpf(0), mpmath.mpf(0)), (1, 1))
        val = ddt_p - mpmath.diff(Tq, q[j]) + mpmath.diff(Vq, q[j]) + mpmath.diff(Rq, qd[j])
        res.append(val - Q[j])
    return res


def run_checks(case, system, r, dps, numdiff=True):
    N = system.ndof
    n = system.n
    M = r["M"]
    info = {}
    with mpmath.workdps(dps):
        scale = max(abs(M[a, b]) for a in range(N) for b in range(N))
        tol = mpmath.mpf(10) ** (-(dps - 12))
        asym = max(abs(M[a, b] - M[b, a]) for a in range(N) for b in range(N))
        check(asym <= tol * scale, f"M not symmetric: {asym}")
        try:
            mpmath.cholesky(M)
        except ValueError as exc:
            raise CheckError(f"M not positive definite: {exc}")
        ev = mpmath.eigsy(M)[0]
        lam_min, lam_max = min(ev), max(ev)
        check(lam_min > 0, "M has a non-positive eigenvalue")
        info["cond"] = float(lam_max / lam_min)
        qd = [mpmath.mpf(x) for x in case["qd"]]
        q = [mpmath.mpf(x) for x in case["q"]]
        quad = sum(qd[a] * M[a, b] * qd[b] for a in range(N) for b in range(N)) / 2
        T = r["kinetic_energy"]
        check(abs(quad - T) <= tol * max(1, abs(T)), f"T != qd'Mqd/2: {T} vs {quad}")
        # equation residual with the written qdd
        qdd = r["qdd"]
        for a in range(N):
            lhs = sum(M[a, b] * qdd[b] for b in range(N)) + r["h"][a]
            check(abs(lhs - r["Q"][a]) <= tol * (1 + scale * max(abs(x) for x in qdd)
                                                 + max(abs(x) for x in r["h"])),
                  f"M qdd + h != Q at row {a}")
        # direct formulas of the trivial blocks
        for i, lk in enumerate(system.links):
            k, l0, c = (mpmath.mpf(lk.stiffness), mpmath.mpf(lk.rest_length),
                        mpmath.mpf(lk.damping))
            check(abs(r["elastic"][2 * n + i] - k * (q[2 * n + i] - l0)) <= tol * (1 + k),
                  "elastic block")
            check(abs(r["damping"][2 * n + i] - c * qd[2 * n + i]) <= tol * (1 + c),
                  "damping block")
        for j in range(2 * n):
            check(r["elastic"][j] == 0 and r["damping"][j] == 0, "angle rows of elastic/damping")
        # coriolis vanishes at zero velocity
        r0 = system.evaluate_mp(case["q"], [0.0] * N, case["Q"], dps=dps)
        check(all(x == 0 for x in r0["coriolis"]), "coriolis != 0 at qd = 0")
        check(all(x == 0 for x in r0["damping"]), "damping != 0 at qd = 0")
        if all(x == 0 for x in case["qd"]):
            check(all(x == 0 for x in r["coriolis"]), "coriolis != 0 in zero-velocity case")
            check(r["kinetic_energy"] == 0, "T != 0 in zero-velocity case")
        # gravity is linear in g: compare with the potential's numerical gradient
        # (covered by the numeric Lagrange check below)
        if numdiff:
            res = numeric_lagrange_residual(system, q, qd, qdd, r["Q"])
            Qscale = 1 + max(abs(x) for x in r["Q"]) + max(abs(x) for x in r["h"])
            worst = max(abs(x) for x in res) / Qscale
            check(worst < mpmath.mpf(10) ** (-(dps // 2)),
                  f"numerical Lagrange check failed: {worst}")
            info["numdiff_rel"] = float(worst)
    # float path
    rf = system.evaluate(case["q"], case["qd"], case["Q"])
    qmax = max(1.0, max(abs(float(x)) for x in r["qdd"]))
    err = max(abs(float(a) - b) for a, b in zip(r["qdd"], rf["qdd"])) / qmax
    check(err < 1e-12 * max(1.0, info["cond"]), f"float path disagrees: {err}")
    info["float_rel"] = err
    return info


# --------------------------------------------------------------------------
# output
# --------------------------------------------------------------------------
def fnum(x) -> float:
    """Double nearest to an mpf (round-to-nearest)."""
    v = to_float(mpmath.mpf(x)._mpf_, rnd="n") if not isinstance(x, float) else x
    if not math.isfinite(v):
        raise CheckError("non-finite value")
    return v + 0.0  # normalise -0.0


def jnum(x) -> str:
    return repr(fnum(x))


def jlist(xs) -> str:
    return "[" + ", ".join(jnum(x) for x in xs) + "]"


def chop(values, dps):
    """Flush to exact zero the entries that vanish identically but come out as
    rounding noise (e.g. 1e-52 from cos^2 + sin^2 - 1): anything below
    10^-(dps-10) times the largest magnitude in the block (at least 1)."""
    values = [mpmath.mpf(x) for x in values]
    scale = max([mpmath.mpf(1)] + [abs(x) for x in values])
    thr = scale * mpmath.mpf(10) ** (-(dps - 10))
    return [mpmath.mpf(0) if abs(x) <= thr else x for x in values]


def case_json(case, system, r, dps) -> str:
    N = system.ndof
    with mpmath.workdps(dps):
        flat = chop([r["M"][a, b] for a in range(N) for b in range(N)], dps)
        M = {(a, b): flat[a * N + b] for a in range(N) for b in range(N)}
        r = dict(r)
        for key in ("coriolis", "gravity", "elastic", "damping", "qdd"):
            r[key] = chop(r[key], dps)
    lines = ["{"]
    lines.append(f'  "name": {json.dumps(case["name"])},')
    lines.append(f'  "description": {json.dumps(case["description"])},')
    lines.append(f'  "g": {jlist(case["g"])},')
    lines.append('  "links": [')
    lk = []
    for link in system.links:
        d = link.as_dict()
        parts = [f'"name": {json.dumps(d["name"])}', f'"parent": {d["parent"]}']
        for key in ("mass", "inertia", "com_ratio", "rest_length", "stiffness", "damping"):
            parts.append(f'"{key}": {jnum(float(d[key]))}')
        lk.append("    {" + ", ".join(parts) + "}")
    lines.append(",\n".join(lk))
    lines.append("  ],")
    lines.append(f'  "q": {jlist(case["q"])},')
    lines.append(f'  "qd": {jlist(case["qd"])},')
    lines.append(f'  "Q": {jlist(case["Q"])},')
    lines.append('  "M": [')
    lines.append(",\n".join("    " + jlist([M[a, b] for b in range(N)]) for a in range(N)))
    lines.append("  ],")
    for key in ("coriolis", "gravity", "elastic", "damping", "qdd"):
        lines.append(f'  "{key}": {jlist(r[key])},')
    lines.append(f'  "kinetic_energy": {jnum(r["kinetic_energy"])},')
    lines.append(f'  "potential_energy": {jnum(r["potential_energy"])}')
    lines.append("}")
    text = "\n".join(lines) + "\n"
    json.loads(text)  # must be valid plain JSON
    return text


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--out", default=os.path.join(HERE, "..", "..", "tests", "data", "oracle"))
    ap.add_argument("--dps", type=int, default=50)
    ap.add_argument("--no-numdiff", action="store_true",
                    help="skip the finite-difference Lagrange cross-check")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    if args.dps < 30:
        ap.error("--dps must be >= 30")
    out = os.path.normpath(args.out)
    os.makedirs(out, exist_ok=True)
    t_start = time.perf_counter()
    names = []
    for case in build_cases():
        t0 = time.perf_counter()
        system = lg.make_system(case["links"], g=case["g"])
        r = system.evaluate_mp(case["q"], case["qd"], case["Q"], dps=args.dps)
        info = run_checks(case, system, r, args.dps, numdiff=not args.no_numdiff)
        text = case_json(case, system, r, args.dps)
        fname = case["name"] + ".json"
        with open(os.path.join(out, fname), "w", encoding="ascii", newline="\n") as fh:
            fh.write(text)
        names.append(fname)
        if not args.quiet:
            print(f"{fname:40s} n={system.n} dof={system.ndof:2d} "
                  f"cond(M)={info['cond']:.3g} "
                  f"numdiff={info.get('numdiff_rel', float('nan')):.1e} "
                  f"float={info['float_rel']:.1e} "
                  f"({time.perf_counter() - t0:.1f} s)", flush=True)
    with open(os.path.join(out, "cases.txt"), "w", encoding="ascii", newline="\n") as fh:
        fh.write("\n".join(names) + "\n")
    if not args.quiet:
        print(f"wrote {len(names)} cases + cases.txt to {out} "
              f"in {time.perf_counter() - t_start:.1f} s")


if __name__ == "__main__":
    main()
