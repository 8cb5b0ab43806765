#!/usr/bin/env python3
"""exosim against MuJoCo at equal accuracy: CPU time to reach a tip error (issue #14).

The same systems in both: chains of n links, each link a hinge about z, then a hinge about
the rotated y (the angle chart of docs/model.md: the rod direction
u = (cos psi cos phi, cos psi sin phi, sin psi)), then for an elastic link a slide joint along
the rod with its spring (k, rest at slide 0), or no slide for a rigid link
(exosim: `length: {mode: rigid}`). A link's mass sits at its distal end (com_ratio 1: the
slide moves it with the length, as exodyn's COM at n l does for n = 1), with the rotary
inertia I about the axes across the rod (MuJoCo: diaginertia (eps, I, I), eps = 1e-10 about
the rod, which exodyn's rods do not have). The same initial state (from rest, the links
turned and, elastic, stretched), gravity -x (on the angle chart's equator, far from its poles), 1 s.

Tip error: the largest distance over the samples (every 10 ms) between the last link's tip
and the engine's own reference: exosim with Adams at rtol 1e-13, MuJoCo's RK4 at dt 1e-5
(the two references are compared too, which shows that both model the same system; they
differ by the modelling of the rod's spin, eps, and the references' own errors). CPU time: exosim's `cpu_time` of
its run() (summary JSON: the integration and its samples, not the process start or YAML);
MuJoCo's process CPU time of `mujoco.rollout.rollout` (C) over the steps. For each method
the loosest tolerance (exosim) or the largest step (MuJoCo) of a ladder whose error is
<= the target gives the time to accuracy. One script run: the ratios are side by side.

    python3 bench/peers/mujoco_peer.py --exosim build/bin/exosim [--target 1e-7] [--repeat 3]

Without MuJoCo (pip install mujoco) it prints a message and exits 0.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
    import mujoco
    from mujoco import rollout
except ImportError as e:  # optional peer, as Pinocchio's
    print("bench/peers/mujoco_peer.py: MuJoCo is not available (%s): skipped; "
          "pip install mujoco numpy" % e)
    sys.exit(0)

G = 9.81
T_END = 1.0
DT_OUT = 0.01


def system(n, rigid):
    """Per link (mass, inertia, length, stiffness) and the initial joint values
    (hinge z, hinge y, slide) in MuJoCo's relative joints."""
    links, init = [], []
    for i in range(n):
        m, l = 1.0 - 0.5 * i / max(n - 1, 1), 0.3 - 0.1 * i / max(n - 1, 1)
        links.append((m, 0.05 * m * l * l, l, 2000.0))
        init.append((0.4 if i == 0 else 0.25 * (-1) ** i, 0.3 if i == 0 else 0.1 * (-1) ** i,
                     0.0 if rigid else 0.004))
    return links, init


def mjcf(links, rigid, dt, integrator):
    def body(i):
        if i == len(links):
            return ""
        m, I, l, k = links[i]
        slide = "" if rigid else '<joint name="s%d" type="slide" axis="1 0 0" stiffness="%r"/>' % (i, k)
        pos = "0 0 0" if i == 0 else "%r 0 0" % links[i - 1][2]
        return ('<body name="b%d" pos="%s"><joint name="z%d" type="hinge" axis="0 0 1"/>'
                '<joint name="y%d" type="hinge" axis="0 -1 0"/>%s'
                '<inertial pos="%r 0 0" mass="%r" diaginertia="1e-10 %r %r"/>%s%s</body>'
                % (i, pos, i, i, slide, l, m, I, I,
                   '<site name="tip" pos="%r 0 0"/>' % l if i == len(links) - 1 else "", body(i + 1)))
    return ('<mujoco><option timestep="%r" integrator="%s" gravity="%r 0 0"><flag contact="disable"/></option>'
            '<worldbody>%s</worldbody></mujoco>' % (dt, integrator, -G, body(0)))


def initial_qpos(model, init, rigid):
    q = []
    for a, b, s in init:
        q += [a, b] + ([] if rigid else [s])
    return np.array(q)


def mujoco_tips(links, init, rigid, dt, integrator, repeat):
    """Tip positions at the output times and the best CPU time of a rollout."""
    model = mujoco.MjModel.from_xml_string(mjcf(links, rigid, dt, integrator))
    data = mujoco.MjData(model)
    nsteps = int(round(T_END / dt))
    every = int(round(DT_OUT / dt)) if dt <= DT_OUT else None
    state0 = np.zeros(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    data.qpos[:] = initial_qpos(model, init, rigid)
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    best = math.inf
    for _ in range(repeat):
        c0 = time.process_time()
        states, _ = rollout.rollout(model, data, state0[None, :], nstep=nsteps)
        best = min(best, time.process_time() - c0)
    tips = []
    site = model.site("tip").id
    nq = model.nq
    for k in range(0, nsteps + 1, every or nsteps):
        qpos = state0[1:1 + nq] if k == 0 else states[0, k - 1, 1:1 + nq]
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        tips.append(data.site_xpos[site].copy())
    return np.array(tips), best


def absolute_state(links, init, rigid):
    """exodyn's absolute phi, psi and lengths of MuJoCo's initial pose (forward kinematics)."""
    model = mujoco.MjModel.from_xml_string(mjcf(links, rigid, 1e-3, "RK4"))
    data = mujoco.MjData(model)
    data.qpos[:] = initial_qpos(model, init, rigid)
    mujoco.mj_kinematics(model, data)
    out = []
    for i, (a, b, s) in enumerate(init):
        u = data.xmat[model.body("b%d" % i).id].reshape(3, 3)[:, 0]
        out.append((math.atan2(u[1], u[0]), math.asin(max(-1.0, min(1.0, u[2]))), links[i][2] + s))
    return out


def exosim_config(links, init, rigid, method, order, rtol):
    st = absolute_state(links, init, rigid)
    y = ["schema_version: 1", "gravity: [%r, 0, 0]" % -G, "links:"]
    for i, ((m, I, l, k), (phi, psi, length)) in enumerate(zip(links, st)):
        y += ["  - name: L%d" % (i + 1), "    parent: %s" % ("base" if i == 0 else "L%d" % i),
              "    mass: %r" % m, "    inertia: %r" % I, "    com_ratio: 1.0", "    rest_length: %r" % l]
        if rigid:
            y += ["    length: {mode: rigid}", "    initial: {phi: %r, psi: %r}" % (phi, psi)]
        else:
            y += ["    stiffness: %r" % k, "    initial: {phi: %r, psi: %r, length: %r}" % (phi, psi, length)]
    y += ["simulation:", "  t_end: %r" % T_END, "  dt_out: %r" % DT_OUT, "  method: %s" % method,
          "  order: %d" % order, "  rtol: %r" % rtol, "  atol: %r" % (rtol * 1e-2)]
    return "\n".join(y) + "\n"


def exosim_tips(exe, links, init, rigid, method, order, rtol, repeat, tmp):
    n = len(links)
    cfg = os.path.join(tmp, "c.yaml")
    with open(cfg, "w") as f:
        f.write(exosim_config(links, init, rigid, method, order, rtol))
    best, tips, stats = math.inf, None, None
    for _ in range(repeat):
        csv, summ = os.path.join(tmp, "o.csv"), os.path.join(tmp, "s.json")
        subprocess.run([exe, "run", cfg, "-q", "-o", csv, "--summary", summ], check=True)
        with open(summ) as f:
            s = json.load(f)
        if s["status"] != "completed":
            raise RuntimeError("exosim: %s" % s["message"])
        best = min(best, s["cpu_time"])
        stats = s["stats"]
        if tips is None:
            with open(csv) as f:
                head = f.readline().strip().split(",")
                cols = [head.index(c) for c in ("x_%d" % n, "y_%d" % n, "z_%d" % n)]
                tips = np.array([[float(r.split(",")[c]) for c in cols] for r in f if r.strip()])
    return tips, best, stats


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exosim", default="build/bin/exosim")
    ap.add_argument("--target", type=float, default=1e-7, help="tip error [m]")
    ap.add_argument("--repeat", type=int, default=3, help="runs per point (the minimum CPU time)")
    ap.add_argument("--systems", default="3e,3r,12e,12r", help="n and e(lastic)/r(igid), comma-separated")
    args = ap.parse_args()
    if not os.path.exists(args.exosim):
        print("bench/peers/mujoco_peer.py: %s not found (build exosim, or pass --exosim)" % args.exosim)
        return 1
    print("MuJoCo %s, exosim %s; target tip error %g m over %g s, CPU time min of %d" %
          (mujoco.__version__, args.exosim, args.target, T_END, args.repeat))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for spec in args.systems.split(","):
            n, rigid = int(spec[:-1]), spec[-1] == "r"
            links, init = system(n, rigid)
            ref, _, _ = exosim_tips(args.exosim, links, init, rigid, "adams", 5, 1e-13, 1, tmp)
            fine, _ = mujoco_tips(links, init, rigid, 1e-5, "RK4", 1)
            agree = np.max(np.linalg.norm(fine - ref, axis=1))
            label = "%d links, %s" % (n, "rigid" if rigid else "elastic")
            print("\n%s: exosim reference vs MuJoCo RK4 dt 1e-5: %.2e m (the same system)" % (label, agree))
            results = {}
            for name, method, order in (("exosim bdf", "bdf", 5), ("exosim adams", "adams", 5),
                                        ("exosim erk5", "erk", 5), ("exosim erk8", "erk", 8),
                                        ("exosim auto", "auto", 5)):
                for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11):
                    tips, cpu, st = exosim_tips(args.exosim, links, init, rigid, method, order, rtol, args.repeat, tmp)
                    err = np.max(np.linalg.norm(tips - ref, axis=1))
                    print("  %-13s rtol %.0e: error %.2e m, %7.2f ms, %d steps" % (name, rtol, err, 1e3 * cpu, st["steps"]))
                    if err <= args.target:
                        results[name] = (cpu, "rtol %.0e" % rtol)
                        break
            for name, integ in (("MuJoCo RK4", "RK4"), ("MuJoCo Euler", "Euler")):
                for dt in (5e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1e-4, 5e-5, 2e-5, 1e-5):
                    if integ == "Euler" and dt > 1e-4 and name in results:
                        break
                    tips, cpu = mujoco_tips(links, init, rigid, dt, integ, args.repeat)
                    err = np.max(np.linalg.norm(tips - fine, axis=1))
                    print("  %-13s dt %.1e: error %.2e m, %7.2f ms" % (name, dt, err, 1e3 * cpu))
                    if err <= args.target:
                        results[name] = (cpu, "dt %.0e" % dt)
                        break
            rows.append((label, results))
    names = ["exosim bdf", "exosim adams", "exosim erk5", "exosim erk8", "exosim auto", "MuJoCo RK4", "MuJoCo Euler"]
    print("\nCPU time to a tip error <= %g m over %g s (ms; the setting that reached it):\n" % (args.target, T_END))
    print("| system | " + " | ".join(names) + " | MuJoCo RK4 / best exosim |")
    print("|---" * (len(names) + 2) + "|")
    for label, res in rows:
        cells = ["%.2f (%s)" % (1e3 * res[k][0], res[k][1]) if k in res else "not reached" for k in names]
        best = min((res[k][0] for k in names[:5] if k in res), default=None)
        ratio = "%.1fx" % (res["MuJoCo RK4"][0] / best) if best and "MuJoCo RK4" in res else "-"
        print("| %s | %s | %s |" % (label, " | ".join(cells), ratio))
    return 0


if __name__ == "__main__":
    sys.exit(main())
