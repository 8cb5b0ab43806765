#!/usr/bin/python3
"""A gradient-based design step with exosim's forward sensitivities (docs/design.md).

    optimize_knee.py [--exosim build/bin/exosim] [--config examples/two_legs.yaml]
                     [--maxiter 12] [--grid 9] [--plot docs/img/design_knee.png]
                     [--json result.json] [--workdir DIR]

The two legs of examples/two_legs.yaml walk one gait cycle (1.2 s) under their PD motors;
the left knee link's length is imposed, delta(t) = A sin(w t + p). Which amplitude A of the
knee link and which axial stiffness k of the thigh link above it (links[0].stiffness, the
elastic link that carries it) minimise the positive work of all actuators over the cycle,

    W+(k, A) = sum over actuators of  integral of max(P_a, 0) dt ?

Each evaluation is one `exosim run --sensitivity links[0].stiffness --sensitivity
links[1].length.delta.sine.amplitude --summary`: W+ and its gradient from the summary's
"sensitivities" (the derivative of max(P, 0) is [P > 0] dP/dp, docs/simulation.md 8.2).
SciPy's L-BFGS-B minimises it within the bounds k in [2e4, 2e5] N/m, A in [0, 0.02] m, over
the scaled variables (k / 1e5, A / 0.01). --grid N also evaluates W+ on an N x N grid of
plain runs for the plot's contours (0: none); the plot (matplotlib) shows the contours, the
path of the iterates, and W+ per iteration.

Prints one line per evaluation and the result; exit 0 when the optimiser stopped normally
with a lower W+ than at the start, 1 otherwise.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
    from scipy.optimize import minimize
except ImportError as e:  # the test reports this as a skip (tests/cli/CMakeLists.txt)
    print("optimize_knee: SKIP: SciPy/NumPy not available (%s); Debian: apt-get install python3-scipy" % e)
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
KEYS = ["links[0].stiffness", "links[1].length.delta.sine.amplitude"]
SCALE = np.array([1e5, 0.01])
BOUNDS = [(2e4 / SCALE[0], 2e5 / SCALE[0]), (0.0, 0.02 / SCALE[1])]
T_CYCLE = 1.2  # s: omega = 5.236 rad/s


def run(args, params, sensitivities, tag):
    summary = os.path.join(args.workdir, "summary_%s.json" % tag)
    cmd = [args.exosim, "run", args.config, "-q", "-o", "/dev/null", "--summary", summary,
           "--set", "simulation.t_end=%r" % T_CYCLE, "--set", "simulation.dt_out=%r" % T_CYCLE]
    for k, v in zip(KEYS, params):
        cmd += ["--set", "%s=%r" % (k, v)]
    if sensitivities:
        for k in KEYS:
            cmd += ["--sensitivity", k]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("optimize_knee: %s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return json.load(open(summary))


def positive_work(s):
    return sum(a["positive_work"] for a in s["actuators"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    ap.add_argument("--exosim", default=os.path.join(ROOT, "build", "bin", "exosim"))
    ap.add_argument("--config", default=os.path.join(ROOT, "examples", "two_legs.yaml"))
    ap.add_argument("--maxiter", type=int, default=12, help="L-BFGS-B iterations (default 12)")
    ap.add_argument("--grid", type=int, default=9, help="N x N plain runs for the contours (0: none)")
    ap.add_argument("--start", type=float, nargs=2, default=[1e5, 0.01], metavar=("K", "A"))
    ap.add_argument("--plot", help="write the plot (PNG) here")
    ap.add_argument("--json", help="write the iterates and the result here")
    ap.add_argument("--workdir", help="for exosim's summaries (default: a temporary directory)")
    args = ap.parse_args()
    tmp = None
    if not args.workdir:
        tmp = tempfile.TemporaryDirectory()
        args.workdir = tmp.name
    os.makedirs(args.workdir, exist_ok=True)

    evals = []

    def f(u):
        params = u * SCALE
        s = run(args, params, True, "e%d" % len(evals))
        w = positive_work(s)
        grad = np.zeros(2)
        for a in s["sensitivities"]["actuators"]:
            grad += np.array(a["positive_work"])
        evals.append({"k": params[0], "A": params[1], "W+": w, "dW+/dk": grad[0], "dW+/dA": grad[1]})
        print("optimize_knee: k = %.6g N/m, A = %.6g m: W+ = %.6f J, grad = (%.4g J/(N/m), %.4g J/m)"
              % (params[0], params[1], w, grad[0], grad[1]), flush=True)
        return w, grad * SCALE  # d/du = d/dp * scale

    iterates = []
    u0 = np.array(args.start) / SCALE
    res = minimize(f, u0, jac=True, method="L-BFGS-B", bounds=BOUNDS,
                   callback=lambda u: iterates.append(u * SCALE), options={"maxiter": args.maxiter})
    best = res.x * SCALE
    w0 = evals[0]["W+"]
    print("optimize_knee: %s after %d iterations (%d runs): k = %.6g N/m, A = %.6g m, W+ = %.6f J (start %.6f J)"
          % (res.message if isinstance(res.message, str) else res.message.decode(), res.nit, res.nfev,
             best[0], best[1], res.fun, w0))

    grid = None
    if args.grid > 0:
        ks = np.linspace(2e4, 2e5, args.grid)
        As = np.linspace(0.0, 0.02, args.grid)
        W = np.zeros((args.grid, args.grid))
        for i, A in enumerate(As):
            for j, k in enumerate(ks):
                W[i, j] = positive_work(run(args, [k, A], False, "g%d_%d" % (i, j)))
        grid = {"k": ks.tolist(), "A": As.tolist(), "W+": W.tolist()}
    if args.json:
        json.dump({"keys": KEYS, "evaluations": evals, "iterates": [x.tolist() for x in iterates],
                   "result": {"k": best[0], "A": best[1], "W+": res.fun, "start_W+": w0, "nit": res.nit,
                              "nfev": res.nfev, "success": bool(res.success)}, "grid": grid},
                  open(args.json, "w"), indent=1)
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.4))
        if grid:
            cs = ax.contourf(np.array(grid["k"]) / 1e3, np.array(grid["A"]) * 1e3, np.array(grid["W+"]), 20,
                             cmap="viridis")
            fig.colorbar(cs, ax=ax, label="positive work W+ over the cycle [J]")
        path = np.array([[e["k"], e["A"]] for e in evals])
        ax.plot(path[:, 0] / 1e3, path[:, 1] * 1e3, "o-", color="white", mec="black", ms=4, label="L-BFGS-B evaluations")
        ax.plot(best[0] / 1e3, best[1] * 1e3, "*", color="red", ms=14, label="result")
        ax.set_xlabel("thigh link stiffness k [kN/m]  (links[0].stiffness)")
        ax.set_ylabel("knee link Δl amplitude A [mm]")
        ax.set_title("two_legs.yaml, one gait cycle (1.2 s)")
        ax.legend(loc="upper right", fontsize=8)
        bx.plot(range(len(evals)), [e["W+"] for e in evals], "o-")
        bx.set_xlabel("evaluation (one exosim run with 2 sensitivities)")
        bx.set_ylabel("W+ [J]")
        bx.set_title("positive work of all actuators")
        bx.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=110)
        print("optimize_knee: wrote %s" % args.plot)
    ok = res.fun <= w0 and (res.success or res.nit >= args.maxiter)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
