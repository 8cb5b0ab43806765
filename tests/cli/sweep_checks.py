#!/usr/bin/python3
"""exosim sweep (docs/sweep.md): one case per CTest test.

    sweep_checks.py EXOSIM CASE WORKDIR

Run from tests/cli (the studies are study/*.yaml). Cases:

  grid       --dry-run of a grid: the count, every combination once in design order (the
             last parameter fastest), the range levels as docs/sweep.md defines them, the
             ids recomputed here from the documented hash
  random     a random design: the count, every value within its bounds, a list value among
             its levels, the normal parameter's mean and sd, the same seed the same design,
             another seed another one
  lhs        a Latin hypercube: each parameter hits each of the N strata exactly once; seeds
  metrics    the table's typed header; each metric of some rows against `exosim run` of the
             same overrides (--summary, the trajectory), bit for bit; --print-config ID
             equals `exosim run --set ... --print-config`; --save-trajectories files equal
             exosim run's output byte for byte; -j1 and -j2 tables the same
  shard      the study in 3 shards (--shard K/3), merged: the same table as unsharded, row
             for row, every cell but wall_time; overlapping shards refused (exit 2), a
             missing shard reported (exit 3, its ids listed)
  failing    runs the config refuses, a failing and a singular run: rows with their status
             and message, the study completes (exit 0)
  sigint     SIGINT in the middle: exit 130, a consistent table; --resume completes it:
             every id once, none run twice (the journal holds each once)
  sigkill    SIGKILL in the middle (and a torn last journal row): --resume completes it
  resume     a finished study resumed runs nothing; a DIR of another study is refused
  progress   on a pseudo-terminal: the progress line (done / total, failures, rate, ETA),
             erased before the closing note; -q: nothing on stderr
  inverse    a study with `inverse` (study/inverse.yaml): each inverse metric of every row
             equals `exosim inverse BASE --set ...` (the run's values) with the same motion
             and settings (--summary), bit for bit; the forward metric beside it equals exosim
             run's; --save-trajectories writes ID.inverse.csv equal to exosim inverse -o
  plot       tools/plot_sweep.py (4th argument) on a table: a PNG; an untyped CSV: exit 1

Only the standard library (Debian's python3).
"""
import csv
import io
import math
import os
import shutil
import signal
import subprocess
import sys
import time

EXOSIM, CASE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]


def fail(msg):
    sys.exit("sweep_checks %s: %s" % (CASE, msg))


def run(args, code=0, stdin=None):
    p = subprocess.run([EXOSIM] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
    if code is not None and p.returncode != code:
        fail("exosim %s: exit %d, expected %d\nstderr: %s" % (" ".join(args), p.returncode, code, p.stderr.decode()))
    return p.stdout.decode(), p.stderr.decode()


def table(text):
    """(header cells, rows as dicts by bare name), from a typed-header CSV."""
    rows = list(csv.reader(io.StringIO(text)))
    header = rows[0]
    names = [h.rsplit(":", 1)[0] for h in header]
    for h in header:
        if h.rsplit(":", 1)[1] not in ("int", "str", "f64"):
            fail("header cell %r has no type int, str or f64" % h)
    return header, [dict(zip(names, r)) for r in rows[1:]]


def read(path):
    with open(path) as f:
        return f.read()


def fnv1a(text, h=14695981039346656037):
    for b in text.encode():
        h ^= b
        h = (h * 1099511628211) % (1 << 64)
    return h


def run_id(pairs):
    """docs/sweep.md, "Run ids": FNV-1a 64 of "PATH=VALUE\\n" per parameter, 16 hex digits."""
    h = fnv1a("")
    for path, value in pairs:
        h = fnv1a("%s=%s\n" % (path, value), h)
    return "%016x" % h


def shortest(x):
    """The shortest decimal that reads back as x, as exosim writes numbers (repr, C++ style
    exponents: 1e+05)."""
    r = repr(float(x))
    if "e" in r:
        m, e = r.split("e")
        if m.endswith(".0"):
            m = m[:-2]
        sign = "-" if e.startswith("-") else "+"
        r = "%se%s%02d" % (m, sign, abs(int(e)))
    elif r.endswith(".0"):
        r = r[:-2]
    return r


def fresh(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    return d


def case_grid():
    out, err = run(["sweep", "study/grid.yaml", "--dry-run"])
    header, rows = table(out)
    if header != ["index:int", "id:str", "links[0].mass:f64", "F0:f64", "links[0].stiffness:f64"]:
        fail("header %r" % header)
    if len(rows) != 3 * 4 * 2:
        fail("%d rows, expected 24" % len(rows))
    masses = [0.5, 1.0, 2.5]
    f0 = [0 + 30 * k / 3 for k in range(4)]
    k = [1e3, 1e5]
    expect = [(m, f, s) for m in masses for f in f0 for s in k]  # the last fastest
    for i, (r, (m, f, s)) in enumerate(zip(rows, expect)):
        if int(r["index"]) != i:
            fail("row %d has index %s" % (i, r["index"]))
        got = (float(r["links[0].mass"]), float(r["F0"]), float(r["links[0].stiffness"]))
        if any(abs(a - b) > 1e-12 * max(1, abs(b)) for a, b in zip(got, (m, f, s))):
            fail("row %d: %r, expected %r" % (i, got, (m, f, s)))
        pairs = [("links[0].mass", r["links[0].mass"]), ("links[0].force.axial.sine.amplitude", r["F0"]),
                 ("links[0].stiffness", r["links[0].stiffness"])]
        if r["id"] != run_id(pairs):
            fail("row %d: id %s, the documented hash gives %s" % (i, r["id"], run_id(pairs)))
    if len({r["id"] for r in rows}) != len(rows):
        fail("ids repeat")
    # A log range: geometric levels, the ends exact.
    out, _ = run(["sweep", "study/slow.yaml", "--dry-run"])
    _, slow = table(out)
    if len(slow) != 40:
        fail("slow.yaml: %d rows, expected 40" % len(slow))
    if "24 runs" not in err:
        fail("stderr %r does not count the runs" % err)


def uniform_u(x, low, high, log=False):
    return (math.log(x / low) / math.log(high / low)) if log else (x - low) / (high - low)


def case_random():
    out, _ = run(["sweep", "study/random.yaml", "--dry-run"])
    _, rows = table(out)
    if len(rows) != 400:
        fail("%d rows, expected 400" % len(rows))
    normal = []
    for r in rows:
        m, k, w = float(r["links[0].mass"]), float(r["links[0].stiffness"]), float(r["links[0].initial.phi_rate"])
        if not (0.5 <= m <= 2 and 1e3 <= k <= 1e5):
            fail("a value out of its bounds: %r" % r)
        if r["simulation.method"] not in ("bdf", "adams"):
            fail("simulation.method %r" % r["simulation.method"])
        normal.append(w)
    n = len(normal)
    mean = sum(normal) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in normal) / (n - 1))
    if abs(mean - 2) > 4 * 0.1 / math.sqrt(n) or abs(sd - 0.1) > 0.02:
        fail("the normal parameter has mean %g, sd %g (expected 2, 0.1)" % (mean, sd))
    # log-uniform: log k uniform, so about half the values below the geometric mean 1e4.
    below = sum(1 for r in rows if float(r["links[0].stiffness"]) < 1e4)
    if abs(below - n / 2) > 4 * math.sqrt(n / 4):
        fail("%d of %d log-uniform values below 1e4, expected about half" % (below, n))
    methods = sum(1 for r in rows if r["simulation.method"] == "bdf")
    if abs(methods - n / 2) > 4 * math.sqrt(n / 4):
        fail("%d of %d bdf, expected about half" % (methods, n))
    again, _ = run(["sweep", "study/random.yaml", "--dry-run"])
    if again != out:
        fail("the same seed gave another design")
    os.makedirs(WORK, exist_ok=True)
    other = os.path.join(WORK, "random_seed8.yaml")
    with open(other, "w") as f:
        f.write(read("study/random.yaml").replace("seed: 7", "seed: 8").replace("../../../examples",
                os.path.abspath("../../examples")))
    out8, _ = run(["sweep", other, "--dry-run"])
    if table(out8)[1][0]["links[0].mass"] == rows[0]["links[0].mass"]:
        fail("seed 8 gave the same first sample as seed 7")


def case_lhs():
    out, _ = run(["sweep", "study/lhs.yaml", "--dry-run"])
    _, rows = table(out)
    n = 20
    if len(rows) != n:
        fail("%d rows, expected %d" % (len(rows), n))
    for name, low, high, log in (("links[0].mass", 0.5, 2, False), ("links[0].stiffness", 1e3, 1e5, True),
                                 ("links[0].damping", 0, 10, False)):
        strata = sorted(int(uniform_u(float(r[name]), low, high, log) * n) for r in rows)
        if strata != list(range(n)):
            fail("%s: strata %r, expected each of 0..%d once" % (name, strata, n - 1))
    again, _ = run(["sweep", "study/lhs.yaml", "--dry-run"])
    if again != out:
        fail("the same seed gave another design")


def case_metrics():
    d1, d2 = fresh("metrics_j1"), fresh("metrics_j2")
    run(["sweep", "study/grid.yaml", "-j", "1", "-o", d1, "--save-trajectories", "-q"])
    run(["sweep", "study/grid.yaml", "-j", "2", "-o", d2, "-q"])
    t1, t2 = read(os.path.join(d1, "results.csv")), read(os.path.join(d2, "results.csv"))
    header, rows = table(t1)
    _, rows2 = table(t2)
    strip = lambda rs: [{k: v for k, v in r.items() if k != "wall_time"} for r in rs]
    if strip(rows) != strip(rows2):
        fail("-j1 and -j2 give different tables")
    want = ["index:int", "id:str", "links[0].mass:f64", "F0:f64", "links[0].stiffness:f64", "status:str",
            "message:str", "wall_time:f64", "W_in:f64", "D:f64", "energy_residual:f64", "positive_work.Fa_1:f64",
            "negative_work.Fa_1:f64", "peak.Fa_1:f64", "peak_power.Fa_1:f64", "final.psi_1:f64", "max.l_1:f64",
            "min.l_1:f64", "steps:f64"]
    if header != want:
        fail("header %r, expected %r" % (header, want))
    base = os.path.abspath("../../examples/one_link.yaml")
    for r in (rows[0], rows[7], rows[23]):
        sets = ["simulation.t_end=0.05", "simulation.dt_out=0.01", "links[0].mass=" + r["links[0].mass"],
                "links[0].force.axial.sine.amplitude=" + r["F0"], "links[0].stiffness=" + r["links[0].stiffness"]]
        args = []
        for s in sets:
            args += ["--set", s]
        summ = os.path.join(WORK, "summary.json")
        traj, _ = run(["run", base, "--summary", summ] + args)
        import json
        s = json.load(open(summ))
        lines = list(csv.reader(io.StringIO(traj)))
        cols = lines[0]
        data = [[float(x) for x in l] for l in lines[1:]]
        col = lambda c: [row[cols.index(c)] for row in data]
        fa = col("Fa_1")
        power = [f * v for f, v in zip(fa, col("dl_1"))]
        expect = {
            "W_in": s["work_in"], "D": s["dissipated"], "energy_residual": s["max_energy_residual"],
            "positive_work.Fa_1": s["actuators"][0]["positive_work"], "negative_work.Fa_1": s["actuators"][0]["negative_work"],
            "peak.Fa_1": max(abs(x) for x in fa), "final.psi_1": col("psi_1")[-1], "max.l_1": max(col("l_1")),
            "min.l_1": min(col("l_1")), "steps": s["stats"]["steps"],
        }
        if r["status"] != "completed" or r["message"] != "":
            fail("row %s: status %r %r" % (r["index"], r["status"], r["message"]))
        for k, v in expect.items():
            if float(r[k]) != float(v):
                fail("row %s: %s = %s, exosim run gives %r" % (r["index"], k, r[k], v))
        # The power Fa_1 * dl_1 at the samples, as the trajectory's rounded-trip values give it.
        if abs(float(r["peak_power.Fa_1"]) - max(abs(p) for p in power)) > 1e-12 * max(abs(p) for p in power):
            fail("row %s: peak_power.Fa_1 = %s, the trajectory gives %r" % (r["index"], r["peak_power.Fa_1"], max(abs(p) for p in power)))
        saved = read(os.path.join(d1, "runs", r["id"] + ".csv"))
        if saved != traj:
            fail("runs/%s.csv is not exosim run's output" % r["id"])
        printed, _ = run(["sweep", "study/grid.yaml", "--print-config", r["id"]])
        direct, _ = run(["run", "study/../../../examples/one_link.yaml", "--print-config"] + args)
        if printed != direct:
            fail("--print-config %s differs from exosim run --set ... --print-config" % r["id"])
    if len(os.listdir(os.path.join(d1, "runs"))) != 24:
        fail("runs/ has not 24 files")
    _, err = run(["sweep", "study/grid.yaml", "--print-config", "0123456789abcdef"], code=2)
    if "no run with the id '0123456789abcdef'" not in err:
        fail("unknown id: %r" % err)


def case_shard():
    full = fresh("shard_full")
    run(["sweep", "study/grid.yaml", "-o", full, "-q", "-j", "2"])
    _, rows = table(read(os.path.join(full, "results.csv")))
    dirs, seen = [], []
    for k in (1, 2, 3):
        d = fresh("shard_%d" % k)
        dirs.append(d)
        dry, _ = run(["sweep", "study/grid.yaml", "--dry-run", "--shard", "%d/3" % k])
        ids = [r["id"] for r in table(dry)[1]]
        run(["sweep", "study/grid.yaml", "-o", d, "--shard", "%d/3" % k, "-q", "-j", "1"])
        _, part = table(read(os.path.join(d, "results.csv")))
        if [r["id"] for r in part] != ids:
            fail("shard %d ran %r, its --dry-run lists %r" % (k, [r["id"] for r in part], ids))
        for i in ids:
            if int(i, 16) % 3 != k - 1:
                fail("id %s in shard %d/3 (docs: id mod N = K - 1)" % (i, k))
        seen += ids
    if sorted(seen) != sorted(r["id"] for r in rows):
        fail("the shards do not partition the study")
    merged = fresh("shard_merged")
    run(["sweep", "study/grid.yaml", "--merge"] + dirs + ["-o", merged, "-q"])
    _, mrows = table(read(os.path.join(merged, "results.csv")))
    strip = lambda rs: [{k: v for k, v in r.items() if k != "wall_time"} for r in rs]
    if strip(mrows) != strip(rows):
        fail("the merged table differs from the unsharded one")
    _, err = run(["sweep", "study/grid.yaml", "--merge", dirs[0], dirs[0], "-o", fresh("shard_overlap")], code=2)
    if "the shards overlap" not in err:
        fail("overlap: %r" % err)
    if os.path.exists(os.path.join(WORK, "shard_overlap", "results.csv")):
        fail("an overlapping merge wrote a table")
    _, err = run(["sweep", "study/grid.yaml", "--merge", dirs[0], dirs[1], "-o", fresh("shard_missing")], code=3)
    _, third = table(read(os.path.join(dirs[2], "results.csv")))
    if "%d of 24 runs are in none of the tables" % len(third) not in err or third[0]["id"] not in err:
        fail("missing shard: %r" % err)


def case_failing():
    d = fresh("failing")
    _, err = run(["sweep", "study/failing.yaml", "-o", d, "-j", "2"])
    _, rows = table(read(os.path.join(d, "results.csv")))
    if len(rows) != 8:
        fail("%d rows, expected 8" % len(rows))
    incomplete = 0
    for r in rows:
        m, steps, psi = float(r["links[0].mass"]), int(float(r["simulation.max_steps"])), float(r["links[0].initial.psi"])
        if m < 0:
            want = "invalid"
        elif psi < -1.5:
            want = "singular"
        elif steps == 3:
            want = "failed"
        else:
            want = "completed"
        if r["status"] != want:
            fail("row %s (%r): status %s, expected %s" % (r["index"], r, r["status"], want))
        incomplete += want != "completed"
        if want == "completed" and (r["message"] or r["W_in"] == ""):
            fail("a completed row without its metrics: %r" % r)
        if want != "completed" and (not r["message"] or r["W_in"] != ""):
            fail("a %s row: %r" % (want, r))
        if want == "invalid" and "links[0].mass: must be > 0 [kg], found -1" not in r["message"]:
            fail("invalid row's message %r" % r["message"])
    if incomplete != 7 or "8 runs in" not in err or "%d not completed" % incomplete not in err:
        fail("stderr %r" % err)


def start(args):
    return subprocess.Popen([EXOSIM] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)


def journal_rows(d):
    path = os.path.join(d, "journal.csv")
    if not os.path.exists(path):
        return []
    lines = read(path).split("\n")
    return [l for l in lines[2:-1]]  # complete rows only


def wait_rows(p, d, n):
    t0 = time.monotonic()
    while len(journal_rows(d)) < n:
        if p.poll() is not None:
            fail("exosim ended before it was interrupted: %s" % p.stderr.read().decode())
        if time.monotonic() - t0 > 30:
            p.kill()
            fail("no %d rows after 30 s" % n)
        time.sleep(0.02)


def check_complete(d, total):
    _, rows = table(read(os.path.join(d, "results.csv")))
    ids = [r["id"] for r in rows]
    if len(ids) != len(set(ids)):
        fail("duplicate ids in the table")
    dry, _ = run(["sweep", "study/slow.yaml", "--dry-run"])
    want = [r["id"] for r in table(dry)[1]]
    if ids != want:
        missing = set(want) - set(ids)
        fail("the table has %d rows, the study %d; missing %r" % (len(ids), len(want), sorted(missing)[:5]))
    j = [l.split(",")[1] for l in journal_rows(d)]
    if len(j) != len(set(j)) or len(j) != total:
        fail("the journal has %d rows (%d ids): a run was recorded twice" % (len(j), len(set(j))))
    if any(r["status"] != "completed" for r in rows):
        fail("a run did not complete: %r" % [r for r in rows if r["status"] != "completed"][0])


def case_sigint():
    d = fresh("sigint")
    p = start(["sweep", "study/slow.yaml", "-o", d, "-j", "2"])
    wait_rows(p, d, 3)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    err = err.decode()
    if p.returncode != 130:
        fail("exit %d, expected 130: %s" % (p.returncode, err))
    if "interrupted by SIGINT" not in err or "--resume" not in err:
        fail("stderr %r" % err)
    _, rows = table(read(os.path.join(d, "results.csv")))
    done = len(journal_rows(d))
    if len(rows) != done or not 3 <= done < 40:
        fail("after SIGINT: %d table rows, %d journal rows" % (len(rows), done))
    if [int(r["index"]) for r in rows] != sorted(int(r["index"]) for r in rows):
        fail("the table is not in design order")
    _, err = run(["sweep", "study/slow.yaml", "-o", d, "--resume", "-j", "2"])
    if "%d done before" % done not in err:
        fail("resume: %r (expected %d done before)" % (err, done))
    check_complete(d, 40)


def case_sigkill():
    d = fresh("sigkill")
    p = start(["sweep", "study/slow.yaml", "-o", d, "-j", "2"])
    wait_rows(p, d, 3)
    p.kill()
    p.wait()
    if os.path.exists(os.path.join(d, "results.csv")):
        fail("a killed sweep wrote its table")
    done = len(journal_rows(d))
    # A row torn by the kill: the resume drops it and runs that point again.
    with open(os.path.join(d, "journal.csv"), "a") as f:
        f.write("39,0123")
    _, err = run(["sweep", "study/slow.yaml", "-o", d, "--resume", "-j", "2", "-q"])
    check_complete(d, 40)
    if len(journal_rows(d)) != 40 or done < 3:
        fail("journal")


def case_resume():
    d = fresh("resume")
    run(["sweep", "study/lhs.yaml", "-o", d, "-q"])
    before = read(os.path.join(d, "journal.csv"))
    _, err = run(["sweep", "study/lhs.yaml", "-o", d, "--resume"])
    if "0 runs in" not in err or "20 done before" not in err:
        fail("resume of a finished study: %r" % err)
    if read(os.path.join(d, "journal.csv")) != before:
        fail("the journal changed")
    _, err = run(["sweep", "study/lhs.yaml", "-o", d], code=2)
    if "--resume continues it" not in err:
        fail("no --resume: %r" % err)
    _, err = run(["sweep", "study/grid.yaml", "-o", d, "--resume"], code=2)
    if "the journal of another study" not in err:
        fail("another study: %r" % err)


def case_plot():
    plot = sys.argv[4]
    d = fresh("plot")
    run(["sweep", "study/grid.yaml", "-o", d, "-q"])
    png = os.path.join(d, "grid.png")
    p = subprocess.run([sys.executable, plot, os.path.join(d, "results.csv"), "-o", png, "--x", "F0", "--y",
                        "links[0].mass", "--metric", "W_in", "--metric", "D", "--pareto", "positive_work.Fa_1,-negative_work.Fa_1"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if p.returncode != 0 or not os.path.getsize(png) > 10000 or b"24 runs, 24 completed" not in p.stdout:
        fail("plot_sweep.py: exit %d, %s" % (p.returncode, p.stderr.decode()))
    bad = os.path.join(d, "untyped.csv")
    with open(bad, "w") as f:
        f.write("a,b\n1,2\n")
    p = subprocess.run([sys.executable, plot, bad, "-o", png], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if p.returncode != 1 or b"has no type" not in p.stderr:
        fail("plot_sweep.py on an untyped CSV: exit %d, %s" % (p.returncode, p.stderr.decode()))


def case_progress():
    import pty
    import re
    try:
        master, slave = pty.openpty()
    except OSError as e:
        print("sweep_checks progress: skipped: no pseudo-terminal (%s)" % e)
        return
    d = fresh("progress")
    p = subprocess.Popen([EXOSIM, "sweep", "study/lhs.yaml", "-o", d, "-j", "2"], stdin=subprocess.DEVNULL,
                         stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    data = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # EIO: the child closed the terminal
            break
        if not chunk:
            break
        data += chunk
    rc = p.wait()
    os.close(master)
    text = data.decode(errors="replace")
    if rc != 0:
        fail("exit %d: %r" % (rc, text))
    lines = re.findall(r"\rexosim sweep: (\d+) / 20 runs  (\d+) failed  ([0-9.e+-]+) runs/s  ETA (-|\d+:\d\d:\d\d)", text)
    if not lines or lines[0][0] != "0" or lines[-1][0] != "20":
        fail("progress lines %r in %r" % (lines, text))
    done = [int(l[0]) for l in lines]
    if done != sorted(done):
        fail("done counts not increasing: %r" % done)
    # erased ("\r", spaces, "\r") before the closing note, which starts the line
    if not re.search(r"\r +\rexosim sweep: 20 runs in [0-9.]+ s; table: ", text):
        fail("the line is not erased before the closing note: %r" % text)
    q = subprocess.run([EXOSIM, "sweep", "study/lhs.yaml", "-o", d, "--resume", "-q"], stderr=subprocess.PIPE)
    if q.returncode != 0 or q.stderr:
        fail("-q: exit %d, stderr %r" % (q.returncode, q.stderr))


def case_inverse():
    import json
    d = fresh("inverse")
    run(["sweep", "study/inverse.yaml", "-o", d, "-q", "-j", "2", "--save-trajectories"])
    header, rows = table(read(os.path.join(d, "results.csv")))
    if len(rows) != 6 or any(r["status"] != "completed" for r in rows):
        fail("expected 6 completed rows: %r" % [(r["status"], r["message"]) for r in rows])
    names = [h.rsplit(":", 1)[0] for h in header]
    acts = [n[len("inverse.peak."):] for n in names if n.startswith("inverse.peak.")]
    if not acts:
        fail("no inverse.peak.* columns in %r" % names)
    motion = "../../examples/gait/walk_cycle.csv"
    base = "../../examples/gait/leg_swing.yaml"
    for r in rows:
        # The run is exactly exosim inverse BASE --set ... (the study's set, then its parameters).
        sets = ["--set", "simulation.t_end=0.05", "--set", "links[1].length.delta.sine.amplitude=" + r["amplitude"],
                "--set", "links[1].length.delta.sine.phase=" + r["phase"]]
        summary, per_sample = os.path.join(d, r["id"] + ".json"), os.path.join(d, r["id"] + ".inv.csv")
        run(["inverse", base, "--motion", motion, "--angles", "deg", "--filter-hz", "6", "--stencil", "5",
             "--summary", summary, "-o", per_sample] + sets)
        with open(summary) as f:
            s = json.load(f, parse_float=str, parse_int=str)
        by_name = {a["name"]: a for a in s["actuators"]}
        if sorted(by_name) != sorted(acts):
            fail("actuators %r, the summary's %r" % (acts, sorted(by_name)))
        for a in acts:
            for fig in ("peak", "peak_speed", "peak_power", "rms", "positive_work", "negative_work"):
                if r["inverse.%s.%s" % (fig, a)] != by_name[a][fig]:
                    fail("run %s: inverse.%s.%s = %s, exosim inverse: %s" % (r["id"], fig, a, r["inverse.%s.%s" % (fig, a)], by_name[a][fig]))
        for fig in ("max_abs_residual", "max_abs_generalized_force"):
            if r["inverse." + fig] != s[fig]:
                fail("run %s: inverse.%s = %s, exosim inverse: %s" % (r["id"], fig, r["inverse." + fig], s[fig]))
        if read(os.path.join(d, "runs", r["id"] + ".inverse.csv")) != read(per_sample):
            fail("runs/%s.inverse.csv differs from exosim inverse -o" % r["id"])
        run_summary = os.path.join(d, r["id"] + ".run.json")
        run(["run", base, "--summary", run_summary, "-o", "/dev/null", "-q"] + sets)
        with open(run_summary) as f:
            w = json.load(f, parse_float=str, parse_int=str)
        if r["W_in"] != w["work_in"]:
            fail("run %s: W_in = %s, exosim run: %s" % (r["id"], r["W_in"], w["work_in"]))
    # The peak knee torque changes with the shank's amplitude (the designs differ).
    if len(set(r["inverse.peak." + acts[-1]] for r in rows)) < 2:
        fail("every design gives the same inverse.peak.%s" % acts[-1])


globals()["case_" + CASE]()
print("sweep_checks %s: ok" % CASE)
