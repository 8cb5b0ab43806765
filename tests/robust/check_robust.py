"""exosim at the edges (issue #11; docs/config.md, "Limits" and "Signals"): one case per run,

    check_robust.py EXOSIM REPO WORKDIR CASE

each asserting the exit code, the message and the files (nothing half-written, an old file
intact, no temporary left). The cases:

  exit_codes     `exosim --help`'s table of exit codes = README.md's = docs/config.md's
  table_unreadable  a table file that cannot be read: exit 4 (not 2), located
  vertical       a vertical initial link: exit 2 from validate, eval and run alike
  top_level      "a map of top-level keys (...)" names every top-level key of the schema
  utf8_key       invalid UTF-8 in an unknown key is escaped (\\xff), the message is UTF-8
  huge_output    t_end 1e9, dt_out 1e-6: validate warns, run refuses (exit 5), nothing
                 written, an old file intact; --max-output; the free disk space
  config_cap     a config over 16 MiB (file and stdin): exit 4
  binary         random bytes, NUL bytes: "not a YAML text file", exit 2
  out_of_memory  eval --mass-matrix of 10,000 links under a 1 GiB address-space cap: exit 5
  large          validate and eval of 1000 links (<= 0.5 s target, asserted <= 5 s) and of
                 10,000 links within 1 GiB (<= 5 s target, asserted <= 30 s); run of 1000
                 links up to its first step (<= 1 s target, asserted <= 10 s)
  sigint_loading SIGINT at random moments of loading and validation: always exit 130 and
                 the message (or exit 0 when it came too late)
  sigint_writing SIGINT at random moments of writing `template -o`: the old file or the
                 new one whole, never a temporary left
  sto_two_sigints  two SIGINTs 0.3 s apart during a .sto run: exit 130 and the message
  sto_streamed   a .sto run's memory stays bounded (max RSS) and the file is whole
  xfsz           SIGXFSZ under `ulimit -f` (not ignored by the caller): exit 4, no temporary
  warnings       a free slider, millions of steps: in validate and at run's start
  template_prescribed  a template link switched to prescribed with no other edit: valid
"""
import os
import random
import resource
import signal
import subprocess
import sys
import time

EXOSIM, REPO, WORK, CASE = sys.argv[1:5]


def fail(msg):
    sys.exit("check_robust %s: %s" % (CASE, msg))


# An exosim built with AddressSanitizer (tools/ci/sanitize.sh) reserves terabytes of address
# space for its shadow memory at start, so it cannot run under an address-space cap
# (RLIMIT_AS), and its allocator's own memory hides a bound on the max RSS: those checks are
# the Release build's (the README's test command); the rest of each case runs here too.
with open(EXOSIM, "rb") as _f:
    SANITIZED = b"AddressSanitizer" in _f.read()


def skip(msg):
    print("check_robust %s: skipped: %s" % (CASE, msg))
    sys.exit(77)


def run(args, stdin=None, preexec_fn=None, timeout=120):
    p = subprocess.run([EXOSIM] + args, input=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       preexec_fn=preexec_fn, timeout=timeout)
    return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace"), p.stderr


def child_cpu():
    """CPU seconds (user + system) of the children waited for so far: the bounds below are
    on CPU time, which a loaded machine (CI's -j2, other builds) does not stretch."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def expect(rc, want, err, *needles):
    if rc != want:
        fail("exit %d, expected %d; stderr: %r" % (rc, want, err[-600:]))
    for n in needles:
        if n not in err:
            fail("%r not in stderr %r" % (n, err[-600:]))


def write(name, text):
    path = os.path.join(WORK, name)
    with open(path, "w" if isinstance(text, str) else "wb") as f:
        f.write(text)
    return path


def no_temporaries():
    left = [f for f in os.listdir(WORK) if f.startswith(".")]
    if left:
        fail("temporary files left: %s" % left)


LINK = "  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5, stiffness: 1.0e4%s}\n"


def chain(n, extra="", sim="simulation: {t_end: 1, dt_out: 0.01}\n"):
    return "links:\n" + (LINK % extra) * n + sim


def cap_memory(limit):
    def pre():
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    return pre


def interrupt_writing(args, out, old, delay):
    """Writes `old` to `out`, starts exosim ARGS (which writes `out`), sends SIGINT after
    `delay` s; returns the process, its stderr and the text of `out` then."""
    with open(out, "w") as f:
        f.write(old)
    p = subprocess.Popen([EXOSIM] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(delay)
    p.send_signal(signal.SIGINT)
    err = p.communicate(timeout=60)[1].decode()
    with open(out) as f:
        return p, err, f.read()


os.makedirs(WORK, exist_ok=True)
for f in os.listdir(WORK):
    os.unlink(os.path.join(WORK, f))

if CASE == "exit_codes":
    rc, out, err, _ = run(["--help"])
    expect(rc, 0, err)
    section = out[out.index("Exit codes:\n") + len("Exit codes:\n"):]
    rows = []
    for line in section.splitlines():
        if not line.startswith("   ") and line.strip():  # "  CODE meaning"
            code, meaning = line.split(None, 1)
            rows.append([code, meaning])
        elif line.strip():
            rows[-1][1] += " " + line.strip()
    if [r[0] for r in rows] != ["0", "1", "2", "3", "4", "5", "130"]:
        fail("--help's codes: %s" % [r[0] for r in rows])
    for doc in ("README.md", "docs/config.md"):
        text = open(os.path.join(REPO, doc), encoding="utf-8").read()
        for code, meaning in rows:
            row = "| %s | %s |" % (code, meaning)
            if row not in text:
                fail("%s has no row %r (the table of src/cli/exit_codes.hpp, as --help prints it)" % (doc, row))
    # Every subcommand's help ends with the same table.
    listed = [l.split()[0] for l in out.split("Subcommands:\n")[1].split("\n\n")[0].splitlines()
              if l.startswith("  ") and not l.startswith("   ")]
    if not {"eval", "validate", "template", "equations", "inverse", "animate"} <= set(listed):
        fail("--help lists the subcommands %s" % listed)
    for sub in listed:
        rc, out2, err, _ = run([sub, "--help"])
        if rc != 0 or section.strip() not in out2:
            fail("%s --help lacks the table of exit codes" % sub)

elif CASE == "table_unreadable":
    cfg = write("t.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5,\n"
                          "     force: {phi: {table: {file: missing.csv}}}}\n")
    for sub in ("validate", "eval"):
        rc, out, err, _ = run([sub, cfg])
        expect(rc, 4, err, "t.yaml:3:34: links[0].force.phi.table.file: cannot read '%s/missing.csv'" % WORK)
    os.mkdir(os.path.join(WORK, "dir.csv"))
    cfg = write("d.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5,\n"
                          "     force: {phi: {table: {file: dir.csv}}}}\n")
    rc, out, err, _ = run(["validate", cfg])
    expect(rc, 4, err, "Is a directory")
    os.rmdir(os.path.join(WORK, "dir.csv"))
    # With a config error beside it: 2, both reported.
    cfg = write("b.yaml", "links:\n  - {mass: -1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5,\n"
                          "     force: {phi: {table: {file: missing.csv}}}}\n")
    rc, out, err, _ = run(["validate", cfg])
    expect(rc, 2, err, "cannot read", "links[0].mass: must be > 0")

elif CASE == "vertical":
    cfg = write("v.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5,\n"
                          "     initial: {psi: 1.5707963267948966}}\nsimulation: {t_end: 1}\n")
    msgs = []
    for sub in ("validate", "eval", "run"):
        args = [sub, cfg] + (["-o", os.path.join(WORK, "v.csv")] if sub == "run" else [])
        rc, out, err, _ = run(args)
        expect(rc, 2, err, "vertical")
        if out:
            fail("%s wrote to stdout: %r" % (sub, out[:200]))
        msgs.append(err)
    if len(set(msgs)) != 1:
        fail("validate, eval and run say different things: %r" % msgs)
    if os.path.exists(os.path.join(WORK, "v.csv")):
        fail("run wrote its output")
    no_temporaries()

elif CASE == "top_level":
    cfg = write("l.yaml", "- 1\n- 2\n")
    rc, out, err, _ = run(["validate", cfg])
    expect(rc, 2, err, "expected a map of top-level keys (schema_version, angles, gravity, chart, links, "
                       "external_forces, simulation, definitions")

elif CASE == "utf8_key":
    # In a file such a key is refused before it is read (not UTF-8 text); in a --set it is
    # an unknown key, named escaped.
    cfg = write("u.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5}\n")
    p = subprocess.run([EXOSIM.encode(), b"validate", cfg.encode(), b"--set", b"links[0].ma\xffss=1"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    err = p.stderr.decode("utf-8")  # strict: every byte of the message is UTF-8
    expect(p.returncode, 2, err, "ma\\xffss")
    cfg = write("u2.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5}\nmaße: 1\n".encode())
    rc, out, err, raw = run(["validate", cfg])
    expect(rc, 2, err, "'maße'")  # valid UTF-8 stays as it is

elif CASE == "huge_output":
    cfg = write("h.yaml", chain(1, sim="simulation: {t_end: 1.0e9, dt_out: 1.0e-6}\n"))
    rc, out, err, _ = run(["validate", cfg])
    expect(rc, 0, err, "warning: simulation: the trajectory will be about", "more than --max-output 2 GiB")
    old = write("old.csv", "precious\n")
    rc, out, err, _ = run(["run", cfg, "-o", old], timeout=30)
    expect(rc, 5, err, "exosim: the trajectory would be about", "more than --max-output 2 GiB")
    if open(old).read() != "precious\n":
        fail("the old output was changed")
    no_temporaries()
    rc, out, err, _ = run(["run", cfg], timeout=30)  # standard output too
    expect(rc, 5, err, "more than --max-output")
    if out:
        fail("rows on stdout")
    # A small run beyond a small --max-output; within a raised one.
    small = write("s.yaml", chain(1, extra=", initial: {psi: -1.0, phi_rate: 2.0}"))
    rc, out, err, _ = run(["run", small, "-o", os.path.join(WORK, "s.csv"), "--max-output", "10K"])
    expect(rc, 5, err, "more than --max-output 10 KiB")
    rc, out, err, _ = run(["run", small, "-o", os.path.join(WORK, "s.csv"), "--max-output", "1M"])
    expect(rc, 0, err)
    rc, out, err, _ = run(["run", small, "--max-output", "lots"])
    expect(rc, 2, err, "--max-output: expected a size")
    # A limit above the estimate, but more than the disk holds.
    rc, out, err, _ = run(["run", cfg, "-o", os.path.join(WORK, "h.csv"), "--max-output", "1000000T"], timeout=30)
    expect(rc, 5, err, "free; free some space or write elsewhere")
    no_temporaries()

elif CASE == "config_cap":
    big = "# " + "x" * 1000 + "\n"
    text = chain(1) + big * (17 * 1024)
    cfg = write("big.yaml", text)
    rc, out, err, _ = run(["validate", cfg])
    expect(rc, 4, err, "exosim: cannot read '%s': more than 16 MiB, the most a config file may have" % cfg)
    rc, out, err, _ = run(["validate", "-"], stdin=text.encode())
    expect(rc, 4, err, "cannot read standard input: more than 16 MiB")

elif CASE == "binary":
    rng = random.Random(11)
    rnd = write("r.yaml", bytes(rng.getrandbits(8) for _ in range(1 << 16)))
    rc, out, err, _ = run(["eval", rnd])
    expect(rc, 2, err, "not a YAML text file")
    nul = write("n.yaml", b"links:\n  - {mass: 1\x00}\n")
    rc, out, err, _ = run(["eval", nul])
    expect(rc, 2, err, "n.yaml:2:13: not a YAML text file: a NUL byte (a binary file?)")
    lat = write("l.yaml", b"links:\n  - name: caf\xe9\n")
    rc, out, err, _ = run(["validate", lat])
    expect(rc, 2, err, "l.yaml:2:14: not a YAML text file: invalid UTF-8 (byte 0xe9")
    rc, out, err, _ = run(["eval", "/dev/urandom"], timeout=60)
    if rc not in (2, 4):
        fail("/dev/urandom: exit %d: %r" % (rc, err[-300:]))

elif CASE == "out_of_memory":
    if SANITIZED:
        skip("exosim is built with AddressSanitizer, which cannot start under a memory cap")
    cfg = write("m.yaml", chain(10000))
    rc, out, err, _ = run(["eval", cfg, "--mass-matrix"], preexec_fn=cap_memory(1 << 30))
    expect(rc, 5, err, "exosim: out of memory")
    if "internal error" in err or out:
        fail("reported as a bug, or output written: %r" % err)

elif CASE == "large":
    for n, budget, cap in ((1000, 5.0, None), (10000, 30.0, 1 << 30)):
        cfg = write("c%d.yaml" % n, chain(n))
        for sub in ("validate", "eval"):
            t0, c0 = time.monotonic(), child_cpu()
            rc, out, err, _ = run([sub, cfg, "--format", "json"] if sub == "validate" else [sub, cfg],
                                  preexec_fn=cap_memory(cap) if cap and not SANITIZED else None)
            wall, cpu = time.monotonic() - t0, child_cpu() - c0
            expect(rc, 0, err)
            print("check_robust large: %s of %d links: %.2f s CPU (%.2f s wall)" % (sub, n, cpu, wall))
            if cpu > budget:
                fail("%s of %d links took %.1f s of CPU (> %.0f s)" % (sub, n, cpu, budget))
    # exosim run's start at 1000 links (loading, checks, the solver's setup, the output
    # estimate; issue #11 saw 86 s before the first step): stopped by --max-output 1 just
    # before its first step (<= 1 s target, asserted <= 10 s). Only with exodyn::sim.
    if run(["run", "--help"])[0] == 0:
        t0, c0 = time.monotonic(), child_cpu()
        rc, out, err, _ = run(["run", os.path.join(WORK, "c1000.yaml"), "-o", os.path.join(WORK, "r.csv"),
                               "--max-output", "1"])
        wall, cpu = time.monotonic() - t0, child_cpu() - c0
        expect(rc, 5, err, "more than --max-output")
        print("check_robust large: run of 1000 links up to its first step: %.2f s CPU (%.2f s wall)" % (cpu, wall))
        if cpu > 10:
            fail("run of 1000 links took %.1f s of CPU to its first step (> 10 s)" % cpu)

elif CASE == "sigint_loading":
    cfg = write("c.yaml", chain(6000))
    # The signals fall between exosim's start (its handlers are installed first thing) and the
    # end of the loading, as timed here and now: a loaded machine stretches both.
    t0 = time.monotonic()
    run(["--version"])
    t_start = time.monotonic() - t0
    t0 = time.monotonic()
    expect(run(["validate", cfg])[0], 0, "")
    t_full = time.monotonic() - t0
    lo, hi = 1.5 * t_start, max(1.5 * t_start, t_start + 0.8 * (t_full - t_start))
    print("check_robust sigint_loading: start %.3f s, validate %.3f s: signals at %.3f .. %.3f s" %
          (t_start, t_full, lo, hi))
    rng = random.Random(5)
    stopped = 0
    for k in range(12):
        p = subprocess.Popen([EXOSIM, "validate", cfg], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        time.sleep(rng.uniform(lo, hi))
        p.send_signal(signal.SIGINT)
        err = p.communicate(timeout=60)[1].decode()
        if p.returncode == 0:
            continue  # done before the signal
        if p.returncode == -signal.SIGINT and not err:
            continue  # before exosim's first instruction: nothing done
        stopped += 1
        if p.returncode != 130 or err != "exosim: interrupted by SIGINT\n":
            fail("try %d: exit %d, stderr %r" % (k, p.returncode, err[-300:]))
    p = subprocess.Popen([EXOSIM, "eval", cfg], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(lo)
    p.send_signal(signal.SIGTERM)
    err = p.communicate(timeout=60)[1].decode()
    if p.returncode != 143 or "interrupted by SIGTERM" not in err:
        fail("SIGTERM: exit %d, %r" % (p.returncode, err))
    print("check_robust sigint_loading: %d of 12 interrupted" % stopped)
    if stopped == 0:
        fail("no try was interrupted")

elif CASE == "sigint_writing":
    out = os.path.join(WORK, "t.yaml")
    rng = random.Random(7)
    old = "precious: true\n"
    new_seen = old_seen = early = 0
    for k in range(12):
        p, err, text = interrupt_writing(["template", "--links", "1000", "-o", out, "--force"], out, old,
                                         rng.uniform(0.0, 0.02))
        if p.returncode == -signal.SIGINT and not err and text == old:
            early += 1  # before exosim's first instruction (the system loading it): nothing done
        elif p.returncode == 130:
            # Interrupted: the old file, or (the signal came after the rename into place, before
            # the exit) the new one whole; never a torn file, and always the message.
            if "interrupted by SIGINT" not in err:
                fail("try %d: exit 130 without the message (%r)" % (k, err))
            if text == old:
                old_seen += 1
            elif text.startswith("# A starter config") and text.endswith("\n"):
                new_seen += 1
            else:
                fail("try %d: interrupted, and the file is neither the old one nor the new one whole"
                     % k)
        elif p.returncode == 0:
            if not text.startswith("# A starter config") or not text.endswith("\n"):
                fail("try %d: a torn file" % k)
            new_seen += 1
        else:
            fail("try %d: exit %d %r" % (k, p.returncode, err))
        no_temporaries()
    # A run's output: SIGINT before its integration leaves the old file, during it the rows
    # so far (whole rows, renamed into place); never a torn file or a temporary.
    out = os.path.join(WORK, "r.csv")
    cfg = os.path.join(REPO, "tests/cli/run/long.yaml")
    for k in range(8):
        p, err, text = interrupt_writing(["run", cfg, "-o", out, "--max-output", "none", "-q"], out, old,
                                         rng.uniform(0.0, 0.3))
        if p.returncode == -signal.SIGINT and not err and text == old:
            early += 1
            continue
        if p.returncode != 130 or "interrupted by SIGINT" not in err:
            fail("run try %d: exit %d %r" % (k, p.returncode, err[-300:]))
        if text != old:
            lines = text.splitlines()
            if not text.endswith("\n") or not lines[0].startswith("t,") or \
                    any(l.count(",") != lines[0].count(",") for l in lines):
                fail("run try %d: a torn file" % k)
            new_seen += 1
        else:
            old_seen += 1
        no_temporaries()
    print("check_robust sigint_writing: %d interrupted with the old file, %d written whole, %d before "
          "exosim's first instruction" % (old_seen, new_seen, early))

elif CASE in ("sto_two_sigints", "sto_streamed"):
    cfg = os.path.join(REPO, "tests/cli/run/long.yaml")
    out = os.path.join(WORK, "out.sto")
    if CASE == "sto_two_sigints":
        p = subprocess.Popen([EXOSIM, "run", cfg, "-o", out, "--max-output", "none", "-q"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        time.sleep(0.3)
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
        err = p.communicate(timeout=60)[1].decode()
        expect(p.returncode, 130, err, "exosim: interrupted by SIGINT")
        no_temporaries()
        if os.path.exists(out):
            text = open(out).read()
            n_rows = int(text.split("nRows=")[1].split("\n")[0])
            if len(text.split("endheader\n")[1].splitlines()) != n_rows + 1:
                fail("the .sto file does not hold nRows rows")
    else:
        # about 60 MB of rows (200,001); the rows wait in a scratch file, not in memory
        p = subprocess.Popen([EXOSIM, "run", cfg, "-o", out, "--max-output", "none", "-q",
                              "--set", "simulation.t_end=100", "--set", "simulation.dt_out=0.0005"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        err = p.communicate(timeout=600)[1].decode()
        expect(p.returncode, 0, err)
        rss_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
        size_mb = os.path.getsize(out) / 1e6
        print("check_robust sto_streamed: %.0f MB written, max RSS %.0f MB" % (size_mb, rss_mb))
        if size_mb < 40 or (rss_mb > 0.4 * size_mb and not SANITIZED):
            fail("%.0f MB written with a max RSS of %.0f MB" % (size_mb, rss_mb))
        if SANITIZED:
            print("check_robust sto_streamed: the max RSS is not bounded under AddressSanitizer")
        with open(out) as f:
            head = [next(f) for _ in range(3)]
        if head[2] != "nRows=200001\n":
            fail("header %r" % head)
        no_temporaries()

elif CASE == "xfsz":
    out = write("x.csv", "precious\n")

    def limit():  # the default action of SIGXFSZ (the caller does not ignore it): exosim must
        signal.signal(signal.SIGXFSZ, signal.SIG_DFL)
        resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))

    rc, so, err, _ = run(["run", os.path.join(REPO, "examples/two_legs.yaml"), "-o", out], preexec_fn=limit)
    expect(rc, 4, err, "File too large")
    if open(out).read() != "precious\n":
        fail("the old file was changed")
    no_temporaries()

elif CASE == "warnings":
    slider = write("f.yaml", "links:\n  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5}\n"
                             "simulation: {t_end: 2}\n")
    rc, out, err, _ = run(["validate", slider])
    expect(rc, 0, err, "f.yaml: warning: links[0]: link 1 'link1' is elastic with stiffness 0: a free slider")
    stiff = write("k.yaml", chain(1, extra="", sim="simulation: {t_end: 1}\n").replace("1.0e4", "1.0e12"))
    rc, out, err, _ = run(["validate", stiff])
    expect(rc, 0, err, "solver steps to t_end = 1 s")
    for cfg, needle in ((slider, "free slider"), (stiff, "solver steps")):
        # run warns at its start (stopped by the output limit right after)
        rc, out, err, _ = run(["run", cfg, "-o", os.path.join(WORK, "w.csv"), "--max-output", "1"])
        expect(rc, 5, err, "warning: ", needle)

elif CASE == "template_prescribed":
    t = os.path.join(WORK, "t.yaml")
    rc, out, err, _ = run(["template", "--links", "2", "-o", t])
    expect(rc, 0, err)
    text = open(t).read().replace("length: {mode: elastic}", "length: {mode: prescribed, delta: 0.0}", 1)
    write("t.yaml", text)
    rc, out, err, _ = run(["validate", t])
    expect(rc, 0, err)
    if "prescribed" not in out:
        fail("link 1 is not prescribed: %r" % out[:400])

else:
    fail("unknown case")
print("check_robust %s: ok" % CASE)
