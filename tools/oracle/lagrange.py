#!/usr/bin/python3
"""Symbolic oracle for the equations of motion of n-link spatial rod systems.

The equations are obtained *only* from the energies, by SymPy differentiation
of the kinetic energy T, the potential energy V and the Rayleigh function R,
through Lagrange's equations of the second kind

    d/dt(dT/dqdot) - dT/dq + dV/dq + dR/dqdot = Q .

No closed form of the mass matrix or of the velocity-dependent terms is written
by hand: the COM velocities are the symbolic Jacobians of the COM positions
times qdot.

Model (see tools/oracle/README.md):
  * n links, link i attached at the fixed origin (parent -1) or at the distal
    end of its parent (parent < i);
  * generalized coordinates q = [phi_1..phi_n, psi_1..psi_n, l_1..l_n]
    (absolute azimuth, absolute elevation, current length);
  * u_i = (cos psi cos phi, cos psi sin phi, sin psi),
    p_i = p_parent + l_parent u_parent (0 for a root), c_i = p_i + n_i l_i u_i;
  * T = sum 1/2 m |dc/dt|^2 + 1/2 I (psidot^2 + cos^2 psi phidot^2),
    V = sum -m g.c + 1/2 k (l - l0)^2,  R = sum 1/2 c ldot^2.

Splitting:  M(q) qdd + coriolis(q, qd) + gravity(q) + elastic(q) + damping(qd) = Q.

Usage as a module:

    from lagrange import Link, make_system
    sys = make_system([Link(parent=-1, mass=1.0, inertia=0.1, com_ratio=0.5,
                            rest_length=1.0, stiffness=100.0, damping=1.0)],
                      g=(0.0, 0.0, -9.81))
    r = sys.evaluate_mp(q, qd, Q, dps=50)   # dict of mpmath values
    r = sys.evaluate(q, qd, Q)               # dict of numpy arrays (float path)
    sol = scipy.integrate.solve_ivp(sys.rhs_factory(Q_func), ...)

Self-test:  /usr/bin/python3 tools/oracle/lagrange.py --selftest
"""

from __future__ import annotations

import functools
import sys as _sys
import time
from dataclasses import dataclass, field, asdict
from typing import Callable, Optional, Sequence

import mpmath
import numpy as np
import sympy as sp

DEFAULT_G = (0.0, 0.0, -9.81)


# --------------------------------------------------------------------------
# System description
# --------------------------------------------------------------------------
@dataclass
class Link:
    parent: int = -1
    mass: float = 1.0
    inertia: float = 0.0
    com_ratio: float = 0.5
    rest_length: float = 1.0
    stiffness: float = 0.0
    damping: float = 0.0
    name: str = ""

    def as_dict(self) -> dict:
        return {
            "name": self.name,
            "parent": int(self.parent),
            "mass": self.mass,
            "inertia": self.inertia,
            "com_ratio": self.com_ratio,
            "rest_length": self.rest_length,
            "stiffness": self.stiffness,
            "damping": self.damping,
        }


def _check_parents(parents: Sequence[int]) -> tuple:
    parents = tuple(int(p) for p in parents)
    for i, p in enumerate(parents):
        if not (p == -1 or 0 <= p < i):
            raise ValueError(f"link {i}: parent must be -1 or in [0, {i}), got {p}")
    if not parents:
        raise ValueError("at least one link is required")
    return parents


# --------------------------------------------------------------------------
# Symbolic derivation (parameters symbolic, cached per topology)
# --------------------------------------------------------------------------
class SymbolicModel:
    """Symbolic equations of motion for a topology (tuple of parent indices).

    All physical parameters and the gravity vector are symbols, so one
    derivation serves every parameter set with that topology.

    Attributes
    ----------
    q, qd, qdd : lists of 3n symbols (block order phi, psi, l)
    params     : list of 6n+3 symbols [m.., I.., n.., l0.., k.., c.., gx, gy, gz]
    T, V, R    : energies / Rayleigh function
    p          : generalized momenta dT/dqd (list of 3n)
    M          : sympy Matrix 3n x 3n, d2T/dqd2
    coriolis, gravity, elastic, damping : lists of 3n expressions
    proximal, distal, com : lists of 3-vectors (sympy Matrix) per link
    """

    def __init__(self, parents: Sequence[int]):
        t0 = time.perf_counter()
        self.parents = _check_parents(parents)
        n = self.n = len(self.parents)
        idx = range(1, n + 1)
        phi = [sp.Symbol(f"phi_{i}", real=True) for i in idx]
        psi = [sp.Symbol(f"psi_{i}", real=True) for i in idx]
        ll = [sp.Symbol(f"l_{i}", positive=True) for i in idx]
        phid = [sp.Symbol(f"phid_{i}", real=True) for i in idx]
        psid = [sp.Symbol(f"psid_{i}", real=True) for i in idx]
        ld = [sp.Symbol(f"ld_{i}", real=True) for i in idx]
        self.q = phi + psi + ll
        self.qd = phid + psid + ld
        self.qdd = [sp.Symbol(f"{s.name.split('_')[0]}dd_{s.name.split('_')[1]}", real=True)
                    for s in self.q]
        m = [sp.Symbol(f"m_{i}", positive=True) for i in idx]
        inert = [sp.Symbol(f"I_{i}", nonnegative=True) for i in idx]
        nr = [sp.Symbol(f"n_{i}", nonnegative=True) for i in idx]
        l0 = [sp.Symbol(f"l0_{i}", positive=True) for i in idx]
        k = [sp.Symbol(f"k_{i}", nonnegative=True) for i in idx]
        c = [sp.Symbol(f"c_{i}", nonnegative=True) for i in idx]
        g = [sp.Symbol(s, real=True) for s in ("g_x", "g_y", "g_z")]
        self.sym = dict(phi=phi, psi=psi, l=ll, phid=phid, psid=psid, ld=ld,
                        m=m, I=inert, n=nr, l0=l0, k=k, c=c, g=g)
        self.params = m + inert + nr + l0 + k + c + g
        gvec = sp.Matrix(g)

        # --- positions -----------------------------------------------------
        u = [sp.Matrix([sp.cos(psi[i]) * sp.cos(phi[i]),
                        sp.cos(psi[i]) * sp.sin(phi[i]),
                        sp.sin(psi[i])]) for i in range(n)]
        prox, dist, com = [], [], []
        for i, par in enumerate(self.parents):
            p_i = sp.zeros(3, 1) if par < 0 else dist[par]
            prox.append(p_i)
            dist.append(p_i + ll[i] * u[i])
            com.append(p_i + nr[i] * ll[i] * u[i])
        self.proximal, self.distal, self.com = prox, dist, com

        # --- velocities by symbolic differentiation of the positions ---------
        qv = sp.Matrix(self.q)
        qdv = sp.Matrix(self.qd)
        vel = [ci.jacobian(qv) * qdv for ci in com]
        self.com_velocity = vel

        half = sp.Rational(1, 2)
        T = 0
        for i in range(n):
            T += half * m[i] * (vel[i].T * vel[i])[0, 0]
            T += half * inert[i] * (psid[i] ** 2 + sp.cos(psi[i]) ** 2 * phid[i] ** 2)
        Vg = sum(-m[i] * (gvec.T * com[i])[0, 0] for i in range(n))
        Ve = sum(half * k[i] * (ll[i] - l0[i]) ** 2 for i in range(n))
        R = sum(half * c[i] * ld[i] ** 2 for i in range(n))
        self.T, self.Vg, self.Ve, self.R = T, Vg, Ve, R
        self.V = Vg + Ve

        # --- Lagrange's equations of the second kind -------------------------
        N = 3 * n
        # generalized momenta p_j = dT/dqd_j
        self.p = [sp.diff(T, s) for s in self.qd]
        # d/dt p_j = sum_k dp_j/dq_k qd_k + sum_k dp_j/dqd_k qdd_k ;
        # the qdd part defines M, the rest (minus dT/dq) is the quadratic part.
        Mrows = []
        cor = []
        for j in range(N):
            pj = self.p[j]
            Mrows.append([sp.diff(pj, s) for s in self.qd])
            dpdt_noacc = sum((sp.diff(pj, self.q[kk]) * self.qd[kk] for kk in range(N)),
                             sp.Integer(0))
            cor.append(dpdt_noacc - sp.diff(T, self.q[j]))
        self.M = sp.Matrix(Mrows)
        self.coriolis = cor
        self.gravity = [sp.diff(Vg, s) for s in self.q]
        self.elastic = [sp.diff(Ve, s) for s in self.q]
        self.damping = [sp.diff(R, s) for s in self.qd]
        self.derive_seconds = time.perf_counter() - t0
        self._lambdas = {}

    # ---------------------------------------------------------------------
    def equations(self) -> list:
        """Left-hand sides M qdd + coriolis + gravity + elastic + damping (3n)."""
        qdd = sp.Matrix(self.qdd)
        Mq = self.M * qdd
        return [Mq[j] + self.coriolis[j] + self.gravity[j] + self.elastic[j]
                + self.damping[j] for j in range(3 * self.n)]

    def lagrange_raw(self) -> list:
        """Lagrange's equations written literally with a time variable:
        q_j -> q_j(t), d/dt by sympy, then back to plain symbols.
        Independent of the splitting used in __init__ (used by the self-test)."""
        t = sp.Symbol("t")
        fq = [sp.Function(s.name)(t) for s in self.q]
        to_t = {s: f for s, f in zip(self.q, fq)}
        to_t.update({s: f.diff(t) for s, f in zip(self.qd, fq)})
        back = {}
        for s, sd, sdd, f in zip(self.q, self.qd, self.qdd, fq):
            back[f.diff(t, 2)] = sdd
            back[f.diff(t)] = sd
        for s, f in zip(self.q, fq):
            back[f] = s
        out = []
        for j in range(3 * self.n):
            dTdqd = sp.diff(self.T, self.qd[j]).subs(to_t)
            term = sp.diff(dTdqd, t)
            term = term.subs(back)  # replace derivatives first (dict order)
            term = term - sp.diff(self.T, self.q[j]) + sp.diff(self.V, self.q[j]) \
                + sp.diff(self.R, self.qd[j])
            out.append(term)
        return out

    def expression_size(self) -> dict:
        ops = lambda es: sum(sp.count_ops(e, visual=False) for e in es)
        return {
            "T": sp.count_ops(self.T),
            "M": ops(list(self.M)),
            "coriolis": ops(self.coriolis),
        }

    # ---------------------------------------------------------------------
    def _lambdify(self, module: str):
        if module in self._lambdas:
            return self._lambdas[module]
        args = [self.q, self.qd, self.params]
        N = 3 * self.n
        dyn_exprs = list(self.M) + self.coriolis + self.gravity + self.elastic + self.damping
        en_exprs = [self.T, self.V]
        mods = "mpmath" if module == "mpmath" else "numpy"
        f_dyn = sp.lambdify(args, dyn_exprs, modules=mods, cse=True)
        f_en = sp.lambdify(args, en_exprs, modules=mods, cse=True)
        self._lambdas[module] = (f_dyn, f_en)
        return self._lambdas[module]


@functools.lru_cache(maxsize=None)
def derive(parents: tuple) -> SymbolicModel:
    """Symbolic model for a topology, cached."""
    return SymbolicModel(parents)


# --------------------------------------------------------------------------
# Numerical system (parameters bound)
# --------------------------------------------------------------------------
class System:
    """A system with numeric parameters; evaluates the symbolic model."""

    def __init__(self, links: Sequence[Link], g=DEFAULT_G):
        self.links = [l if isinstance(l, Link) else Link(**l) for l in links]
        self.g = tuple(float(x) for x in g)
        if len(self.g) != 3:
            raise ValueError("gravity must have 3 components")
        for i, l in enumerate(self.links):
            if not l.mass > 0:
                raise ValueError(f"link {i}: mass must be > 0")
            if not l.inertia >= 0:
                raise ValueError(f"link {i}: inertia must be >= 0")
            if not 0 <= l.com_ratio <= 1:
                raise ValueError(f"link {i}: com_ratio must be in [0,1]")
            if not l.rest_length > 0:
                raise ValueError(f"link {i}: rest_length must be > 0")
            if not (l.stiffness >= 0 and l.damping >= 0):
                raise ValueError(f"link {i}: stiffness and damping must be >= 0")
        self.parents = tuple(l.parent for l in self.links)
        self.model = derive(_check_parents(self.parents))
        self.n = len(self.links)
        self.ndof = 3 * self.n
        L = self.links
        self.param_values = ([l.mass for l in L] + [l.inertia for l in L]
                             + [l.com_ratio for l in L] + [l.rest_length for l in L]
                             + [l.stiffness for l in L] + [l.damping for l in L]
                             + list(self.g))
        self.param_values = [float(x) for x in self.param_values]

    # ---- symbolic with numbers substituted (exact rationals of the doubles)
    def substituted(self, expr):
        sub = {s: sp.Rational(v) for s, v in zip(self.model.params, self.param_values)}
        return sp.sympify(expr).xreplace(sub)

    # ---- high precision path ----------------------------------------------
    def evaluate_mp(self, q, qd, Q=None, dps: int = 50) -> dict:
        """Evaluate everything with mpmath at `dps` digits.

        Inputs are converted exactly (mpf(float) is exact for doubles; strings
        are parsed at the working precision). Returns a dict with mpmath
        matrices / mpf values: M, coriolis, gravity, elastic, damping, h,
        kinetic_energy, potential_energy and (if Q given or not: Q=0) qdd.
        """
        f_dyn, f_en = self.model._lambdify("mpmath")
        N = self.ndof
        with mpmath.workdps(dps):
            cv = lambda x: mpmath.mpf(x)
            qv = [cv(x) for x in q]
            qdv = [cv(x) for x in qd]
            pv = [cv(x) for x in self.param_values]
            Qv = [cv(x) for x in (Q if Q is not None else [0] * N)]
            if len(qv) != N or len(qdv) != N or len(Qv) != N:
                raise ValueError("q, qd, Q must have length 3n")
            out = f_dyn(qv, qdv, pv)
            out = [mpmath.mpf(x) for x in out]
            M = mpmath.matrix(N, N)
            for a in range(N):
                for b in range(N):
                    M[a, b] = out[a * N + b]
            off = N * N
            cor = out[off:off + N]
            grav = out[off + N:off + 2 * N]
            ela = out[off + 2 * N:off + 3 * N]
            dam = out[off + 3 * N:off + 4 * N]
            h = [cor[j] + grav[j] + ela[j] + dam[j] for j in range(N)]
            rhs = mpmath.matrix([Qv[j] - h[j] for j in range(N)])
            qdd = mpmath.lu_solve(M, rhs)
            T, V = [mpmath.mpf(x) for x in f_en(qv, qdv, pv)]
            return {
                "M": M, "coriolis": cor, "gravity": grav, "elastic": ela,
                "damping": dam, "h": h, "qdd": [qdd[j] for j in range(N)],
                "kinetic_energy": T, "potential_energy": V, "Q": Qv,
                "dps": dps,
            }

    def energies_mp(self, q, qd, dps: int = 50):
        _, f_en = self.model._lambdify("mpmath")
        with mpmath.workdps(dps):
            cv = mpmath.mpf
            T, V = f_en([cv(x) for x in q], [cv(x) for x in qd],
                        [cv(x) for x in self.param_values])
            return mpmath.mpf(T), mpmath.mpf(V)

    # ---- fast float path ----------------------------------------------------
    def _np_dyn(self, q, qd):
        f_dyn, _ = self.model._lambdify("numpy")
        N = self.ndof
        out = np.array([float(x) for x in f_dyn(list(q), list(qd), self.param_values)])
        M = out[:N * N].reshape(N, N)
        off = N * N
        return (M, out[off:off + N], out[off + N:off + 2 * N],
                out[off + 2 * N:off + 3 * N], out[off + 3 * N:off + 4 * N])

    def evaluate(self, q, qd, Q=None) -> dict:
        """Float (numpy) evaluation; same keys as evaluate_mp, numpy arrays."""
        q = np.asarray(q, dtype=float)
        qd = np.asarray(qd, dtype=float)
        N = self.ndof
        Qv = np.zeros(N) if Q is None else np.asarray(Q, dtype=float)
        M, cor, grav, ela, dam = self._np_dyn(q, qd)
        h = cor + grav + ela + dam
        qdd = np.linalg.solve(M, Qv - h)
        _, f_en = self.model._lambdify("numpy")
        T, V = (float(x) for x in f_en(list(q), list(qd), self.param_values))
        return {"M": M, "coriolis": cor, "gravity": grav, "elastic": ela,
                "damping": dam, "h": h, "qdd": qdd, "kinetic_energy": T,
                "potential_energy": V, "Q": Qv}

    def accelerations(self, q, qd, Q=None) -> np.ndarray:
        """qdd = M^{-1} (Q - h), float path."""
        M, cor, grav, ela, dam = self._np_dyn(q, qd)
        Qv = np.zeros(self.ndof) if Q is None else np.asarray(Q, dtype=float)
        return np.linalg.solve(M, Qv - (cor + grav + ela + dam))

    def energy(self, q, qd) -> tuple:
        _, f_en = self.model._lambdify("numpy")
        T, V = f_en(list(q), list(qd), self.param_values)
        return float(T), float(V)

    def rhs_factory(self, Q: Optional[Callable] = None) -> Callable:
        """Return f(t, y) for scipy.integrate.solve_ivp with y = [q, qd].

        Q may be None (unforced), an array (constant), or a callable
        Q(t, q, qd) -> array of length 3n.
        """
        N = self.ndof
        if Q is None:
            Qf = lambda t, q, qd: np.zeros(N)
        elif callable(Q):
            Qf = Q
        else:
            Qc = np.asarray(Q, dtype=float)
            Qf = lambda t, q, qd: Qc

        def f(t, y):
            q, qd = y[:N], y[N:]
            return np.concatenate([qd, self.accelerations(q, qd, Qf(t, q, qd))])

        return f


def make_system(links: Sequence, g=DEFAULT_G) -> System:
    """Build a System from a list of Link (or dicts with Link's fields)."""
    return System(links, g)


def system_from_json(obj: dict) -> System:
    """Build a System from an oracle-case JSON object (see README)."""
    links = [Link(parent=d["parent"], mass=d["mass"], inertia=d["inertia"],
                  com_ratio=d["com_ratio"], rest_length=d["rest_length"],
                  stiffness=d["stiffness"], damping=d["damping"],
                  name=d.get("name", "")) for d in obj["links"]]
    return System(links, obj.get("g", DEFAULT_G))


# --------------------------------------------------------------------------
# Self-test
# --------------------------------------------------------------------------
def selftest(verbose: bool = True) -> None:
    """Single-link equations vs. the known corrected closed form (symbolic)."""
    mdl = SymbolicModel((-1,))
    s = mdl.sym
    phi, psi, l = s["phi"][0], s["psi"][0], s["l"][0]
    phid, psid, ld = s["phid"][0], s["psid"][0], s["ld"][0]
    phidd, psidd, ldd = mdl.qdd
    m, I, n, l0, k, c = (s[x][0] for x in ("m", "I", "n", "l0", "k", "c"))
    g = sp.Symbol("g", positive=True)
    gsub = {s["g"][0]: 0, s["g"][1]: 0, s["g"][2]: -g}  # default gravity (0,0,-g)

    eqs = [e.xreplace(gsub) for e in mdl.equations()]
    rate_products = [phid * psid, phid ** 2, psid ** 2, ld * phid, ld * psid]
    tidy = lambda x: sp.factor(sp.trigsimp(sp.factor(x)))
    shown = [sp.collect(sp.expand(e), list(mdl.qdd) + rate_products, func=tidy) for e in eqs]
    J = I + m * n ** 2 * l ** 2
    cp, sn = sp.cos(psi), sp.sin(psi)
    expected = [
        J * cp ** 2 * phidd + 2 * m * n ** 2 * l * cp ** 2 * ld * phid
        - 2 * J * cp * sn * phid * psid,
        J * psidd + J * cp * sn * phid ** 2 + 2 * m * n ** 2 * l * ld * psid
        + g * m * n * l * cp,
        m * n ** 2 * ldd - m * n ** 2 * l * (cp ** 2 * phid ** 2 + psid ** 2)
        + g * m * n * sn + k * (l - l0) + c * ld,
    ]
    names = ["phi", "psi", "l"]
    if verbose:
        print("Single-link equations derived by Lagrange (g = (0,0,-g)):")
        for nm, e in zip(names, shown):
            print(f"  [{nm}]  {e} = Q_{nm}")
        print("Energies:")
        print("  T =", sp.simplify(mdl.T))
        print("  V =", sp.simplify(mdl.V.xreplace(gsub)))
        print("  R =", mdl.R)
    for nm, e, ex in zip(names, eqs, expected):
        d = sp.simplify(sp.expand_trig(sp.expand(e - ex)))
        assert d == 0, f"single-link {nm} row mismatch: {d}"
    # literal Lagrange with q(t) and sympy d/dt must agree with the split form
    raw = mdl.lagrange_raw()
    for nm, e, r in zip(names, mdl.equations(), raw):
        d = sp.simplify(sp.expand(e - r))
        assert d == 0, f"single-link {nm}: split form != literal d/dt form: {d}"
    # M symmetric by construction, T = 1/2 qd^T M qd symbolically
    qdv = sp.Matrix(mdl.qd)
    assert sp.simplify((qdv.T * mdl.M * qdv)[0, 0] / 2 - mdl.T) == 0
    assert sp.simplify(mdl.M - mdl.M.T) == sp.zeros(3, 3)
    if verbose:
        print("selftest (1 link): derived equations == corrected closed form: OK")

    # two-link chain: split form vs literal time-derivative form (symbolic)
    mdl2 = SymbolicModel((-1, 0))
    for j, (e, r) in enumerate(zip(mdl2.equations(), mdl2.lagrange_raw())):
        d = sp.expand(e - r)
        assert d == 0, f"two-link row {j}: split form != literal d/dt form"
    if verbose:
        print("selftest (2 links): split form == literal d/dt Lagrange form: OK")

    # numeric: mp path vs float path on a tree
    links = [Link(-1, 2.0, 0.1, 0.4, 0.8, 100.0, 2.0), Link(0, 1.0, 0.0, 1.0, 0.5, 0.0, 0.0),
             Link(0, 1.5, 0.05, 0.5, 0.6, 50.0, 1.0)]
    sysn = make_system(links, g=(1.3, -2.1, -9.5))
    q = [0.3, -1.1, 2.0, 0.4, -0.7, 0.2, 0.85, 0.45, 0.62]
    qd = [0.5, -0.2, 0.3, 0.1, 0.7, -0.4, 0.05, -0.1, 0.2]
    Q = [1, 2, 3, -1, -2, -3, 0.5, 0.25, -0.5]
    rm = sysn.evaluate_mp(q, qd, Q)
    rf = sysn.evaluate(q, qd, Q)
    err = max(abs(float(a) - b) for a, b in zip(rm["qdd"], rf["qdd"]))
    assert err < 1e-9, err
    if verbose:
        print(f"selftest (tree): float path vs mpmath path max |dqdd| = {err:.2e}: OK")

    # float path + SciPy: conservative system keeps T + V constant
    from scipy.integrate import solve_ivp
    cons = make_system([Link(-1, 2.0, 0.1, 0.4, 0.8, 300.0, 0.0),
                        Link(0, 1.0, 0.0, 1.0, 0.5, 200.0, 0.0)], g=(1.3, -2.1, -9.5))
    y0 = np.array([0.3, -1.1, 0.4, -0.7, 0.85, 0.45, 0.5, -0.2, 0.3, 0.1, 0.05, -0.1])
    sol = solve_ivp(cons.rhs_factory(), (0.0, 1.0), y0, method="DOP853",
                    rtol=1e-11, atol=1e-12)
    E = [sum(cons.energy(y[:6], y[6:])) for y in sol.y.T]
    drift = max(abs(e - E[0]) for e in E) / max(1.0, abs(E[0]))
    assert sol.success and drift < 1e-7, drift
    if verbose:
        print(f"selftest (ODE, conservative 2-link): relative energy drift {drift:.1e}: OK")


if __name__ == "__main__":
    if "--selftest" in _sys.argv[1:]:
        selftest()
    else:
        print(__doc__)
