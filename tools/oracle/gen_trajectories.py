#!/usr/bin/python3
"""Generate reference trajectories for the exodyn simulator.

    /usr/bin/python3 tools/oracle/gen_trajectories.py [--out tests/data/trajectories]
        [--rtol 1e-13] [--atol 1e-13] [--only NAME ...] [--verify] [--quiet]

The equations of motion come from tools/oracle/lagrange.py (Lagrange's equations
of the second kind, derived by SymPy from T, V and R). This script adds the
simulation inputs of docs/simulation.md: signal or PD torques on the angles,
elastic or prescribed lengths, axial forces. It integrates with SciPy's
solve_ivp(method="DOP853", rtol = atol = 1e-13 by default), samples every
dt_out = 0.01 s (t_eval, i.e. DOP853's dense output), and writes one JSON
file per case plus cases.txt. The output is deterministic.

Semantics (the contract that the C++ simulator mirrors):
  * q = [phi_1..phi_n, psi_1..psi_n, l_1..l_n]. Generalized forces on phi_i and
    psi_i are `torque_phi` and `torque_psi`: a signal, or a PD motor
    kp (ref(t) - angle) + kd (ref'(t) - rate) with ref' the exact derivative.
  * "elastic" link: l_i is free, with spring k_i, damper c_i and the axial
    generalized force `axial_force`(t) on the l_i row.
  * "prescribed" link: l_i(t) = rest_length_i + delta_length_i(t), and its rate and
    acceleration are exact. That link's spring and damper are dropped from V and R.
    The free accelerations solve M_ff qdd_f = Q_f - h_f - M_fp qdd_p.
    The axial force that imposes the length is F_i = (M qdd + h)_{l_i}.
  * The prescribed entries of q0/qd0 are overwritten by l0 + dl(0) and dl'(0).

Checks (the script fails when one does not hold):
  * |cos psi| >= 0.05 and l > l0/2 at every sample;
  * power balance: the ODE also integrates W_in = int sum Q_r qdot_r (free
    coordinates), W_F = int sum F_i ldot_i (prescribed links) and
    W_d = int sum c_i ldot_i^2 (elastic links). E(t) - E(0) must equal
    W_in + W_F - W_d at every sample;
  * for a case without inputs and damping, E itself is conserved;
  * after the JSON is written and parsed again, every prescribed length and
    rate equals rest_length + dl(t) and dl'(t) bit for bit.
  * --verify also reruns every case with DOP853 at rtol = atol = 2.5e-14 and
    with Radau (implicit, independent) at 1e-13 to estimate the reference error,
    and with the initial free state perturbed by 1e-10 (sensitivity).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import lagrange as lg  # noqa: E402

G0 = (0.0, 0.0, -9.81)
DT_OUT = 0.01
PSI_MARGIN = 0.05  # |cos psi| must stay above this


# --------------------------------------------------------------------------
# signals and torques (JSON dicts)
# --------------------------------------------------------------------------
def const(c=0.0):
    return {"kind": "constant", "value": float(c)}


def sine(offset, amplitude, omega, phase=0.0):
    return {"kind": "sine", "offset": float(offset), "amplitude": float(amplitude),
            "omega": float(omega), "phase": float(phase)}


def pd(reference, kp, kd):
    return {"kind": "pd", "reference": reference, "kp": float(kp), "kd": float(kd)}


def signal_eval(s, t):
    """(value, rate, acceleration) of a signal at t, the same operation order as
    exodyn::Signal::eval."""
    kind = s["kind"]
    if kind == "constant":
        return s["value"], 0.0, 0.0
    if kind == "sine":
        arg = s["omega"] * t + s["phase"]
        sn, cs = math.sin(arg), math.cos(arg)
        a, w = s["amplitude"], s["omega"]
        return s["offset"] + a * sn, a * w * cs, -a * w * w * sn
    raise ValueError(f"unknown signal kind {kind!r}")


def torque_eval(spec, t, angle, rate):
    if spec["kind"] == "pd":
        v, r, _ = signal_eval(spec["reference"], t)
        return spec["kp"] * (v - angle) + spec["kd"] * (r - rate)
    return signal_eval(spec, t)[0]


def is_zero_input(spec):
    return spec["kind"] == "constant" and spec["value"] == 0.0


# --------------------------------------------------------------------------
# cases
# --------------------------------------------------------------------------
def link(name, parent, mass, inertia, com_ratio, rest_length, stiffness, damping,
         torque_phi=None, torque_psi=None, length_mode="elastic", axial_force=None,
         delta_length=None):
    return {
        "name": name, "parent": int(parent), "mass": float(mass), "inertia": float(inertia),
        "com_ratio": float(com_ratio), "rest_length": float(rest_length),
        "stiffness": float(stiffness), "damping": float(damping),
        "inputs": {
            "torque_phi": torque_phi or const(),
            "torque_psi": torque_psi or const(),
            "length_mode": length_mode,
            "axial_force": axial_force or const(),
            "delta_length": delta_length or const(),
        },
    }


def build_cases():
    cases = []

    # 1 ---------------------------------------------------------------------
    # A spinning two-link chain (a conical double pendulum): the angular
    # momentum about z keeps both links away from the pole psi = -pi/2.
    cases.append({
        "name": "free_springs_2link",
        "description": "two-link chain, no inputs, springs on both links, no damping, "
                       "spinning about the vertical with nonzero initial rates; "
                       "default gravity; T + V is conserved",
        "g": list(G0),
        "links": [
            link("upper", -1, 2.0, 0.06, 0.45, 0.5, 4000.0, 0.0),
            link("lower", 0, 1.5, 0.04, 0.5, 0.45, 3000.0, 0.0),
        ],
        "q0": [0.2, 0.5, -0.6, -0.75, 0.51, 0.455],
        "qd0": [4.2, 4.5, 0.3, -0.4, 0.2, -0.15],
        "t_end": 2.0,
    })

    # 2 ---------------------------------------------------------------------
    cases.append({
        "name": "forced_2link",
        "description": "two-link chain with sine axial forces on both links, sine torques "
                       "on phi and psi of link 1, a constant psi torque on link 2, "
                       "damping on link 2; default gravity",
        "g": list(G0),
        "links": [
            link("upper", -1, 2.5, 0.07, 0.42, 0.55, 5000.0, 0.0,
                 torque_phi=sine(0.5, 2.0, 3.0, 0.2),
                 torque_psi=sine(4.0, 3.0, 5.0, -0.4),
                 axial_force=sine(0.0, 40.0, 25.0, 0.0)),
            link("lower", 0, 1.2, 0.03, 0.5, 0.4, 2500.0, 15.0,
                 torque_psi=const(1.5),
                 axial_force=sine(0.0, 15.0, 40.0, 0.7)),
        ],
        "q0": [-0.3, -0.1, -0.5, -0.7, 0.56, 0.405],
        "qd0": [4.0, 4.4, -0.2, 0.3, -0.1, 0.2],
        "t_end": 2.0,
    })

    # 3 ---------------------------------------------------------------------
    cases.append({
        "name": "prescribed_3link",
        "description": "three-link chain; link 1 elastic with a spring and a PD motor on psi "
                       "tracking a sine; links 2 and 3 prescribed dl = A sin(wt + phase) "
                       "(their nonzero stiffness and damping must be ignored); "
                       "spinning about the vertical; default gravity",
        "g": list(G0),
        "links": [
            link("upper", -1, 3.0, 0.08, 0.45, 0.5, 6000.0, 8.0,
                 torque_psi=pd(sine(-0.5, 0.2, 3.0, 0.3), 150.0, 6.0)),
            link("middle", 0, 2.0, 0.05, 0.5, 0.45, 3000.0, 10.0, length_mode="prescribed",
                 delta_length=sine(0.0, 0.015, 12.0, 0.4)),
            link("lower", 1, 1.0, 0.02, 0.4, 0.35, 2000.0, 5.0, length_mode="prescribed",
                 delta_length=sine(0.0, 0.01, 18.0, -1.1)),
        ],
        # the length entries of links 2 and 3 are overwritten (kept consistent here)
        "q0": [0.1, 0.25, 0.4, -0.55, -0.7, -0.8, 0.502, 0.0, 0.0],
        "qd0": [4.0, 4.3, 4.6, 0.2, -0.3, 0.25, 0.1, 0.0, 0.0],
        "t_end": 2.0,
    })

    # 4 ---------------------------------------------------------------------
    # g along -x: a hanging leg points to u = (-1, 0, 0), i.e. phi = pi, psi = 0.
    pi = math.pi
    cases.append({
        "name": "tree_pd_forest",
        "description": "two 2-link legs hanging from the base (parents -1,0,-1,2), "
                       "g = (-9.81,0,0) so hanging is phi = pi, psi = 0; PD motors on all "
                       "angles tracking sines; right knee link prescribed, others elastic",
        "g": [-9.81, 0.0, 0.0],
        "links": [
            link("left_thigh", -1, 7.0, 0.12, 0.43, 0.45, 9000.0, 20.0,
                 torque_phi=pd(sine(pi, 0.25, 4.0, 0.0), 300.0, 10.0),
                 torque_psi=pd(sine(0.05, 0.15, 3.0, 0.5), 300.0, 10.0)),
            link("left_shank", 0, 3.5, 0.05, 0.43, 0.43, 8000.0, 0.0,
                 torque_phi=pd(sine(pi + 0.1, 0.3, 4.0, -0.6), 120.0, 4.0),
                 torque_psi=pd(sine(-0.05, 0.1, 5.0, 0.0), 120.0, 4.0)),
            link("right_thigh", -1, 7.0, 0.12, 0.43, 0.45, 9000.0, 0.0,
                 torque_phi=pd(sine(pi, 0.25, 4.0, pi), 300.0, 10.0),
                 torque_psi=pd(sine(-0.05, 0.15, 3.0, 2.0), 300.0, 10.0)),
            link("right_shank", 2, 3.5, 0.05, 0.43, 0.43, 8000.0, 25.0,
                 length_mode="prescribed", delta_length=sine(0.0, 0.02, 8.0, 0.3),
                 torque_phi=pd(sine(pi + 0.1, 0.3, 4.0, 2.5), 120.0, 4.0),
                 torque_psi=pd(sine(0.05, 0.1, 5.0, 1.0), 120.0, 4.0)),
        ],
        "q0": [pi, pi + 0.05, pi - 0.05, pi + 0.1,
               0.1, -0.05, 0.0, 0.08,
               0.457, 0.434, 0.456, 0.0],
        "qd0": [0.5, -0.3, -0.4, 0.2, 0.2, 0.1, -0.3, 0.0, 0.05, 0.0, -0.05, 0.0],
        "t_end": 1.5,
    })
    return cases


# --------------------------------------------------------------------------
# simulation
# --------------------------------------------------------------------------
class CheckError(RuntimeError):
    pass


def check(cond, msg):
    if not cond:
        raise CheckError(msg)


class Simulation:
    """Oracle dynamics plus the inputs of one case."""

    def __init__(self, case):
        self.case = case
        L = case["links"]
        n = self.n = len(L)
        N = self.N = 3 * n
        self.inputs = [d["inputs"] for d in L]
        self.presc = [i for i in range(n) if self.inputs[i]["length_mode"] == "prescribed"]
        for i in range(n):
            check(self.inputs[i]["length_mode"] in ("elastic", "prescribed"),
                  f"link {i}: bad length_mode")
        self.elastic = [i for i in range(n) if i not in self.presc]
        pidx = [2 * n + i for i in self.presc]
        self.pidx = np.array(pidx, dtype=int)
        self.fidx = np.array([j for j in range(N) if j not in pidx], dtype=int)
        # the dynamics system: a prescribed link's spring and damper are dropped
        links = []
        for i, d in enumerate(L):
            k, c = (0.0, 0.0) if i in self.presc else (d["stiffness"], d["damping"])
            links.append(lg.Link(parent=d["parent"], mass=d["mass"], inertia=d["inertia"],
                                 com_ratio=d["com_ratio"], rest_length=d["rest_length"],
                                 stiffness=k, damping=c, name=d["name"]))
        self.system = lg.make_system(links, g=case["g"])
        self.l0 = [d["rest_length"] for d in L]
        self.c = [d["damping"] for d in L]

    # -- prescribed lengths -------------------------------------------------
    def prescribed(self, t):
        lp, ldp, lddp = [], [], []
        for i in self.presc:
            v, r, a = signal_eval(self.inputs[i]["delta_length"], t)
            lp.append(self.l0[i] + v)
            ldp.append(r)
            lddp.append(a)
        return np.array(lp), np.array(ldp), np.array(lddp)

    def full_state(self, t, qf, qdf):
        q = np.empty(self.N)
        qd = np.empty(self.N)
        q[self.fidx] = qf
        qd[self.fidx] = qdf
        lp, ldp, lddp = self.prescribed(t)
        q[self.pidx] = lp
        qd[self.pidx] = ldp
        return q, qd, lddp

    def initial_state(self):
        q = np.array(self.case["q0"], dtype=float)
        qd = np.array(self.case["qd0"], dtype=float)
        lp, ldp, _ = self.prescribed(0.0)
        q[self.pidx] = lp
        qd[self.pidx] = ldp
        return q, qd

    # -- inputs ------------------------------------------------------------
    def generalized_inputs(self, t, q, qd):
        """Q of the free coordinates in full layout: torques, axial forces of the
        elastic links, 0 in the prescribed l rows."""
        n = self.n
        Q = np.zeros(self.N)
        for i, inp in enumerate(self.inputs):
            Q[i] = torque_eval(inp["torque_phi"], t, q[i], qd[i])
            Q[n + i] = torque_eval(inp["torque_psi"], t, q[n + i], qd[n + i])
            if i not in self.presc:
                Q[2 * n + i] = signal_eval(inp["axial_force"], t)[0]
        return Q

    # -- dynamics ----------------------------------------------------------
    def accelerations(self, t, q, qd, lddp):
        """Full qdd, the prescribed axial forces F and the input vector Q."""
        M, cor, grav, ela, dam = self.system._np_dyn(q, qd)
        h = cor + grav + ela + dam
        Q = self.generalized_inputs(t, q, qd)
        f, p = self.fidx, self.pidx
        rhs = Q[f] - h[f]
        if len(p):
            rhs = rhs - M[np.ix_(f, p)] @ lddp
        qdd = np.empty(self.N)
        qdd[f] = np.linalg.solve(M[np.ix_(f, f)], rhs)
        qdd[p] = lddp
        F = (M[p, :] @ qdd + h[p]) if len(p) else np.zeros(0)
        return qdd, F, Q

    def rhs(self, t, y):
        nf = len(self.fidx)
        q, qd, lddp = self.full_state(t, y[:nf], y[nf:2 * nf])
        qdd, F, Q = self.accelerations(t, q, qd, lddp)
        f, p = self.fidx, self.pidx
        p_in = float(Q[f] @ qd[f])
        p_F = float(F @ qd[p]) if len(p) else 0.0
        p_d = sum(self.c[i] * qd[2 * self.n + i] ** 2 for i in self.elastic)
        return np.concatenate([qd[f], qdd[f], [p_in, p_F, p_d]])

    def integrate(self, t_samples, rtol, atol, y0_perturb=None, method="DOP853"):
        q0, qd0 = self.initial_state()
        f = self.fidx
        y0 = np.concatenate([q0[f], qd0[f], [0.0, 0.0, 0.0]])
        if y0_perturb is not None:
            y0[:2 * len(f)] += y0_perturb
        sol = solve_ivp(self.rhs, (t_samples[0], t_samples[-1]), y0, method=method,
                        rtol=rtol, atol=atol, t_eval=t_samples)
        check(sol.success, f"solve_ivp failed: {sol.message}")
        check(len(sol.t) == len(t_samples), "solve_ivp returned a wrong number of samples")
        return sol

    def samples(self, sol):
        """Per-sample full q, qd, energies, prescribed forces, inputs, work integrals."""
        nf = len(self.fidx)
        out = {"t": [], "q": [], "qd": [], "T": [], "V": [], "F_prescribed": [],
               "inputs": [], "W": []}
        for k, t in enumerate(sol.t):
            y = sol.y[:, k]
            q, qd, lddp = self.full_state(t, y[:nf], y[nf:2 * nf])
            _, F, Q = self.accelerations(t, q, qd, lddp)
            T, V = self.system.energy(q, qd)
            out["t"].append(float(t))
            out["q"].append([float(x) for x in q])
            out["qd"].append([float(x) for x in qd])
            out["T"].append(T)
            out["V"].append(V)
            out["F_prescribed"].append([float(x) for x in F])
            out["inputs"].append([float(x) for x in Q])
            out["W"].append([float(x) for x in y[2 * nf:]])
        return out


# --------------------------------------------------------------------------
# checks
# --------------------------------------------------------------------------
def energy_checks(case, sim, s):
    """Power balance E(t) - E(0) = W_in + W_F - W_d, and pure conservation when
    the case has no inputs, prescribed links or damping."""
    E = np.array(s["T"]) + np.array(s["V"])
    W = np.array(s["W"])
    work = W[:, 0] + W[:, 1] - W[:, 2]
    scale = max(np.max(np.abs(s["T"])), np.max(np.abs(s["V"])), 1.0)
    res = (E - E[0]) - work
    info = {
        "E0": float(E[0]),
        "energy_scale": float(scale),
        "balance_abs": float(np.max(np.abs(res))),
        "balance_rel": float(np.max(np.abs(res)) / scale),
        "drift_rel": float(np.max(np.abs(E - E[0])) / scale),
        "W_end": [float(x) for x in W[-1]],
    }
    conservative = (not sim.presc
                    and all(sim.c[i] == 0.0 for i in sim.elastic)
                    and all(is_zero_input(inp[key]) for inp in sim.inputs
                            for key in ("torque_phi", "torque_psi", "axial_force")))
    info["conservative"] = conservative
    if conservative:
        check(info["drift_rel"] < 1e-10, f"energy drift {info['drift_rel']:.2e} >= 1e-10")
    check(info["balance_rel"] < 1e-10, f"power balance residual {info['balance_rel']:.2e}")
    return info


def chart_checks(sim, s):
    n = sim.n
    q = np.array(s["q"])
    min_cos = float(np.min(np.abs(np.cos(q[:, n:2 * n]))))
    min_l = float(np.min(q[:, 2 * n:] / np.array(sim.l0)))
    check(min_cos >= PSI_MARGIN, f"|cos psi| reaches {min_cos:.3f} < {PSI_MARGIN}")
    check(min_l > 0.5, f"a length shrinks to {min_l:.3f} of its rest length")
    return {"min_cos_psi": min_cos, "min_l_over_l0": min_l,
            "max_abs_dl": float(np.max(np.abs(q[:, 2 * n:] - np.array(sim.l0))))}


def prescribed_exact_check(obj):
    """On the parsed JSON: prescribed lengths and rates equal l0 + dl(t), dl'(t)."""
    n = len(obj["links"])
    count = 0
    for i, d in enumerate(obj["links"]):
        inp = d["inputs"]
        if inp["length_mode"] != "prescribed":
            continue
        for t, q, qd in zip(obj["samples"]["t"], obj["samples"]["q"], obj["samples"]["qd"]):
            v, r, _ = signal_eval(inp["delta_length"], t)
            check(q[2 * n + i] == d["rest_length"] + v,
                  f"{obj['name']}: prescribed l_{i + 1} != l0 + dl at t = {t}")
            check(qd[2 * n + i] == r, f"{obj['name']}: prescribed ldot_{i + 1} != dl' at t = {t}")
            count += 1
        v, r, _ = signal_eval(inp["delta_length"], 0.0)
        check(obj["q0"][2 * n + i] == d["rest_length"] + v and obj["qd0"][2 * n + i] == r,
              f"{obj['name']}: q0/qd0 prescribed entries inconsistent")
    return count


# --------------------------------------------------------------------------
# output
# --------------------------------------------------------------------------
def jnum(x) -> str:
    x = float(x)
    if not math.isfinite(x):
        raise CheckError("non-finite value")
    return repr(x + 0.0)  # normalise -0.0


def jlist(xs) -> str:
    return "[" + ", ".join(jnum(x) for x in xs) + "]"


def jsignal(s) -> str:
    if s["kind"] == "constant":
        return '{"kind": "constant", "value": ' + jnum(s["value"]) + "}"
    if s["kind"] == "sine":
        return ('{"kind": "sine", ' + ", ".join(
            f'"{k}": {jnum(s[k])}' for k in ("offset", "amplitude", "omega", "phase")) + "}")
    if s["kind"] == "pd":
        return ('{"kind": "pd", "reference": ' + jsignal(s["reference"])
                + f', "kp": {jnum(s["kp"])}, "kd": {jnum(s["kd"])}' + "}")
    raise ValueError(s["kind"])


def jrows(rows, indent="      ") -> str:
    if not rows:
        return "[]"
    return "[\n" + ",\n".join(indent + jlist(r) for r in rows) + "\n" + indent[:-2] + "]"


def case_json(case, q0, qd0, s) -> str:
    lines = ["{"]
    lines.append(f'  "name": {json.dumps(case["name"])},')
    lines.append(f'  "description": {json.dumps(case["description"])},')
    lines.append(f'  "g": {jlist(case["g"])},')
    lines.append('  "links": [')
    lk = []
    for d in case["links"]:
        parts = [f'"name": {json.dumps(d["name"])}', f'"parent": {d["parent"]}']
        for key in ("mass", "inertia", "com_ratio", "rest_length", "stiffness", "damping"):
            parts.append(f'"{key}": {jnum(d[key])}')
        inp = d["inputs"]
        ip = [f'"torque_phi": {jsignal(inp["torque_phi"])}',
              f'"torque_psi": {jsignal(inp["torque_psi"])}',
              f'"length_mode": {json.dumps(inp["length_mode"])}',
              f'"axial_force": {jsignal(inp["axial_force"])}',
              f'"delta_length": {jsignal(inp["delta_length"])}']
        parts.append('"inputs": {\n       ' + ",\n       ".join(ip) + "}")
        lk.append("    {" + ", ".join(parts) + "}")
    lines.append(",\n".join(lk))
    lines.append("  ],")
    lines.append(f'  "q0": {jlist(q0)},')
    lines.append(f'  "qd0": {jlist(qd0)},')
    lines.append(f'  "t_end": {jnum(case["t_end"])},')
    lines.append(f'  "dt_out": {jnum(DT_OUT)},')
    lines.append('  "samples": {')
    sp = [f'    "t": {jlist(s["t"])}']
    for key in ("q", "qd"):
        sp.append(f'    "{key}": {jrows(s[key])}')
    for key in ("T", "V"):
        sp.append(f'    "{key}": {jlist(s[key])}')
    for key in ("F_prescribed", "inputs"):
        sp.append(f'    "{key}": {jrows(s[key])}')
    lines.append(",\n".join(sp))
    lines.append("  }")
    lines.append("}")
    text = "\n".join(lines) + "\n"
    json.loads(text)  # must be valid plain JSON
    return text


# --------------------------------------------------------------------------
def sample_times(t_end):
    K = int(round(t_end / DT_OUT))
    check(abs(K * DT_OUT - t_end) < 1e-12, "t_end must be a multiple of dt_out")
    return np.array([k / 100.0 for k in range(K + 1)])  # nearest doubles to k * 0.01


def verify_case(sim, t, s, rtol_ref=2.5e-14, rtol_radau=1e-13):
    """Reference error estimates (DOP853 rerun at rtol_ref, and an independent
    implicit method, Radau at rtol_radau) and the sensitivity to a 1e-10
    perturbation of the initial free state."""
    nf = len(sim.fidx)
    q = np.array(s["q"])[:, sim.fidx].T
    qd = np.array(s["qd"])[:, sim.fidx].T
    out = {}
    sol = sim.integrate(t, rtol_ref, rtol_ref)
    out["dop_q"] = float(np.max(np.abs(sol.y[:nf] - q)))
    out["dop_qd"] = float(np.max(np.abs(sol.y[nf:2 * nf] - qd)))
    rad = sim.integrate(t, rtol_radau, rtol_radau, method="Radau")
    out["radau_q"] = float(np.max(np.abs(rad.y[:nf] - q)))
    out["radau_qd"] = float(np.max(np.abs(rad.y[nf:2 * nf] - qd)))
    pert = 1e-10 * np.where(np.arange(2 * nf) % 2 == 0, 1.0, -1.0)
    solp = sim.integrate(t, rtol_ref, rtol_ref, y0_perturb=pert)
    dev_q = np.abs(solp.y[:nf] - sol.y[:nf])
    dev_qd = np.abs(solp.y[nf:2 * nf] - sol.y[nf:2 * nf])
    out.update({"pert_end_q": float(np.max(dev_q[:, -1])),
                "pert_end_qd": float(np.max(dev_qd[:, -1])),
                "pert_max_q": float(np.max(dev_q)), "pert_max_qd": float(np.max(dev_qd))})
    return out


def axial_frequency(sim):
    """Highest natural frequency [rad/s] of the elastic lengths linearised at q0
    (sqrt of the largest eigenvalue of M_ff^-1 K_ff, K the spring stiffnesses);
    a guide for the C++ integrator's step size."""
    q0, qd0 = sim.initial_state()
    M = sim.system._np_dyn(q0, np.zeros(sim.N))[0]
    f = sim.fidx
    K = np.zeros(sim.N)
    for i in sim.elastic:
        K[2 * sim.n + i] = sim.case["links"][i]["stiffness"]
    ev = np.linalg.eigvals(np.linalg.solve(M[np.ix_(f, f)], np.diag(K[f])))
    return float(np.sqrt(np.max(ev.real)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--out", default=os.path.join(HERE, "..", "..", "tests", "data",
                                                  "trajectories"))
    ap.add_argument("--rtol", type=float, default=1e-13)
    ap.add_argument("--atol", type=float, default=1e-13)
    ap.add_argument("--only", nargs="*", help="generate only these cases (cases.txt untouched)")
    ap.add_argument("--verify", action="store_true",
                    help="also estimate the reference error (DOP853 at 2.5e-14, Radau) and the "
                         "sensitivity to a 1e-10 initial perturbation")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    check(args.rtol <= 1e-12 and args.atol <= 1e-12, "tolerances must be 1e-12 or tighter")
    out = os.path.normpath(args.out)
    os.makedirs(out, exist_ok=True)
    t_start = time.perf_counter()
    names = []
    for case in build_cases():
        if args.only and case["name"] not in args.only:
            continue
        t0 = time.perf_counter()
        sim = Simulation(case)
        t = sample_times(case["t_end"])
        sol = sim.integrate(t, args.rtol, args.atol)
        s = sim.samples(sol)
        chart = chart_checks(sim, s)
        en = energy_checks(case, sim, s)
        q0, qd0 = sim.initial_state()
        text = case_json(case, q0, qd0, s)
        npres = prescribed_exact_check(json.loads(text))
        fname = case["name"] + ".json"
        with open(os.path.join(out, fname), "w", encoding="ascii", newline="\n") as fh:
            fh.write(text)
        names.append(fname)
        if not args.quiet:
            print(f"{fname:28s} n={sim.n} free={len(sim.fidx):2d} samples={len(t)} "
                  f"nfev={sol.nfev} ({time.perf_counter() - t0:.1f} s)", flush=True)
            print(f"    min|cos psi|={chart['min_cos_psi']:.3f} "
                  f"min l/l0={chart['min_l_over_l0']:.3f} max|dl|={chart['max_abs_dl']:.4f} m "
                  f"axial omega_max={axial_frequency(sim):.1f} rad/s")
            print(f"    E0={en['E0']:.6g} J, scale={en['energy_scale']:.4g} J, "
                  f"max|E-E0|/scale={en['drift_rel']:.2e}, "
                  f"power balance residual={en['balance_abs']:.2e} J "
                  f"({en['balance_rel']:.2e} rel); W_in,W_F,W_d(end)="
                  + ", ".join(f"{w:.6g}" for w in en["W_end"]))
            if npres:
                print(f"    prescribed lengths/rates exact at {npres} (link, sample) pairs")
        if args.verify:
            t1 = time.perf_counter()
            v = verify_case(sim, t, s)
            if not args.quiet:
                print(f"    verify: max|x - x_ref| vs DOP853 at 2.5e-14: q {v['dop_q']:.2e}, "
                      f"qd {v['dop_qd']:.2e}; vs Radau at 1e-13: q {v['radau_q']:.2e}, "
                      f"qd {v['radau_qd']:.2e}", flush=True)
                print(f"    verify: 1e-10 perturbation -> at t_end "
                      f"q {v['pert_end_q']:.2e}, qd {v['pert_end_qd']:.2e}; over run "
                      f"q {v['pert_max_q']:.2e}, qd {v['pert_max_qd']:.2e} "
                      f"({time.perf_counter() - t1:.1f} s)", flush=True)
    if not args.only:
        with open(os.path.join(out, "cases.txt"), "w", encoding="ascii", newline="\n") as fh:
            fh.write("\n".join(names) + "\n")
    if not args.quiet:
        print(f"wrote {len(names)} cases to {out} in {time.perf_counter() - t_start:.1f} s")


if __name__ == "__main__":
    try:
        main()
    except CheckError as e:
        print(f"CHECK FAILED: {e}", file=sys.stderr)
        sys.exit(1)
