#!/usr/bin/python3
"""Plots the results table of `exosim sweep` (docs/sweep.md, "A worked example").

    plot_sweep.py RESULTS.csv [-o out.png] [--x COL] [--y COL] [--metric COL ...] [--pareto A,B]

One heat map per metric over two parameters (default: the first two parameter columns and
the first metric), the runs that did not complete crossed out; with --pareto A,B also a
scatter of metric A against metric B for every completed run, the Pareto front (the runs no
other run beats in both, smaller is better; give -B to prefer larger B) drawn as a line.
Numbers are read from the table's typed header (name:type). Needs matplotlib.
"""
import argparse
import csv
import math
import sys


def fail(msg):
    sys.exit("plot_sweep.py: " + msg)


def read_table(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        fail("%s: %s" % (path, e.strerror))
    if not rows:
        fail("%s: empty" % path)
    header = rows[0]
    names, types = [], []
    for h in header:
        name, _, typ = h.rpartition(":")
        if typ not in ("int", "str", "f64"):
            fail("%s:1: column %r has no type (not a table of exosim sweep?)" % (path, h))
        names.append(name)
        types.append(typ)
    if "status" not in names or "wall_time" not in names:
        fail("%s:1: not a table of exosim sweep (no status, wall_time)" % path)
    table = []
    for k, r in enumerate(rows[1:], start=2):
        if len(r) != len(names):
            fail("%s:%d: %d cells, the header has %d" % (path, k, len(r), len(names)))
        row = {}
        for n, t, v in zip(names, types, r):
            row[n] = (float(v) if v != "" else math.nan) if t == "f64" else int(v) if t == "int" else v
        table.append(row)
    params = names[2:names.index("status")]
    metrics = names[names.index("wall_time") + 1:]
    return table, params, metrics, dict(zip(names, types))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("table")
    ap.add_argument("-o", "--output", default="sweep.png")
    ap.add_argument("--x", help="the parameter along x (default: the first)")
    ap.add_argument("--y", help="the parameter along y (default: the second)")
    ap.add_argument("--metric", action="append", help="a metric to map (repeatable; default: the first)")
    ap.add_argument("--pareto", help="A,B: also metric A against metric B with the Pareto front (-B: larger B is better)")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    table, params, metrics, types = read_table(a.table)
    if len(params) < 2:
        fail("a heat map needs two parameters; the table has %d" % len(params))
    x, y = a.x or params[0], a.y or params[1]
    chosen = a.metric or metrics[:1]
    for c in [x, y] + chosen:
        if c not in types:
            fail("no column %r; columns: %s" % (c, ", ".join(types)))
        if types[c] != "f64":
            fail("column %r is not numeric" % c)
    pareto = None
    if a.pareto:
        pa, _, pb = a.pareto.partition(",")
        larger_b = pb.startswith("-")
        pb = pb.lstrip("-")
        for c in (pa, pb):
            if c not in metrics:
                fail("--pareto: no metric %r" % c)
        pareto = (pa, pb, larger_b)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    xs = sorted({r[x] for r in table})
    ys = sorted({r[y] for r in table})
    panels = len(chosen) + (1 if pareto else 0)
    fig, axes = plt.subplots(1, panels, figsize=(5.2 * panels, 4.4), squeeze=False)
    for ax, m in zip(axes[0], chosen):
        grid = np.full((len(ys), len(xs)), np.nan)
        for r in table:
            grid[ys.index(r[y]), xs.index(r[x])] = r[m] if r["status"] == "completed" else np.nan
        im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        for r in table:
            if r["status"] != "completed":
                ax.plot(xs.index(r[x]), ys.index(r[y]), "rx", ms=10)
        for i in range(len(ys)):
            for j in range(len(xs)):
                if not np.isnan(grid[i, j]):
                    ax.text(j, i, "%.3g" % grid[i, j], ha="center", va="center", fontsize=7, color="w")
        ax.set_xticks(range(len(xs)), ["%.3g" % v for v in xs], rotation=30)
        ax.set_yticks(range(len(ys)), ["%.3g" % v for v in ys])
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        ax.set_title(m)
        fig.colorbar(im, ax=ax, shrink=0.85)
    if pareto:
        pa, pb, larger_b = pareto
        ax = axes[0][-1]
        pts = [(r[pa], r[pb], r) for r in table if r["status"] == "completed" and not math.isnan(r[pa]) and not math.isnan(r[pb])]
        sign = -1 if larger_b else 1
        front = []
        for p in sorted(pts, key=lambda t: (t[0], sign * t[1])):
            if not front or sign * p[1] < sign * front[-1][1]:
                front.append(p)
        sc = ax.scatter([p[0] for p in pts], [p[1] for p in pts], c=[p[2][x] for p in pts], cmap="plasma", s=30)
        ax.plot([p[0] for p in front], [p[1] for p in front], "k-o", ms=4, lw=1, label="Pareto front")
        ax.set_xlabel(pa + " (smaller is better)")
        ax.set_ylabel(pb + (" (larger is better)" if larger_b else " (smaller is better)"))
        ax.legend(loc="best", fontsize=8)
        fig.colorbar(sc, ax=ax, shrink=0.85, label=x)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print("plot_sweep.py: %s (%d runs, %d completed)" % (a.output, len(table), sum(r["status"] == "completed" for r in table)))


if __name__ == "__main__":
    main()
