#!/usr/bin/python3
"""Checks `exosim run CONFIG --sensitivity KEY` against central finite differences of exosim
runs (docs/config.md, "Sensitivities"; docs/simulation.md 8).

    check_sensitivity.py EXOSIM CONFIG --key KEY [--key KEY2]... --t-end T --workdir DIR
                         [--step H] [--tol TOL] [--set KEY=VALUE]... [--method M]

Runs CONFIG to t = T at rtol 1e-10, atol 1e-12 with --sensitivity for every key, in CSV,
JSON Lines and .sto, and for each key twice more without it, at KEY = p +- h (h = H max(|p|,
1), p the key's value in `--print-config`), and checks:
(--set: overrides given to every run, before the key's own, e.g. a joint motor for the
config to have one; --method: the method the summary must report, e.g. adams for auto.)
Under `angles: deg` an angle key's p is converted back to degrees (--print-config writes rad).

- exit 0; the columns d(c)/d(KEY), then d(dc)/d(KEY) for every coordinate c, after the
  usual ones; the three formats hold the same numbers;
- the final row's d(x)/d(KEY) against (x(p + h) - x(p - h)) / 2h: the norm of the
  difference <= TOL max(1, |fd|) over the coordinates, and over the rates;
- the summary's sensitivities: final_state equal to the last row's columns; d(work_in)/dp
  and each actuator's d(positive_work + negative_work)/dp against the differences of the
  runs' summaries to TOL max(1, |fd|); positive_work to 10 % (its quadrature of max(P, 0)
  is first order where P changes sign, so its difference quotient is noisy).

Needs PyYAML (python3-yaml) for --print-config.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import yaml


def fail(msg):
    sys.exit("check_sensitivity: %s: %s" % (ARGS.config, msg))


def run(extra, out, summary=None):
    cmd = [ARGS.exosim, "run", ARGS.config, "-q", "-o", out] + COMMON + extra
    if summary:
        cmd += ["--summary", summary]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return json.load(open(summary)) if summary else None


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def read_jsonl(path):
    rows = [json.loads(line) for line in open(path) if line.strip()]
    return rows


def read_sto(path):
    lines = open(path).read().split("\n")
    k = lines.index("endheader")
    head = lines[k + 1].split("\t")
    rows = [[float(x) for x in l.split("\t")] for l in lines[k + 2:] if l.strip()]
    return head, rows


def lookup(cfg, key):
    """The value at a key path like links[1].length.delta.sine.amplitude."""
    node = cfg
    for part in key.replace("]", "").replace("[", ".").split("."):
        node = node[int(part)] if part.isdigit() else node[part]
    return float(node)


def is_angle(key):
    """The key's value is an angle under `angles: deg` (docs/config.md, "Angles in degrees"):
    a sine's phase, a PD reference's offset and amplitude, an initial angle or rate."""
    last = key.rsplit(".", 1)[-1]
    return (last == "phase" or (".pd.reference." in key and last in ("offset", "amplitude"))
            or (".initial." in key and last in ("phi", "psi", "phi_rate", "psi_rate")))


def main():
    global ARGS, COMMON
    ap = argparse.ArgumentParser()
    ap.add_argument("exosim")
    ap.add_argument("config")
    ap.add_argument("--key", action="append", required=True)
    ap.add_argument("--t-end", type=float, required=True)
    ap.add_argument("--step", type=float, default=1e-4)
    ap.add_argument("--tol", type=float, default=1e-4)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--method", help="the method the run must have used (its summary's 'method')")
    ARGS = ap.parse_args()
    os.makedirs(ARGS.workdir, exist_ok=True)
    T = ARGS.t_end
    COMMON = ["--set", "simulation.t_end=%r" % T, "--set", "simulation.dt_out=%r" % (T / 4),
              "--set", "simulation.rtol=1e-10", "--set", "simulation.atol=1e-12"]
    for o in ARGS.overrides:
        COMMON += ["--set", o]
    w = lambda name: os.path.join(ARGS.workdir, name)
    sens_args = sum((["--sensitivity", k] for k in ARGS.key), [])
    summary = run(sens_args, w("sens.csv"), w("sens.json"))
    head, rows = read_csv(w("sens.csv"))
    n = sum(1 for c in head if c.startswith("phi_"))
    coords = ["%s_%d" % (c, i + 1) for c in ("phi", "psi", "l") for i in range(n)]
    rates = ["d" + c for c in coords]
    want = []
    for k in ARGS.key:
        want += ["d(%s)/d(%s)" % (c, k) for c in coords] + ["d(%s)/d(%s)" % (c, k) for c in rates]
    if head[-len(want):] != want:
        fail("the sensitivity columns are %s, expected %s" % (head[-len(want):], want))
    last = dict(zip(head, rows[-1]))
    if abs(last["t"] - T) > 1e-12 * max(1, T):
        fail("the last row is at t = %r, not %r" % (last["t"], T))
    # The same numbers in JSON Lines and .sto.
    run(sens_args, w("sens.jsonl"))
    jl = read_jsonl(w("sens.jsonl"))[-1]
    run(sens_args, w("sens.sto"))
    sh, sr = read_sto(w("sens.sto"))
    sto = dict(zip(sh, sr[-1]))
    for c in want:
        if jl.get(c) != last[c] or sto.get(c) != last[c]:
            fail("column %s: CSV %r, JSON Lines %r, .sto %r" % (c, last[c], jl.get(c), sto.get(c)))
    if ARGS.method and summary.get("method") != ARGS.method:
        fail("the run used method %r, expected %r" % (summary.get("method"), ARGS.method))
    s = summary.get("sensitivities")
    if not s or s["parameters"] != ARGS.key:
        fail("the summary's sensitivities.parameters are %r" % (s and s["parameters"]))
    for j, k in enumerate(ARGS.key):
        for c in coords + rates:
            if s["final_state"][c][j] != last["d(%s)/d(%s)" % (c, k)]:
                fail("summary final_state %s for %s differs from the last row" % (c, k))

    p = subprocess.run([ARGS.exosim, "run", ARGS.config, "--print-config"] + COMMON,
                       capture_output=True, text=True, check=True)
    cfg = yaml.safe_load(p.stdout)
    # --print-config writes angles in rad; --set reads them in the config's unit.
    deg = yaml.safe_load(open(ARGS.config)).get("angles") == "deg"
    for o in ARGS.overrides:
        if o.replace(" ", "") in ("angles=deg", "angles=rad"):
            deg = o.replace(" ", "") == "angles=deg"
    worst = 0.0
    for j, k in enumerate(ARGS.key):
        p0 = lookup(cfg, k) * (180.0 / math.pi if deg and is_angle(k) else 1.0)
        h = ARGS.step * max(abs(p0), 1.0)
        ends, sums = [], []
        for side, v in (("p", p0 + h), ("m", p0 - h)):
            sm = run(["--set", "%s=%r" % (k, v)], w("%d%s.csv" % (j, side)), w("%d%s.json" % (j, side)))
            hh, rr = read_csv(w("%d%s.csv" % (j, side)))
            ends.append(dict(zip(hh, rr[-1])))
            sums.append(sm)

        def check(what, an, fd, tol):
            nonlocal worst
            err = math.sqrt(sum((a - b) ** 2 for a, b in zip(an, fd)))
            scale = max(1.0, math.sqrt(sum(b * b for b in fd)))
            worst = max(worst, err / scale)
            if err > tol * scale:
                fail("d(%s)/d(%s): |analytic - finite difference| = %.3g > %g x %.3g\n analytic %r\n fd %r"
                     % (what, k, err, tol, scale, an, fd))

        for group, names in (("coordinates", coords), ("rates", rates)):
            an = [last["d(%s)/d(%s)" % (c, k)] for c in names]
            fd = [(ends[0][c] - ends[1][c]) / (2 * h) for c in names]
            check(group, an, fd, ARGS.tol)
        check("work_in", [s["work_in"][j]], [(sums[0]["work_in"] - sums[1]["work_in"]) / (2 * h)], ARGS.tol)
        for a, act in enumerate(s["actuators"]):
            pa, ma = sums[0]["actuators"][a], sums[1]["actuators"][a]
            if pa["name"] != act["name"]:
                fail("actuator %d is %s in the summary of the run, %s in its sensitivities" % (a, pa["name"], act["name"]))
            net = (pa["positive_work"] + pa["negative_work"] - ma["positive_work"] - ma["negative_work"]) / (2 * h)
            check("net work of " + act["name"], [act["positive_work"][j] + act["negative_work"][j]], [net], ARGS.tol)
            fp = (pa["positive_work"] - ma["positive_work"]) / (2 * h)
            if abs(act["positive_work"][j] - fp) > 0.1 * max(0.1, abs(fp)):
                fail("d(positive work of %s)/d(%s): %r, finite difference %r" % (act["name"], k, act["positive_work"][j], fp))
    print("check_sensitivity: %s: %s agree with finite differences (worst relative %.2g <= %g)"
          % (os.path.basename(ARGS.config), ", ".join(ARGS.key), worst, ARGS.tol))


if __name__ == "__main__":
    main()
