#!/usr/bin/python3
"""Checks `exosim run CONFIG` against the CSV and summary contract of docs/config.md.

    check_run.py EXOSIM CONFIG --links N --parents P1,P2,.. --actuators A1,A2,..
                 --t-end T --dt D [--prescribed I:L0:AMP:OMEGA:PHASE]...
                 [--table-column NAME=CSV[:OFFSET]]... --workdir DIR

Runs `exosim run CONFIG -o DIR/out.csv --summary DIR/summary.json`, then again to
standard output, and checks:

- exit 0 and an empty stderr, both times; the two CSVs are identical byte for byte (the
  same config gives the same output), and no temporary file is left in DIR;
- the header is exactly the documented one for N links and these actuators, in order:
  t, phi_i, psi_i, l_i, dphi_i, dpsi_i, dl_i, x_i y_i z_i, T, V, E, W_in, D, actuators;
- there are T/D + 1 rows, each complete, every cell a finite number written so that it
  reads back (no more than 17 significant digits); t is k D (the last T);
- the distal ends are those of the angles and lengths (parents: 0 is the base, else the
  1-based parent link); E = T + V;
- the summary has every documented member; status completed, t_final T, rows as in the
  CSV; the actuators are the CSV's, positive work >= 0 >= negative work; work_in and
  dissipated are the last row's W_in and D; max_energy_residual is the largest
  |E - E(0) - W_in + D| over the rows;
- --prescribed: link I's length is L0 + AMP sin(OMEGA t + PHASE) and its rate the
  derivative, at every row;
- --table-column: at each row whose t is a time of the CSV table, column NAME equals the
  table's value (plus OFFSET): a table drives the run.

Uses only the standard library (Debian's minimal python3).
"""
import argparse
import json
import math
import os
import subprocess
import sys


def fail(msg):
    sys.exit("check_run: %s: %s" % (ARGS.config, msg))


def close(a, b, tol):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def expected_header(n, actuators):
    h = ["t"]
    for q in ("phi", "psi", "l"):
        h += ["%s_%d" % (q, i) for i in range(1, n + 1)]
    for q in ("dphi", "dpsi", "dl"):
        h += ["%s_%d" % (q, i) for i in range(1, n + 1)]
    for i in range(1, n + 1):
        h += ["x_%d" % i, "y_%d" % i, "z_%d" % i]
    h += ["T", "V", "E", "W_in", "D"]
    return h + actuators


def read_table(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            cells = [c.strip() for c in line.split(",")]
            try:
                rows.append((float(cells[0]), float(cells[1])))
            except ValueError:
                continue  # the header
    return rows


def run(args, out_path=None, summary_path=None):
    cmd = [ARGS.exosim, "run", ARGS.config]
    if out_path:
        cmd += ["-o", out_path]
    if summary_path:
        cmd += ["--summary", summary_path]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if p.returncode != 0 or p.stderr:
        fail("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, p.stderr.decode(errors="replace")))
    return p.stdout


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("exosim")
    ap.add_argument("config")
    ap.add_argument("--links", type=int, required=True)
    ap.add_argument("--parents", required=True)
    ap.add_argument("--actuators", default="")
    ap.add_argument("--t-end", type=float, required=True)
    ap.add_argument("--dt", type=float, required=True)
    ap.add_argument("--prescribed", action="append", default=[])
    ap.add_argument("--table-column", action="append", default=[])
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--chart", default="1,0,0,0,1,0,0,0,1",
                    help="the config's chart C, 9 numbers row by row: x_world = C^T x_chart")
    ARGS = ap.parse_args()

    os.makedirs(ARGS.workdir, exist_ok=True)
    out = os.path.join(ARGS.workdir, "out.csv")
    summ = os.path.join(ARGS.workdir, "summary.json")
    for p in (out, summ):
        if os.path.exists(p):
            os.remove(p)
    run(ARGS, out, summ)
    with open(out, "rb") as f:
        data = f.read()
    if run(ARGS) != data:
        fail("the CSV written to stdout differs from the one written with -o: not deterministic")
    leftovers = [f for f in os.listdir(ARGS.workdir) if f.startswith(".")]
    if leftovers:
        fail("temporary files left behind: %s" % leftovers)

    n = ARGS.links
    actuators = [a for a in ARGS.actuators.split(",") if a]
    if not data.endswith(b"\n"):
        fail("the CSV does not end with a newline")
    lines = data.decode().split("\n")[:-1]
    header = lines[0].split(",")
    want = expected_header(n, actuators)
    if header != want:
        fail("header\n  %s\nexpected\n  %s" % (",".join(header), ",".join(want)))
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        if len(cells) != len(header):
            fail("line %d has %d cells, expected %d" % (k, len(cells), len(header)))
        row = []
        for name, cell in zip(header, cells):
            v = float(cell)
            if not math.isfinite(v):
                fail("line %d: %s = %s is not finite" % (k, name, cell))
            digits = len(cell.lstrip("-").split("e")[0].replace(".", "").lstrip("0"))
            if digits > 17 or repr(v) != repr(float(repr(v))):
                fail("line %d: %s = %s is not a shortest round-trip number" % (k, name, cell))
            row.append(v)
        rows.append(dict(zip(header, row)))

    n_rows = int(round(ARGS.t_end / ARGS.dt)) + 1
    if len(rows) != n_rows:
        fail("%d rows, expected t_end/dt_out + 1 = %d" % (len(rows), n_rows))
    for k, r in enumerate(rows):
        t = ARGS.t_end if k == n_rows - 1 else k * ARGS.dt
        if r["t"] != t:
            fail("row %d: t = %r, expected %r" % (k, r["t"], t))

    parents = [int(p) for p in ARGS.parents.split(",")]
    cv = [float(x) for x in ARGS.chart.split(",")]
    C = [cv[0:3], cv[3:6], cv[6:9]]
    if len(parents) != n:
        fail("--parents needs %d entries" % n)
    for k, r in enumerate(rows):
        if not close(r["E"], r["T"] + r["V"], 1e-12):
            fail("row %d: E = %r is not T + V = %r" % (k, r["E"], r["T"] + r["V"]))
        for i in range(1, n + 1):
            phi, psi, l = r["phi_%d" % i], r["psi_%d" % i], r["l_%d" % i]
            base = [0.0, 0.0, 0.0] if parents[i - 1] == 0 else [r["%s_%d" % (a, parents[i - 1])] for a in "xyz"]
            u = [math.cos(psi) * math.cos(phi), math.cos(psi) * math.sin(phi), math.sin(psi)]
            u = [sum(C[r][c] * u[r] for r in range(3)) for c in range(3)]  # into the world
            d = [base[a] + l * u[a] for a in range(3)]
            for a, v in zip("xyz", d):
                if abs(r["%s_%d" % (a, i)] - v) > 1e-12 * (1 + abs(v)):
                    fail("row %d: %s_%d = %r, expected %r from the angles and lengths" % (k, a, i, r["%s_%d" % (a, i)], v))

    for spec in ARGS.prescribed:
        i, l0, amp, w, ph = spec.split(":")
        i, l0, amp, w, ph = int(i), float(l0), float(amp), float(w), float(ph)
        for k, r in enumerate(rows):
            t = r["t"]
            l, ld = l0 + amp * math.sin(w * t + ph), amp * w * math.cos(w * t + ph)
            if abs(r["l_%d" % i] - l) > 1e-12 or abs(r["dl_%d" % i] - ld) > 1e-11:
                fail("row %d (t = %r): l_%d = %r, dl_%d = %r; the prescribed length is %r, its rate %r"
                     % (k, t, i, r["l_%d" % i], i, r["dl_%d" % i], l, ld))

    for spec in ARGS.table_column:
        name, rest = spec.split("=", 1)
        path, _, offset = rest.partition(":")
        offset = float(offset) if offset else 0.0
        table = read_table(path)
        period = None
        matched = 0
        for tk, vk in table:
            for r in rows:
                if abs(r["t"] - tk) < 1e-12:
                    matched += 1
                    if abs(r[name] - (vk + offset)) > 1e-12 * (1 + abs(vk + offset)):
                        fail("t = %r: %s = %r, but the table %s gives %r" % (tk, name, r[name], path, vk + offset))
        if matched < 2:
            fail("--table-column %s: fewer than 2 table times are output times" % spec)

    with open(summ) as f:
        s = json.load(f)
    members = ["status", "flag_name", "message", "t_final", "rows", "stats", "wall_time", "cpu_time", "method", "linear_solver", "work_in",
               "dissipated", "max_energy_residual", "actuators"]
    if list(s.keys()) != members:
        fail("summary members %s, expected %s" % (list(s.keys()), members))
    stats = ["steps", "rhs_evals", "jac_evals", "lin_rhs_evals", "err_test_fails", "nonlin_iters",
             "nonlin_conv_fails", "root_evals", "output_evals", "lin_iters", "prec_evals"]
    if list(s["stats"].keys()) != stats:
        fail("summary stats %s, expected %s" % (list(s["stats"].keys()), stats))
    if any(not isinstance(v, int) or v < 0 for v in s["stats"].values()) or s["stats"]["steps"] < 1:
        fail("bad stats %s" % s["stats"])
    if s["status"] != "completed" or s["flag_name"] != "" or s["message"] != "":
        fail("summary status %r %r %r" % (s["status"], s["flag_name"], s["message"]))
    if s["t_final"] != ARGS.t_end or s["rows"] != len(rows):
        fail("summary t_final %r, rows %r" % (s["t_final"], s["rows"]))
    if not (isinstance(s["wall_time"], float) or s["wall_time"] == 0) or s["wall_time"] < 0:
        fail("summary wall_time %r" % s["wall_time"])
    if [a["name"] for a in s["actuators"]] != actuators:
        fail("summary actuators %s, expected %s" % ([a["name"] for a in s["actuators"]], actuators))
    for a in s["actuators"]:
        if list(a.keys()) != ["name", "positive_work", "negative_work"] or a["positive_work"] < 0 or a["negative_work"] > 0:
            fail("summary actuator %s" % a)
    last = rows[-1]
    if s["work_in"] != last["W_in"] or s["dissipated"] != last["D"]:
        fail("summary work_in %r, dissipated %r; the last row has W_in %r, D %r"
             % (s["work_in"], s["dissipated"], last["W_in"], last["D"]))
    total = sum(a["positive_work"] + a["negative_work"] for a in s["actuators"])
    if not close(total, s["work_in"], 1e-9):
        fail("the actuators' work adds up to %r, work_in is %r" % (total, s["work_in"]))
    E0 = rows[0]["E"]
    worst = max(abs(r["E"] - E0 - r["W_in"] + r["D"]) for r in rows)
    if not close(worst, s["max_energy_residual"], 1e-9):
        fail("max |E - E0 - W_in + D| over the rows is %r, the summary says %r" % (worst, s["max_energy_residual"]))
    print("check_run: %s: %d rows, %d columns, max energy residual %.3g J, %d steps"
          % (ARGS.config, len(rows), len(header), worst, s["stats"]["steps"]))


if __name__ == "__main__":
    main()
