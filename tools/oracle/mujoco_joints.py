#!/usr/bin/env python3
"""One-off cross-check of exodyn's joints (docs/model.md §12) against MuJoCo's hinge chains.

    pip install --target /tmp/mj mujoco
    PYTHONPATH=/tmp/mj python3 tools/oracle/mujoco_joints.py [--out tests/data/joints]

Not run in CI (MuJoCo is not a dependency). It builds a tree of bodies in MuJoCo — a pelvis
on two hinges (world z, then -y), two legs on hips (flexion -y, then abduction +-x) and
knees (flexion +y, then the implied +x) — each body's rod along a body axis, from ordinary
hinge joints (MuJoCo composes a body's joints in order, each axis in the body's frame:
R = R_parent R(th1 a1) R(th2 a2), a Cardan joint). At random joint angles and rates it reads
MuJoCo's body frames (xmat), body angular velocities (mj_objectVelocity) and the rod tips
(sites), turns the tips into exodyn's coordinates (phi, psi, l) and their rates, and gets
d theta / d q by inverting d(phi, psi)/d theta (MuJoCo's site velocities for unit joint
rates). It writes the case in the format of tools/oracle/joints.py
(`mujoco_tree_pelvis_knees.json`, without point forces), so that tests/unit/test_joints.cpp
checks exodyn against MuJoCo on every run; joints.py keeps mujoco_*.json in cases.txt.
"""

import argparse
import json
import math
import os
import random

import mujoco
import numpy as np

PARENTS = [-1, 0, 1, 0, 3]
LENGTHS = [0.25, 0.46, 0.43, 0.45, 0.42]
JOINTS = [  # (kind, axis1, axis2, rod_axis), in the parent's frame at zero angles
    ("cardan", [0, 0, 1], [0, -1, 0], [1, 0, 0]),   # pelvis: the default (azimuth, elevation)
    ("cardan", [0, -1, 0], [1, 0, 0], [0, 0, -1]),  # left hip
    ("hinge", [0, 1, 0], [1, 0, 0], [0, 0, -1]),    # left knee
    ("cardan", [0, -1, 0], [-1, 0, 0], [0, 0, -1]),  # right hip
    ("hinge", [0, 1, 0], [1, 0, 0], [0, 0, -1]),    # right knee
]


def fmt(v):
    return " ".join(repr(float(x)) for x in v)


def xml():
    def body(i, indent):
        kind, a1, a2, d = JOINTS[i]
        pad = " " * indent
        p = PARENTS[i]
        pos = [0, 0, 0] if p < 0 else [LENGTHS[p] * x for x in JOINTS[p][3]]
        tip = [LENGTHS[i] * x for x in d]
        s = (f'{pad}<body name="L{i}" pos="{fmt(pos)}">\n'
             f'{pad}  <inertial pos="{fmt([0.5 * x for x in tip])}" mass="1" diaginertia="0.01 0.01 0.01"/>\n'
             f'{pad}  <joint name="j{i}_1" type="hinge" axis="{fmt(a1)}"/>\n'
             f'{pad}  <joint name="j{i}_2" type="hinge" axis="{fmt(a2)}"/>\n'
             f'{pad}  <site name="tip{i}" pos="{fmt(tip)}"/>\n')
        for c in range(len(PARENTS)):
            if PARENTS[c] == i:
                s += body(c, indent + 2)
        return s + f"{pad}</body>\n"

    return ("<mujoco><option gravity='0 0 0'/><worldbody>\n" + body(0, 2) +
            "</worldbody></mujoco>\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "..", "tests",
                                                  "data", "joints"))
    args = ap.parse_args()
    m = mujoco.MjModel.from_xml_string(xml())
    d = mujoco.MjData(m)
    n = len(PARENTS)
    rng = random.Random(5050)
    th = [rng.uniform(-2.5, 2.5) if k == 0 else rng.uniform(-1.2, 1.2) for i in range(n) for k in range(2)]
    th[0], th[1] = 0.7, 1.1  # the pelvis up and away from the pole
    thd = [rng.uniform(-2, 2) for _ in range(2 * n)]
    tau = [[round(rng.uniform(-20, 20), 4), round(rng.uniform(-20, 20), 4)] for _ in range(n)]
    # joint order in qpos: body by body (depth first), two hinges each
    order = [m.jnt_bodyid[m.joint(f"j{i}_1").id] for i in range(n)]
    dof = {(i, k): m.joint(f"j{i}_{k + 1}").dofadr[0] for i in range(n) for k in range(2)}
    for (i, k), a in dof.items():
        d.qpos[a] = th[2 * i + k]
        d.qvel[a] = thd[2 * i + k]
    mujoco.mj_forward(m, d)

    def tips_and_rates():
        out = []
        for i in range(n):
            res = np.zeros(6)
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, m.site(f"tip{i}").id, res, 0)
            out.append((d.site(f"tip{i}").xpos.copy(), res[3:].copy()))
        return out

    def coords(tr):
        q, qd = [0.0] * (3 * n), [0.0] * (3 * n)
        for i in range(n):
            p = PARENTS[i]
            x0, v0 = (np.zeros(3), np.zeros(3)) if p < 0 else tr[p]
            r, rd = tr[i][0] - x0, tr[i][1] - v0
            ln = np.linalg.norm(r)
            u, ud = r / ln, rd / ln
            phi, cp = math.atan2(u[1], u[0]), math.hypot(u[0], u[1])
            psi = math.atan2(u[2], cp)
            e_phi = np.array([-math.sin(phi), math.cos(phi), 0.0])
            e_psi = np.array([-u[2] * math.cos(phi), -u[2] * math.sin(phi), cp])
            q[i], q[n + i], q[2 * n + i] = phi, psi, ln
            qd[i], qd[n + i] = float(e_phi @ ud) / cp, float(e_psi @ ud)
        return q, qd

    q, qd = coords(tips_and_rates())
    # d(phi, psi)/d theta, column by column (unit joint rates)
    T = np.zeros((2 * n, 2 * n))
    saved = d.qvel.copy()
    for (i, k), a in dof.items():
        d.qvel[:] = 0
        d.qvel[a] = 1
        mujoco.mj_forward(m, d)
        _, qdk = coords(tips_and_rates())
        T[:, 2 * i + k] = qdk[:2 * n]
    d.qvel[:] = saved
    mujoco.mj_forward(m, d)
    dth = np.zeros((2 * n, 3 * n))
    dth[:, :2 * n] = np.linalg.inv(T)
    taus = np.array([tau[i][k] for i in range(n) for k in range(2)])
    Q = dth.T @ taus
    R, omega = [], []
    for i in range(n):
        b = order[i]
        R.append(d.xmat[b].reshape(3, 3).tolist())
        res = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, b, res, 0)
        omega.append(res[:3].tolist())
    out = dict(name="mujoco_tree_pelvis_knees",
               description="MuJoCo (mujoco " + mujoco.__version__ + ", tools/oracle/mujoco_joints.py): "
                           "a pelvis on hinges z, -y and two legs on hip and knee hinges; exodyn's "
                           "coordinates from MuJoCo's rod tips, d theta/d q by inverting MuJoCo's "
                           "d(phi, psi)/d theta. No point forces.",
               parents=PARENTS,
               joints=[dict(kind=k, axis1=[float(x) for x in a1], axis2=[float(x) for x in a2],
                            rod_axis=[float(x) for x in dd]) for k, a1, a2, dd in JOINTS],
               q=q, qd=qd, tau=tau,
               theta=[[th[2 * i], th[2 * i + 1]] for i in range(n)],
               theta_dot=[[thd[2 * i], thd[2 * i + 1]] for i in range(n)],
               dtheta_dq=dth.tolist(), R=R, omega=omega, Q_motor=Q.tolist(),
               motor_power=float(taus @ np.array(thd)), forces=[])
    path = os.path.join(args.out, "mujoco_tree_pelvis_knees.json")
    with open(path, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
