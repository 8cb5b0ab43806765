#!/usr/bin/python3
"""`exosim inverse` and joint space in configs (docs/config.md, "Joints", "exosim inverse").

    check_inverse.py EXOSIM CASE WORKDIR

Run from tests/cli. CASE is one of:

  roundtrip   exosim run of inverse/leg3d.yaml (joint motors in 3D, two of them PD, a
              prescribed thigh, an elastic shank, an external force at the foot), then
              exosim inverse of its output, from the absolute angles and from the joint
              angles: every motor torque and the prescribed length's force come back to
              <= 1e-6 of their peak; the residuals of the angle rows vanish (the motors span
              them); the elastic shank's length row needs no force (its residual <= 1e-6 of
              its generalized force's peak): the motion is the free spring's
  reactions   the joint reactions against Newton's law for the subtrees, from the run's
              positions alone: R_root = d/dt(sum m v_c) - M g - F_ext, R_shank likewise,
              the COM accelerations by fourth-order central differences of the COM
              positions (<= 1e-6 of the peak reaction, interior samples)
  noise       the joint angles with Gaussian noise of 0.05 deg, --filter-hz 6: the motors'
              torques within 8 % RMS of their peak (the first and last tenth of the record
              left out: the filter's end effects); without the filter the error is larger
  zup         a z-up leg hanging straight down (every joint angle 0, set in motion by its
              joint rates), set up with `chart` and joint-angle initial states,
              runs like the same system set up with rotated gravity and phi, psi initial
              states: the same phi, psi rows (1e-9), positions rotated by the chart (1e-9)
  bad         bad motion files: exit 2, a located message (file:line:col), no output file;
              an unreadable motion: exit 4

Uses only the standard library (Debian's minimal python3).
"""
import csv
import json
import math
import os
import random
import shutil
import subprocess
import sys

EXOSIM, CASE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
HERE = os.path.dirname(os.path.abspath(__file__))
LEG = os.path.join(HERE, "inverse", "leg3d.yaml")
MOTORS = ["tau1_1", "tau2_1", "tau1_2", "tau2_2"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(args, expect=0):
    p = subprocess.run([EXOSIM] + args, capture_output=True, text=True)
    if p.returncode != expect:
        fail("exosim %s: exit %d (expected %d)\n%s" % (" ".join(args), p.returncode, expect, p.stderr))
    return p


def rows(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def simulate():
    out = os.path.join(WORK, "run.csv")
    if not os.path.exists(out):
        run(["run", LEG, "-o", out])
    return out


def compare(a, b, names, tol, lo=0, hi=None, what=""):
    worst = 0.0
    for name in names:
        x = [r[name] for r in a][lo:hi]
        y = [r[name] for r in b][lo:hi]
        peak = max(abs(v) for v in x)
        err = max(abs(u - v) for u, v in zip(x, y)) / peak
        worst = max(worst, err)
        if not err <= tol:
            fail("%s%s: max error %.3g of its peak %.4g (tolerance %g)" % (what, name, err, peak, tol))
    return worst


def roundtrip():
    motion = simulate()
    a = rows(motion)
    for coords in ("absolute", "joint"):
        out = os.path.join(WORK, "inverse_%s.csv" % coords)
        run(["inverse", LEG, "--motion", motion, "-o", out, "--coordinates", coords])
        b = rows(out)
        if len(b) != len(a):
            fail("%d inverse rows for %d motion rows" % (len(b), len(a)))
        worst = compare(a, b, MOTORS + ["F_1"], 1e-6, what=coords + ": ")
        qmax = max(abs(r[k]) for r in b for k in r if k.startswith("Q_"))
        for k in ("res_phi_1", "res_phi_2", "res_psi_1", "res_psi_2", "res_l_1"):
            res = max(abs(r[k]) for r in b)
            if not res <= 1e-9 * qmax:
                fail("%s: %s reaches %.3g (largest |Q| %.3g)" % (coords, k, res, qmax))
        spring = max(abs(20000.0 * (r["l_2"] - 0.42)) for r in a)  # leg3d.yaml's shank spring force
        res = max(abs(r["res_l_2"]) for r in b)
        if not res <= 1e-6 * spring:
            fail("%s: the free shank's length row needs %.3g N (its spring force peaks at %.3g N)" % (coords, res, spring))
        print("%s: torques and F_1 back to %.2g of their peaks, residuals <= %.2g" % (coords, worst, res))


def reactions():
    motion = simulate()
    out = os.path.join(WORK, "inverse_absolute.csv")
    run(["inverse", LEG, "--motion", motion, "-o", out])
    a, b = rows(motion), rows(out)
    m1, m2, s1, s2 = 8.0, 3.5, 0.43, 0.43
    g = (0.0, 0.0, -9.81)
    dt = a[1]["t"] - a[0]["t"]

    def com(r, link):
        x1 = [r["x_1"], r["y_1"], r["z_1"]]
        if link == 1:
            return [s1 * v for v in x1]
        x2 = [r["x_2"], r["y_2"], r["z_2"]]
        return [p + s2 * (q - p) for p, q in zip(x1, x2)]

    def fext(t):  # inverse/leg3d.yaml's force at the foot, world frame
        return (5 * math.sin(2 * t), 3.0, 20 + 10 * math.sin(4 * t))

    worst, peak = 0.0, 0.0
    for k in range(2, len(a) - 2):
        acc = {}
        for link in (1, 2):
            c = [com(a[k + j], link) for j in (-2, -1, 0, 1, 2)]
            acc[link] = [(-c[0][i] + 16 * c[1][i] - 30 * c[2][i] + 16 * c[3][i] - c[4][i]) / (12 * dt ** 2)
                         for i in range(3)]
        F = fext(a[k]["t"])
        want2 = [m2 * (acc[2][i] - g[i]) - F[i] for i in range(3)]
        want1 = [m1 * (acc[1][i] - g[i]) + want2[i] for i in range(3)]
        for link, want in ((1, want1), (2, want2)):
            got = [b[k]["R%s_%d" % (ax, link)] for ax in "xyz"]
            worst = max(worst, max(abs(u - v) for u, v in zip(got, want)))
            peak = max(peak, max(abs(v) for v in want))
    if not worst <= 1e-6 * peak:
        fail("reactions differ from Newton's law by %.3g (peak %.3g)" % (worst, peak))
    print("reactions: Newton's law for both subtrees to %.2g of the peak %.4g N" % (worst / peak, peak))


def noise():
    motion = simulate()
    a = rows(motion)
    random.seed(12345)
    cols = ["theta1_1", "theta2_1", "theta1_2", "theta2_2"]
    noisy = os.path.join(WORK, "noisy.csv")
    with open(noisy, "w") as f:
        f.write("t," + ",".join(cols) + "\n")
        for r in a:
            f.write(repr(r["t"]) + "," + ",".join(repr(r[c] + random.gauss(0, math.radians(0.05))) for c in cols) + "\n")
    n = len(a)
    lo, hi = n // 10, n - n // 10

    def rms_error(extra):
        out = os.path.join(WORK, "noisy_inverse.csv")
        run(["inverse", LEG, "--motion", noisy, "-o", out] + extra)
        b = rows(out)
        errs = []
        for name in MOTORS:
            x = [r[name] for r in a][lo:hi]
            y = [r[name] for r in b][lo:hi]
            peak = max(abs(v) for v in [r[name] for r in a])
            errs.append(math.sqrt(sum((u - v) ** 2 for u, v in zip(x, y)) / len(x)) / peak)
        return errs

    filtered = rms_error(["--filter-hz", "6"])
    raw = rms_error([])
    for name, e, r in zip(MOTORS, filtered, raw):
        if not e <= 0.08:
            fail("%s: RMS error %.3g of its peak with the 6 Hz filter (tolerance 0.08)" % (name, e))
        if not r > e:
            fail("%s: the filter does not help (%.3g filtered, %.3g raw)" % (name, e, r))
    print("noise 0.05 deg, 6 Hz: RMS errors %s of the peaks (unfiltered %s)"
          % (", ".join("%.3f" % e for e in filtered), ", ".join("%.3g" % r for r in raw)))


ZUP = """angles: deg
gravity: [0, 0, -9.81]
chart: {pole: -y, azimuth_zero: -z}
links:
  - {name: thigh, mass: 8, inertia: 0.14, com_ratio: 0.43, rest_length: 0.45, stiffness: 20000, damping: 100,
     joint: hip_right, initial: {theta: [0, 0], theta_rate: [60, -10]}}
  - {name: shank, mass: 3.5, inertia: 0.05, com_ratio: 0.43, rest_length: 0.42,
     joint: knee, initial: {theta: 0, theta_rate: 90}}
simulation: {t_end: 1.5, dt_out: 0.01, rtol: 1e-11, atol: 1e-12}
"""


def zup():
    a_cfg = os.path.join(WORK, "zup.yaml")
    with open(a_cfg, "w") as f:
        f.write(ZUP)
    e = json.loads(run(["eval", a_cfg]).stdout)
    q, qd = e["q"], e["qd"]
    # C: world -> chart, rows X' = azimuth_zero = -z, Y' = pole x zero = x, Z' = pole = -y.
    C = [[0, 0, -1], [1, 0, 0], [0, -1, 0]]
    g = [sum(C[i][j] * v for j, v in enumerate((0, 0, -9.81))) for i in range(3)]
    b_cfg = os.path.join(WORK, "rotated.yaml")
    with open(b_cfg, "w") as f:
        f.write("gravity: [%r, %r, %r]\nlinks:\n" % tuple(g))
        for i, (name, m, I, l0, k, c) in enumerate((("thigh", 8, 0.14, 0.45, 20000, 100), ("shank", 3.5, 0.05, 0.42, 0, 0))):
            f.write("  - {name: %s, mass: %r, inertia: %r, com_ratio: 0.43, rest_length: %r, stiffness: %r, damping: %r,\n"
                    "     initial: {phi: %r, psi: %r, phi_rate: %r, psi_rate: %r}}\n"
                    % (name, m, I, l0, k, c, q[i], q[2 + i], qd[i], qd[2 + i]))
        f.write("simulation: {t_end: 1.5, dt_out: 0.01, rtol: 1e-11, atol: 1e-12}\n")
    run(["run", a_cfg, "-o", os.path.join(WORK, "zup.csv")])
    run(["run", b_cfg, "-o", os.path.join(WORK, "rotated.csv")])
    A, B = rows(os.path.join(WORK, "zup.csv")), rows(os.path.join(WORK, "rotated.csv"))
    if len(A) != len(B) or len(A) != 151:
        fail("%d and %d rows (expected 151)" % (len(A), len(B)))
    if q[:4] != [0, 0, 0, 0]:
        fail("a leg hanging straight down should be at phi = psi = 0 of this chart, found %r" % q[:4])
    worst = 0.0
    for ra, rb in zip(A, B):
        for k in ("phi_1", "phi_2", "psi_1", "psi_2", "l_1", "dphi_1", "dpsi_2", "E"):
            worst = max(worst, abs(ra[k] - rb[k]))
        for i in (1, 2):
            xb = [rb["x_%d" % i], rb["y_%d" % i], rb["z_%d" % i]]
            xa = [sum(C[r][c] * xb[r] for r in range(3)) for c in range(3)]  # C^T x_chart
            worst = max(worst, max(abs(ra[ax + "_%d" % i] - v) for ax, v in zip("xyz", xa)))
    if not worst <= 1e-9:
        fail("the z-up run and the rotated-gravity run differ by %.3g" % worst)
    # The foot hangs below the hip in the z-up world: z_2 < 0 throughout the first instants.
    if abs(A[0]["z_2"] + 0.87) > 1e-12 or abs(A[0]["x_2"]) > 1e-12 or abs(A[0]["y_2"]) > 1e-12:
        fail("the foot starts at %r, expected (0, 0, -0.87) (a leg hanging straight down)"
             % [A[0]["x_2"], A[0]["y_2"], A[0]["z_2"]])
    print("z-up with chart and joint angles = rotated gravity: max difference %.2g" % worst)


def bad():
    cases = [
        ("t,theta1_1,theta1_2\n0,1,2\n0.1,x,2\n", ":3:5:", "expected a finite number"),
        ("t,theta1_1,theta1_2\n0,1,2\n0,1,2\n", ":3:1:", "times must increase strictly"),
        ("t,theta1_1\n0,1\n0.1,1\n0.2,1\n0.3,1\n0.4,1\n0.5,1\n0.6,1\n", ":1:1:", "theta1_2"),
        ("t,theta1_1,theta1_2\n0,1,2\n0.1,1\n", ":3:1:", "found 2 cells, but the header (line 1) names 3 columns"),
        ("", ":1:1:", "empty"),
        ("time\tphi_1\n0\t1\n", ":1:1:", "Storage"),
        ("t,phi_1,phi_2,psi_1,psi_2\n" + "".join("%g,0,0,1.5707963267948966,0\n" % (k / 10) for k in range(8)),
         ":2:1:", "pole"),
    ]
    for k, (text, where, what) in enumerate(cases):
        if what == "Storage":  # a Storage header without endheader reads as CSV: first column 'time\tphi_1'
            what = "first column is the time"
        path = os.path.join(WORK, "bad%d.csv" % k)
        with open(path, "w") as f:
            f.write(text)
        out = os.path.join(WORK, "bad%d_out.csv" % k)
        p = run(["inverse", LEG, "--motion", path, "-o", out], expect=2)
        if path + where not in p.stderr or what not in p.stderr:
            fail("bad motion %d: expected '%s%s' ... '%s' on stderr, found:\n%s" % (k, path, where, what, p.stderr))
        if os.path.exists(out):
            fail("bad motion %d: the output was written" % k)
    good = os.path.join(WORK, "good.csv")
    with open(good, "w") as f:
        f.write("t,hip,theta1_2\n" + "".join("%g,0.1,0.2\n" % (k / 10) for k in range(8)))
    p = run(["inverse", LEG, "--motion", good, "--map", "theta1_1=hips"], expect=2)
    if "no column 'hips'; did you mean 'hip'?" not in p.stderr:
        fail("--map to a missing column: " + p.stderr)
    p = run(["inverse", LEG, "--motion", os.path.join(WORK, "missing.csv")], expect=4)
    if "cannot read" not in p.stderr:
        fail("a missing motion: " + p.stderr)
    run(["inverse", LEG, "--motion", good, "--map", "theta1_1=-hip", "-o", os.path.join(WORK, "good_out.csv")])
    print("bad motions: %d located errors, exit 2, nothing written; a missing file: exit 4" % len(cases))


if __name__ == "__main__":
    if CASE != "roundtrip" or not os.path.isdir(WORK):
        os.makedirs(WORK, exist_ok=True)
    {"roundtrip": roundtrip, "reactions": reactions, "noise": noise, "zup": zup, "bad": bad}[CASE]()
