#!/usr/bin/python3
"""Independent oracle for joints, joint angles, joint motors and point forces
(docs/model.md §12, rules B1, A1, A2, T1, X1).

    /usr/bin/python3 tools/oracle/joints.py [--out tests/data/joints] [--dps 50] [--quiet]

Nothing here uses exodyn's closed forms. For every case:

  * the body frames are explicit products of axis-angle rotation matrices chained from the
    base, R_i = R_parent * Rot(a1_i, th1_i) * Rot(a2_i, th2_i) (SymPy, in the symbols th);
  * the joint angles are *solved* from R_i d_i = u_i(q) numerically (a grid start, then
    mpmath.findroot at --dps digits), link by link from the base, and put on the branch
    th2 in [-pi/2, pi/2], th1 in (-pi, pi];
  * d th / d q comes from the implicit function theorem on E(th, q) = [R_i(th) d_i - u_i(q)]_i
    = 0 with SymPy's derivatives of E: d th/dq = -(A^T A)^-1 A^T B, A = dE/dth, B = dE/dq;
  * theta_dot = (d th/dq) qd; the body angular velocities omega_i = vee(dR_i/dt R_i^T) with
    dR_i/dt = sum_k dR_i/dth_k theta_dot_k (SymPy derivatives);
  * Q_motor = (d th/dq)^T tau (the virtual work of the joint angles);
  * Q_force = (dp/dq)^T F with p the point at the fraction s of a link, its Jacobian by SymPy;
    the force's power F . (dp/dq) qd.

Self-checks (the script fails if one does not hold): the solved angles reproduce u to 1e-40;
every R_i is orthogonal; the implicit derivative satisfies A (dth/dq) + B = 0 to 1e-40 (the
system is consistent); a finite-difference check of th(q) with mpmath.diff agrees to 1e-20.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import sys

import mpmath
import sympy as sp

mp = mpmath.mp


# --------------------------------------------------------------------------------------------
# symbolic model
# --------------------------------------------------------------------------------------------
def rot(a, th):
    """Rodrigues: the rotation by th about the unit axis a (a 3-vector of symbols)."""
    K = sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return sp.eye(3) + sp.sin(th) * K + (1 - sp.cos(th)) * K * K


class Symbolic:
    """The model's pieces as SymPy expressions, lambdified to mpmath: one axis-angle rotation
    Rot(a, t) and its derivative dRot/dt, the rod direction u(phi, psi) and its derivatives,
    and the points of the links as functions of q. The body frames are products of Rot along
    the path from the base, R_i = prod_(j on the path, k = 1, 2) Rot(a_k,j, th_k,j); their
    derivatives follow by the product rule with SymPy's dRot/dt."""

    def __init__(self, parents):
        self.parents = parents
        n = self.n = len(parents)
        t = sp.Symbol("t")
        a = sp.symbols("a0:3")
        Rot = rot(a, t)
        self.f_rot = sp.lambdify([t, *a], Rot, "mpmath")
        self.f_drot = sp.lambdify([t, *a], Rot.diff(t), "mpmath")
        phi, psi = sp.symbols("phi psi")
        u = sp.Matrix([sp.cos(psi) * sp.cos(phi), sp.cos(psi) * sp.sin(phi), sp.sin(psi)])
        self.f_u = sp.lambdify([phi, psi], u, "mpmath")
        self.f_du = sp.lambdify([phi, psi], u.jacobian([phi, psi]), "mpmath")
        # the single joint map, for the root finding: Rot(a1, t1) Rot(a2, t2) d
        t1, t2 = sp.symbols("t1 t2")
        ja, jb, jd = sp.symbols("ja0:3"), sp.symbols("jb0:3"), sp.symbols("jd0:3")
        self.f_joint = sp.lambdify([t1, t2, *ja, *jb, *jd],
                                   rot(ja, t1) * rot(jb, t2) * sp.Matrix(jd), "mpmath")
        # q symbols, for the points
        self.phi = sp.symbols(f"phi0:{n}")
        self.psi = sp.symbols(f"psi0:{n}")
        self.l = sp.symbols(f"l0:{n}")
        self.q = list(self.phi) + list(self.psi) + list(self.l)
        self.us = [sp.Matrix([sp.cos(self.psi[i]) * sp.cos(self.phi[i]),
                              sp.cos(self.psi[i]) * sp.sin(self.phi[i]),
                              sp.sin(self.psi[i])]) for i in range(n)]
        # the rotation factors of each body frame: (link j, axis k) from the base to the link
        self.path = []
        for i in range(n):
            chain, j = [], i
            while j >= 0:
                chain.append(j)
                j = parents[j]
            self.path.append([(j, k) for j in reversed(chain) for k in (0, 1)])

    def frames(self, th, axes):
        """R_i and dR_i/dth (a dict (j, k) -> 3x3) for every link, at the angles th (2n)."""
        R, dR = [], []
        for i in range(self.n):
            f = self.path[i]
            rots = [self.f_rot(th[2 * j + k], *axes[j][k]) for j, k in f]
            drots = [self.f_drot(th[2 * j + k], *axes[j][k]) for j, k in f]
            P = mpmath.eye(3)
            for r in rots:
                P = P * r
            R.append(P)
            d = {}
            for m, (j, k) in enumerate(f):
                M = mpmath.eye(3)
                for mm, r in enumerate(rots):
                    M = M * (drots[mm] if mm == m else r)
                d[(j, k)] = M
            dR.append(d)
        return R, dR

    def point(self, link, s):
        """The point at the fraction s of link `link`: sum over ancestors l_a u_a + s l u."""
        p = s * self.l[link] * self.us[link]
        a = self.parents[link]
        while a >= 0:
            p = p + self.l[a] * self.us[a]
            a = self.parents[a]
        return p


def mpvec(x):
    return mpmath.matrix([mpmath.mpf(v) for v in x])


def unit(x):
    v = mpvec(x)
    return v / mpmath.norm(v)


def cross(a, b):
    return mpmath.matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                          a[0] * b[1] - a[1] * b[0]])


def dotv(a, b):
    return sum(a[k] * b[k] for k in range(3))


def solve_joint(S, a1, a2, d, v, guess=None):
    """th1, th2 with Rot(a1, th1) Rot(a2, th2) d = v, numerically (no closed form): Newton
    (mpmath.findroot) from the best point of a 5-degree grid, or from `guess`."""
    def f(t1, t2):
        return S.f_joint(t1, t2, *a1, *a2, *d)

    # two tangent directions at v
    e = mpmath.matrix([1, 0, 0]) if abs(v[0]) < 0.6 else mpmath.matrix([0, 1, 0])
    t_a = cross(v, e)
    t_a = t_a / mpmath.norm(t_a)
    t_b = cross(v, t_a)
    best = None if guess is None else (0, guess[0], guess[1])
    for i in range(72 if guess is None else 0):
        for j in range(37):
            g1 = -mpmath.pi + 2 * mpmath.pi * i / 72
            g2 = -mpmath.pi / 2 + mpmath.pi * j / 36
            r = mpmath.norm(f(g1, g2) - v)
            if best is None or r < best[0]:
                best = (r, g1, g2)
    sol = mpmath.findroot(lambda x, y: [dotv(f(x, y) - v, t_a), dotv(f(x, y) - v, t_b)],
                          (best[1], best[2]))
    t1, t2 = sol[0], sol[1]
    # the branch: th2 in [-pi/2, pi/2], th1 in (-pi, pi]
    if t2 > mpmath.pi / 2 or t2 < -mpmath.pi / 2:
        t2 = (mpmath.pi if t2 > 0 else -mpmath.pi) - t2
        t1 = t1 + mpmath.pi
    while t1 > mpmath.pi:
        t1 -= 2 * mpmath.pi
    while t1 <= -mpmath.pi:
        t1 += 2 * mpmath.pi
    res = mpmath.norm(f(t1, t2) - v)
    assert res < mpmath.mpf(10) ** (-40), f"joint angles do not reproduce u: {res}"
    return t1, t2


def unit_axes(joints):
    return [(unit(j["axis1"]), unit(j["axis2"]), unit(j["rod_axis"])) for j in joints]


def solve_angles(S, axes, qm, guess=None):
    """The joint angles of q, link by link from the base (parents first)."""
    n = S.n
    th = [mpmath.mpf(0)] * (2 * n)
    for i in range(n):
        p = S.parents[i]
        Rp = mpmath.eye(3) if p < 0 else S.frames(th, axes)[0][p]
        v = Rp.T * S.f_u(qm[i], qm[n + i])
        a1, a2, d = axes[i]
        g = None if guess is None else (guess[2 * i], guess[2 * i + 1])
        th[2 * i], th[2 * i + 1] = solve_joint(S, a1, a2, d, v, g)
    return th


def evaluate(S, joints, q, qd, tau, forces):
    n = S.n
    axes = unit_axes(joints)
    qm = [mpmath.mpf(x) for x in q]
    qdm = mpvec(qd)
    th = solve_angles(S, axes, qm)
    Rs, dRs = S.frames(th, axes)
    eps = mpmath.mpf(10) ** (-40)
    for i in range(n):
        u = S.f_u(qm[i], qm[n + i])
        assert mpmath.norm(Rs[i].T * Rs[i] - mpmath.eye(3)) < eps
        assert mpmath.norm(Rs[i] * axes[i][2] - u) < eps
    # E(th, q) = [R_i(th) d_i - u_i(q)]: A = dE/dth, B = dE/dq
    A = mpmath.zeros(3 * n, 2 * n)
    B = mpmath.zeros(3 * n, 3 * n)
    for i in range(n):
        for (j, k), M in dRs[i].items():
            col = M * axes[i][2]
            for r in range(3):
                A[3 * i + r, 2 * j + k] = col[r]
        du = S.f_du(qm[i], qm[n + i])
        for r in range(3):
            B[3 * i + r, i] = -du[r, 0]
            B[3 * i + r, n + i] = -du[r, 1]
    At = A.T
    dth = -(mpmath.inverse(At * A) * (At * B))  # 2n x 3n
    assert mpmath.norm(A * dth + B) < eps, "implicit derivative inconsistent"
    th_dot = dth * qdm
    taum = mpvec([tau[i][k] for i in range(n) for k in range(2)])
    Q_motor = dth.T * taum
    omega = []
    for i in range(n):
        Rdot = mpmath.zeros(3, 3)
        for (j, k), M in dRs[i].items():
            Rdot += M * th_dot[2 * j + k]
        W = Rdot * Rs[i].T
        assert mpmath.norm(W + W.T) < eps
        omega.append([W[2, 1], W[0, 2], W[1, 0]])
    out_forces = []
    for fc in forces:
        p = S.point(fc["link"], sp.Rational(fc["fraction"]))
        Jp = p.jacobian(S.q)
        J = sp.lambdify(S.q, Jp, "mpmath")(*qm)
        F = mpvec(fc["force"])
        out_forces.append(dict(Q=J.T * F, power=dotv(F, J * qdm),
                               position=sp.lambdify(S.q, p, "mpmath")(*qm), velocity=J * qdm))
    return dict(theta=th, dtheta_dq=dth, theta_dot=th_dot, Q_motor=Q_motor, R=Rs, omega=omega,
                forces=out_forces)


def fd_check(S, joints, q, th0, dth):
    """theta(q) by root finding, differentiated by central differences at --dps digits."""
    n = S.n
    axes = unit_axes(joints)
    base = [mpmath.mpf(x) for x in q]
    h = mpmath.mpf(10) ** (-12)
    worst = mpmath.mpf(0)
    for c in range(2 * n):  # the angle coordinates (lengths do not enter)
        qp, qm_ = list(base), list(base)
        qp[c] += h
        qm_[c] -= h
        tp, tm = solve_angles(S, axes, qp, th0), solve_angles(S, axes, qm_, th0)
        for k in range(2 * n):
            worst = max(worst, abs((tp[k] - tm[k]) / (2 * h) - dth[k, c]))
    assert worst < mpmath.mpf(10) ** (-20), f"finite-difference check failed: {worst}"
    return worst


# --------------------------------------------------------------------------------------------
# cases
# --------------------------------------------------------------------------------------------
X, Y, Z = [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]


def neg(v):
    return [-x for x in v]


def default_joint():
    return dict(kind="cardan", axis1=Z, axis2=neg(Y), rod_axis=X)


def hip(side):
    return dict(kind="cardan", axis1=neg(Y), axis2=X if side == "left" else neg(X), rod_axis=neg(Z))


def knee():
    # hinge about +y, rod along -z; implied a2 = d x a1 = (-z) x y = +x
    return dict(kind="hinge", axis1=Y, axis2=X, rod_axis=neg(Z))


def quat_rot(a, b, c, d):
    """A rotation with rational entries from the integer quaternion (a, b, c, d)."""
    s = a * a + b * b + c * c + d * d
    return [[(a * a + b * b - c * c - d * d) / s, 2 * (b * c - a * d) / s, 2 * (b * d + a * c) / s],
            [2 * (b * c + a * d) / s, (a * a - b * b + c * c - d * d) / s, 2 * (c * d - a * b) / s],
            [2 * (b * d - a * c) / s, 2 * (c * d + a * b) / s, (a * a - b * b - c * c + d * d) / s]]


def oblique_joint(quat, hinge=False):
    R = quat_rot(*quat)
    cols = [[R[r][c] for r in range(3)] for c in range(3)]
    return dict(kind="hinge" if hinge else "cardan", axis1=cols[2], axis2=neg(cols[1]), rod_axis=cols[0])


def r4(x):
    return round(x, 4)


def nz(rng, a):
    x = 0.0
    while abs(x) < 0.1 * a:
        x = r4(rng.uniform(-a, a))
    return x


def state(rng, n, psi_ranges=None, phi_ranges=None):
    phi = [r4(rng.uniform(*(phi_ranges[i] if phi_ranges else (-3.0, 3.0)))) for i in range(n)]
    psi = [r4(rng.uniform(*(psi_ranges[i] if psi_ranges else (-1.2, 1.2)))) for i in range(n)]
    ll = [r4(rng.uniform(0.3, 0.8)) for _ in range(n)]
    qd = [nz(rng, 2.0) for _ in range(2 * n)] + [nz(rng, 0.5) for _ in range(n)]
    tau = [[nz(rng, 20.0), nz(rng, 20.0)] for _ in range(n)]
    return phi + psi + ll, qd, tau


def forces_for(rng, n):
    out = []
    for link, frac in [(n - 1, 1.0), (rng.randrange(n), 0.375), (0, 0.5)]:
        out.append(dict(link=link, fraction=frac, force=[nz(rng, 50.0) for _ in range(3)]))
    return out


def build_cases():
    cases = []
    rng = random.Random(1010)
    q, qd, tau = state(rng, 3)
    cases.append(dict(name="chain3_chart",
                      description="3-link chain, every joint the default (azimuth about z, then "
                                  "elevation about -y, rod along x): the root's angles are "
                                  "(phi, psi), its frame the chart frame.",
                      parents=[-1, 0, 1], joints=[default_joint()] * 3, q=q, qd=qd, tau=tau,
                      forces=forces_for(rng, 3)))
    rng = random.Random(2020)
    q, qd, tau = state(rng, 3, psi_ranges=[(-1.45, -1.0), (-1.5, -0.9), (-0.4, 0.3)],
                       phi_ranges=[(-0.6, 0.6), (2.5, 3.6), (-0.5, 0.5)])
    cases.append(dict(name="leg_z_up",
                      description="z-up leg: thigh on a left hip (flexion -y, abduction +x), "
                                  "shank on a knee hinge (+y), foot on an oblique Cardan joint; "
                                  "near the hanging pose.",
                      parents=[-1, 0, 1],
                      joints=[hip("left"), knee(), dict(kind="cardan", axis1=Y, axis2=Z, rod_axis=X)],
                      q=q, qd=qd, tau=tau, forces=forces_for(rng, 3)))
    rng = random.Random(3030)
    q, qd, tau = state(rng, 5, psi_ranges=[(0.9, 1.3), (-1.4, -0.9), (-1.4, -0.9), (-1.4, -0.9),
                                           (-1.4, -0.9)])
    cases.append(dict(name="tree_pelvis_knees",
                      description="Tree: a pelvis root (default joint) carrying two legs on hips "
                                  "(left, right) with knee hinges; the knees' parents are not "
                                  "root links (parents [-1,0,1,0,3]).",
                      parents=[-1, 0, 1, 0, 3],
                      joints=[default_joint(), hip("left"), knee(), hip("right"), knee()],
                      q=q, qd=qd, tau=tau, forces=forces_for(rng, 5)))
    rng = random.Random(4040)
    q, qd, tau = state(rng, 4)
    cases.append(dict(name="chain4_oblique",
                      description="4-link chain, every joint on oblique orthonormal axes (rational "
                                  "rotations), a hinge at link 3.",
                      parents=[-1, 0, 1, 2],
                      joints=[oblique_joint((1, 2, 3, 4)), oblique_joint((2, -1, 1, 3)),
                              oblique_joint((3, 1, -2, 1), hinge=True), oblique_joint((1, -3, 2, 2))],
                      q=q, qd=qd, tau=tau, forces=forces_for(rng, 4)))
    return cases


def tofloat(x):
    return float(x)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "..", "tests",
                                                  "data", "joints"))
    ap.add_argument("--dps", type=int, default=50)
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()
    mp.dps = args.dps
    os.makedirs(args.out, exist_ok=True)
    names = []
    cache = {}
    for c in build_cases():
        key = tuple(c["parents"])
        if key not in cache:
            cache[key] = Symbolic(c["parents"])
        S = cache[key]
        r = evaluate(S, c["joints"], c["q"], c["qd"], c["tau"], c["forces"])
        worst = fd_check(S, c["joints"], c["q"], r["theta"], r["dtheta_dq"])
        n = S.n
        # the root's world-z property of the chart joint: a motor on a1 = z gives Q_phi = tau
        for i, (p, j) in enumerate(zip(c["parents"], c["joints"])):
            if p < 0 and j == default_joint():
                row = r["dtheta_dq"][2 * i, :]
                for col in range(3 * n):
                    assert abs(row[col] - (1 if col == i else 0)) < mpmath.mpf(10) ** (-40)
        out = dict(name=c["name"], description=c["description"], parents=c["parents"],
                   joints=c["joints"], q=c["q"], qd=c["qd"], tau=c["tau"],
                   theta=[[tofloat(r["theta"][2 * i]), tofloat(r["theta"][2 * i + 1])] for i in range(n)],
                   theta_dot=[[tofloat(r["theta_dot"][2 * i]), tofloat(r["theta_dot"][2 * i + 1])]
                              for i in range(n)],
                   dtheta_dq=[[tofloat(r["dtheta_dq"][k, col]) for col in range(3 * n)]
                              for k in range(2 * n)],
                   R=[[[tofloat(r["R"][i][a, b]) for b in range(3)] for a in range(3)] for i in range(n)],
                   omega=[[tofloat(x) for x in w] for w in r["omega"]],
                   Q_motor=[tofloat(x) for x in r["Q_motor"]],
                   motor_power=tofloat(sum(r["Q_motor"][k] * mpmath.mpf(c["qd"][k]) for k in range(3 * n))),
                   forces=[dict(link=f["link"], fraction=f["fraction"], force=f["force"],
                                Q=[tofloat(x) for x in rf["Q"]], power=tofloat(rf["power"]),
                                position=[tofloat(x) for x in rf["position"]],
                                velocity=[tofloat(x) for x in rf["velocity"]])
                           for f, rf in zip(c["forces"], r["forces"])])
        fname = c["name"] + ".json"
        with open(os.path.join(args.out, fname), "w") as fh:
            json.dump(out, fh, indent=1)
            fh.write("\n")
        names.append(fname)
        if not args.quiet:
            print(f"{c['name']}: {n} links, finite-difference check {mpmath.nstr(worst, 3)}")
    with open(os.path.join(args.out, "cases.txt"), "w") as fh:
        fh.write("# written by tools/oracle/joints.py\n")
        for nm in names:
            fh.write(nm + "\n")
        # cases written by the one-off MuJoCo cross-check (tools/oracle/mujoco_joints.py)
        for nm in sorted(os.listdir(args.out)):
            if nm.startswith("mujoco_") and nm.endswith(".json"):
                fh.write(nm + "\n")


if __name__ == "__main__":
    main()
