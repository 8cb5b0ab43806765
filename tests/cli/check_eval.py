#!/usr/bin/python3
"""Checks that `exosim eval CONFIG` prints what the equations say, from its own numbers.

    check_eval.py EXOSIM CONFIG [EXPECTED.json]

- stdout is one strict JSON object (no NaN/Infinity), exit 0, stderr empty;
- M is symmetric and positive definite;
- the printed qdd solves M qdd + coriolis + gravity + elastic + damping = Q;
- kinetic_energy = 1/2 qd' M qd (exodyn computes T from the COM velocities, not from M);
- elastic and damping act on the length rows only;
- with EXPECTED.json: its "n", "q", "qd", "Q" equal the printed ones exactly (numbers
  round-trip: the config's text and the printed text are the same double), and any other
  member it has ("kinetic_energy", "gravity", ...) agrees to 1e-12 relative.

Uses only the standard library (Debian's minimal python3).
"""
import json
import math
import subprocess
import sys


def fail(msg):
    sys.exit("check_eval: %s: %s" % (CONFIG, msg))


def reject_constant(name):
    fail("non-JSON number %s in the output" % name)


def close(a, b, scale, rel):
    return abs(a - b) <= rel * max(scale, abs(a), abs(b), 1e-300)


def cholesky_ok(M):
    n = len(M)
    L = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = M[i][j] - sum(L[i][k] * L[j][k] for k in range(j))
            if i == j:
                if s <= 0.0:
                    return False
                L[i][i] = math.sqrt(s)
            else:
                L[i][j] = s / L[j][j]
    return True


if len(sys.argv) not in (3, 4):
    sys.exit(__doc__)
EXOSIM, CONFIG = sys.argv[1], sys.argv[2]

run = subprocess.run([EXOSIM, "eval", CONFIG], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
if run.returncode != 0 or run.stderr:
    fail("exit %d, stderr:\n%s" % (run.returncode, run.stderr.decode(errors="replace")))
out = json.loads(run.stdout.decode(), parse_constant=reject_constant)

n = out["n"]
nq = 3 * n
M = out["M"]
q, qd, Q, qdd = out["q"], out["qd"], out["Q"], out["qdd"]
terms = [out[k] for k in ("coriolis", "gravity", "elastic", "damping")]
for name in ("q", "qd", "Q", "qdd", "coriolis", "gravity", "elastic", "damping"):
    if len(out[name]) != nq:
        fail("%s has %d entries, expected %d" % (name, len(out[name]), nq))
if len(M) != nq or any(len(row) != nq for row in M):
    fail("M is not %d x %d" % (nq, nq))

for i in range(nq):
    for j in range(i):
        if not close(M[i][j], M[j][i], 0.0, 1e-14):
            fail("M is not symmetric: M[%d][%d] = %r, M[%d][%d] = %r" % (i, j, M[i][j], j, i, M[j][i]))
if not cholesky_ok(M):
    fail("M is not positive definite")

for i in range(nq):
    Mqdd = [M[i][j] * qdd[j] for j in range(nq)]
    lhs = math.fsum(Mqdd) + math.fsum(t[i] for t in terms)
    scale = math.fsum(abs(x) for x in Mqdd) + sum(abs(t[i]) for t in terms) + abs(Q[i])
    if not close(lhs, Q[i], scale, 1e-10):
        fail("row %d (%s): M qdd + h = %r, Q = %r" % (i, out["coordinates"][i], lhs, Q[i]))

T = 0.5 * math.fsum(qd[i] * M[i][j] * qd[j] for i in range(nq) for j in range(nq))
scale = 0.5 * math.fsum(abs(qd[i] * M[i][j] * qd[j]) for i in range(nq) for j in range(nq))
if not close(T, out["kinetic_energy"], scale, 1e-12):
    fail("kinetic_energy = %r, but 1/2 qd' M qd = %r" % (out["kinetic_energy"], T))

for name in ("elastic", "damping"):
    if any(x != 0 for x in out[name][: 2 * n]):
        fail("%s is nonzero in an angle row: %r" % (name, out[name]))

if len(sys.argv) == 4:
    with open(sys.argv[3]) as f:
        expected = json.load(f)
    for key, want in expected.items():
        got = out[key]
        if key in ("n", "q", "qd", "Q"):
            if got != want:
                fail("%s = %r, expected exactly %r" % (key, got, want))
        elif isinstance(want, list):
            scale = max(abs(x) for x in want) if want else 0.0
            if len(got) != len(want) or not all(close(g, w, scale, 1e-12) for g, w in zip(got, want)):
                fail("%s = %r, expected %r" % (key, got, want))
        elif not close(got, want, 0.0, 1e-12):
            fail("%s = %r, expected %r" % (key, got, want))
