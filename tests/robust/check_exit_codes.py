"""Every exit code of every subcommand, by its cause (issue #11; the table of
src/cli/exit_codes.hpp, as `exosim --help`, README.md and docs/config.md print it):

    check_exit_codes.py EXOSIM REPO WORKDIR

One row of CASES per (subcommand, cause): the arguments, the exit code the table promises,
what the message must say (the cause; for a config, study or motion error its
file:line:col and key path). For every row that fails, also: nothing on stdout, no
temporary file left beside the outputs, and an existing output file (PRECIOUS, written
before the row) keeps its content; a success replaces an existing output (mode 0600) and keeps
its mode. Exit 3 (a run that failed) keeps the rows up to the
failure, as the table says. Then SIGINT/SIGTERM once in each subcommand while it works:
130/143 and "interrupted by SIGINT/SIGTERM", or, when the signal came before exosim's first
instruction or after its work, the signal's default death with nothing said or a complete
success (no timing is assumed). Memory caps (RLIMIT_AS) are skipped under AddressSanitizer,
which cannot start under one. About 10 s.
"""
import os
import resource
import signal
import subprocess
import sys
import time

EXOSIM, REPO, WORK = sys.argv[1:4]
with open(EXOSIM, "rb") as _f:
    SANITIZED = b"AddressSanitizer" in _f.read()
failures = []
PRECIOUS = "precious: the old content\n"


def W(*names):
    return os.path.join(WORK, *names)


def write(name, text):
    with open(W(name), "w" if isinstance(text, str) else "wb") as f:
        f.write(text)
    return W(name)


def cap_memory(limit):
    def pre():
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    return pre


def cap_file_size(limit):
    def pre():
        signal.signal(signal.SIGXFSZ, signal.SIG_DFL)  # exosim must not die of it
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return pre


def exosim(args, stdin=None, preexec_fn=None, stdout_file=None, timeout=60, env=None):
    out = open(stdout_file, "wb") if stdout_file else subprocess.PIPE
    try:
        p = subprocess.run([EXOSIM] + args, input=stdin, stdout=out, stderr=subprocess.PIPE,
                           preexec_fn=preexec_fn, timeout=timeout, cwd=WORK,
                           env=dict(os.environ, **env) if env else None)
    finally:
        if stdout_file:
            out.close()
    return p.returncode, (p.stdout or b"").decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")


def temporaries():
    found = []
    for root, dirs, files in os.walk(WORK):
        found += [os.path.join(root, f) for f in files if f.startswith(".") and f != ".keep"]
    return found


# ---- the inputs ------------------------------------------------------------------------
os.makedirs(WORK, exist_ok=True)
subprocess.run(["rm", "-rf", WORK])
os.makedirs(WORK)

LINK = "  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5, stiffness: 1.0e4%s}\n"
GOOD = ("links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5, stiffness: 1.0e4,\n"
        "     initial: {psi: -1.0, phi_rate: 2.0}}\nsimulation: {t_end: 0.2, dt_out: 0.01}\n")
write("good.yaml", GOOD)
write("bad.yaml", "links:\n  - {mass: -1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5}\n")
write("unknown.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5}\nsimulaton: {}\n")
write("vertical.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5,\n"
                       "     initial: {psi: 1.5707963267948966}}\nsimulation: {t_end: 1}\n")
write("budget.yaml", GOOD.replace("dt_out: 0.01}", "dt_out: 0.01, max_steps: 3}"))
write("table.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5,\n"
                    "     force: {phi: {table: {file: missing.csv}}}}\nsimulation: {t_end: 0.1}\n")
write("binary.yaml", b"links:\n  - {mass: 1\x00}\n")
os.mkdir(W("dir.yaml"))
os.mkdir(W("outdir"))
with open(W("big.yaml"), "w") as f:  # over the 16 MiB cap of a config (and of a study)
    f.write(GOOD)
    f.write(("# " + "x" * 1021 + "\n") * (17 * 1024))
big_text = open(W("big.yaml"), "rb").read()
write("mid.yaml", "links:\n" + LINK % "" * 3000 + "simulation: {t_end: 1}\n")     # 3000 links
write("many.yaml", "links:\n" + LINK % "" * 6000 + "simulation: {t_end: 1}\n")    # loading takes > 0.3 s
# A run output: the motion of inverse, the input of animate.
rc, _, err = exosim(["run", "good.yaml", "-o", "motion.csv", "-q"])
if rc != 0:
    sys.exit("check_exit_codes: the setup run failed: %r" % err)
rc, _, err = exosim(["run", "good.yaml", "-o", "motion.sto", "-q"])
motion = open(W("motion.csv")).read().splitlines()
write("bad_motion.csv", "\n".join(motion[:3] + [motion[2]] + motion[4:]) + "\n")   # a time repeated, line 4
write("motion_nolinks.csv", "t,foo\n0,1\n0.1,2\n0.2,3\n")
# A long motion (the SIGINT of inverse and animate): 0.2 s of rows repeated, shifted in time.
rows = [l.split(",", 1) for l in motion[1:]]
with open(W("long.csv"), "w") as f:
    f.write(motion[0] + "\n")
    dt = 0.01
    for k in range(20000):
        f.write("%.10g,%s\n" % (k * dt, rows[k % (len(rows) - 1)][1]))
write("study.yaml", "config: good.yaml\nset: {simulation.t_end: 0.05}\nparameters:\n"
                    "  - path: links[0].mass\n    values: [1, 2, 3, 4]\nmetrics: [W_in, steps]\n")
write("bad_study.yaml", "config: good.yaml\nparameters:\n  - path: links[0].mass\n    valeus: [1, 2]\n")
write("bad_path_study.yaml", "config: good.yaml\nparameters:\n  - path: links[0].mas\n    values: [1, 2]\n")
write("noconfig_study.yaml", "config: no_such.yaml\nparameters:\n  - path: links[0].mass\n    values: [1, 2]\n")
write("mid_study.yaml", "config: mid.yaml\nparameters:\n  - path: links[0].mass\n    values: [1, 2]\n")
write("binary_study.yaml", b"config: good.yaml\x00\n")
with open(W("big_study.yaml"), "w") as f:
    f.write("config: good.yaml\nparameters:\n  - path: links[0].mass\n    values: [1, 2]\n")
    f.write(("# " + "x" * 1021 + "\n") * (17 * 1024))
write("slow_study.yaml", "config: %s\nset: {simulation.t_end: 15, simulation.dt_out: 0.1}\nparameters:\n"
                         "  - path: links[0].mass\n    range: {from: 7, to: 9, steps: 8}\n"
                         "  - path: links[1].stiffness\n    values: [5.0e4, 1.0e5, 2.0e5, 4.0e5, 8.0e5]\n"
                         "metrics: [W_in]\n" % os.path.join(REPO, "examples/three_link.yaml"))
HAS_RUN = "\n  run " in exosim(["--help"])[1]  # robust.cmake adds this test only with exodyn::sim
if HAS_RUN:
    for args in (["sweep", "study.yaml", "-o", "s_all", "-q", "-j", "1"],
                 ["sweep", "study.yaml", "-o", "s_half", "-q", "-j", "1", "--shard", "1/2"]):
        rc, _, err = exosim(args)
        if rc != 0:
            sys.exit("check_exit_codes: the setup sweep failed: %r" % err)

# ---- the table: (subcommand, cause, args, code, needles, options) -------------------------
# options: out = the output path a failing row must leave as it was (PRECIOUS written
# first; "new": must not exist after), stdin, pre (preexec), asan (False: skipped under
# ASan), stdout_file (stdout goes to this file), keep (the file a code-3 row must leave).
OOM = "exosim: out of memory"
MEM = cap_memory(20 << 20)
CASES = [
    # --- bad usage / bad config (2): located, nothing on stdout, no output touched
    ("eval", "unknown option", ["eval", "good.yaml", "--frobnicate"], 2, ["--frobnicate"], {}),
    ("eval", "bad config", ["eval", "bad.yaml"], 2, ["bad.yaml:2:12: links[0].mass: must be > 0 [kg], found -1"], {}),
    ("eval", "unknown key", ["eval", "unknown.yaml"], 2, ["unknown.yaml:3:1:", "simulaton", "did you mean 'simulation'"], {}),
    ("eval", "vertical link", ["eval", "vertical.yaml"], 2, ["vertical.yaml:3:", "vertical"], {}),
    ("eval", "binary file", ["eval", "binary.yaml"], 2, ["binary.yaml:2:13: not a YAML text file"], {}),
    ("eval", "bad --set", ["eval", "good.yaml", "--set", "links[0].mas=2"], 2, ["links[0].mas", "did you mean"], {}),
    ("validate", "bad config", ["validate", "bad.yaml"], 2, ["bad.yaml:2:12: links[0].mass: must be > 0 [kg], found -1"], {}),
    ("validate", "vertical link", ["validate", "vertical.yaml"], 2, ["vertical.yaml:3:", "vertical"], {}),
    ("validate", "bad --max-output", ["validate", "good.yaml", "--max-output", "lots"], 2, ["--max-output: expected a size"], {}),
    ("run", "bad config", ["run", "bad.yaml", "-o", "r.csv"], 2, ["bad.yaml:2:12: links[0].mass: must be > 0 [kg], found -1"], {"out": "r.csv"}),
    ("run", "vertical link", ["run", "vertical.yaml", "-o", "r.csv"], 2, ["vertical.yaml:3:", "vertical"], {"out": "r.csv"}),
    ("run", "bad --set", ["run", "good.yaml", "--set", "simulation.t_end=-1", "-o", "r.csv"], 2,
     ["simulation.t_end: must be > 0"], {"out": "r.csv"}),
    ("run", "bad format", ["run", "good.yaml", "-o", "r.xyz"], 2, ["r.xyz"], {"out": "new"}),
    ("run", "bad --max-output", ["run", "good.yaml", "-o", "r.csv", "--max-output", "lots"], 2, ["--max-output: expected a size"], {"out": "r.csv"}),
    ("template", "bad --links", ["template", "--links", "0", "-o", "t.yaml"], 2, ["--links"], {"out": "t.yaml"}),
    ("equations", "bad usage", ["equations", "good.yaml", "--links", "2"], 2, ["give only one of"], {}),
    ("equations", "bad config", ["equations", "bad.yaml", "-o", "e.txt"], 2, ["bad.yaml:2:12: links[0].mass: must be > 0 [kg], found -1"], {"out": "e.txt"}),
    ("equations", "bad --format", ["equations", "--links", "2", "--format", "pdf", "-o", "e.txt"], 2, ["--format"], {"out": "e.txt"}),
    ("inverse", "bad config", ["inverse", "bad.yaml", "--motion", "motion.csv", "-o", "i.csv"], 2,
     ["bad.yaml:2:12: links[0].mass: must be > 0 [kg], found -1"], {"out": "i.csv"}),
    ("inverse", "bad motion", ["inverse", "good.yaml", "--motion", "bad_motion.csv", "-o", "i.csv"], 2,
     ["bad_motion.csv:4:1:", "time"], {"out": "i.csv"}),
    ("inverse", "motion of other links", ["inverse", "good.yaml", "--motion", "motion_nolinks.csv", "-o", "i.csv"], 2,
     ["motion_nolinks.csv:1:"], {"out": "i.csv"}),
    ("inverse", "bad --map", ["inverse", "good.yaml", "--motion", "motion.csv", "--map", "x", "-o", "i.csv"], 2,
     ["--map expects TARGET=COLUMN"], {"out": "i.csv"}),
    ("animate", "bad config", ["animate", "motion.csv", "--config", "bad.yaml", "-o", "a.html"], 2,
     ["bad.yaml:2:12: links[0].mass: must be > 0 [kg], found -1"], {"out": "a.html"}),
    ("animate", "bad run output", ["animate", "bad_motion.csv", "--config", "good.yaml", "-o", "a.html"], 2,
     ["bad_motion.csv:4:1:"], {"out": "a.html"}),
    ("animate", "form not the extension's", ["animate", "motion.sto", "--config", "good.yaml", "--format", "csv", "-o", "a.html"], 2,
     ["reads as sto, not as the csv"], {"out": "a.html"}),
    ("animate", "bad --trace", ["animate", "motion.csv", "--config", "good.yaml", "--trace", "nobody", "-o", "a.html"], 2,
     ["--trace 'nobody'"], {"out": "a.html"}),
    # --- unreadable input / unwritable output (4): the cause named, no partial output
    ("eval", "missing config", ["eval", "no_such.yaml"], 4, ["cannot read 'no_such.yaml': No such file or directory"], {}),
    ("eval", "config a directory", ["eval", "dir.yaml"], 4, ["cannot read 'dir.yaml': Is a directory"], {}),
    ("eval", "config over the cap", ["eval", "big.yaml"], 4, ["more than 16 MiB, the most a config file may have"], {}),
    ("eval", "stdin over the cap", ["eval", "-"], 4, ["cannot read standard input: more than 16 MiB"], {"stdin": big_text}),
    ("eval", "unreadable table", ["eval", "table.yaml"], 4, ["table.yaml:3:34: links[0].force.phi.table.file: cannot read"], {}),
    ("eval", "stdout unwritable", ["eval", "good.yaml"], 4, ["cannot write", "standard output"], {"stdout_file": "/dev/full"}),
    ("validate", "missing config", ["validate", "no_such.yaml"], 4, ["cannot read 'no_such.yaml'"], {}),
    ("validate", "unreadable table", ["validate", "table.yaml"], 4, ["table.yaml:3:34:", "cannot read"], {}),
    ("validate", "stdout unwritable", ["validate", "good.yaml"], 4, ["cannot write", "standard output"], {"stdout_file": "/dev/full"}),
    ("run", "missing config", ["run", "no_such.yaml", "-o", "r.csv"], 4, ["cannot read 'no_such.yaml'"], {"out": "r.csv"}),
    ("run", "unreadable table", ["run", "table.yaml", "-o", "r.csv"], 4, ["table.yaml:3:34:", "cannot read"], {"out": "r.csv"}),
    ("run", "output in a missing directory", ["run", "good.yaml", "-o", "nodir/r.csv"], 4,
     ["cannot write 'nodir/r.csv': No such file or directory"], {}),
    ("run", "output a directory", ["run", "good.yaml", "-o", "outdir", "-f", "csv"], 4, ["cannot write 'outdir'", "Is a directory"], {}),
    ("run", "output device full", ["run", "good.yaml", "-o", "/dev/full"], 4, ["cannot write '/dev/full'", "No space left on device"], {}),
    ("run", "summary unwritable", ["run", "good.yaml", "-o", "r.csv", "--summary", "nodir/s.json"], 4,
     ["cannot write 'nodir/s.json'"], {"out": "r.csv"}),
    ("run", "output over ulimit -f", ["run", "good.yaml", "-o", "r.csv"], 4, ["File too large"],
     {"out": "r.csv", "pre": cap_file_size(4000)}),
    ("template", "output exists", ["template", "-o", "t.yaml"], 4, ["the file exists (--force overwrites it)"], {"out": "t.yaml"}),
    ("template", "output in a missing directory", ["template", "-o", "nodir/t.yaml"], 4, ["cannot write 'nodir/t.yaml'"], {}),
    ("template", "output a directory", ["template", "-o", "outdir", "--force"], 4, ["Is a directory"], {}),
    ("template", "output over ulimit -f", ["template", "--links", "100", "-o", "t.yaml", "--force"], 4, ["File too large"],
     {"out": "t.yaml", "pre": cap_file_size(4000)}),
    ("template", "stdout unwritable", ["template"], 4, ["cannot write", "standard output"], {"stdout_file": "/dev/full"}),
    ("equations", "missing config", ["equations", "no_such.yaml", "-o", "e.txt"], 4, ["cannot read 'no_such.yaml'"], {"out": "e.txt"}),
    ("equations", "output a directory", ["equations", "--links", "2", "-o", "outdir"], 4, ["Is a directory"], {}),
    ("equations", "output over ulimit -f", ["equations", "--links", "6", "-o", "e.txt"], 4, ["File too large"],
     {"out": "e.txt", "pre": cap_file_size(4000)}),
    ("equations", "stdout unwritable", ["equations", "--links", "2"], 4, ["cannot write", "standard output"], {"stdout_file": "/dev/full"}),
    ("inverse", "missing config", ["inverse", "no_such.yaml", "--motion", "motion.csv", "-o", "i.csv"], 4,
     ["cannot read 'no_such.yaml'"], {"out": "i.csv"}),
    ("inverse", "missing motion", ["inverse", "good.yaml", "--motion", "no_such.csv", "-o", "i.csv"], 4,
     ["cannot read 'no_such.csv': No such file or directory"], {"out": "i.csv"}),
    ("inverse", "motion a directory", ["inverse", "good.yaml", "--motion", "outdir", "-o", "i.csv"], 4,
     ["cannot read 'outdir'", "Is a directory"], {"out": "i.csv"}),
    ("inverse", "output a directory", ["inverse", "good.yaml", "--motion", "motion.csv", "-o", "outdir", "-f", "csv"], 4,
     ["Is a directory"], {}),
    ("inverse", "summary unwritable", ["inverse", "good.yaml", "--motion", "motion.csv", "-o", "i.csv", "--summary", "nodir/s.json"],
     4, ["cannot write 'nodir/s.json'"], {"out": "i.csv"}),
    ("inverse", "output over ulimit -f", ["inverse", "good.yaml", "--motion", "motion.csv", "-o", "i.csv"], 4,
     ["File too large"], {"out": "i.csv", "pre": cap_file_size(4000)}),
    ("animate", "missing run output", ["animate", "no_such.csv", "--config", "good.yaml", "-o", "a.html"], 4,
     ["cannot read 'no_such.csv'"], {"out": "a.html"}),
    ("animate", "missing config", ["animate", "motion.csv", "--config", "no_such.yaml", "-o", "a.html"], 4,
     ["cannot read 'no_such.yaml'"], {"out": "a.html"}),
    ("animate", "output a directory", ["animate", "motion.csv", "--config", "good.yaml", "-o", "outdir.html"], 4,
     ["Is a directory"], {"mkdir": "outdir.html"}),
    ("animate", "export without Chromium", ["animate", "motion.csv", "--config", "good.yaml", "-o", "a.gif"], 4,
     ["needs Chromium to draw the frames, and none was found"], {"out": "a.gif", "env": {"EXOSIM_CHROMIUM": "/nonexistent/chromium"}}),
    ("animate", "output over ulimit -f", ["animate", "motion.csv", "--config", "good.yaml", "-o", "a.html"], 4,
     ["File too large"], {"out": "a.html", "pre": cap_file_size(4000)}),
    # --- limits (5): nothing written
    ("run", "--max-output too small", ["run", "good.yaml", "-o", "r.csv", "--max-output", "1K"], 5,
     ["more than --max-output 1 KiB"], {"out": "r.csv"}),
    ("run", "--max-output too small, stdout", ["run", "good.yaml", "--max-output", "1K"], 5, ["more than --max-output 1 KiB"], {}),
    ("run", "more than the disk holds", ["run", "good.yaml", "--set", "simulation.t_end=1e9", "-o", "r.csv",
                                        "--max-output", "1000000T"], 5, ["free; free some space or write elsewhere"], {"out": "r.csv"}),
    # A memory cap (RLIMIT_AS) too small for the model: exosim runs a one-link config within
    # 16 MiB, a config of 3000 links needs more than 20 MiB to load (robust.out_of_memory: eval
    # --mass-matrix of 10,000 links in 1 GiB, an allocation after the loading).
    ("eval", "memory cap", ["eval", "mid.yaml"], 5, [OOM], {"pre": MEM, "asan": False}),
    ("validate", "memory cap", ["validate", "mid.yaml"], 5, [OOM], {"pre": MEM, "asan": False}),
    ("run", "memory cap", ["run", "mid.yaml", "-o", "r.csv"], 5, [OOM], {"out": "r.csv", "pre": MEM, "asan": False}),
    ("equations", "memory cap", ["equations", "mid.yaml", "-o", "e.txt"], 5, [OOM], {"out": "e.txt", "pre": MEM, "asan": False}),
    ("inverse", "memory cap", ["inverse", "mid.yaml", "--motion", "motion.csv", "-o", "i.csv"], 5, [OOM],
     {"out": "i.csv", "pre": MEM, "asan": False}),
    ("animate", "memory cap", ["animate", "motion.csv", "--config", "mid.yaml", "-o", "a.html"], 5, [OOM],
     {"out": "a.html", "pre": MEM, "asan": False}),
    # --- the simulation failed (3): the rows up to the failure are written
    ("run", "step budget", ["run", "budget.yaml", "-o", "r.csv"], 3, ["simulation failed at t = ", "rows (up to t = "],
     {"keep": "r.csv"}),
]
if HAS_RUN:
    CASES += [
        ("sweep", "unknown option", ["sweep", "study.yaml", "--frobnicate"], 2, ["--frobnicate"], {}),
        ("sweep", "bad study", ["sweep", "bad_study.yaml", "-o", "sw"], 2,
         ["bad_study.yaml:4:5: parameters[0].valeus: unknown key 'valeus'; did you mean 'values'?"], {"nodir": "sw"}),
        ("sweep", "key path not in the config", ["sweep", "bad_path_study.yaml", "-o", "sw"], 2,
         ["bad_path_study.yaml:3:5: parameters[0]: with links[0].mas = 1 (its first value) the config is refused: "
          "links[0].mas: unknown key 'mas'"], {"nodir": "sw"}),
        ("sweep", "binary study", ["sweep", "binary_study.yaml", "-o", "sw"], 2, ["binary_study.yaml:1:18: not a YAML text file: a NUL byte"],
         {"nodir": "sw"}),
        ("sweep", "bad --shard", ["sweep", "study.yaml", "--shard", "3/2", "-o", "sw"], 2, ["--shard: expected K/N"], {"nodir": "sw"}),
        ("sweep", "unknown --print-config id", ["sweep", "study.yaml", "--print-config", "0123456789abcdef"], 2,
         ["no run with the id '0123456789abcdef'"], {}),
        ("sweep", "journal without --resume", ["sweep", "study.yaml", "-o", "s_all", "-q"], 2, ["--resume"], {}),
        ("sweep", "missing study", ["sweep", "no_such.yaml", "-o", "sw"], 4, ["cannot read 'no_such.yaml'"], {"nodir": "sw"}),
        ("sweep", "study over the cap", ["sweep", "big_study.yaml", "-o", "sw"], 4, ["more than 16 MiB"], {"nodir": "sw"}),
        ("sweep", "missing base config", ["sweep", "noconfig_study.yaml", "-o", "sw"], 4,
         ["noconfig_study.yaml:1:9: config: cannot read"], {"nodir": "sw"}),
        ("sweep", "output a file", ["sweep", "study.yaml", "-o", "good.yaml", "-q"], 4, ["good.yaml"], {}),
        ("sweep", "output under a file", ["sweep", "study.yaml", "-o", "good.yaml/sw", "-q"], 4, ["good.yaml/sw"], {}),
        ("sweep", "memory cap", ["sweep", "mid_study.yaml", "-o", "sw"], 5, [OOM], {"nodir": "sw", "pre": MEM, "asan": False}),
        ("sweep --merge", "bad study", ["sweep", "bad_study.yaml", "--merge", "s_all", "-o", "m"], 2, ["bad_study.yaml:4:5: parameters[0].valeus: unknown key"],
         {"nodir": "m"}),
        ("sweep --merge", "overlapping tables", ["sweep", "study.yaml", "--merge", "s_all", "s_half", "-o", "m"], 2,
         ["is also in s_all/results.csv: the shards overlap"], {"nodir": "m"}),
        ("sweep --merge", "missing table", ["sweep", "study.yaml", "--merge", "no_such_dir", "-o", "m"], 4,
         ["no_such_dir/results.csv"], {"nodir": "m"}),
        ("sweep --merge", "output a file", ["sweep", "study.yaml", "--merge", "s_all", "-o", "good.yaml"], 4, ["good.yaml"], {}),
        ("sweep --merge", "runs missing", ["sweep", "study.yaml", "--merge", "s_half", "-o", "m_half", "-q"], 3,
         ["runs are in none of the tables"], {"keep": "m_half/results.csv"}),
    ]
# Successes (0), each once: what the failing rows above are measured against.
SUCCESSES = [
    ["eval", "good.yaml"], ["eval", "-"], ["validate", "good.yaml"], ["run", "good.yaml", "-o", "ok.csv"],
    ["template", "-o", "ok_t.yaml", "--force"], ["equations", "good.yaml", "-o", "ok_e.txt"],
    ["inverse", "good.yaml", "--motion", "motion.csv", "-o", "ok_i.csv", "--summary", "ok_s.json"],
    ["animate", "motion.csv", "--config", "good.yaml", "-o", "ok.html", "--quiet"],
]
if HAS_RUN:
    SUCCESSES += [["sweep", "study.yaml", "-o", "ok_sweep", "-q"], ["sweep", "study.yaml", "--dry-run", "-q"],
                  ["sweep", "study.yaml", "--merge", "s_all", "-o", "ok_merge", "-q"]]

subcommands_help = exosim(["--help"])[1]
listed = [l.split()[0] for l in subcommands_help.split("Subcommands:\n")[1].split("\n\n")[0].splitlines()
          if l.startswith("  ") and not l.startswith("   ")]
covered = set(c[0].split()[0] for c in CASES)
for sub in listed:
    if sub not in covered:
        failures.append("exosim --help lists '%s', which has no row in CASES" % sub)

t0 = time.monotonic()
for args in SUCCESSES:
    # An existing output (mode 0600) is replaced and keeps its mode (issue #11: 600 -> 644).
    replaced = [args[k + 1] for k, a in enumerate(args) if a in ("-o", "--summary") and args[0] != "sweep"]
    for f in replaced:
        write(f, "old\n")
        os.chmod(W(f), 0o600)
    rc, out, err = exosim(args, stdin=GOOD.encode() if args[-1] == "-" else None)
    if rc != 0:
        failures.append("success %s: exit %d: %r" % (" ".join(args), rc, err[-300:]))
    for f in replaced:
        if open(W(f)).read() == "old\n" or os.stat(W(f)).st_mode & 0o777 != 0o600:
            failures.append("success %s: %s not replaced, or its mode %o not kept"
                            % (" ".join(args), f, os.stat(W(f)).st_mode & 0o777))

skipped = 0
for sub, cause, args, code, needles, opt in CASES:
    name = "%s / %s" % (sub, cause)
    if opt.get("asan") is False and SANITIZED:
        skipped += 1
        continue
    out_path = opt.get("out")
    if out_path and out_path != "new":
        write(out_path, PRECIOUS)
    if opt.get("mkdir"):
        os.makedirs(W(opt["mkdir"]), exist_ok=True)
    stdout_file = opt.get("stdout_file")
    t_row = time.monotonic()
    rc, out, err = exosim(args, stdin=opt.get("stdin"), preexec_fn=opt.get("pre"), stdout_file=stdout_file,
                          env=opt.get("env"))
    t_row = time.monotonic() - t_row
    if t_row > 0.5:
        print("check_exit_codes: %s took %.2f s" % (name, t_row))
    problems = []
    if rc != code:
        problems.append("exit %d, the table promises %d" % (rc, code))
    for n in needles:
        if n not in err:
            problems.append("the message lacks %r" % n)
    if "internal error" in err:
        problems.append("an internal error")
    if out and code != 0:
        problems.append("%d bytes on stdout" % len(out))
    if out_path and out_path != "new" and open(W(out_path)).read() != PRECIOUS:
        problems.append("the old %s was changed" % out_path)
    if out_path == "new" and any(f.startswith("r.") for f in os.listdir(WORK)):
        problems.append("an output was written")
    if opt.get("nodir") and os.path.exists(W(opt["nodir"])):
        problems.append("the output directory %s was made" % opt["nodir"])
    if opt.get("keep"):
        kept = W(opt["keep"])
        if not os.path.exists(kept) or not open(kept).read().startswith(("t,", "index:int")):
            problems.append("%s does not hold what the table says is kept" % opt["keep"])
    left = temporaries()
    if left:
        problems.append("temporaries left: %s" % left)
        for f in left:
            os.unlink(f)
    if out_path and out_path != "new":
        os.unlink(W(out_path))
    if opt.get("keep") and os.path.exists(W(opt["keep"])):
        os.unlink(W(opt["keep"]))
    if problems:
        failures.append("%s (exosim %s): %s; stderr %r" % (name, " ".join(args), "; ".join(problems), err[-400:]))
print("check_exit_codes: %d rows (%d skipped under AddressSanitizer), %d successes in %.1f s"
      % (len(CASES), skipped, len(SUCCESSES), time.monotonic() - t0))

# ---- SIGINT / SIGTERM in each subcommand while it works ----------------------------------
SIGNALLED = [
    ("eval", ["eval", "many.yaml"], 0.15),
    ("validate", ["validate", "many.yaml"], 0.15),
    ("run", ["run", os.path.join(REPO, "tests/cli/run/long.yaml"), "-o", "sig.csv", "--max-output", "none", "-q"], 0.3),
    ("template", ["template", "--links", "1000", "-o", "sig.yaml", "--force"], 0.005),
    ("equations", ["equations", "--links", "50", "-o", "sig.txt"], 0.05),
    ("inverse", ["inverse", "good.yaml", "--motion", "long.csv", "-o", "sig_i.csv"], 0.1),
    ("animate", ["animate", "long.csv", "--config", "good.yaml", "-o", "sig.html", "--max-samples", "100000"], 0.1),
]
if HAS_RUN:
    SIGNALLED += [("sweep", ["sweep", "slow_study.yaml", "-o", "sig_sweep", "-q", "-j", "1"], 0.5)]
interrupted = []
t0 = time.monotonic()
for k, (sub, args, delay) in enumerate(SIGNALLED):
    sig = signal.SIGINT if k % 2 == 0 else signal.SIGTERM
    want = "interrupted by " + ("SIGINT" if sig == signal.SIGINT else "SIGTERM")
    p = subprocess.Popen([EXOSIM] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=WORK)
    time.sleep(delay)
    p.send_signal(sig)
    out, err = p.communicate(timeout=60)
    err = err.decode("utf-8", "replace")
    if p.returncode == 128 + sig:
        interrupted.append(sub)
        if want not in err:
            failures.append("%s: exit %d without %r: %r" % (sub, p.returncode, want, err[-300:]))
        if out:
            failures.append("%s: interrupted, %d bytes on stdout" % (sub, len(out)))
    elif p.returncode == -sig and not err:
        pass  # before exosim's first instruction: the default action, nothing done
    elif p.returncode == 0:
        pass  # done before the signal
    else:
        failures.append("%s: %s: exit %d: %r" % (sub, want, p.returncode, err[-300:]))
    left = temporaries()
    if left:
        failures.append("%s: temporaries left after the signal: %s" % (sub, left))
print("check_exit_codes: signals in %.1f s; interrupted while working: %s; done first or before exosim started: %s"
      % (time.monotonic() - t0, ", ".join(interrupted) or "none",
         ", ".join(s for s, _, _ in SIGNALLED if s not in interrupted) or "none"))
if len(interrupted) < len(SIGNALLED) // 2:
    failures.append("fewer than half of the subcommands were interrupted while working: %s" % interrupted)

if failures:
    print("check_exit_codes: %d failures:" % len(failures))
    for f in failures:
        print("  " + f)
    sys.exit(1)
print("check_exit_codes: ok")
